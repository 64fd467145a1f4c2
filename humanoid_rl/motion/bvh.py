"""BVH motion capture (CMU, LAFAN1, most exporters) onto this robot, and our clips out as BVH.

A BVH file is a skeleton (``HIERARCHY``: joints with an ``OFFSET`` from their parent and
``CHANNELS``) and one row of channel values per frame (``MOTION``). The parser here is small on
purpose: the format is a few keywords, and the maintained PyPI parsers add dependencies without
doing the part that matters here, the retargeting.

The retargeting, in order:

1. **Axes.** The source's up axis (``up`` in the skeleton map) becomes our z; its left, read from
   the rest offsets of the two hip joints, becomes our y; x = y cross z is forward.
2. **Rest poses.** Each source joint's global rotation is measured from the source's rest pose
   (every channel zero). Where a bone points elsewhere at rest than ours does at zero angles (a
   T-pose's arms against our arms down), the constant rotation between the two bone directions is
   taken out, so that the source's rest pose maps onto the pose it is, not onto our zero pose.
3. **Joints.** Each of our joint groups takes the rotation of the source joint that the map names
   for it, relative to the source joint mapped to its parent group: hip -> Rz(yaw) Rx(roll)
   Ry(pitch); knee, ankle and elbow -> the twist about their axis; shoulder -> Ry(pitch) Rx(roll).
   Angles are clamped to the joint limits and counted.
4. **Lengths and time** as in the DeepMimic importer: the root path is scaled by the leg-length
   ratio (source hip-knee-ankle against ours), and resampled to ``fps``.
5. **Contact**: :func:`humanoid_rl.motion.retarget.plant_feet` plants the stance feet.

A skeleton map (``conf/bvh/*.yaml``) is ``up`` and, under ``joints``, the source joint for each of
our groups: ``root``, ``{left,right}_{hip,knee,ankle,shoulder,elbow}``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from humanoid_rl.robot import RobotSpec

from .clip import Clip, ClipError, robot_path
from .gait import sole_corners_world
from .kinematics import Kinematics, axis_angle_matrix, euler_yxz, euler_zxy, quat_from_matrix, quat_to_matrix
from .retarget import close_loop, plant_feet, require_hip_order

__all__ = ["Bvh", "BvhJoint", "export_bvh", "import_bvh", "load_skeleton_map", "parse_bvh"]

GROUPS = ("hip", "knee", "ankle", "shoulder", "elbow")
PARENT_GROUP = {"hip": "root", "knee": "hip", "ankle": "knee", "shoulder": "root", "elbow": "shoulder"}
AXES = {"x": 0, "y": 1, "z": 2}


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

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """(F, J, 3, 3) rotations and (F, J, 3) positions of every joint, in the file's axes and units."""
        f = len(self.motion)
        rot = np.zeros((f, len(self.joints), 3, 3))
        pos = np.zeros((f, len(self.joints), 3))
        col = 0
        for i, j in enumerate(self.joints):
            local_rot = np.broadcast_to(np.eye(3), (f, 3, 3)).copy()
            local_pos = np.broadcast_to(j.offset, (f, 3)).copy()
            for ch in j.channels:
                v = self.motion[:, col]
                col += 1
                axis = AXES[ch[0].lower()]
                if ch.endswith("position"):
                    local_pos[:, axis] = v if j.parent < 0 else local_pos[:, axis] + v
                else:
                    local_rot = local_rot @ axis_angle_matrix(np.eye(3)[axis], np.radians(v))
            if j.parent < 0:
                rot[:, i], pos[:, i] = local_rot, local_pos
            else:
                rot[:, i] = rot[:, j.parent] @ local_rot
                pos[:, i] = pos[:, j.parent] + np.einsum("fij,fj->fi", rot[:, j.parent], local_pos)
        return rot, pos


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
    if not frame_time > 0:
        raise ClipError(f"{source}: 'Frame Time:' must be positive, found {frame_time}")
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


