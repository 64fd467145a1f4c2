"""Our clips out as BVH, in any of the conventions the importer reads: for other tools (Blender,
MotionBuilder), and to test the importer on files in every convention.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_rl.errors import ConfigError
from humanoid_rl.robot import RobotSpec

from .bvh_format import UNITS
from .clip import Clip
from .kinematics import axis_angle_matrix, euler_zxy
from .limbs import SIDES, RobotLimbs

__all__ = ["NAME_STYLES", "export_bvh"]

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
    to_file = (np.diag([-1.0, 1.0, 1.0]) if mirror else np.eye(3)) @ _UP[up].T  # file = to_file @ ours
    nodes = _skeleton(limbs, spec, NAME_STYLES[names])
    tf = limbs.kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)
    writer = _Writer(nodes, limbs.zero_pose, tf, to_file, rest=rest, per_unit=size / UNITS[units])
    text = writer.text(1.0 / clip.fps, positions=positions, root_above_hips=root_above_hips)
    Path(path).write_text(text)
    _, _, _, side_fmt, parts = NAME_STYLES[names]
    joints = {
        f"{s}_{key}": side_fmt[k].format(parts[i])
        for k, s in enumerate(SIDES)
        for key, i in (("knee", 1), ("elbow", 5))
    }
    return {"up": up, "joints": joints}


@dataclass
class _Node:
    """A joint of the exported skeleton: a point of one of the robot's links."""

    name: str
    parent: str | None
    link: int  # the robot link it moves with
    point: np.ndarray  # (3,) in that link's frame
    end: np.ndarray | None = None  # the End Site's direction in the link frame, for a joint with no children
    arm: str | None = None  # the side, for a joint of an arm (the T-pose turns those)


def _skeleton(limbs: RobotLimbs, spec: RobotSpec, style: tuple) -> list[_Node]:
    """Hips, spine and neck, then per side the leg's and the arm's joints, named in ``style``."""
    hips_name, spine_name, neck_name, side_fmt, parts = style
    kin, zero, points = limbs.kin, limbs.zero_pose, limbs.points
    root = kin.link_names.index(kin.root)
    torso = root
    if "left_shoulder" in points:  # the link the shoulders hang from
        torso = kin.link_names.index(
            next(j.parent for j in kin.joints if j.child == kin.link_names[points["left_shoulder"].link])
        )
    sh = [zero[points[f"{s}_shoulder"].link, :3, 3] for s in SIDES if f"{s}_shoulder" in points]
    neck = (np.mean(sh, 0) if sh else zero[torso, :3, 3] + [0.0, 0.0, 0.3]) + [0.0, 0.0, 0.05]
    neck_local = zero[torso, :3, :3].T @ (neck - zero[torso, :3, 3])
    nodes = [
        _Node(hips_name, None, root, np.zeros(3)),
        _Node(spine_name, hips_name, torso, np.zeros(3)),
        _Node(neck_name, spine_name, torso, neck_local, np.array([0.0, 0.0, 0.15])),
    ]
    for k, side in enumerate(SIDES):
        n = [side_fmt[k].format(p) for p in parts]
        sole = kin.sole_points(spec.feet[k])
        toe_local = np.array([sole[:, 0].max() * 0.7, sole[:, 1].mean(), sole[:, 2].min() + 0.03])
        link = {
            key: points[f"{side}_{key}"].link
            for key in ("hip", "knee", "ankle", "foot", "shoulder", "elbow", "wrist")
            if f"{side}_{key}" in points
        }
        nodes += [
            _Node(n[0], hips_name, link["hip"], np.zeros(3)),
            _Node(n[1], n[0], link["knee"], np.zeros(3)),
            _Node(n[2], n[1], link["ankle"], np.zeros(3)),
            _Node(n[3], n[2], link["foot"], toe_local, np.array([0.05, 0.0, 0.0])),
        ]
        if "shoulder" in link:
            hand = np.array([0.0, 0.0, -0.08])
            nodes.append(_Node(n[4], spine_name, link["shoulder"], np.zeros(3), arm=side))
            nodes.append(
                _Node(
                    n[5],
                    n[4],
                    link["elbow"],
                    np.zeros(3),
                    None if "wrist" in link else np.array([0.0, 0.0, -0.2]),
                    side,
                )
            )
            if "wrist" in link:
                nodes.append(_Node(n[6], n[5], link["wrist"], np.zeros(3), hand, side))
    return nodes


