"""BVH motion capture (CMU, LAFAN1, Bandai Namco, Mixamo, most exporters) onto any robot, and our clips out as BVH.

A BVH file is a skeleton (``HIERARCHY``: joints with an ``OFFSET`` from their parent and
``CHANNELS``) and one row of channel values per frame (``MOTION``). The parser here is small on
purpose: the format is a few keywords, and the maintained PyPI parsers add dependencies without
doing the part that matters here, the retargeting.

The import works from where the file's joints are, not from its angles, so the rest pose
(T-pose, A-pose, bones along +x), the rotation channel order and the proportions do not matter:

1. **Forward kinematics** of the file: every joint's position per frame. Position channels on
   joints below the root are read as the joint's whole local translation when they repeat the
   ``OFFSET`` (the usual convention), else as added to it.
2. **Limbs by name** (:func:`find_limbs`): per side the knee (``LeftLeg``, ``LeftKnee``,
   ``LowerLeg_L``, ``l_shin`` ...) and the elbow (``LeftForeArm``, ``LeftElbow``, ``LowerArm_L``
   ...); the thigh's and upper arm's tops are their parents, the ankle and the wrist their
   children, the toe the ankle's child or End Site. A skeleton map (``conf/bvh/*.yaml``) may name
   any of them instead.
3. **Conventions** (:func:`detect_conventions`): the up axis (the one along which the shoulders
   stand above the ankles), the facing (the hip line's normal), the handedness (a mirrored file
   has its toes pointing backwards against that facing) and the units (the ones that make the
   legs human: m, cm, mm, inches or CMU's 0.0564 m). Each can be given instead.
4. **Time**: the keypoints are resampled to ``fps``; ``cycle="auto"`` keeps one gait cycle
   (:func:`find_cycle`).
5. **Angles**: :func:`humanoid_rl.motion.limbs.retarget_limbs` points the robot's limbs along the
   source's; the clip is turned to face +x at its start; then
   :func:`humanoid_rl.motion.retarget.plant_feet` plants the stance feet.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from humanoid_rl.errors import ConfigError
from humanoid_rl.robot import RobotSpec

from .clip import Clip, ClipError
from .kinematics import axis_angle_matrix, euler_zxy
from .limbs import KEYPOINTS, SIDES, RobotLimbs, clip_from_keypoints
from .retarget import ContactParams, detect_stance, stance_segments

__all__ = [
    "Bvh",
    "BvhJoint",
    "UNITS",
    "detect_conventions",
    "export_bvh",
    "find_cycle",
    "find_limbs",
    "import_bvh",
    "load_skeleton_map",
    "parse_bvh",
    "source_keypoints",
]

AXES = {"x": 0, "y": 1, "z": 2}
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inch": 0.0254, "cmu": 0.0254 / 0.45}  # metres per file unit


@dataclass
class BvhJoint:
    name: str
    parent: int  # index into Bvh.joints, -1 for the root
    offset: np.ndarray  # (3,) from the parent joint, in the file's units and axes
    channels: tuple[str, ...]  # e.g. ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
    end: np.ndarray | None = None  # the End Site offset, if the joint has one


@dataclass
class Bvh:
    joints: list[BvhJoint]
    frame_time: float  # s
    motion: np.ndarray  # (F, total channels)
    source: str = "<memory>"

    def index(self, name: str) -> int:
        for i, j in enumerate(self.joints):
            if j.name == name:
                return i
        raise ClipError(
            f"{self.source}: no joint '{name}' in the BVH hierarchy (it has {[j.name for j in self.joints]})"
        )

    def positions_replace_offsets(self) -> bool:
        """Whether position channels below the root hold a joint's whole local translation (they repeat
        its OFFSET, as most exporters write them) rather than a displacement added to it."""
        col, votes = 0, []
        for j in self.joints:
            cols = [col + k for k, ch in enumerate(j.channels) if ch.endswith("position")]
            col += len(j.channels)
            if j.parent < 0 or len(cols) != 3 or np.linalg.norm(j.offset) < 1e-6:
                continue
            v = self.motion[:, cols]
            votes.append(np.median(np.linalg.norm(v - j.offset, axis=1)) < np.median(np.linalg.norm(v, axis=1)))
        return bool(votes) and sum(votes) * 2 >= len(votes)

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """(F, J, 3, 3) rotations and (F, J, 3) positions of every joint, in the file's axes and units."""
        f = len(self.motion)
        rot = np.zeros((f, len(self.joints), 3, 3))
        pos = np.zeros((f, len(self.joints), 3))
        replace = self.positions_replace_offsets()
        col = 0
        for i, j in enumerate(self.joints):
            local_rot = np.broadcast_to(np.eye(3), (f, 3, 3)).copy()
            local_pos = np.broadcast_to(j.offset, (f, 3)).copy()
            for ch in j.channels:
                v = self.motion[:, col]
                col += 1
                axis = AXES[ch[0].lower()]
                if ch.endswith("position"):
                    local_pos[:, axis] = v if j.parent < 0 or replace else local_pos[:, axis] + v
                else:
                    local_rot = local_rot @ axis_angle_matrix(np.eye(3)[axis], np.radians(v))
            if j.parent < 0:
                rot[:, i], pos[:, i] = local_rot, local_pos
            else:
                rot[:, i] = rot[:, j.parent] @ local_rot
                pos[:, i] = pos[:, j.parent] + np.einsum("fij,fj->fi", rot[:, j.parent], local_pos)
        return rot, pos

    def children(self, i: int) -> list[int]:
        return [k for k, j in enumerate(self.joints) if j.parent == i]


