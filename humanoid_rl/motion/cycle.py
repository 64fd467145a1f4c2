"""One gait cycle from a long take: the two successive foot-strikes of the same foot that match best.

Works on keypoints (hips, knees, ankles, toes ... by name) in our axes and robot-scaled metres, so
any source that gives them (a BVH file after :mod:`humanoid_rl.motion.bvh_conventions`) can use it.
"""

from __future__ import annotations

import numpy as np

from .clip import ClipError
from .limbs import SIDES
from .retarget import ContactParams, detect_stance, stance_segments

__all__ = ["find_cycle"]


def find_cycle(
    points: dict[str, np.ndarray],
    fps: float,
    *,
    min_period: float = 0.4,
    max_period: float = 2.0,
    min_speed: float = 0.2,
):
    """(first, last) frames of the cleanest gait cycle in ``points`` (keypoints in our axes, robot-scaled
    metres, at ``fps``): two successive foot-strikes of the same foot whose poses (keypoints relative to the
    hips, in the heading frame) and velocities differ least, and which moves at ``min_speed`` [m/s] at
    least (a walk, not a shuffle on the spot). Also returns how many strikes were found and
    the chosen pair's pose and velocity gaps."""
    f = len(points["left_hip"])
    hips = (points["left_hip"] + points["right_hip"]) / 2
    left = points["left_hip"] - points["right_hip"]
    yaw = np.arctan2(-left[:, 0], left[:, 1])  # the heading: left turned a quarter turn clockwise
    c, s = np.cos(-yaw), np.sin(-yaw)
    rel = np.stack([p - hips for p in points.values()], 1)  # (F, K, 3)
    local = np.stack(
        [
            c[:, None] * rel[..., 0] - s[:, None] * rel[..., 1],
            s[:, None] * rel[..., 0] + c[:, None] * rel[..., 1],
            rel[..., 2],
        ],
        -1,
    )
    pose = local.reshape(f, -1)
    vel = np.gradient(pose, axis=0) * fps
    hv = np.gradient(hips, axis=0) * fps
    root_vel = np.stack([c * hv[:, 0] - s * hv[:, 1], s * hv[:, 0] + c * hv[:, 1], hv[:, 2]], -1)
    feet = [f"{side}_{'toe' if f'{side}_toe' in points else 'ankle'}" for side in SIDES]
    low = np.stack([np.minimum(points[f"{side}_ankle"][:, 2], points[k][:, 2]) for side, k in zip(SIDES, feet)], 1)
    low -= low.min()
    centre = np.stack([points[f"{side}_ankle"][:, :2] for side in SIDES], 1)
    mask = detect_stance(low, centre, np.zeros((f, 2)), fps, ContactParams(height=0.03))
    best, strikes = None, 0
    for k in range(2):
        starts = [a for a, _ in stance_segments(mask[:, k]) if a > 0]
        strikes += len(starts)
        for a, b in zip(starts, starts[1:]):
            if not min_period * fps <= b - a <= max_period * fps:
                continue
            if np.linalg.norm(hips[b, :2] - hips[a, :2]) * fps / (b - a) < min_speed:
                continue
            pose_gap = float(np.sqrt(np.mean((pose[a] - pose[b]) ** 2)))
            vel_gap = float(np.sqrt(np.mean((vel[a] - vel[b]) ** 2) + np.mean((root_vel[a] - root_vel[b]) ** 2)))
            turn = float(abs(np.angle(np.exp(1j * (yaw[b] - yaw[a])))))
            # 0.1 s: a velocity gap as the pose gap it makes in that time; 0.1 m per radian of turn
            score = pose_gap + 0.1 * vel_gap + 0.1 * turn
            if best is None or score < best[0]:
                best = (score, a, b, pose_gap, vel_gap, turn)
    if best is None:
        raise ClipError(
            f"no gait cycle found: {strikes} foot-strikes, none followed by the same foot's next within "
            f"{min_period}-{max_period} s at {min_speed} m/s or more; give the cycle's frames (--frames FIRST END "
            "--loop wrap) instead"
        )
    found = {"foot_strikes": strikes, "cycle_pose_gap_m": best[3], "cycle_velocity_gap_m_s": best[4]}
    return best[1], best[2], found | {"cycle_turn_deg": float(np.degrees(best[5]))}
