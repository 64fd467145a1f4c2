"""Left-right mirror maps of a robot: which joint and which link is each one's mirror image, and the sign.

Reflecting a robot in its sagittal plane (x-z; the reflection ``M = diag(1, -1, 1)``) takes each
left joint to its right twin and each link to its twin (a joint or link on the midline to itself).
The twins come from the joint roles (``left_hip_roll`` and ``right_hip_roll``), and else from the
names (``left``/``right``, ``l_``/``r_``, ``_L``/``_R`` swapped); the sign from the kinematics: a
rotation by ``q`` about the axis ``a`` is, reflected, a rotation by ``q`` about ``-M a``, so the twin's
angle is ``q`` times the sign of its axis against ``-M a`` (-1 for most roll and yaw joints, +1 for
pitch joints, whatever the description's own axis conventions). A robot that is not symmetric (a
twin's axis or place not the reflection of the joint's) is an error naming the joint.

Used for left-right symmetry in training: a mirrored state with the mirrored action is as good an
experience as the one collected (``humanoid_rl.envs`` mirrors the observation with these maps).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from humanoid_rl.errors import RobotError
from humanoid_rl.robot import ROLES, RobotSpec

from .kinematics import Kinematics

__all__ = ["Mirror", "joint_mirror", "link_mirror", "twin_name"]

REFLECT = np.diag([1.0, -1.0, 1.0])
_SWAPS = [
    (r"left", "right"),
    (r"Left", "Right"),
    (r"LEFT", "RIGHT"),
    (r"(?<![A-Za-z])l_", "r_"),
    (r"(?<![A-Za-z])L_", "R_"),
    (r"_l(?![A-Za-z])", "_r"),
    (r"_L(?![A-Za-z])", "_R"),
]


@dataclass(frozen=True)
class Mirror:
    """Entry ``i`` of a mirrored vector is ``sign[i]`` times entry ``index[i]`` of the original."""

    index: tuple[int, ...]
    sign: tuple[float, ...]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return x[..., list(self.index)] * np.asarray(self.sign, dtype=x.dtype)


def twin_name(name: str, names: list[str] | tuple[str, ...]) -> str:
    """The name of ``name``'s mirror twin among ``names``: its side word swapped, or itself on the midline."""
    for a, b in _SWAPS:
        for x, y in ((a, b), (b, a)):
            if re.search(x, name):
                other = re.sub(x, y.replace("(?<![A-Za-z])", ""), name)
                if other in names:
                    return other
    return name


def _joint_twins(spec: RobotSpec) -> list[int]:
    names = list(spec.joint_names)
    by_role = {}
    for role in ROLES:
        if role.startswith("left_"):
            a, b = spec.joint(role), spec.joint("right_" + role[len("left_") :])
            if a is not None and b is not None:
                by_role[a], by_role[b] = b, a
    return [names.index(by_role.get(n, twin_name(n, names))) for n in names]


def joint_mirror(spec: RobotSpec) -> Mirror:
    """The joints' mirror map (module docstring): mirrored angles ``q'`` = ``Mirror(q)``."""
    kin = Kinematics(spec.description, spec.joint_names)
    zero = kin.link_transforms(np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, spec.num_joints)))[0]
    link = {name: i for i, name in enumerate(kin.link_names)}
    by_name = {j.name: j for j in kin.joints}
    axis, place = {}, {}
    for name in spec.joint_names:
        j = by_name[name]
        frame = zero[link[j.parent]] @ j.origin
        axis[name], place[name] = frame[:3, :3] @ j.axis, frame[:3, 3]
    twins = _joint_twins(spec)
    sign = []
    for i, name in enumerate(spec.joint_names):
        other = spec.joint_names[twins[i]]
        d = float(np.dot(axis[other], -REFLECT @ axis[name]))
        if abs(abs(d) - 1.0) > 1e-3 or np.linalg.norm(place[other] - REFLECT @ place[name]) > 5e-3:
            raise RobotError(
                f"robot '{spec.name}': joint '{other}' is not the mirror image of '{name}' (axis "
                f"{axis[other].round(3)} against {(-REFLECT @ axis[name]).round(3)}, place {place[other].round(3)} "
                f"against {(REFLECT @ place[name]).round(3)}): no left-right symmetry for this robot"
            )
        sign.append(1.0 if d > 0 else -1.0)
    return Mirror(tuple(twins), tuple(sign))


def link_mirror(spec: RobotSpec, link_names: list[str] | tuple[str, ...]) -> tuple[int, ...]:
    """For each of ``link_names`` (the simulator's bodies), the index of its mirror twin among them: down
    the kinematic tree, the child of a joint's twin joint (of a fixed joint, the child of the parent's
    twin that sits where the reflection of the link does)."""
    names = list(link_names)
    kin = Kinematics(spec.description, spec.joint_names)
    zero = kin.link_transforms(np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, spec.num_joints)))[0]
    where = {n: zero[i, :3, 3] for i, n in enumerate(kin.link_names)}
    joints = {j.child: j for j in kin.joints}
    mirror = joint_mirror(spec)
    twin_joint = {n: spec.joint_names[mirror.index[i]] for i, n in enumerate(spec.joint_names)}
    child_of = {j.name: j.child for j in kin.joints}
    twin: dict[str, str] = {}

    def of(link: str) -> str:
        if link in twin:
            return twin[link]
        j = joints.get(link)
        if j is None:  # the root
            twin[link] = link
        elif j.movable:
            twin[link] = child_of[twin_joint[j.name]]
        else:
            parent = of(j.parent)
            kids = [c for c, jj in joints.items() if jj.parent == parent and not jj.movable]
            twin[link] = min(kids, key=lambda c: np.linalg.norm(where[c] - REFLECT @ where[link]))
        if np.linalg.norm(where[twin[link]] - REFLECT @ where[link]) > 5e-3:
            raise RobotError(f"robot '{spec.name}': link '{twin[link]}' is not where the mirror image of '{link}' is")
        return twin[link]

    missing = [n for n in names if n not in where]
    if missing:
        raise RobotError(f"robot '{spec.name}': links {missing} are not in {spec.description.name}")
    return tuple(names.index(of(n)) for n in names)