def parse_bvh(text: str, source: str = "<memory>") -> Bvh:
    """Read BVH text; errors name the file and line."""
    tokens: list[tuple[int, str]] = [(n, t) for n, line in enumerate(text.splitlines(), 1) for t in line.split()]
    pos = 0

    def take(expect: str | None = None) -> tuple[int, str]:
        nonlocal pos
        if pos >= len(tokens):
            raise ClipError(f"{source}: the file ends early" + (f" (expected '{expect}')" if expect else ""))
        line, tok = tokens[pos]
        pos += 1
        if expect is not None and tok.upper() != expect.upper():
            raise ClipError(f"{source}:{line}: expected '{expect}', found '{tok}'")
        return line, tok

    def number() -> float:
        line, tok = take()
        try:
            return float(tok)
        except ValueError:
            raise ClipError(f"{source}:{line}: expected a number, found '{tok}'") from None

    joints: list[BvhJoint] = []
    take("HIERARCHY")

    def joint(parent: int) -> None:
        line, name = take()
        take("{")
        take("OFFSET")
        offset = np.array([number(), number(), number()])
        take("CHANNELS")
        line, n = take()
        if not n.isdigit():
            raise ClipError(f"{source}:{line}: expected the number of channels, found '{n}'")
        channels = tuple(take()[1] for _ in range(int(n)))
        for ch in channels:
            if len(ch) < 2 or ch[0].lower() not in AXES or ch[1:].lower() not in ("position", "rotation"):
                raise ClipError(f"{source}:{line}: joint '{name}': unknown channel '{ch}' (Xposition ... Zrotation)")
        joints.append(BvhJoint(name, parent, offset, channels))
        me = len(joints) - 1
        while True:
            line, tok = take()
            key = tok.upper()
            if key == "}":
                return
            if key == "JOINT":
                joint(me)
            elif key == "END":
                take("Site")
                take("{")
                take("OFFSET")
                joints[me].end = np.array([number(), number(), number()])
                take("}")
            else:
                raise ClipError(f"{source}:{line}: expected JOINT, End Site or '}}' in joint '{name}', found '{tok}'")

    take("ROOT")
    joint(-1)
    take("MOTION")
    take("Frames:")
    line, n = take()
    if not n.isdigit() or int(n) < 2:
        raise ClipError(f"{source}:{line}: 'Frames:' must be followed by a whole number of at least 2, found '{n}'")
    take("Frame")
    take("Time:")
    frame_time = number()
    if not 1e-4 <= frame_time <= 10.0:  # 10 kHz to 0.1 Hz; also refuses nan and inf
        raise ClipError(f"{source}: 'Frame Time:' must be 0.0001-10 s per frame, found {frame_time}")
    width = sum(len(j.channels) for j in joints)
    values = tokens[pos:]
    if len(values) != int(n) * width:
        raise ClipError(f"{source}: {n} frames of {width} channels need {int(n) * width} numbers, found {len(values)}")
    try:
        motion = np.array([float(t) for _, t in values]).reshape(int(n), width)
    except ValueError:
        bad = next((ln, t) for ln, t in values if not _is_float(t))
        raise ClipError(f"{source}:{bad[0]}: expected a number, found '{bad[1]}'") from None
    if not np.isfinite(motion).all():
        raise ClipError(f"{source}: frame {int(np.argwhere(~np.isfinite(motion))[0, 0])} has a non-finite value")
    return Bvh(joints, frame_time, motion, source)