def load_skeleton_map(path: str | Path) -> dict:
    """A skeleton map: ``{"up": "y", "joints": {"root": ..., "left_hip": ..., ...}}`` (module docstring)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise ClipError(f"{path}: cannot read the skeleton map: {e}") from e
    need = ["root"] + [f"{s}_{g}" for s in ("left", "right") for g in GROUPS]
    if not isinstance(data, dict) or not isinstance(data.get("joints"), dict):
        raise ClipError(f"{path}: expected 'up' and a 'joints' mapping of {need}")
    missing = [k for k in need if k not in data["joints"]]
    if missing:
        raise ClipError(f"{path}: 'joints' lacks {missing}")
    if str(data.get("up", "y")).lower() not in AXES:
        raise ClipError(f"{path}: 'up: {data.get('up')}' must be x, y or z")
    return {"up": str(data.get("up", "y")).lower(), "joints": {k: str(v) for k, v in data["joints"].items()}}


def _axes(bvh: Bvh, skeleton: dict) -> np.ndarray:
    """C with ours = C @ file's: the file's up -> z, its left (right hip -> left hip at rest) -> y."""
    up = np.eye(3)[AXES[skeleton["up"]]]
    j = skeleton["joints"]
    left = _rest_position(bvh, bvh.index(j["left_hip"])) - _rest_position(bvh, bvh.index(j["right_hip"]))
    left = left - up * (left @ up)
    if np.linalg.norm(left) < 1e-9:
        raise ClipError(
            f"{bvh.source}: the hips ('{j['left_hip']}', '{j['right_hip']}') do not lie side by side at rest"
        )
    left /= np.linalg.norm(left)
    return np.stack([np.cross(left, up), left, up])  # rows: our x, y, z in the file's axes


def _rest_position(bvh: Bvh, i: int) -> np.ndarray:
    p = np.zeros(3)
    while i >= 0:
        p = p + bvh.joints[i].offset
        i = bvh.joints[i].parent
    return p


def _bone(bvh: Bvh, i: int, towards: int | None) -> np.ndarray:
    """The rest direction of joint i's bone: to its child on the way to joint ``towards``, else to its
    first child, else to its End Site."""
    if towards is not None:
        child = towards
        while bvh.joints[child].parent != i:
            child = bvh.joints[child].parent
            if child < 0:
                raise ClipError(f"{bvh.source}: '{bvh.joints[towards].name}' is not below '{bvh.joints[i].name}'")
        d = bvh.joints[child].offset
    else:
        kids = [j.offset for j in bvh.joints if j.parent == i]
        d = kids[0] if kids else bvh.joints[i].end if bvh.joints[i].end is not None else np.zeros(3)
    if np.linalg.norm(d) < 1e-9:
        raise ClipError(f"{bvh.source}: joint '{bvh.joints[i].name}' has no bone (no child or End Site offset)")
    return d / np.linalg.norm(d)


def _align(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation taking unit vector a onto unit vector b."""
    v, c = np.cross(a, b), float(a @ b)
    if np.linalg.norm(v) < 1e-9:  # parallel, or opposite: half a turn about any axis across a
        if c > 0:
            return np.eye(3)
        return axis_angle_matrix(np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0]), np.pi)
    return axis_angle_matrix(v / np.linalg.norm(v), np.arctan2(np.linalg.norm(v), c))


