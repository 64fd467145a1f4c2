"""BVH motion capture (CMU, LAFAN1, Bandai Namco, Mixamo, most exporters) onto any robot.

The rooms of the BVH work: ``bvh_format`` (the parser and the file's forward kinematics),
``bvh_skeleton`` (the limbs by name, skeleton maps), ``bvh_conventions`` (up, facing, handedness,
units), ``cycle`` (one gait cycle of a take), ``bvh_export`` (our clips out as BVH), and this
module, the import that runs them in turn (their public names are here too).

The import works from where the file's joints are, not from its angles, so the rest pose
(T-pose, A-pose, bones along +x), the rotation channel order and the proportions do not matter:

1. **Forward kinematics** of the file: every joint's position per frame. Position channels on
   joints below the root are read as the joint's whole local translation when they repeat the
   ``OFFSET`` (the usual convention), else as added to it.
2. **Limbs by name** (``bvh_skeleton``): per side the knee (``LeftLeg``, ``LeftKnee``,
   ``LowerLeg_L``, ``l_shin`` ...) and the elbow (``LeftForeArm``, ``LeftElbow``, ``LowerArm_L``
   ...), and from them the hips, ankles, toes, shoulders and wrists; a skeleton map
   (``conf/bvh/*.yaml``) may name any of them instead.
3. **Conventions** (``bvh_conventions``): the up axis, the facing, the handedness and the units,
   read from where the keypoints are. Each can be given instead.
4. **Time**: the keypoints are resampled to ``fps``; ``cycle="auto"`` keeps one gait cycle
   (:func:`~humanoid_rl.motion.cycle.find_cycle`).
5. **Angles**: :func:`humanoid_rl.motion.limbs.retarget_limbs` points the robot's limbs along the
   source's; the clip is turned to face +x at its start; then
   :func:`humanoid_rl.motion.retarget.plant_feet` plants the stance feet.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from humanoid_rl.robot import RobotSpec

from .bvh_conventions import detect_conventions
from .bvh_export import NAME_STYLES, export_bvh
from .bvh_format import UNITS, Bvh, BvhJoint, parse_bvh
from .bvh_skeleton import check_skeleton, find_limbs, joint_side, keypoint_positions, load_skeleton_map
from .clip import Clip, ClipError
from .cycle import find_cycle
from .kinematics import axis_angle_matrix
from .limbs import RobotLimbs, clip_from_keypoints

__all__ = [
    "NAME_STYLES",
    "UNITS",
    "Bvh",
    "BvhJoint",
    "detect_conventions",
    "export_bvh",
    "find_cycle",
    "find_limbs",
    "import_bvh",
    "joint_side",
    "load_skeleton_map",
    "parse_bvh",
    "source_keypoints",
]


def _resample(x: np.ndarray, src_dt: float, fps: float) -> np.ndarray:
    """(F, D) samples every ``src_dt`` seconds -> samples at ``fps``, on Catmull-Rom cubics (so that a 30 fps
    source gives smooth velocities at 60 fps, not steps)."""
    t = np.linspace(0.0, (len(x) - 1) * src_dt, int(round((len(x) - 1) * src_dt * fps)) + 1) / src_dt
    i = np.clip(np.floor(t).astype(int), 0, len(x) - 2)
    u = (t - i)[:, None]
    p0, p1, p2, p3 = (x[np.clip(i + k, 0, len(x) - 1)] for k in (-1, 0, 1, 2))
    return 0.5 * (2 * p1 + (p2 - p0) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u**2 + (3 * p1 - p0 - 3 * p2 + p3) * u**3)


def import_bvh(
    path: str | Path,
    spec: RobotSpec,
    skeleton: dict | None = None,
    *,
    fps: float = 60.0,
    loop: str = "none",
    cycle: str | None = None,
    scale: float | None = None,
    contact: bool = True,
    frames: tuple[int, int] | None = None,
    up: str | None = None,
    forward: str | None = None,
    units: str | None = None,
) -> tuple[Clip, dict[str, object]]:
    """Read a BVH file and retarget it onto ``spec``'s robot (module docstring).

    ``frames`` (first, end) takes a slice of the file; ``loop="wrap"`` when that slice is one cycle
    whose last frame repeats the first; ``cycle="auto"`` finds one cycle and wraps it. ``skeleton`` is a
    map (:func:`load_skeleton_map`) to name joints that the names do not tell. ``up``/``forward``/``units``
    override what :func:`detect_conventions` finds. Returns the clip and what was found and done."""
    path = Path(path)
    if loop not in ("wrap", "none"):
        raise ClipError(f"loop '{loop}' must be 'wrap' or 'none'")
    if cycle not in (None, "auto"):
        raise ClipError(f"cycle '{cycle}' must be 'auto' or not given")
    bvh, total = _read(path, frames)
    skeleton = skeleton or {}
    offset = frames[0] if frames is not None else 0
    span = (offset, offset + len(bvh.motion) - 1)  # the file's frames the clip comes from
    points = keypoint_positions(bvh, find_limbs(bvh, skeleton.get("joints")))
    check_skeleton(points, path)
    conv = detect_conventions(points, up=up or skeleton.get("up"), forward=forward, units=units)
    limbs = RobotLimbs(spec)
    size = limbs.leg_length / conv["leg_length_m"] if scale is None else scale
    # our axes, robot-sized metres, at fps
    ours = {k: _resample(v @ conv["axes"].T * conv["metres"] * size, bvh.frame_time, fps) for k, v in points.items()}
    info = _found(bvh, total, conv, size)
    if cycle == "auto":
        ours, span = _one_cycle(ours, fps, conv, path, offset, bvh.frame_time, info)
        loop = "wrap"
    header = {
        "source": f"BVH {path.name}",
        "source_frames": f"{span[0]}-{span[1]}",
        "retarget_scale": f"{size:.4f}",
        "conventions": f"up {conv['up']}, forward {conv['forward']}, units {conv['units']}"
        + (", mirrored" if conv["mirrored"] else ""),
    }
    clip, solved = clip_from_keypoints(
        limbs, ours, fps=fps, loop=loop, contact=contact, header=header, source=str(path), scale=1.0
    )
    solved.pop("scale")  # the retargeting's own (1: ``ours`` is robot-sized already), not the file's
    return clip, info | solved


def _read(path: Path, frames: tuple[int, int] | None) -> tuple[Bvh, int]:
    """The parsed file, cut to ``frames`` (first, end) if given, and how many frames the file has."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise ClipError(f"{path}: cannot read: {e}") from e
    bvh = parse_bvh(text, str(path))
    total = len(bvh.motion)
    if frames is not None:
        bvh.motion = bvh.motion[frames[0] : frames[1]]
        if len(bvh.motion) < 2:
            raise ClipError(f"{path}: frames {list(frames)} leave fewer than 2 of its {total} frames")
    return bvh, total


