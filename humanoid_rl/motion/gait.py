"""A steady walking cycle made from foot and pelvis trajectories and inverse kinematics.

The pelvis moves forward at constant speed with a small vertical bob; each foot is planted flat
for ``duty`` of the cycle and swings forward one stride in the rest, on a smooth profile that lifts
its sole by ``clearance``. The leg angles come from Gauss-Newton inverse kinematics on the
robot's own kinematics (the URDF), solving every frame at once; the arms swing opposite to the
legs. :func:`clip_report` measures what makes a clip usable: speed, foot slide, sole penetration,
clearance, joint-limit margins, arm/leg phase and the seam of the loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_rl.robot import RobotSpec

from .clip import Clip, robot_path
from .kinematics import Kinematics, gauss_newton, quat_to_matrix, smooth_step

__all__ = [
    "MAX_JOINT_SPEED",
    "MAX_STANCE_ERROR_MM",
    "MAX_STANCE_SLIDE_MM",
    "GaitParams",
    "clip_report",
    "generate_stand",
    "generate_walk",
    "import_report",
    "plausibility_problems",
    "sole_corners",
]


@dataclass(frozen=True)
class GaitParams:
    speed: float = 0.4  # m/s, forward
    period: float = 1.0  # s, one full cycle (two steps)
    clearance: float = 0.06  # m, swing sole lift at mid-swing
    duty: float = 0.6  # fraction of the cycle each foot is planted (0.5 = no double support)
    pelvis_height: float = 0.725  # m, mean base height above the ground (knees >= 0.4 rad)
    bob: float = 0.01  # m, base height oscillation (highest at mid-stance)
    arm_swing: float = 0.35  # rad, shoulder pitch amplitude
    elbow: float = 0.35  # rad, mean elbow flexion
    fps: float = 60.0

    @property
    def stride(self) -> float:
        """m: how far the root advances per cycle (each foot moves this far per swing)."""
        return self.speed * self.period


def _foot_track(phase: np.ndarray, swing_start: float, p: GaitParams) -> tuple[np.ndarray, np.ndarray]:
    """Sole-centre x and height for a foot that lifts off at ``swing_start`` (in cycles).

    Each stance is centred under the base (base x = stride * phase), so a foot lands half a
    stance ahead of the base and leaves half a stance behind it."""
    swing = 1.0 - p.duty
    mid_stance = swing_start + swing + p.duty / 2
    cycle = np.floor(phase - swing_start)
    u = phase - swing_start - cycle  # time since this cycle's lift-off, in cycles
    plant = p.stride * (mid_stance + cycle)  # where the foot stands after this cycle's swing
    s = np.clip(u / swing, 0.0, 1.0)
    in_swing = u < swing
    x = np.where(in_swing, plant - p.stride + p.stride * smooth_step(s), plant)
    z = np.where(in_swing, p.clearance * (1 - np.cos(2 * np.pi * s)) / 2, 0.0)
    return x, z


def sole_corners(kin: Kinematics, link: str) -> np.ndarray:
    """(P, 3) the lowest points of the link's collision shapes (a box sole's 4 corners), in the link frame."""
    return kin.sole_points(link)


def sole_corners_world(kin: Kinematics, feet, root_pos, root_quat, joint_pos) -> np.ndarray:
    """(F, len(feet), P, 3) world positions of each foot's sole points (the feet have as many each)."""
    tf = kin.link_transforms(root_pos, root_quat, joint_pos)
    out = []
    for foot in feet:
        points = kin.sole_points(foot)
        out.append(np.einsum("fij,cj->fci", tf[:, kin.link_names.index(foot)], np.c_[points, np.ones(len(points))]))
    return np.stack(out, 1)[..., :3]


def _place_foot(kin, root_pos, root_quat, q, dofs, foot_idx, sole_offset, target_pos) -> None:
    """The leg angles ``q[:, dofs]`` (in place) that put the sole centre on ``target_pos`` with the sole
    level and facing +x, by Gauss-Newton on all frames at once."""
    f = q.shape[0]

    def residual(qq):  # (m F, J): the angles and their finite-difference neighbours
        m = qq.shape[0] // f
        roots = np.tile(root_pos, (m, 1)), np.tile(root_quat, (m, 1))
        tf = kin.link_transforms(*roots, qq, links=(foot_idx,))[:, foot_idx]
        rot = tf[:, :3, :3]
        sole = rot @ sole_offset + tf[:, :3, 3]
        # orientation error: the sole frame's x and y axes should be world x and y
        return np.concatenate(
            [sole - np.tile(target_pos, (m, 1)), 0.2 * (rot[:, :, 0] - [1, 0, 0]), 0.2 * (rot[:, :, 1] - [0, 1, 0])], 1
        )

    gauss_newton(residual, q, dofs, iters=30, eps=1e-5, damping=1e-6, tol=1e-9)