def _twist(r: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The angle of the twist of rotations r (F, 3, 3) about unit ``axis`` (swing-twist decomposition)."""
    q = quat_from_matrix(r)
    return 2 * np.arctan2(q[:, :3] @ axis, q[:, 3])


class _Robot:
    """Our side of the map: per group its joints, link, and the bone direction at zero angles."""

    def __init__(self, spec: RobotSpec) -> None:
        self.kin = kin = Kinematics(spec.description, spec.joint_names)
        origin, upright = np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]])
        zero = kin.link_transforms(origin, upright, np.zeros((1, spec.num_joints)))[0]
        self.joint = {j.name: j for j in kin.joints}
        self.link_pos = {name: zero[i, :3, 3] for i, name in enumerate(kin.link_names)}
        self.spec = spec

    def names(self, side: str, group: str) -> list[str]:
        prefix = f"{side}_{group}"
        return [n for n in self.spec.joint_names if n == prefix or n.startswith(prefix + "_")]

    def link(self, side: str, group: str) -> str:
        """The link a group moves: the child of its last joint."""
        return self.joint[self.names(side, group)[-1]].child

    def bone(self, side: str, group: str) -> np.ndarray | None:
        """The group's bone at zero angles: to the next group's link, else to its link's child link (the
        hand); None for the foot, whose rest pose is flat in every skeleton."""
        here = self.link(side, group)
        child_group = CHILD_GROUP[group]
        if child_group is not None:
            there = self.link(side, child_group)
        elif group == "ankle":
            return None
        else:
            kids = [j.child for j in self.joint.values() if j.parent == here]
            if not kids:
                return None
            there = kids[0]
        d = self.link_pos[there] - self.link_pos[here]
        return d / np.linalg.norm(d)


CHILD_GROUP = {"hip": "knee", "knee": "ankle", "ankle": None, "shoulder": "elbow", "elbow": None}


def import_bvh(
    path: str | Path,
    spec: RobotSpec,
    skeleton: dict,
    *,
    fps: float = 60.0,
    loop: str = "none",
    scale: float | None = None,
    contact: bool = True,
    frames: tuple[int, int] | None = None,
) -> tuple[Clip, dict[str, float]]:
    """Read a BVH file and retarget it onto ``spec``'s robot (module docstring).

    ``frames`` (first, end) takes a slice of the file; ``loop="wrap"`` when that slice is one cycle
    whose last frame repeats the first. Returns the clip and ``{"clamped": ...}`` plus what
    :func:`~humanoid_rl.motion.retarget.plant_feet` did."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ClipError(f"{path}: cannot read: {e}") from e
    bvh = parse_bvh(text, str(path))
    if frames is not None:
        bvh.motion = bvh.motion[frames[0] : frames[1]]
        if len(bvh.motion) < 2:
            raise ClipError(f"{path}: frames {frames} leave fewer than 2 frames of {len(parse_bvh(text).motion)}")
    if loop not in ("wrap", "none"):
        raise ClipError(f"loop '{loop}' must be 'wrap' or 'none'")
    m, robot = skeleton["joints"], _Robot(spec)
    require_hip_order(spec, robot.kin, importer=f"{path}: the BVH importer")
    c = _axes(bvh, skeleton)
    g_rot, g_pos = bvh.global_transforms()
    src = {k: bvh.index(v) for k, v in m.items()}

    def ours(r: np.ndarray) -> np.ndarray:
        return c @ r @ c.T

    # each group's global rotation in our axes, with the rest-pose bone offset taken out
    glob = {"root": ours(g_rot[:, src["root"]])}
    for side in ("left", "right"):
        for group in GROUPS:
            key, child = f"{side}_{group}", CHILD_GROUP[group]
            mine = robot.bone(side, group)
            if mine is None:
                align = np.eye(3)
            else:
                align = _align(mine, c @ _bone(bvh, src[key], src[f"{side}_{child}"] if child else None))
            glob[key] = ours(g_rot[:, src[key]]) @ align

    q = np.tile(np.asarray(spec.default_joint_pos, dtype=np.float64), (len(bvh.motion), 1))
    idx = {n: i for i, n in enumerate(spec.joint_names)}
    axes = {
        j.name: np.asarray(j.axis, dtype=np.float64) / np.linalg.norm(j.axis) for j in robot.kin.joints if j.name in idx
    }
    for side in ("left", "right"):
        for group in GROUPS:
            parent = "root" if PARENT_GROUP[group] == "root" else f"{side}_{PARENT_GROUP[group]}"
            local = np.swapaxes(glob[parent], -1, -2) @ glob[f"{side}_{group}"]
            names = robot.names(side, group)
            if group == "hip":  # R = Rz(yaw) Rx(roll) Ry(pitch)
                yaw, roll, pitch = euler_zxy(local)
                values = {"yaw": yaw, "roll": roll, "pitch": pitch}
            elif group == "shoulder":  # R = Ry(pitch) Rx(roll) Rz(twist, dropped)
                pitch, roll, _ = euler_yxz(local)
                values = {"pitch": pitch, "roll": roll}
            else:  # knee, ankle, elbow: the twist about the joint's own axis
                values = {n.rsplit("_", 1)[1]: _twist(local, axes[n]) for n in names}
            for n in names:
                q[:, idx[n]] = values[n.rsplit("_", 1)[1]]
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    clamped = int(((q < lo) | (q > hi)).sum())
    q = np.clip(q, lo, hi)

    # lengths: our hip-pitch-to-ankle length over the source's hip-knee-ankle
    if scale is None:
        src_leg = sum(np.linalg.norm(bvh.joints[src[f"left_{g}"]].offset) for g in ("knee", "ankle"))
        pos = [robot.link_pos[robot.link("left", g)] for g in ("hip", "knee", "ankle")]
        scale = (np.linalg.norm(pos[0] - pos[1]) + np.linalg.norm(pos[1] - pos[2])) / src_leg
    root_pos = g_pos[:, src["root"]] @ c.T * scale
    root_rot = glob["root"]

    # time: resample from the file's frame time to fps
    times = np.arange(len(q)) * bvh.frame_time
    t = np.linspace(0.0, times[-1], int(round(times[-1] * fps)) + 1)
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    w = ((t - times[i]) / bvh.frame_time)[:, None]
    q = q[i] * (1 - w) + q[i + 1] * w
    root_pos = root_pos[i] * (1 - w) + root_pos[i + 1] * w
    q0, q1 = quat_from_matrix(root_rot[i]), quat_from_matrix(root_rot[i + 1])
    q1 = np.where((q0 * q1).sum(-1, keepdims=True) < 0, -q1, q1)
    root_quat = q0 * (1 - w) + q1 * w
    root_quat /= np.linalg.norm(root_quat, axis=-1, keepdims=True)
    if loop == "wrap":  # the slice's last frame repeats its first up to noise
        q, root_pos, root_quat = close_loop(q, root_pos, quat_to_matrix(root_quat), lo, hi)
    if not contact:  # each frame's lowest sole point on the ground
        root_pos[:, 2] = 0.0
        root_pos[:, 2] = -sole_corners_world(robot.kin, spec.feet, root_pos, root_quat, q)[..., 2].min(axis=(1, 2))
    clip = Clip(
        robot=robot_path(spec.description),
        fps=fps,
        loop=loop,
        feet=tuple(spec.feet),
        joint_names=tuple(spec.joint_names),
        root_pos=root_pos,
        root_quat=root_quat,
        joint_pos=q,
        header={"source": f"BVH {path.name}", "retarget_scale": f"{scale:.4f}"},
        source=str(path),
    )
    info: dict[str, float] = {"clamped": clamped}
    if contact:
        clip, planted = plant_feet(clip, spec)
        info.update(planted)
    return clip, info