def _found(bvh: Bvh, total: int, conv: dict, size: float) -> dict[str, object]:
    """What the import found in the file, for its report."""
    return {
        "frames_in_file": total,
        "file_fps": 1.0 / bvh.frame_time,
        "up": conv["up"],
        "forward": conv["forward"],
        "mirrored": conv["mirrored"],
        "units": conv["units"],
        "source_leg_length_m": conv["leg_length_m"],
        "scale": size,
        "position_channels": _position_channels(bvh),
    }


def _one_cycle(
    ours: dict[str, np.ndarray], fps: float, conv: dict, path: Path, offset: int, frame_time: float, info: dict
) -> tuple[dict[str, np.ndarray], tuple[int, int]]:
    """``cycle="auto"``: the keypoints cut to one gait cycle, and the file's frames it spans (what
    :func:`find_cycle` found goes into ``info``)."""
    try:
        first, last, found = find_cycle(ours, fps)
    except ClipError as e:
        raise ClipError(
            f"{path}: {e} (detected up {conv['up']}, forward {conv['forward']}, units {conv['units']}; "
            "if one is wrong, give --up, --forward or --units)"
        ) from None
    info.update(found, cycle_frames=(first, last))
    span = (offset + int(round(first / fps / frame_time)), offset + int(round(last / fps / frame_time)))
    return {k: v[first : last + 1] for k, v in ours.items()}, span


def source_keypoints(path: str | Path, clip: Clip, skeleton: dict | None = None) -> dict[str, np.ndarray]:
    """The keypoints of the BVH file an imported ``clip`` came from, over the frames it took (its
    ``source_frames``), in our axes and metres and turned to face +x at the start, as the clip is: for a
    picture of the source beside the clip."""
    path = Path(path)
    bvh = parse_bvh(path.read_text(), str(path))
    first, last = (int(v) for v in clip.header.get("source_frames", f"0-{len(bvh.motion) - 1}").split("-"))
    bvh.motion = bvh.motion[first : last + 1]
    points = keypoint_positions(bvh, find_limbs(bvh, (skeleton or {}).get("joints")))
    found = dict(re.findall(r"(up|forward|units) (\S+?)(?:,|$)", clip.header.get("conventions", "")))
    conv = detect_conventions(points, up=found.get("up"), forward=found.get("forward"), units=found.get("units"))
    ours = {k: v @ conv["axes"].T * conv["metres"] for k, v in points.items()}
    left = ours["left_hip"][0] - ours["right_hip"][0]
    turn = axis_angle_matrix(np.array([0.0, 0.0, 1.0]), -np.arctan2(-left[0], left[1]))
    start = (ours["left_hip"][0] + ours["right_hip"][0]) / 2 * [1.0, 1.0, 0.0]
    return {k: (v - start) @ turn.T for k, v in ours.items()}


def _position_channels(bvh: Bvh) -> str:
    below = [j for j in bvh.joints if j.parent >= 0 and any(c.endswith("position") for c in j.channels)]
    if not below:
        return "root only"
    how = "whole translation" if bvh.positions_replace_offsets() else "added to the offset"
    return f"on {len(below)} joints below the root ({how})"