class _Writer:
    """The BVH text of a skeleton of :class:`_Node` moving as the robot's links do (``tf``: (F, L, 4, 4))."""

    def __init__(
        self, nodes: list[_Node], zero: np.ndarray, tf: np.ndarray, to_file: np.ndarray, *, rest: str, per_unit: float
    ) -> None:
        self.nodes = {n.name: n for n in nodes}
        self.children = {n.name: [c.name for c in nodes if c.parent == n.name] for n in nodes}
        self.to_file, self.per_unit, self.frames = to_file, per_unit, len(tf)
        self.x0 = {n.name: _world(n, zero) for n in nodes}  # at the zero pose (ours axes)
        self.x = {n.name: _world(n, tf) for n in nodes}
        self.end0 = {n.name: zero[n.link, :3, :3] @ n.end for n in nodes if n.end is not None}
        self.align = {n.name: self._rest(n, rest) for n in nodes}
        # each node's frame: its link's rotation since the zero pose, after the rest pose's
        self.glob = {n.name: tf[:, n.link, :3, :3] @ zero[n.link, :3, :3].T @ self.align[n.name].T for n in nodes}

    def _rest(self, node: _Node, rest: str) -> np.ndarray:
        """The rest pose: the node's bone there = this @ its bone at our zero pose."""
        kids = self.children[node.name]
        bone = self.x0[kids[0]] - self.x0[node.name] if kids else self.end0[node.name]
        bone = bone / np.linalg.norm(bone)
        if rest == "x" and node.parent is not None:
            return _align(bone, self.to_file.T @ np.array([1.0, 0.0, 0.0]))  # the file's +x in our axes
        if rest == "t-pose" and node.arm is not None:
            return _align(bone, np.array([0.0, 1.0 if node.arm == "left" else -1.0, 0.0]))
        return np.eye(3)

    def _offset(self, name: str) -> np.ndarray:
        p = self.nodes[name].parent
        return (
            np.zeros(3) if p is None else self.to_file @ (self.align[p] @ (self.x0[name] - self.x0[p])) * self.per_unit
        )

    def text(self, frame_time: float, *, positions: str, root_above_hips: bool) -> str:
        lines, rows = ["HIERARCHY"], []
        if root_above_hips:
            lines += ["ROOT Root", "{", "  OFFSET 0.000000 0.000000 0.000000", f"  CHANNELS 6 {_POS} {_ROT}"]
            rows.append(np.zeros((self.frames, 6)))
        hips = next(iter(self.nodes))
        self._emit(hips, 1 if root_above_hips else 0, lines, rows, positions=positions, under_root=root_above_hips)
        if root_above_hips:
            lines.append("}")
        lines += ["MOTION", f"Frames: {self.frames}", f"Frame Time: {frame_time:.8f}"]
        lines += [" ".join(f"{v:.6f}" for v in row) for row in np.concatenate(rows, 1)]
        return "\n".join(lines) + "\n"

    def _emit(self, name: str, depth: int, lines: list[str], rows: list, *, positions: str, under_root: bool) -> None:
        """The joint ``name`` and those below it: its lines, and its channels' values into ``rows``."""
        pad, parent, f = "  " * depth, self.nodes[name].parent, self.frames
        lines += [f"{pad}{'ROOT' if parent is None and not under_root else 'JOINT'} {name}", f"{pad}{{"]
        o = np.zeros(3) if parent is None else self._offset(name)
        lines.append(f"{pad}  OFFSET {o[0]:.6f} {o[1]:.6f} {o[2]:.6f}")
        local = self.glob[name] if parent is None else np.swapaxes(self.glob[parent], -1, -2) @ self.glob[name]
        angles = np.degrees(np.stack(euler_zxy(self.to_file @ local @ self.to_file.T), -1))
        if parent is None:
            chans, values = 6, np.concatenate([self.x[name] @ self.to_file.T * self.per_unit, angles], 1)
        elif positions == "all":
            chans, values = 6, np.concatenate([np.tile(o, (f, 1)), angles], 1)
        else:
            chans, values = 3, angles
        lines.append(f"{pad}  CHANNELS {chans} {_POS + ' ' if chans == 6 else ''}{_ROT}")
        rows.append(values)
        for kid in self.children[name]:
            self._emit(kid, depth + 1, lines, rows, positions=positions, under_root=under_root)
        if not self.children[name]:
            e = self.to_file @ (self.align[name] @ self.end0[name]) * self.per_unit
            lines += [
                f"{pad}  End Site",
                f"{pad}  {{",
                f"{pad}    OFFSET {e[0]:.6f} {e[1]:.6f} {e[2]:.6f}",
                f"{pad}  }}",
            ]
        lines.append(f"{pad}}}")


_ROT, _POS = "Zrotation Xrotation Yrotation", "Xposition Yposition Zposition"


def _world(node: _Node, t: np.ndarray) -> np.ndarray:
    return t[..., node.link, :3, :3] @ node.point + t[..., node.link, :3, 3]
