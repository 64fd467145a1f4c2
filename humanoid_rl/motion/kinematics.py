"""Forward kinematics of a robot's tree, vectorized over frames (numpy), plus rotation helpers.

A URDF is parsed by yourdfpy, an MJCF compiled by MuJoCo; the transforms are composed here so
that a whole clip (every frame, every link) is one batched computation. Quaternions are ``x, y, z,
w`` (Newton's order) everywhere in this package; only the clip file stores ``w, x, y, z``.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_rl.errors import RobotError
from humanoid_rl.rotations import quat_to_matrix

__all__ = [
    "KinJoint",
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
class KinJoint:
    """One joint of the tree: the child link's frame is ``origin @ R(axis, q) @ post`` in the parent's."""

    name: str
    parent: str  # link name
    child: str
    origin: np.ndarray  # (4, 4) the joint frame in the parent link frame at q = 0
    axis: np.ndarray  # (3,) unit, in the joint frame
    movable: bool  # a revolute (hinge) joint; else fixed
    post: np.ndarray = dataclasses.field(default_factory=lambda: np.eye(4))  # joint frame -> child link frame


@dataclass(frozen=True)
class _Step:
    parent: int  # link index
    child: int
    joint: KinJoint
    dof: int  # index into the joint-angle vector, -1 for fixed joints

    @functools.cached_property
    def turns_origin(self) -> bool:
        """The joint frame is turned in its parent's. A product with an identity changes nothing, so
        :meth:`Kinematics.link_transforms` leaves those out (it then takes a quarter to a third less
        time on a leg; ``bench/bvh_import.py``)."""
        return not np.array_equal(self.joint.origin[:3, :3], np.eye(3))

    @functools.cached_property
    def has_post(self) -> bool:
        return not np.array_equal(self.joint.post, np.eye(4))


def _transform(pos, rot) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rot, pos
    return t


class Kinematics:
    """Link frames of a robot description (URDF or MJCF) for batches of root poses and joint angles.

    A URDF is read by yourdfpy, an MJCF compiled by MuJoCo; both become one tree of
    :class:`KinJoint` (``joints``) with each link's collision shapes. ``joint_names`` fixes the order
    of the joint-angle vectors given to :meth:`link_transforms`.
    """

    def __init__(self, description: str | Path, joint_names: list[str] | tuple[str, ...]) -> None:
        self.description = Path(description)
        self.joint_names = tuple(joint_names)
        if self.description.suffix.lower() == ".xml":
            self.link_names, self.joints, self._shapes = _read_mjcf(self.description)
        else:
            self.link_names, self.joints, self._shapes = _read_urdf(self.description)
        index = {name: i for i, name in enumerate(self.link_names)}
        children = {j.child for j in self.joints}
        roots = [name for name in self.link_names if name not in children]
        if len(roots) != 1:
            raise RobotError(f"{description}: expected one root link, found {roots}")
        self.root = roots[0]
        movable = {j.name for j in self.joints if j.movable}
        unknown = [n for n in self.joint_names if n not in movable]
        if unknown:
            raise RobotError(f"{description}: joints {unknown} are not revolute joints of this robot")
        by_parent: dict[str, list[KinJoint]] = {}
        for j in self.joints:
            by_parent.setdefault(j.parent, []).append(j)
        self._steps: list[_Step] = []  # parents before children
        self._chains: dict[tuple[int, ...], list[_Step]] = {}  # links -> the steps down to them (_steps_to)
        stack = [self.root]
        while stack:
            link = stack.pop()
            for j in by_parent.get(link, []):
                dof = self.joint_names.index(j.name) if j.name in self.joint_names else -1
                if dof < 0 and j.movable:
                    raise RobotError(f"{description}: revolute joint '{j.name}' has no angle in the given joint names")
                self._steps.append(_Step(index[j.parent], index[j.child], j, dof))
                stack.append(j.child)

    def link_transforms(
        self,
        root_pos: np.ndarray,
        root_quat: np.ndarray,
        joint_pos: np.ndarray,
        links: tuple[int, ...] | None = None,
    ) -> np.ndarray:
        """(F, 3), (F, 4) x y z w, (F, J) -> (F, L, 4, 4) world transforms of every link.

        ``links`` (link indices): only these links and the chains from the root down to them are
        computed, the same way; the other links' transforms are left unset, zero but for their corner 1
        (an IK solve that looks at one foot walks one leg, not the whole tree)."""
        f = joint_pos.shape[0]
        out = np.zeros((f, len(self.link_names), 4, 4))
        out[:, :, 3, 3] = 1.0
        root = self.link_names.index(self.root)
        out[:, root, :3, :3] = quat_to_matrix(root_quat)
        out[:, root, :3, 3] = root_pos
        for step in self._steps if links is None else self._steps_to(tuple(links)):
            j = step.joint
            local = np.broadcast_to(j.origin, (f, 4, 4)).copy()
            if step.dof >= 0:
                turn = axis_angle_matrix(j.axis, joint_pos[:, step.dof])
                local[:, :3, :3] = j.origin[:3, :3] @ turn if step.turns_origin else turn
            child = out[:, step.parent] @ local
            out[:, step.child] = child @ j.post if step.has_post else child
        return out

    def _steps_to(self, links: tuple[int, ...]) -> list[_Step]:
        """The steps of :meth:`link_transforms` that ``links`` hang from, parents before children."""
        if links not in self._chains:
            parent = {step.child: step for step in self._steps}
            needed: set[int] = set()
            for link in links:
                while link in parent and link not in needed:
                    needed.add(link)
                    link = parent[link].parent
            self._chains[links] = [step for step in self._steps if step.child in needed]
        return self._chains[links]

    def link_positions(self, root_pos, root_quat, joint_pos, links: list[str] | tuple[str, ...]) -> np.ndarray:
        """(F, len(links), 3) world positions of the named link frames."""
        idx = [self.link_names.index(name) for name in links]
        return self.link_transforms(root_pos, root_quat, joint_pos)[:, idx][..., :3, 3]

    def chain_joints(self, link: str) -> list[str]:
        """Names of the listed (movable) joints from the root down to ``link``, root first."""
        parent = {j.child: j for j in self.joints}
        names = []
        while link in parent:
            j = parent[link]
            if j.name in self.joint_names:
                names.append(j.name)
            link = j.parent
        return names[::-1]

    def leg_joints(self, feet: tuple[str, str] | list[str]) -> list[list[str]]:
        """Each foot's own listed joints, root first: :meth:`chain_joints` less the joints both feet hang
        from (a waist below a chest base), which a leg's solve must leave to the other leg too."""
        chains = [self.chain_joints(foot) for foot in feet]
        shared = set(chains[0]).intersection(*chains[1:])
        return [[n for n in chain if n not in shared] for chain in chains]

    def sole_points(self, link: str) -> np.ndarray:
        """(P, 3) the lowest points of ``link``'s collision shapes, in the link frame: a box's bottom face
        corners, a capsule's two end caps' bottoms, a sphere's bottom ("bottom" along the link's -z)."""
        points = []
        for kind, size, tf in self._shapes.get(link, []):
            if kind == "box":
                hx, hy, hz = size
                local = np.array([[x, y, -hz, 1.0] for x in (-hx, hx) for y in (-hy, hy)])
                points.extend((tf @ local.T).T[:, :3])
            elif kind == "capsule":
                radius, half = size
                for z in (-half, half):
                    points.append((tf @ [0.0, 0.0, z, 1.0])[:3] - [0.0, 0.0, radius])
            elif kind == "sphere":
                points.append(tf[:3, 3] - [0.0, 0.0, size[0]])
        if not points:
            raise RobotError(
                f"{self.description}: link '{link}' has no box, capsule or sphere collision shape (a sole)"
            )
        return np.asarray(points)