def _is_float(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


# ---------------------------------------------------------------------------------------------------
# the source's limbs, by name


_KNEE = {"knee", "leg", "lowerleg", "lowleg", "shin", "calf", "crus"}
_ELBOW = {"elbow", "forearm", "lowerarm", "lowarm"}
_MAP_KEYS = tuple(f"{side}_{k}" for side in SIDES for k in KEYPOINTS)


def joint_side(name: str) -> tuple[str, str] | None:
    """(side, body part in lowercase letters) of a joint name, or None when it names no side: ``LeftLeg``,
    ``LowerLeg_L``, ``l_knee``, ``LHipJoint``, ``mixamorig:LeftForeArm``, ``Bip01 L Calf``."""
    n = re.split(r"[:|]", name)[-1]
    n = re.sub(r"^(bip0?1|model|character|skel)[ _]", "", n, flags=re.IGNORECASE)
    low = n.lower()
    side = rest = None
    for word, s in (("left", "left"), ("right", "right")):
        if low.startswith(word):
            side, rest = s, n[len(word) :]
        elif low.endswith(word) and len(low) > len(word):
            side, rest = s, n[: -len(word)]
    if side is None:
        m = re.match(r"^(.*?)[_. ]([LlRr])$", n) or None
        if m:
            side, rest = ("left" if m.group(2) in "Ll" else "right"), m.group(1)
        elif len(n) > 1 and n[0] in "LlRr" and (n[1] in "_. " or (n[0].isupper() and n[1].isupper())):
            side, rest = ("left" if n[0] in "Ll" else "right"), n[1:]
    if side is None:
        return None
    return side, re.sub(r"[^a-z]", "", rest.lower())


# a keypoint: (joint index, whether it is that joint's End Site rather than the joint itself)
Keypoint = tuple[int, bool]


def find_limbs(bvh: Bvh, hint: dict[str, str] | None = None) -> dict[str, Keypoint]:
    """``{side}_{keypoint}`` (:data:`humanoid_rl.motion.limbs.KEYPOINTS`) -> where it is in the file (module
    docstring, step 2). ``hint`` maps any of those keys to a joint name and wins over the names."""
    hint = dict(hint or {})
    unknown = sorted(set(hint) - set(_MAP_KEYS))
    if unknown:
        raise ClipError(f"{bvh.source}: skeleton map keys {unknown} are not keypoints; known: {list(_MAP_KEYS)}")
    out: dict[str, Keypoint] = {key: (bvh.index(name), False) for key, name in hint.items()}
    sides = [joint_side(j.name) for j in bvh.joints]

    def by_part(side: str, parts: set[str]) -> int | None:
        for i, s in enumerate(sides):
            if s is not None and s[0] == side and s[1] in parts:
                return i
        return None

    def above(i: int) -> int:
        """The nearest ancestor some distance away (skipping zero-length joints)."""
        p = bvh.joints[i].parent
        while (
            p >= 0 and np.linalg.norm(bvh.joints[_child_towards(bvh, p, i)].offset) < 1e-6 and bvh.joints[p].parent >= 0
        ):
            p = bvh.joints[p].parent
        return p

    def below(i: int) -> Keypoint | None:
        """The first child some distance away, else the End Site."""
        for c in bvh.children(i):
            if np.linalg.norm(bvh.joints[c].offset) > 1e-6:
                return c, False
            deeper = below(c)
            if deeper is not None:
                return deeper
        end = bvh.joints[i].end
        return (i, True) if end is not None and np.linalg.norm(end) > 1e-6 else None

    for side in SIDES:
        for middle, top, bottom, parts, what in (
            ("knee", "hip", "ankle", _KNEE, "knee (LeftLeg, LeftKnee, LowerLeg_L, ...)"),
            ("elbow", "shoulder", "wrist", _ELBOW, "elbow (LeftForeArm, LeftElbow, LowerArm_L, ...)"),
        ):
            key = f"{side}_{middle}"
            if key not in out:
                i = by_part(side, parts)
                if i is None:
                    raise ClipError(
                        f"{bvh.source}: no {side} {what} among the joints {[j.name for j in bvh.joints]}; name it "
                        f"in a skeleton map ({key}: JointName, --skeleton map.yaml)"
                    )
                out[key] = (i, False)
            j = out[key][0]
            out.setdefault(f"{side}_{top}", (above(j), False))
            end = below(j)
            if end is None and middle == "knee":
                raise ClipError(f"{bvh.source}: the {side} knee '{bvh.joints[j].name}' has no ankle below it")
            if end is not None:
                out.setdefault(f"{side}_{bottom}", end)
        ankle = out[f"{side}_ankle"]
        if f"{side}_toe" not in out and not ankle[1]:
            toe = below(ankle[0])
            if toe is not None:
                out[f"{side}_toe"] = toe
    return out


def _child_towards(bvh: Bvh, parent: int, i: int) -> int:
    while bvh.joints[i].parent != parent:
        i = bvh.joints[i].parent
    return i


def keypoint_positions(bvh: Bvh, limbs: dict[str, Keypoint]) -> dict[str, np.ndarray]:
    """(F, 3) positions of each keypoint, in the file's axes and units."""
    rot, pos = bvh.global_transforms()
    out = {}
    for key, (i, end) in limbs.items():
        out[key] = pos[:, i] + (rot[:, i] @ bvh.joints[i].end if end else 0.0)
    return out


# ---------------------------------------------------------------------------------------------------
# conventions


def _axis_name(v: np.ndarray) -> str:
    k = int(np.argmax(np.abs(v)))
    return ("+" if v[k] > 0 else "-") + "xyz"[k]


def _axis_vector(name: str, what: str) -> np.ndarray:
    m = re.fullmatch(r"([+-]?)([xyz])", name.strip().lower())
    if not m:
        raise ClipError(f"--{what} '{name}' must be an axis: x, y, z, -x, -y or -z")
    return np.eye(3)[AXES[m.group(2)]] * (-1.0 if m.group(1) == "-" else 1.0)


def detect_conventions(
    points: dict[str, np.ndarray], *, up: str | None = None, forward: str | None = None, units: str | None = None
) -> dict[str, object]:
    """The file's up axis, facing, handedness and units from its keypoints (module docstring, step 3);
    a given ``up``, ``forward`` (the file axis the subject faces at the start; a hip line facing the
    other way then means a mirrored file) or ``units`` wins.

    Returns ``axes`` (3, 3) with ours = axes @ file's (rows: our x, y, z), ``metres`` per file unit, and
    what was found, for the report."""
    ankles = (points["left_ankle"] + points["right_ankle"]) / 2
    shoulders = (points["left_shoulder"] + points["right_shoulder"]) / 2
    if up is None:
        up_v = np.eye(3)[np.argmax(np.abs((shoulders - ankles).mean(0)))]
        up_v = up_v * np.sign((shoulders - ankles).mean(0) @ up_v)
    else:
        up_v = _axis_vector(up, "up")
    n0 = max(1, len(ankles) // 10)  # the first tenth of the take
    left = points["left_hip"] - points["right_hip"]
    facing_each = np.cross(left, up_v)  # per frame: the subject may turn
    facing = facing_each[:n0].mean(0)
    facing -= up_v * (facing @ up_v)
    mirrored = False
    if "left_toe" in points and "right_toe" in points:
        # the toes point behind the hips' facing in a mirrored file (its left is on the right)
        along = [np.sum((points[f"{s}_toe"] - points[f"{s}_ankle"]) * facing_each, -1) for s in SIDES]
        mirrored = bool(np.median(np.concatenate(along)) < 0)
    if forward is not None:  # the way the subject faces, told: a hip line that says otherwise is mirrored
        fwd = _axis_vector(forward, "forward")
        if abs(fwd @ up_v) > 0.5:
            raise ClipError(f"--forward {forward} is the up axis {_axis_name(up_v)}")
        mirrored = bool(facing @ fwd < 0)
    else:
        fwd = -facing if mirrored else facing
    fwd = fwd - up_v * (fwd @ up_v)
    fwd /= np.linalg.norm(fwd)
    y = np.cross(up_v, fwd)
    axes = np.stack([fwd, -y if mirrored else y, up_v])
    leg = np.median(
        np.mean(
            [
                np.linalg.norm(points[f"{s}_knee"] - points[f"{s}_hip"], axis=1)
                + np.linalg.norm(points[f"{s}_ankle"] - points[f"{s}_knee"], axis=1)
                for s in SIDES
            ],
            axis=0,
        )
    )
    if units is None:
        units = min(UNITS, key=lambda u: abs(np.log(leg * UNITS[u] / 0.85)))  # a human's hip-knee-ankle: ~0.85 m
    elif units not in UNITS:
        raise ClipError(f"--units '{units}' must be one of {list(UNITS)}")
    return {
        "axes": axes,
        "metres": UNITS[units],
        "up": _axis_name(up_v),
        "forward": _axis_name(fwd),
        "mirrored": mirrored,
        "units": units,
        "leg_length_m": float(leg * UNITS[units]),
    }


# ---------------------------------------------------------------------------------------------------
# one gait cycle from a long take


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


# ---------------------------------------------------------------------------------------------------
# the import


def load_skeleton_map(path: str | Path) -> dict:
    """A skeleton map: ``{"up": "y", "joints": {"left_knee": "LeftLeg", ...}}``, every entry optional: the
    keys are :data:`_MAP_KEYS`, plus the older ``root``, ``{side}_hip``, ``_knee``, ``_ankle``, ``_shoulder``
    (the upper arm) and ``_elbow`` (the root is no longer needed and is ignored)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ClipError(f"{path}: cannot read the skeleton map: {e}") from e
    if not isinstance(data, dict) or not isinstance(data.get("joints", {}), dict):
        raise ClipError(f"{path}: expected a mapping with 'up' and 'joints' (keypoint: joint name); got {data!r}")
    joints = {str(k): str(v) for k, v in (data.get("joints") or {}).items() if k != "root"}
    unknown = sorted(set(joints) - set(_MAP_KEYS))
    if unknown:
        raise ClipError(f"{path}: 'joints' keys {unknown} are not keypoints; known: {list(_MAP_KEYS)}")
    up = data.get("up")
    if up is not None and not re.fullmatch(r"[+-]?[xyz]", str(up).lower()):
        raise ClipError(f"{path}: 'up: {up}' must be x, y or z (or -x, -y, -z)")
    return {"up": None if up is None else str(up).lower(), "joints": joints}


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
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise ClipError(f"{path}: cannot read: {e}") from e
    bvh = parse_bvh(text, str(path))
    if loop not in ("wrap", "none"):
        raise ClipError(f"loop '{loop}' must be 'wrap' or 'none'")
    if cycle not in (None, "auto"):
        raise ClipError(f"cycle '{cycle}' must be 'auto' or not given")
    total = len(bvh.motion)
    if frames is not None:
        bvh.motion = bvh.motion[frames[0] : frames[1]]
        if len(bvh.motion) < 2:
            raise ClipError(f"{path}: frames {list(frames)} leave fewer than 2 of its {total} frames")
    skeleton = skeleton or {}
    offset = frames[0] if frames is not None else 0
    first_file, last_file = offset, offset + len(bvh.motion) - 1
    points = keypoint_positions(bvh, find_limbs(bvh, skeleton.get("joints")))
    _check_skeleton(points, path)
    conv = detect_conventions(points, up=up or skeleton.get("up"), forward=forward, units=units)
    axes, metres = conv["axes"], conv["metres"]
    limbs = RobotLimbs(spec)
    human_leg = conv["leg_length_m"]
    size = limbs.leg_length / human_leg if scale is None else scale
    # our axes, robot-sized metres, at fps
    ours = {k: _resample(v @ axes.T * metres * size, bvh.frame_time, fps) for k, v in points.items()}
    info: dict[str, object] = {
        "frames_in_file": total,
        "file_fps": 1.0 / bvh.frame_time,
        "up": conv["up"],
        "forward": conv["forward"],
        "mirrored": conv["mirrored"],
        "units": conv["units"],
        "source_leg_length_m": human_leg,
        "scale": size,
        "position_channels": _position_channels(bvh),
    }
    if cycle == "auto":
        try:
            first, last, found = find_cycle(ours, fps)
        except ClipError as e:
            raise ClipError(
                f"{path}: {e} (detected up {conv['up']}, forward {conv['forward']}, units {conv['units']}; "
                "if one is wrong, give --up, --forward or --units)"
            ) from None
        ours = {k: v[first : last + 1] for k, v in ours.items()}
        loop = "wrap"
        first_file = offset + int(round(first / fps / bvh.frame_time))
        last_file = offset + int(round(last / fps / bvh.frame_time))
        info.update(found, cycle_frames=(first, last))
    header = {
        "source": f"BVH {path.name}",
        "source_frames": f"{first_file}-{last_file}",
        "retarget_scale": f"{size:.4f}",
        "conventions": f"up {conv['up']}, forward {conv['forward']}, units {conv['units']}"
        + (", mirrored" if conv["mirrored"] else ""),
    }
    clip, solved = clip_from_keypoints(
        limbs, ours, fps=fps, loop=loop, contact=contact, header=header, source=str(path), scale=1.0
    )
    solved.pop("scale")  # the retargeting's own (1: ``ours`` is robot-sized already), not the file's
    return clip, info | solved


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


def _check_skeleton(points: dict[str, np.ndarray], path: Path) -> None:
    """Keypoints that a pose can be read from: finite, the hips apart, every leg bone of some length."""
    for key, p in points.items():
        if not np.isfinite(p).all():
            raise ClipError(f"{path}: {key} is not finite at frame {int(np.argwhere(~np.isfinite(p))[0, 0])}")
    apart = np.linalg.norm(points["left_hip"] - points["right_hip"], axis=-1)
    if not (apart > 1e-6).all():
        raise ClipError(f"{path}: the hips coincide at frame {int(np.argmax(apart <= 1e-6))}: no left from right")
    for side in SIDES:
        for a, b in (("hip", "knee"), ("knee", "ankle")):
            length = np.linalg.norm(points[f"{side}_{b}"] - points[f"{side}_{a}"], axis=-1)
            if not (length > 1e-6).all():
                raise ClipError(
                    f"{path}: the {side} {a}-{b} bone has no length at frame {int(np.argmax(length <= 1e-6))}"
                )


def _position_channels(bvh: Bvh) -> str:
    below = [j for j in bvh.joints if j.parent >= 0 and any(c.endswith("position") for c in j.channels)]
    if not below:
        return "root only"
    how = "whole translation" if bvh.positions_replace_offsets() else "added to the offset"
    return f"on {len(below)} joints below the root ({how})"


# ---------------------------------------------------------------------------------------------------
# our clips out as BVH, in any of the conventions above

NAME_STYLES = {
    # Hips, spine, neck; per side (left, right) thigh, shin, foot, toe, upper arm, forearm, hand
    "lafan": (
        "Hips",
        "Spine",
        "Neck",
        ("Left{}", "Right{}"),
        ("UpLeg", "Leg", "Foot", "Toe", "Arm", "ForeArm", "Hand"),
    ),
    "cmu": (
        "Hips",
        "Chest",
        "Neck",
        ("Left{}", "Right{}"),
        ("Hip", "Knee", "Ankle", "Toe", "Shoulder", "Elbow", "Wrist"),
    ),
    "bandai": (
        "Hips",
        "Spine",
        "Neck",
        ("{}_L", "{}_R"),
        ("UpperLeg", "LowerLeg", "Foot", "Toes", "UpperArm", "LowerArm", "Hand"),
    ),
    "mixamo": (
        "mixamorig:Hips",
        "mixamorig:Spine",
        "mixamorig:Neck",
        ("mixamorig:Left{}", "mixamorig:Right{}"),
        ("UpLeg", "Leg", "Foot", "ToeBase", "Arm", "ForeArm", "Hand"),
    ),
}
_UP = {"y": np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]), "z": np.eye(3)}  # ours = c @ file's


def _align(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking unit vector a onto unit vector b."""
    v, c = np.cross(a, b), float(a @ b)
    if np.linalg.norm(v) < 1e-9:  # parallel, or opposite: half a turn about any axis across a
        if c > 0:
            return np.eye(3)
        return axis_angle_matrix(np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0]), np.pi)
    return axis_angle_matrix(v / np.linalg.norm(v), np.arctan2(np.linalg.norm(v), c))