def export_bvh(clip: Clip, spec: RobotSpec, path: str | Path, *, up: str = "y", arms_out: bool = True) -> dict:
    """Write ``clip`` as BVH on a skeleton made from the robot's own URDF, and return its skeleton map.

    The file is ``up``-up (x forward becomes the file's horizontal axis after up), in centimetres,
    with Zrotation Xrotation Yrotation channels. With ``arms_out`` the skeleton's rest pose holds
    the arms out sideways (a T-pose, as mocap skeletons do) while ours hangs them down, so a round
    trip exercises the rest-pose alignment too."""
    robot = _Robot(spec)
    kin = robot.kin
    c = {"y": np.array([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]]), "z": np.eye(3)}[up]  # ours = c @ file's
    tf = kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)
    link = {name: i for i, name in enumerate(kin.link_names)}
    units = 100.0  # centimetres
    # the skeleton: root = pelvis, then per side the hip, knee, ankle, shoulder, elbow groups' links
    order = [("root", None, kin.root)]
    for side in ("left", "right"):
        for group in GROUPS:
            parent = "root" if PARENT_GROUP[group] == "root" else f"{side}_{PARENT_GROUP[group]}"
            order.append((f"{side}_{group}", parent, robot.link(side, group)))
    names = {key: f"{key}_joint" if key != "root" else "pelvis_root" for key, _, _ in order}
    rest = {}  # each joint's rest bone direction in the file's skeleton (our axes), and its align rotation
    for key, _, _ in order:
        if key == "root":
            rest[key] = np.eye(3)
            continue
        side, group = key.split("_", 1)
        mine = robot.bone(side, group)
        if mine is not None and arms_out and group in ("shoulder", "elbow"):
            out = np.array([0.0, 1.0 if side == "left" else -1.0, 0.0])
            rest[key] = _align(mine, out)  # the file's rest bone = align @ ours
        else:
            rest[key] = np.eye(3)
    pos0 = {key: robot.link_pos[lk] for key, _, lk in order}

    def offset(key: str, parent: str | None) -> np.ndarray:
        if parent is None:
            return np.zeros(3)
        d = pos0[key] - pos0[parent]
        # in a T-pose the elbow lies out along the upper arm's rest direction
        if key.endswith("elbow"):
            d = rest[parent] @ d
        return c.T @ d * units

    glob = {}
    for key, _, lk in order:
        glob[key] = tf[:, link[lk], :3, :3] @ rest[key].T  # the file's bone frame, in our axes
    lines = ["HIERARCHY"]
    depth = 0

    def emit(key: str, parent: str | None) -> None:
        nonlocal depth
        pad = "  " * depth
        lines.append(f"{pad}{'ROOT' if parent is None else 'JOINT'} {names[key]}")
        lines.append(f"{pad}{{")
        o = offset(key, parent)
        lines.append(f"{pad}  OFFSET {o[0]:.6f} {o[1]:.6f} {o[2]:.6f}")
        chans = (
            "Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            if parent is None
            else "Zrotation Xrotation Yrotation"
        )
        lines.append(f"{pad}  CHANNELS {6 if parent is None else 3} {chans}")
        kids = [k for k, p, _ in order if p == key]
        depth += 1
        for k in kids:
            emit(k, key)
        if not kids:
            side, group = key.split("_", 1)
            hand = robot.bone(side, group)
            tip = np.array([0.1, 0.0, 0.0]) if hand is None else rest[key] @ hand * 0.1
            e = c.T @ tip * units
            lines.extend(
                [f"{pad}  End Site", f"{pad}  {{", f"{pad}    OFFSET {e[0]:.6f} {e[1]:.6f} {e[2]:.6f}", f"{pad}  }}"]
            )
        depth -= 1
        lines.append(f"{pad}}}")

    emit("root", None)
    rows = []
    for f in range(clip.num_frames):
        row = list(c.T @ tf[f, link[kin.root], :3, 3] * units)
        for key, parent, _ in order:
            local = glob[key][f] if parent is None else glob[parent][f].T @ glob[key][f]
            row += list(np.degrees(euler_zxy(c.T @ local @ c)))  # in the file's axes, its Z X Y channels
        rows.append(" ".join(f"{v:.6f}" for v in row))
    lines += ["MOTION", f"Frames: {clip.num_frames}", f"Frame Time: {1.0 / clip.fps:.8f}", *rows]
    Path(path).write_text("\n".join(lines) + "\n")
    return {"up": up, "joints": {key: names[key] for key, _, _ in order}}