def generate_walk(spec: RobotSpec, params: GaitParams = GaitParams()) -> Clip:
    """One walking cycle (``period * fps + 1`` rows, the last closing the loop)."""
    p = params
    kin = Kinematics(spec.description, spec.joint_names)
    frames = int(round(p.period * p.fps))
    phase = np.arange(frames + 1) / frames  # 0 .. 1 inclusive
    f = phase.shape[0]
    left, right = spec.feet
    root_pos = np.zeros((f, 3))
    root_pos[:, 0] = p.stride * phase
    # highest at each mid-stance: the left foot's is at 1 - duty / 2, the right's half a cycle later
    root_pos[:, 2] = p.pelvis_height + p.bob * np.cos(4 * np.pi * (phase - (1 - p.duty / 2)))
    root_quat = np.tile([0.0, 0.0, 0.0, 1.0], (f, 1))
    q = np.tile(np.asarray(spec.default_joint_pos, dtype=np.float64), (f, 1))

    # Arms swing opposite to the legs: an arm is furthest back when its own foot is furthest forward.
    swing_start = {left: 0.0, right: 0.5}
    for side, foot in (("left", left), ("right", right)):
        landing = swing_start[foot] + (1 - p.duty)
        for role, value in (
            (f"{side}_shoulder_pitch", p.arm_swing * np.cos(2 * np.pi * (phase - landing))),
            (f"{side}_elbow", p.elbow + 0.15 * np.cos(2 * np.pi * (phase - landing - 0.5))),
            (f"{side}_shoulder_roll", np.full(f, 0.1 if side == "left" else -0.1)),
        ):
            joint = spec.joint(role)  # a robot without the role keeps its default pose there
            if joint is not None:
                q[:, spec.joint_names.index(joint)] = value

    tf0 = kin.link_transforms(root_pos[:1], root_quat[:1], q[:1])
    legs = dict(zip((left, right), kin.leg_joints((left, right))))  # a shared waist holds its pose
    for foot in (left, right):
        idx = kin.link_names.index(foot)
        corners = sole_corners(kin, foot)
        sole_offset = corners.mean(0)
        x, z = _foot_track(phase, swing_start[foot], p)
        # the foot stays at its lateral position under the hip in the default pose
        y = (tf0[0, idx, :3, :3] @ sole_offset + tf0[0, idx, :3, 3])[1]
        target = np.stack([x, np.full(f, y), z], 1)
        _place_foot(
            kin,
            root_pos,
            root_quat,
            q,
            [spec.joint_names.index(n) for n in legs[foot]],
            idx,
            sole_offset,
            target,
        )
    q[-1] = q[0]  # the closing row repeats the first pose exactly (it already does to solver precision)
    return Clip(
        robot=robot_path(spec.description),
        fps=p.fps,
        loop="wrap",
        feet=(left, right),
        joint_names=spec.joint_names,
        root_pos=root_pos,
        root_quat=root_quat,
        joint_pos=q,
        header={"generator": "humanoid_rl.motion.gait", **{k: f"{v:g}" for k, v in vars(p).items()}},
    )


def generate_stand(spec: RobotSpec, *, seconds: float = 1.0, fps: float = 60.0) -> Clip:
    """Standing still at the default pose, soles on the ground."""
    kin = Kinematics(spec.description, spec.joint_names)
    f = int(round(seconds * fps)) + 1
    q = np.tile(np.asarray(spec.default_joint_pos, dtype=np.float64), (f, 1))
    root_quat = np.tile([0.0, 0.0, 0.0, 1.0], (f, 1))
    root_pos = np.zeros((f, 3))
    lowest = sole_corners_world(kin, spec.feet, root_pos[:1], root_quat[:1], q[:1])[..., 2].min()
    root_pos[:, 2] = -lowest
    return Clip(
        robot=robot_path(spec.description),
        fps=fps,
        loop="wrap",
        feet=tuple(spec.feet),
        joint_names=spec.joint_names,
        root_pos=root_pos,
        root_quat=root_quat,
        joint_pos=q,
        header={"generator": "humanoid_rl.motion.gait (stand)"},
    )