def _read_urdf(path: Path) -> tuple[tuple[str, ...], list[KinJoint], dict[str, list]]:
    import yourdfpy  # here, not at the top: it brings trimesh and scipy (0.6 s), which a robot of yaml never needs

    robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False).robot
    joints = []
    for j in robot.joints:
        origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=np.float64)
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=np.float64)
        joints.append(
            KinJoint(
                j.name, j.parent, j.child, origin, axis / np.linalg.norm(axis), j.type in ("revolute", "continuous")
            )
        )
    shapes: dict[str, list] = {}
    for link in robot.links:
        for c in link.collisions:
            tf = np.eye(4) if c.origin is None else np.asarray(c.origin, dtype=np.float64)
            g = c.geometry
            if g.box is not None:
                shapes.setdefault(link.name, []).append(("box", np.asarray(g.box.size) / 2, tf))
            elif g.sphere is not None:
                shapes.setdefault(link.name, []).append(("sphere", (g.sphere.radius,), tf))
    return tuple(link.name for link in robot.links), joints, shapes


def _read_mjcf(path: Path) -> tuple[tuple[str, ...], list[KinJoint], dict[str, list]]:
    import mujoco

    try:
        m = mujoco.MjModel.from_xml_path(str(path))
    except (ValueError, OSError) as e:
        raise RobotError(f"cannot compile MJCF {path}: {e}") from e
    name = lambda kind, i: mujoco.mj_id2name(m, kind, i)  # noqa: E731
    links = tuple(name(mujoco.mjtObj.mjOBJ_BODY, b) for b in range(1, m.nbody))
    wxyz = lambda q: np.asarray(q)[[1, 2, 3, 0]]  # noqa: E731
    joints = []
    for b in range(1, m.nbody):
        parent = int(m.body_parentid[b])
        if parent == 0:
            continue  # a root body (its free joint is the base)
        origin = _transform(m.body_pos[b], quat_to_matrix(wxyz(m.body_quat[b])))
        count, first = int(m.body_jntnum[b]), int(m.body_jntadr[b])
        child, parent_name = links[b - 1], links[parent - 1]
        if count == 0:
            joints.append(KinJoint(f"{child}_weld", parent_name, child, origin, np.array([1.0, 0, 0]), False))
            continue
        if count > 1 or int(m.jnt_type[first]) != int(mujoco.mjtJoint.mjJNT_HINGE):
            raise RobotError(f"MJCF {path}: body '{child}' needs one hinge joint (or none); it has {count} joints")
        if m.qpos0[m.jnt_qposadr[first]] != 0:
            raise RobotError(f"MJCF {path}: joint '{name(mujoco.mjtObj.mjOBJ_JOINT, first)}' has a nonzero ref")
        anchor = np.asarray(m.jnt_pos[first], dtype=np.float64)
        joints.append(
            KinJoint(
                name(mujoco.mjtObj.mjOBJ_JOINT, first),
                parent_name,
                child,
                origin @ _transform(anchor, np.eye(3)),
                np.asarray(m.jnt_axis[first], dtype=np.float64),
                True,
                post=_transform(-anchor, np.eye(3)),
            )
        )
    kinds = {int(mujoco.mjtGeom.mjGEOM_BOX): "box", int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule"}
    kinds[int(mujoco.mjtGeom.mjGEOM_SPHERE)] = "sphere"
    shapes: dict[str, list] = {}
    for g in range(m.ngeom):
        colliding = m.geom_contype[g] or m.geom_conaffinity[g]
        if m.geom_bodyid[g] == 0 or not colliding or int(m.geom_type[g]) not in kinds:
            continue
        kind = kinds[int(m.geom_type[g])]
        size = {"box": m.geom_size[g][:3], "capsule": m.geom_size[g][:2], "sphere": m.geom_size[g][:1]}[kind]
        tf = _transform(m.geom_pos[g], quat_to_matrix(wxyz(m.geom_quat[g])))
        shapes.setdefault(links[m.geom_bodyid[g] - 1], []).append((kind, np.asarray(size, dtype=np.float64), tf))
    return links, joints, shapes
