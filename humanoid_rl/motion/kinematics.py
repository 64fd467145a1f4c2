"""Forward kinematics of a URDF tree, vectorized over frames (numpy), plus quaternion helpers.

The URDF is parsed by yourdfpy; the transforms are composed here so that a whole clip (every
frame, every link) is one batched computation. Quaternions are ``x, y, z, w`` (Newton's order)
everywhere in this package; only the clip file stores ``w, x, y, z``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yourdfpy

from humanoid_rl.rotations import quat_to_matrix

__all__ = [
    "Kinematics",
    "axis_angle_matrix",
    "euler_yxz",
    "euler_zxy",
    "gauss_newton",
    "quat_from_matrix",
    "quat_to_matrix",
    "smooth_step",
]


def quat_from_matrix(m: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotation matrices -> (..., 4) quaternions x, y, z, w with w >= 0."""
    m = np.asarray(m, dtype=np.float64)
    w = np.sqrt(np.maximum(0.0, 1 + m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2])) / 2
    x = np.sqrt(np.maximum(0.0, 1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2])) / 2
    y = np.sqrt(np.maximum(0.0, 1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2])) / 2
    z = np.sqrt(np.maximum(0.0, 1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2])) / 2
    x = np.copysign(x, m[..., 2, 1] - m[..., 1, 2])
    y = np.copysign(y, m[..., 0, 2] - m[..., 2, 0])
    z = np.copysign(z, m[..., 1, 0] - m[..., 0, 1])
    q = np.stack([x, y, z, w], -1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def axis_angle_matrix(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation about unit ``axis`` (3,) by ``angle`` (...,) [rad] -> (..., 3, 3) (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    s, c = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def euler_zxy(r: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(..., 3, 3) R = Rz(a) Rx(b) Ry(c) -> (a, b, c): the hip's yaw, roll, pitch order."""
    b = np.arcsin(np.clip(r[..., 2, 1], -1, 1))
    return np.arctan2(-r[..., 0, 1], r[..., 1, 1]), b, np.arctan2(-r[..., 2, 0], r[..., 2, 2])


def euler_yxz(r: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(..., 3, 3) R = Ry(a) Rx(b) Rz(c) -> (a, b, c): the shoulder's pitch, roll order (and a twist)."""
    b = np.arcsin(np.clip(-r[..., 1, 2], -1, 1))
    return np.arctan2(r[..., 0, 2], r[..., 2, 2]), b, np.arctan2(r[..., 1, 0], r[..., 1, 1])


def smooth_step(u: np.ndarray) -> np.ndarray:
    """0 -> 1 over u in [0, 1] with zero velocity at both ends (a cycloid): the profile of a step or a blend."""
    return u - np.sin(2 * np.pi * u) / (2 * np.pi)


def gauss_newton(
    residual,
    q: np.ndarray,
    dofs: list[int],
    *,
    iters: int,
    eps: float,
    damping: float,
    tol: float,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    max_step: float | None = None,
) -> None:
    """Damped Gauss-Newton on ``q[:, dofs]`` (F, J), in place, every frame at once.

    ``residual`` maps joint angles (m F, J) to residuals (m F, R): the angles and their ``m - 1 =
    len(dofs)`` finite-difference neighbours come in one batch (frame f of copy k at row k F + f), so
    the forward kinematics runs once per iteration. ``lower``/``upper`` clip the angles of ``dofs``;
    ``max_step`` [rad] caps a step's largest change. Stops when a step's largest change is under ``tol``.
    """
    f, m = q.shape[0], len(dofs) + 1
    probe = np.zeros((m, 1, q.shape[1]))
    probe[np.arange(1, m), 0, dofs] = eps
    for _ in range(iters):
        rr = residual((q[None] + probe).reshape(m * f, -1)).reshape(m, f, -1)
        r = rr[0]
        jac = ((rr[1:] - r) / eps).transpose(1, 2, 0)  # (F, R, dofs)
        jt = jac.transpose(0, 2, 1)
        step = np.linalg.solve(jt @ jac + damping * np.eye(len(dofs)), jt @ r[..., None])[..., 0]
        if max_step is not None:
            step *= np.minimum(1.0, max_step / np.abs(step).max(axis=1, keepdims=True).clip(1e-12))
        q[:, dofs] = q[:, dofs] - step if lower is None else np.clip(q[:, dofs] - step, lower, upper)
        if np.abs(step).max() < tol:
            break


@dataclass(frozen=True)
class _Joint:
    parent: int  # link index
    child: int
    origin: np.ndarray  # (4, 4) child joint frame in the parent link frame at q = 0
    axis: np.ndarray  # (3,)
    dof: int  # index into the joint-angle vector, -1 for fixed joints


class Kinematics:
    """Link frames of a URDF for batches of root poses and joint angles.

    ``joint_names`` fixes the order of the joint-angle vectors given to :meth:`link_transforms`.
    """

    def __init__(self, urdf: str | Path, joint_names: list[str] | tuple[str, ...]) -> None:
        self.urdf = Path(urdf)
        self.robot = robot = yourdfpy.URDF.load(str(urdf), build_scene_graph=False, load_meshes=False).robot
        self.link_names = tuple(link.name for link in robot.links)
        self.joint_names = tuple(joint_names)
        index = {name: i for i, name in enumerate(self.link_names)}
        children = {j.child for j in robot.joints}
        roots = [name for name in self.link_names if name not in children]
        if len(roots) != 1:
            raise ValueError(f"{urdf}: expected one root link, found {roots}")
        self.root = roots[0]
        by_parent: dict[str, list] = {}
        for j in robot.joints:
            by_parent.setdefault(j.parent, []).append(j)
        movable = {j.name for j in robot.joints if j.type in ("revolute", "continuous")}
        unknown = [n for n in self.joint_names if n not in movable]
        if unknown:
            raise ValueError(f"{urdf}: joints {unknown} are not revolute joints of this URDF")
        self._joints: list[_Joint] = []  # parents before children
        stack = [self.root]
        while stack:
            link = stack.pop()
            for j in by_parent.get(link, []):
                origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=np.float64)
                axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=np.float64)
                dof = self.joint_names.index(j.name) if j.name in self.joint_names else -1
                if dof < 0 and j.name in movable:
                    raise ValueError(f"{urdf}: revolute joint '{j.name}' has no angle in the given joint names")
                self._joints.append(_Joint(index[j.parent], index[j.child], origin, axis / np.linalg.norm(axis), dof))
                stack.append(j.child)

    def link_transforms(self, root_pos: np.ndarray, root_quat: np.ndarray, joint_pos: np.ndarray) -> np.ndarray:
        """(F, 3), (F, 4) x y z w, (F, J) -> (F, L, 4, 4) world transforms of every link."""
        f = joint_pos.shape[0]
        out = np.zeros((f, len(self.link_names), 4, 4))
        out[:, :, 3, 3] = 1.0
        root = self.link_names.index(self.root)
        out[:, root, :3, :3] = quat_to_matrix(root_quat)
        out[:, root, :3, 3] = root_pos
        for j in self._joints:
            local = np.broadcast_to(j.origin, (f, 4, 4)).copy()
            if j.dof >= 0:
                local[:, :3, :3] = j.origin[:3, :3] @ axis_angle_matrix(j.axis, joint_pos[:, j.dof])
            out[:, j.child] = out[:, j.parent] @ local
        return out

    def link_positions(self, root_pos, root_quat, joint_pos, links: list[str] | tuple[str, ...]) -> np.ndarray:
        """(F, len(links), 3) world positions of the named link frames."""
        idx = [self.link_names.index(name) for name in links]
        return self.link_transforms(root_pos, root_quat, joint_pos)[:, idx][..., :3, 3]

    def chain_joints(self, link: str) -> list[str]:
        """Names of the listed (movable) joints from the root down to ``link``, root first."""
        parent = {j.child: j for j in self.robot.joints}
        names = []
        while link in parent:
            j = parent[link]
            if j.name in self.joint_names:
                names.append(j.name)
            link = j.parent
        return names[::-1]

    def box_bottom_corners(self, link: str) -> np.ndarray:
        """(4, 3) corners of the bottom face of ``link``'s box collision geometry, in the link frame."""
        boxes = [c for l_ in self.robot.links if l_.name == link for c in l_.collisions if c.geometry.box is not None]
        if len(boxes) != 1:
            raise ValueError(f"{self.urdf}: link '{link}' needs exactly one box collision geometry (a flat sole)")
        sx, sy, sz = boxes[0].geometry.box.size
        origin = np.eye(4) if boxes[0].origin is None else np.asarray(boxes[0].origin)
        local = np.array([[x, y, -sz / 2, 1.0] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2)])
        return (origin @ local.T).T[:, :3]