def clip_report(clip: Clip, spec: RobotSpec) -> dict[str, float]:
    """Measured plausibility numbers of a clip (see the module docstring)."""
    spec = spec.reordered(list(clip.joint_names)) if tuple(spec.joint_names) != clip.joint_names else spec
    kin = Kinematics(spec.description, clip.joint_names)
    corners = sole_corners_world(kin, clip.feet, clip.root_pos, clip.root_quat, clip.joint_pos)  # (F, 2, 4, 3)
    out: dict[str, float] = {}
    out["period_s"] = clip.duration
    displacement = clip.root_pos[-1] - clip.root_pos[0]
    out["speed_m_s"] = float(np.linalg.norm(displacement[:2]) / clip.duration) if clip.duration > 0 else 0.0
    lowest_all, slide_all, clear_all = np.inf, 0.0, np.inf
    for k, foot in enumerate(clip.feet):
        world = corners[:, k]  # (F, 4, 3)
        low = world[..., 2].min(1)
        lowest_all = min(lowest_all, float(low.min()))
        stance = low < 2e-3  # sole within 2 mm of the ground
        centre = world.mean(1)
        both = stance[1:] & stance[:-1]
        slide = np.linalg.norm(np.diff(centre[:, :2], axis=0), axis=1)[both].sum()
        out[f"{foot}_stance_slide_mm"] = float(slide * 1e3)
        slide_all = max(slide_all, float(slide * 1e3))
        if (~stance).any():
            clear_all = min(clear_all, float(low[~stance].max()))
    out["max_stance_slide_mm"] = slide_all
    out["lowest_sole_point_m"] = lowest_all
    out["swing_clearance_m"] = 0.0 if clear_all == np.inf else clear_all
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    margin = np.minimum(clip.joint_pos - lo, hi - clip.joint_pos).min(0)
    # the fastest joint between two frames (across the seam of a looping clip): a walk's joints stay
    # under about 15 rad/s; a flipped IK branch shows as tens of rad/s (bounded below)
    q = np.concatenate([clip.joint_pos, clip.joint_pos[:1]]) if clip.loop == "wrap" else clip.joint_pos
    out["max_joint_speed_rad_s"] = float(np.abs(np.diff(q, axis=0)).max() * clip.fps) if len(q) > 1 else 0.0
    out["min_joint_margin_rad"] = float(margin.min())
    out["min_joint_margin_pct"] = float((margin / (hi - lo)).min() * 100)
    corr = []
    for side in ("left", "right"):
        a, b = spec.joint(f"{side}_shoulder_pitch"), spec.joint(f"{side}_hip_pitch")
        if a in clip.joint_names and b in clip.joint_names:
            x, y = clip.joint_pos[:, clip.joint_names.index(a)], clip.joint_pos[:, clip.joint_names.index(b)]
            if x.std() > 1e-6 and y.std() > 1e-6:
                corr.append(float(np.corrcoef(x, y)[0, 1]))
    out["arm_leg_correlation"] = min(corr) if corr else 0.0  # < 0: arm swings back as the leg swings forward
    if clip.loop == "wrap":
        # the seam: the velocity into the last row and out of the first should match the rest
        v = np.diff(clip.joint_pos, axis=0) * clip.fps
        out["loop_pose_gap_rad"] = float(np.abs(clip.joint_pos[-1] - clip.joint_pos[0]).max())
        out["loop_velocity_jump_rad_s"] = float(np.abs(v[0] - v[-1]).max())
        out["max_velocity_step_rad_s"] = float(np.abs(np.diff(v, axis=0)).max())
        r = quat_to_matrix(clip.root_quat[[0, -1]])
        out["loop_turn_rad"] = float(np.arccos(np.clip((np.trace(r[0].T @ r[1]) - 1) / 2, -1, 1)))
    return out


