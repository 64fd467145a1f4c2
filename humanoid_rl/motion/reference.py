"""The reference motion on a torch device, evaluated for N worlds at once.

Everything per frame is precomputed when the clip is loaded: joint angles and velocities, root
pose and velocities (finite differences, wrapping for looping clips) and every link's position
from forward kinematics. Evaluation at times ``t`` (N,) interpolates between frames; a looping
clip repeats with the root advancing one stride per cycle.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from humanoid_rl.errors import ConfigError

from .clip import Clip
from .kinematics import Kinematics, quat_to_matrix

__all__ = [
    "ReferenceFamily",
    "ReferenceFrame",
    "ReferenceMotion",
    "heading_quat",
    "heading_yaw",
    "quat_mul",
    "quat_rotate",
    "quat_rotate_inv",
    "quat_to_rot6d",
    "rotate",
    "rotate_inv",
    "to_heading_frame",
    "yaw_matrix",
    "yaw_quat",
]


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product of (..., 4) x, y, z, w quaternions."""
    ax, ay, az, aw = a.unbind(-1)
    bx, by, bz, bw = b.unbind(-1)
    return torch.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        -1,
    )


def quat_rotate(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate ``v`` (..., 3) by unit quaternions ``q`` (..., 4) x, y, z, w."""
    xyz, w = q[..., :3], q[..., 3:4]
    t = 2 * torch.linalg.cross(xyz, v, dim=-1)
    return v + w * t + torch.linalg.cross(xyz, t, dim=-1)


def quat_to_rot6d(q: torch.Tensor) -> torch.Tensor:
    """(..., 4) -> (..., 6): the first two columns of the rotation matrix (a continuous encoding)."""
    x, y, z, w = q.unbind(-1)
    c0 = torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)], -1)
    c1 = torch.stack([2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)], -1)
    return torch.cat([c0, c1], -1)


def yaw_quat(yaw: torch.Tensor) -> torch.Tensor:
    """(...,) yaw [rad] -> (..., 4) rotation about world z."""
    zeros = torch.zeros_like(yaw)
    return torch.stack([zeros, zeros, torch.sin(yaw / 2), torch.cos(yaw / 2)], -1)


def quat_rotate_inv(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate ``v`` (..., 3) by the inverse of unit quaternions ``q`` (..., 4) x, y, z, w."""
    xyz, w = -q[..., :3], q[..., 3:4]
    t = 2 * torch.linalg.cross(xyz, v, dim=-1)
    return v + w * t + torch.linalg.cross(xyz, t, dim=-1)


def heading_yaw(q: torch.Tensor) -> torch.Tensor:
    """The facing angle [rad] in (-pi, pi] about world z of orientations ``q`` (..., 4) x, y, z, w."""
    x, y, z, w = q.unbind(-1)
    return torch.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def heading_quat(q: torch.Tensor) -> torch.Tensor:
    """The yaw-only part of ``q`` (..., 4) x, y, z, w: rotation about world z by the facing angle."""
    return yaw_quat(heading_yaw(q))


def yaw_matrix(yaw: torch.Tensor) -> torch.Tensor:
    """(N,) yaw [rad] -> (N, 3, 3) rotation matrices about world z. With :func:`rotate` and
    :func:`rotate_inv` a frame built once rotates many vectors at one batched matmul each (the
    env's step rotates a dozen sets of vectors into the heading frame)."""
    c, s = torch.cos(yaw), torch.sin(yaw)
    zero, one = torch.zeros_like(yaw), torch.ones_like(yaw)
    return torch.stack([c, -s, zero, s, c, zero, zero, zero, one], -1).view(*yaw.shape, 3, 3)


def rotate(r: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Vectors ``v`` (N, ..., 3) rotated by ``r`` (N, 3, 3): r @ v for each."""
    return torch.bmm(v.reshape(v.shape[0], -1, 3), r.transpose(1, 2)).view(v.shape)


def rotate_inv(r: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Vectors ``v`` (N, ..., 3) rotated by the inverse (transpose) of ``r`` (N, 3, 3)."""
    return torch.bmm(v.reshape(v.shape[0], -1, 3), r).view(v.shape)


def to_heading_frame(points: torch.Tensor, origin: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
    """World points (N, ..., 3) into the local heading frame of a base at ``origin`` (N, 3) with
    orientation ``quat`` (N, 4): origin at the base, x along its facing direction, z up (§3.2.1)."""
    rel = points - origin.view(origin.shape[0], *([1] * (points.dim() - 2)), 3)
    return rotate_inv(yaw_matrix(heading_yaw(quat)), rel)


@dataclass
class ReferenceFrame:
    """The reference at N times; world frame, quaternions x, y, z, w."""

    phase: torch.Tensor  # (N,) in [0, 1)
    joint_pos: torch.Tensor  # (N, J) [rad]
    joint_vel: torch.Tensor  # (N, J) [rad/s]
    root_pos: torch.Tensor  # (N, 3) [m]
    root_quat: torch.Tensor  # (N, 4)
    root_lin_vel: torch.Tensor  # (N, 3) [m/s]
    root_ang_vel: torch.Tensor  # (N, 3) [rad/s]
    link_pos: torch.Tensor  # (N, L, 3) [m], links in ``ReferenceMotion.link_names`` order


class ReferenceMotion:
    """A clip ready for batched evaluation. ``joint_names`` / ``link_names`` choose the output
    order (the simulator's); by default the clip's joints and every URDF link."""

    def __init__(
        self,
        clip: Clip,
        *,
        device: str | torch.device | None = None,
        joint_names: tuple[str, ...] | list[str] | None = None,
        link_names: tuple[str, ...] | list[str] | None = None,
    ) -> None:
        self.clip = clip
        self.device = torch.device(device) if device is not None else torch.get_default_device()
        kin = Kinematics(clip.urdf_path, clip.joint_names)
        self.joint_names = tuple(joint_names or clip.joint_names)
        missing = [n for n in self.joint_names if n not in clip.joint_names]
        if missing or len(self.joint_names) != len(clip.joint_names):
            raise ConfigError(f"{clip.source}: clip joints {clip.joint_names} do not match {self.joint_names}")
        self.link_names = tuple(link_names or kin.link_names)
        unknown = [n for n in self.link_names if n not in kin.link_names]
        if unknown:
            raise ConfigError(f"{clip.source}: links {unknown} are not in {clip.urdf_path}")
        order = [clip.joint_names.index(n) for n in self.joint_names]
        fps, loop = clip.fps, clip.loop == "wrap"
        q = clip.joint_pos[:, order]
        pos, quat = clip.root_pos, clip.root_quat
        # A wrapping clip's last row closes the cycle: keep rows 0..F-2 and the stride.
        self.loop = loop
        self.stride = (pos[-1] - pos[0]) if loop else np.zeros(3)
        self.period = clip.duration
        frames = clip.num_frames - 1 if loop else clip.num_frames
        self.num_frames = frames
        self.dt = 1.0 / fps

        def diff(x: np.ndarray, closing: np.ndarray | None) -> np.ndarray:
            """Central differences; across the loop point for a wrapping clip."""
            return _wrap_gradient(x, closing, self.dt) if loop else np.gradient(x, self.dt, axis=0)

        jv = diff(q[:frames], q[-1] if loop else None)
        lv = diff(pos[:frames], pos[-1] if loop else None)
        av = _angular_velocity(quat[: frames + (1 if loop else 0)], self.dt, loop)
        links = kin.link_positions(pos, quat, clip.joint_pos, self.link_names)  # (F, L, 3)
        # One table row per frame: [q, qd, root pos, root quat, root lin vel, root ang vel, link pos];
        # and each row's successor (the next cycle's first row a stride on, its quaternion on the
        # same hemisphere), so evaluating is two gathers and one interpolation.
        j, n_links = q.shape[1], len(self.link_names)
        table = np.concatenate(
            [q[:frames], jv, pos[:frames], quat[:frames], lv, av, links[:frames].reshape(frames, -1)], 1
        )
        widths = {
            "joint_pos": j,
            "joint_vel": j,
            "root_pos": 3,
            "root_quat": 4,
            "root_lin_vel": 3,
            "root_ang_vel": 3,
            "link_pos": 3 * n_links,
        }
        self._cols, start = {}, 0
        for name, width in widths.items():
            self._cols[name] = slice(start, start + width)
            start += width
        stride_row = np.zeros(table.shape[1])  # what one cycle adds to each column
        stride_row[self._cols["root_pos"]] = self.stride
        stride_row[self._cols["link_pos"]] = np.tile(self.stride, n_links)
        nxt = np.arange(1, frames + 1) % frames if loop else np.minimum(np.arange(1, frames + 1), frames - 1)
        successor = table[nxt] + (nxt < np.arange(frames))[:, None] * stride_row
        qc = self._cols["root_quat"]
        flip = (table[:, qc] * successor[:, qc]).sum(-1) < 0
        successor[flip, qc] *= -1
        t = lambda a: torch.as_tensor(np.ascontiguousarray(a), dtype=torch.float32, device=self.device)  # noqa: E731
        self._table, self._successor, self._stride_row = t(table), t(successor), t(stride_row)
        self._link_count = n_links

    def frames(self) -> dict[str, object]:
        """The clip's rows as plain lists, for a controller outside torch (``policy.json``'s
        ``reference``): what :meth:`evaluate` interpolates between, with the timing and the stride."""
        table = self._table.cpu().numpy()
        out: dict[str, object] = {
            "dt": self.dt,
            "period": self.period,
            "loop": self.loop,
            "stride": self.stride.tolist(),
        }
        for name in ("joint_pos", "joint_vel", "root_pos", "root_quat", "root_lin_vel", "root_ang_vel"):
            out[name] = table[:, self._cols[name]].tolist()
        return out

    def phase(self, t: torch.Tensor) -> torch.Tensor:
        """(N,) seconds -> (N,) phase in [0, 1) of the cycle."""
        return torch.remainder(t / self.period, 1.0) if self.loop else torch.clamp(t / self.period, 0.0, 1.0)

    def at_phase(self, phase: torch.Tensor, cycle: torch.Tensor | int = 0) -> ReferenceFrame:
        """The reference at ``phase`` (N,) in [0, 1) of cycle ``cycle`` (the root ``cycle`` strides on)."""
        return self.evaluate((phase + cycle) * self.period)

    def evaluate(self, t: torch.Tensor) -> ReferenceFrame:
        """The reference at times ``t`` (N,) [s] since the clip's first row."""
        t = t.to(self.device, torch.float32)
        if self.loop:
            cycles = torch.floor(t / self.period)
            local = t - cycles * self.period
        else:
            cycles = torch.zeros_like(t)
            local = torch.clamp(t, 0.0, self.period)
        x = local / self.dt
        i0 = torch.clamp(torch.floor(x).long(), 0, self.num_frames - 1)
        w = (x - i0).clamp(0.0, 1.0).unsqueeze(-1)
        row = torch.lerp(self._table[i0], self._successor[i0], w) + cycles.unsqueeze(-1) * self._stride_row
        return _frame(row, self._cols, self._link_count, self.phase(t))


class ReferenceFamily:
    """Looping clips of one robot at several walking speeds (a stand at 0 m/s among them), for a
    reference that follows the command's speed: each world follows the clip whose speed is nearest
    its command's (:meth:`select`), at its own time in that clip. A single clip is a family of one,
    and then every world follows it. :meth:`evaluate` takes the times and each world's clip index."""

    def __init__(self, refs: Sequence[ReferenceMotion], speeds: Sequence[float]) -> None:
        if not refs or len(refs) != len(speeds):
            raise ConfigError(
                f"a reference family needs one speed per clip, got {len(refs)} clips and {len(speeds)} speeds"
            )
        first = refs[0]
        for r in refs[1:]:
            if (r.joint_names, r.link_names, r.dt) != (first.joint_names, first.link_names, first.dt):
                raise ConfigError(
                    f"{r.clip.source}: a family's clips need one robot and frame rate ({first.clip.source} differs)"
                )
        if len(refs) > 1 and not all(r.loop for r in refs):
            raise ConfigError(
                f"a family of clips needs looping clips (loop: wrap): {[r.clip.source for r in refs if not r.loop]}"
            )
        if sorted(speeds) != list(speeds) or len(set(speeds)) != len(speeds) or speeds[0] < 0:
            raise ConfigError(f"a family's speeds must be distinct, >= 0 and in increasing order, got {list(speeds)}")
        self.refs, self.size = tuple(refs), len(refs)
        self.device, self.dt, self.loop = first.device, first.dt, first.loop
        self.joint_names, self.link_names = first.joint_names, first.link_names
        f = max(r.num_frames for r in refs)
        pad = lambda x: torch.cat([x, x[-1:].expand(f - len(x), -1)]) if len(x) < f else x  # noqa: E731
        self._table = torch.stack([pad(r._table) for r in refs])  # (K, F, C); rows past a clip's end are never read
        self._successor = torch.stack([pad(r._successor) for r in refs])
        self._stride_row = torch.stack([r._stride_row for r in refs])  # (K, C)
        self._periods = torch.tensor([r.period for r in refs], dtype=torch.float32, device=self.device)
        self._frames = torch.tensor([r.num_frames for r in refs], device=self.device)
        self.speed_values = tuple(float(s) for s in speeds)  # [m/s], as given
        self.speeds = torch.tensor(self.speed_values, dtype=torch.float32, device=self.device)
        self._cols, self._link_count = first._cols, first._link_count

    @property
    def period(self) -> float:
        """The cycle [s] of a family of one (what the walking test averages the velocity over)."""
        if self.size != 1:
            raise ConfigError("a family of clips has one period per clip: use period_of(index)")
        return self.refs[0].period

    def frames(self) -> dict[str, object]:
        """The rows for a controller outside torch (``policy.json``'s ``reference``): a family of one
        gives its clip's (:meth:`ReferenceMotion.frames`), a larger family ``{"family": [...]}``,
        each clip's rows with its ``speed``."""
        if self.size == 1:
            return self.refs[0].frames()
        return {"family": [{"speed": s, **r.frames()} for r, s in zip(self.refs, self.speed_values, strict=True)]}

    def select(self, speed: torch.Tensor) -> torch.Tensor:
        """(N,) commanded speeds [m/s] -> (N,) index of the clip whose speed is nearest each one."""
        if self.size == 1:
            return torch.zeros(speed.shape[0], dtype=torch.long, device=self.device)
        return torch.argmin((self.speeds - speed.unsqueeze(-1)).abs(), dim=-1)

    def period_of(self, index: torch.Tensor) -> torch.Tensor:
        """(N,) clip indices -> (N,) their cycles [s]."""
        return self._periods[index]

    def phase(self, t: torch.Tensor, index: torch.Tensor) -> torch.Tensor:
        """(N,) seconds in clips ``index`` -> (N,) phase in [0, 1) of their cycles."""
        if self.size == 1:
            return self.refs[0].phase(t)
        return torch.remainder(t / self._periods[index], 1.0)  # a larger family loops

    def evaluate(self, t: torch.Tensor, index: torch.Tensor) -> ReferenceFrame:
        """The reference at times ``t`` (N,) [s] since the first row of each world's clip ``index`` (N,)."""
        if self.size == 1:  # every world in the one clip: no per-world gathers (the env's default, every step)
            return self.refs[0].evaluate(t)
        t = t.to(self.device, torch.float32)
        period = self._periods[index]
        cycles = torch.floor(t / period)  # a larger family loops
        x = (t - cycles * period) / self.dt
        i0 = torch.minimum(torch.floor(x).long().clamp(min=0), self._frames[index] - 1)
        w = (x - i0).clamp(0.0, 1.0).unsqueeze(-1)
        row = (
            torch.lerp(self._table[index, i0], self._successor[index, i0], w)
            + cycles.unsqueeze(-1) * self._stride_row[index]
        )
        return _frame(row, self._cols, self._link_count, self.phase(t, index))


def _frame(row: torch.Tensor, cols: dict[str, slice], link_count: int, phase: torch.Tensor) -> ReferenceFrame:
    """The :class:`ReferenceFrame` of interpolated table rows (N, C)."""
    return ReferenceFrame(
        phase=phase,
        joint_pos=row[:, cols["joint_pos"]],
        joint_vel=row[:, cols["joint_vel"]],
        root_pos=row[:, cols["root_pos"]],
        root_quat=torch.nn.functional.normalize(row[:, cols["root_quat"]], dim=-1),
        root_lin_vel=row[:, cols["root_lin_vel"]],
        root_ang_vel=row[:, cols["root_ang_vel"]],
        link_pos=row[:, cols["link_pos"]].view(-1, link_count, 3),
    )


def _wrap_gradient(x: np.ndarray, closing: np.ndarray, dt: float) -> np.ndarray:
    """Central differences over one cycle of rows ``x`` (F, ...), the row after the last being
    ``closing`` (the next cycle's first row, displaced by the stride)."""
    shift = closing - x[0]  # the stride for positions, zero for joint angles
    nxt = np.concatenate([x[1:], closing[None]], 0)
    prv = np.concatenate([(x[-1] - shift)[None], x[:-1]], 0)
    return (nxt - prv) / (2 * dt)


def _angular_velocity(quat: np.ndarray, dt: float, loop: bool) -> np.ndarray:
    """World angular velocity [rad/s] per row from consecutive orientations (central differences)."""
    r = quat_to_matrix(quat)
    if loop:
        nxt = r[1:]  # r[-1] closes the cycle (== r[0])
        prv = np.concatenate([r[-2:-1], r[:-2]], 0)
        cur = r[:-1]
    else:
        nxt = np.concatenate([r[1:], r[-1:]], 0)
        prv = np.concatenate([r[:1], r[:-1]], 0)
        cur = r
    rel = nxt @ np.swapaxes(prv, -1, -2)  # rotation over two steps, world frame
    angle = np.arccos(np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1) / 2, -1, 1))
    axis = np.stack([rel[:, 2, 1] - rel[:, 1, 2], rel[:, 0, 2] - rel[:, 2, 0], rel[:, 1, 0] - rel[:, 0, 1]], -1)
    sin = np.sin(angle)[:, None]
    axis = np.where(sin > 1e-9, axis / (2 * np.where(sin > 1e-9, sin, 1.0)), 0.0)
    steps = 2.0 if loop else np.r_[1.0, np.full(len(cur) - 2, 2.0), 1.0] if len(cur) > 2 else 1.0
    return axis * (angle[:, None] / (np.asarray(steps).reshape(-1, 1) * dt))