def export_bvh(
    clip: Clip,
    spec: RobotSpec,
    path: str | Path,
    *,
    up: str = "y",
    units: str = "cm",
    rest: str = "t-pose",
    names: str = "lafan",
    positions: str = "root",
    root_above_hips: bool = False,
    mirror: bool = False,
    size: float = 1.0,
) -> dict:
    """Write ``clip`` as BVH on a skeleton made of the robot's keypoints, and return a skeleton map for it.

    The skeleton is hips, spine, neck and per side thigh, shin, foot, toe, upper arm, forearm and
    hand, named in one of :data:`NAME_STYLES`; ``up`` is ``y`` (forward +z, left +x) or ``z``;
    ``units`` one of :data:`UNITS`. ``rest`` is the pose at zero channels: ``down`` (ours: limbs
    down), ``t-pose`` (arms out sideways, as most mocap skeletons) or ``x`` (every bone along the
    file's +x, as some exporters write). ``positions="all"`` writes position channels on every joint
    (holding its offset); ``root_above_hips`` adds a still root joint on the ground above which the
    hips move; ``mirror`` writes a left-handed file (the file's first axis negated); ``size`` scales the
    skeleton and its path (1.5 makes the 16-joint humanoid a human's size)."""
    if names not in NAME_STYLES or up not in _UP or units not in UNITS or rest not in ("down", "t-pose", "x"):
        raise ConfigError(f"names {names}, up {up}, units {units} or rest {rest} is not one export_bvh writes")
    limbs = RobotLimbs(spec)
    kin = limbs.kin
    to_file = (np.diag([-1.0, 1.0, 1.0]) if mirror else np.eye(3)) @ _UP[up].T  # file = to_file @ ours
    per_unit = size / UNITS[units]
    hips_name, spine_name, neck_name, side_fmt, parts = NAME_STYLES[names]
    tf = kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)
    zero = limbs.zero_pose
    torso = (
        kin.link_names.index(
            next(j.parent for j in kin.joints if j.child == kin.link_names[limbs.points["left_shoulder"].link])
        )
        if "left_shoulder" in limbs.points
        else kin.link_names.index(kin.root)
    )
    # nodes: (name, parent name, link index, point in the link frame, end site direction or None, side of an arm)
    root = kin.link_names.index(kin.root)
    sh = [zero[limbs.points[f"{s}_shoulder"].link, :3, 3] for s in SIDES if f"{s}_shoulder" in limbs.points]
    neck = (np.mean(sh, 0) if sh else zero[torso, :3, 3] + [0.0, 0.0, 0.3]) + [0.0, 0.0, 0.05]
    neck_local = zero[torso, :3, :3].T @ (neck - zero[torso, :3, 3])
    nodes = [
        (hips_name, None, root, np.zeros(3), None, None),
        (spine_name, hips_name, torso, np.zeros(3), None, None),
        (neck_name, spine_name, torso, neck_local, np.array([0.0, 0.0, 0.15]), None),
    ]
    for k, side in enumerate(SIDES):
        n = [side_fmt[k].format(p) for p in parts]
        sole = kin.sole_points(spec.feet[k])
        toe_local = np.array([sole[:, 0].max() * 0.7, sole[:, 1].mean(), sole[:, 2].min() + 0.03])
        nodes += [
            (n[0], hips_name, limbs.points[f"{side}_hip"].link, np.zeros(3), None, None),
            (n[1], n[0], limbs.points[f"{side}_knee"].link, np.zeros(3), None, None),
            (n[2], n[1], limbs.points[f"{side}_ankle"].link, np.zeros(3), None, None),
            (n[3], n[2], limbs.points[f"{side}_foot"].link, toe_local, np.array([0.05, 0.0, 0.0]), None),
        ]
        if f"{side}_shoulder" in limbs.points:
            nodes += [
                (n[4], spine_name, limbs.points[f"{side}_shoulder"].link, np.zeros(3), None, side),
                (n[5], n[4], limbs.points[f"{side}_elbow"].link, np.zeros(3), np.array([0.0, 0.0, -0.2]), side),
            ]
            if f"{side}_wrist" in limbs.points:
                nodes[-1] = nodes[-1][:4] + (None, side)
                nodes.append(
                    (n[6], n[5], limbs.points[f"{side}_wrist"].link, np.zeros(3), np.array([0.0, 0.0, -0.08]), side)
                )
    parent_of = {name: parent for name, parent, *_ in nodes}
    link_of = {name: link for name, _, link, *_ in nodes}
    children = {name: [c for c, p, *_ in nodes if p == name] for name, *_ in nodes}

    def world(link: int, local: np.ndarray, t: np.ndarray) -> np.ndarray:
        return t[..., link, :3, :3] @ local + t[..., link, :3, 3]

    x0 = {name: world(link, p, zero) for name, _, link, p, *_ in nodes}  # at the zero pose (ours axes)
    x = {name: world(link, p, tf) for name, _, link, p, *_ in nodes}
    end0 = {name: zero[link, :3, :3] @ e for name, _, link, _, e, _ in nodes if e is not None}
    file_x = to_file.T @ np.array([1.0, 0.0, 0.0])  # the file's +x in our axes
    align = {}  # the rest pose: each node's bone there = align @ its bone at our zero pose
    for name, parent, _, _, _, arm_side in nodes:
        kids = children[name]
        bone = x0[kids[0]] - x0[name] if kids else end0[name]
        bone = bone / np.linalg.norm(bone)
        if rest == "x" and parent is not None:
            align[name] = _align(bone, file_x)
        elif rest == "t-pose" and arm_side is not None:
            align[name] = _align(bone, np.array([0.0, 1.0 if arm_side == "left" else -1.0, 0.0]))
        else:
            align[name] = np.eye(3)
    # each node's frame: its link's rotation since the zero pose, after the rest pose's
    glob = {name: tf[:, link_of[name], :3, :3] @ zero[link_of[name], :3, :3].T @ align[name].T for name in link_of}

    def offset(name: str) -> np.ndarray:
        p = parent_of[name]
        return np.zeros(3) if p is None else to_file @ (align[p] @ (x0[name] - x0[p])) * per_unit

    lines = ["HIERARCHY"]
    rows: list[list[np.ndarray]] = []
    f = clip.num_frames
    rot_names = "Zrotation Xrotation Yrotation"
    pos_names = "Xposition Yposition Zposition"
    if root_above_hips:
        lines += ["ROOT Root", "{", "  OFFSET 0.000000 0.000000 0.000000", f"  CHANNELS 6 {pos_names} {rot_names}"]
        rows.append(np.zeros((f, 6)))

    def emit(name: str, depth: int) -> None:
        pad = "  " * depth
        parent = parent_of[name]
        is_root = parent is None and not root_above_hips
        keyword = "ROOT" if is_root else "JOINT"
        lines.append(f"{pad}{keyword} {name}")
        lines.append(f"{pad}{{")
        o = np.zeros(3) if parent is None else offset(name)
        lines.append(f"{pad}  OFFSET {o[0]:.6f} {o[1]:.6f} {o[2]:.6f}")
        local = glob[name] if parent is None else np.swapaxes(glob[parent], -1, -2) @ glob[name]
        angles = np.degrees(np.stack(euler_zxy(to_file @ local @ to_file.T), -1))
        if parent is None:
            chans, values = 6, np.concatenate([x[name] @ to_file.T * per_unit, angles], 1)
        elif positions == "all":
            chans, values = 6, np.concatenate([np.tile(o, (f, 1)), angles], 1)
        else:
            chans, values = 3, angles
        lines.append(f"{pad}  CHANNELS {chans} {pos_names + ' ' if chans == 6 else ''}{rot_names}")
        rows.append(values)
        for kid in children[name]:
            emit(kid, depth + 1)
        if not children[name]:
            e = to_file @ (align[name] @ end0[name]) * per_unit
            lines.extend(
                [
                    f"{pad}  End Site",
                    f"{pad}  {{",
                    f"{pad}    OFFSET {e[0]:.6f} {e[1]:.6f} {e[2]:.6f}",
                    f"{pad}  }}",
                ]
            )
        lines.append(f"{pad}}}")

    emit(hips_name, 1 if root_above_hips else 0)
    if root_above_hips:
        lines.append("}")
    motion = np.concatenate(rows, 1)
    lines += ["MOTION", f"Frames: {f}", f"Frame Time: {1.0 / clip.fps:.8f}"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in motion]
    Path(path).write_text("\n".join(lines) + "\n")
    joints = {
        f"{s}_{key}": side_fmt[k].format(parts[i])
        for k, s in enumerate(SIDES)
        for key, i in (("knee", 1), ("elbow", 5))
    }
    return {"up": up, "joints": joints}