def import_report(clip: Clip, spec: RobotSpec, info: dict) -> dict[str, float]:
    """:func:`clip_report` of an imported clip, with the importer's largest stance-foot error (``info``'s
    ``max_stance_error_m``, where the feet were planted) as ``max_stance_error_mm``."""
    report = clip_report(clip, spec)
    if "max_stance_error_m" in info:
        report["max_stance_error_mm"] = float(info["max_stance_error_m"]) * 1e3
    return report


# rad/s: the fastest a joint may move between two frames. Human walking joints stay under about 10-15
# rad/s (the knee at swing, the ankle at push-off); a brisk walk's elbow pumps at up to about 23
# (Bandai-Namco's angry walk at 1.5 m/s). Faster is an inverse-kinematics branch that flipped, or a
# glitch in the capture (29-121 rad/s where seen), and teaches the policy a jerk.
MAX_JOINT_SPEED = {"walk": 25.0, "other": 35.0}
# mm: the farthest a retargeted stance foot may stay from where it is planted (a leg that cannot reach)
MAX_STANCE_ERROR_MM = 10.0
# mm: the most a stance foot may slide over one cycle
MAX_STANCE_SLIDE_MM = 20.0


def plausibility_problems(report: dict[str, float], *, walking: bool = True) -> list[str]:
    """What a clip's report fails of the checks a usable walk must pass (empty when it passes).

    ``walking=False`` skips the checks that only a walk has to meet (speed, period, clearance,
    arm swing) and allows faster joints, for a standing clip or a motion that is not a walk (a run, a
    turn keeps its own speed). An importer's report may add ``max_stance_error_mm``, which is bounded too."""
    problems = []

    def need(ok: bool, text: str) -> None:
        if not ok:
            problems.append(text)

    need(
        report["max_stance_slide_mm"] < MAX_STANCE_SLIDE_MM,
        f"a stance foot slides {report['max_stance_slide_mm']:.1f} mm per cycle (< {MAX_STANCE_SLIDE_MM:g})",
    )
    need(
        report["lowest_sole_point_m"] >= -1e-4,
        f"a sole goes {-report['lowest_sole_point_m'] * 1e3:.1f} mm below the ground",
    )
    need(
        report["lowest_sole_point_m"] <= 5e-3,
        f"the lowest sole point is {report['lowest_sole_point_m'] * 1e3:.1f} mm above the ground (<= 5): the feet hang",
    )
    need(report["min_joint_margin_rad"] >= 0.0, "a joint is outside its limits")
    fastest = MAX_JOINT_SPEED["walk" if walking else "other"]
    need(
        report["max_joint_speed_rad_s"] <= fastest,
        f"a joint moves {report['max_joint_speed_rad_s']:.1f} rad/s between two frames (<= {fastest:g}): a jump",
    )
    if "max_stance_error_mm" in report:  # an import's: how far a planted foot stayed from its lock
        need(
            report["max_stance_error_mm"] <= MAX_STANCE_ERROR_MM,
            f"a stance foot misses the ground by {report['max_stance_error_mm']:.1f} mm (<= {MAX_STANCE_ERROR_MM:g})",
        )
    if "loop_pose_gap_rad" in report:
        need(report["loop_pose_gap_rad"] < 1e-3, f"the loop does not close ({report['loop_pose_gap_rad']:.4f} rad)")
    if walking:
        # a walk of a ~1.2 m robot: 1.7 m/s is a Froude number v^2 / (g leg) of 0.5 for its 0.6 m
        # legs, where humans change from walking to running (a comfortable walk is near 0.25)
        need(0.2 <= report["speed_m_s"] <= 1.7, f"speed {report['speed_m_s']:.2f} m/s (0.2 - 1.7)")
        need(0.5 <= report["period_s"] <= 1.4, f"period {report['period_s']:.2f} s (0.5 - 1.4)")
        need(
            0.03 <= report["swing_clearance_m"] <= 0.15,
            f"swing clearance {report['swing_clearance_m'] * 100:.1f} cm (3 - 15)",
        )
        need(report["arm_leg_correlation"] < -0.5, "the arms do not swing opposite to the legs")
        if "loop_velocity_jump_rad_s" in report:
            need(
                report["loop_velocity_jump_rad_s"] <= 1.5 * report["max_velocity_step_rad_s"],
                "the velocity jumps at the loop point more than half again as much as anywhere else",
            )
    return problems
