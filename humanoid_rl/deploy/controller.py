"""A standalone walking controller for an exported humanoid_rl policy: numpy and onnxruntime only.

This file imports nothing from humanoid_rl; copy it with an export folder (``policy.onnx`` and
``policy.json``, from ``python -m humanoid_rl.export``) to the robot's computer.

    ctrl = WalkController("exported/")
    ctrl.reset(base_pos, command=(0.866, 0.5))          # lays the reference path under the robot
    while running:                                       # at ctrl.policy_hz (60 Hz)
        targets = ctrl.step(state)                       # PD position targets [rad], ctrl.joint_names order
        robot.track(targets, kp=ctrl.stiffness, kd=ctrl.damping)

``state`` is a :class:`RobotState`: joint angles and velocities in ``joint_names`` order, and every
link's world pose and velocities in ``link_names`` order (a real robot gets them from its state
estimator and forward kinematics). The observation is built exactly as the training env builds it
(``humanoid_rl/envs/walk_env.py``): everything in the base's heading frame (origin at the base, x
along its facing direction, z up), the clip's joint angles now and ahead, the clip's root on a path
laid from where the robot was when the command was given, along the command, its velocity, the
command and the phase. ``policy.json["reference"]`` carries the clip's frames, so no clip file is needed.

A policy trained on a family of clips at several speeds (``clip=family``) exports each clip with its
speed (``reference: {"family": [...]}``); the controller then follows the clip nearest the command's
speed and, when a new command's speed is nearer another clip's, goes over to that clip at the same
phase of the cycle, as the env does.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class PolicyFileError(ValueError):
    """An export folder (``policy.json``, ``policy.onnx``) that cannot be used; the message names the file."""


__all__ = ["PolicyFileError", "Reference", "RobotState", "WalkController", "references"]

FORMAT = "humanoid_rl.policy/2"
FORMATS = ("humanoid_rl.policy/1", FORMAT)  # /2: the reference may be a family of clips


@dataclass
class RobotState:
    """The robot's state in the world frame (x forward, z up); quaternions x, y, z, w."""

    joint_pos: np.ndarray  # (J,) [rad]
    joint_vel: np.ndarray  # (J,) [rad/s]
    link_pos: np.ndarray  # (B, 3) [m], link_names order; the base is link base_index
    link_quat: np.ndarray  # (B, 4)
    link_lin_vel: np.ndarray  # (B, 3) [m/s] of each link's centre of mass
    link_ang_vel: np.ndarray  # (B, 3) [rad/s]
    ground_height: float = 0.0  # m, the ground under the base (the reference root's height is above it)


def _yaw(q: np.ndarray) -> float:
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _yaw_matrix(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot6d(q: np.ndarray) -> np.ndarray:
    """(B, 4) -> (B, 2, 3): the first two columns of each rotation matrix."""
    x, y, z, w = q.T
    c0 = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)], -1)
    c1 = np.stack([2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)], -1)
    return np.stack([c0, c1], 1)


class Reference:
    """The clip, evaluated at a time as ``humanoid_rl.motion.reference.ReferenceMotion`` does: rows
    interpolated linearly, a looping clip repeating with its root one stride further each cycle."""

    COLUMNS = ("joint_pos", "joint_vel", "root_pos", "root_quat", "root_lin_vel", "root_ang_vel")

    def __init__(self, spec: dict) -> None:
        self.dt, self.loop = float(spec["dt"]), bool(spec["loop"])
        self.period = float(spec["period"])
        self.stride = np.asarray(spec["stride"], float)
        columns = [np.asarray(spec[name], float) for name in self.COLUMNS]
        self.num_frames = len(columns[0])
        self.table = np.concatenate(columns, 1)
        self._cols, start = {}, 0
        for name, col in zip(self.COLUMNS, columns, strict=True):
            self._cols[name] = slice(start, start + col.shape[1])
            start += col.shape[1]
        self.stride_row = np.zeros(self.table.shape[1])
        self.stride_row[self._cols["root_pos"]] = self.stride
        f = self.num_frames
        nxt = np.arange(1, f + 1) % f if self.loop else np.minimum(np.arange(1, f + 1), f - 1)
        self.successor = self.table[nxt] + (nxt < np.arange(f))[:, None] * self.stride_row
        qc = self._cols["root_quat"]
        flip = (self.table[:, qc] * self.successor[:, qc]).sum(-1) < 0
        self.successor[flip, qc] *= -1

    def evaluate(self, t: float) -> dict[str, np.ndarray | float]:
        if self.loop:
            cycles = math.floor(t / self.period)
            local = t - cycles * self.period
            phase = (t / self.period) % 1.0
        else:
            cycles, local = 0, min(max(t, 0.0), self.period)
            phase = min(max(t / self.period, 0.0), 1.0)
        x = local / self.dt
        i0 = min(max(math.floor(x), 0), self.num_frames - 1)
        w = min(max(x - i0, 0.0), 1.0)
        row = self.table[i0] + w * (self.successor[i0] - self.table[i0]) + cycles * self.stride_row
        out = {name: row[s] for name, s in self._cols.items()}
        out["root_quat"] = out["root_quat"] / np.linalg.norm(out["root_quat"])
        out["phase"] = phase
        return out


def references(spec: dict) -> tuple[tuple[Reference, ...], tuple[float, ...] | None]:
    """``policy.json["reference"]`` -> its clips and their speeds [m/s] (None for a single clip)."""
    if "family" not in spec:
        return (Reference(spec),), None
    clips = spec["family"]
    return tuple(Reference(c) for c in clips), tuple(float(c["speed"]) for c in clips)


def _check_metadata(meta: dict, path: Path) -> None:
    """Every field the controller reads, of the type and size it needs; else an error naming the field."""

    def fail(key: str, want: str) -> None:
        got = "missing" if key not in meta else f"got {str(meta[key])[:60]!r}"
        raise PolicyFileError(f"{path}: '{key}' must be {want} ({got})")

    def finite(v) -> bool:
        return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)

    for key in ("joint_names", "link_names"):
        v = meta.get(key)
        if not isinstance(v, list) or not v or not all(isinstance(n, str) for n in v):
            fail(key, "a list of names")
    if meta.get("base_link") not in meta["link_names"]:
        fail("base_link", "one of link_names")
    if not finite(meta.get("policy_hz")) or meta["policy_hz"] <= 0:
        fail("policy_hz", "a number > 0 [Hz]")
    for key in ("stiffness", "damping", "joint_effort", "joint_lower", "joint_upper"):
        v = meta.get(key)
        if not isinstance(v, list) or len(v) != len(meta["joint_names"]) or not all(finite(x) for x in v):
            fail(key, f"a list of {len(meta['joint_names'])} finite numbers, one per joint")
    layout = meta.get("observation_layout")
    if (
        not isinstance(layout, dict)
        or not layout
        or not all(
            isinstance(v, list) and len(v) == 2 and all(isinstance(i, int) for i in v) and 0 <= v[0] < v[1]
            for v in layout.values()
        )
    ):
        fail("observation_layout", "a mapping of names to [start, stop] column ranges")
    v = meta.get("target_frames")
    if not isinstance(v, list) or not all(finite(x) for x in v):
        fail("target_frames", "a list of frame offsets")


class WalkController:
    """The exported policy with its observation: state in, PD targets out, one call per policy step."""

    def __init__(self, export_dir: str | Path, *, providers: list[str] | None = None) -> None:
        import onnxruntime as ort

        export_dir = Path(export_dir)
        meta_path = export_dir / "policy.json"
        try:
            meta = json.loads(meta_path.read_text())
        except (OSError, json.JSONDecodeError, UnicodeDecodeError) as e:
            raise PolicyFileError(f"{meta_path}: cannot read the policy's metadata ({e})") from None
        if not isinstance(meta, dict):
            raise PolicyFileError(
                f"{meta_path}: expected a JSON object of the policy's metadata, got {type(meta).__name__}"
            )
        if meta.get("format") not in FORMATS:
            raise PolicyFileError(f"{meta_path}: format is {meta.get('format')!r}, expected one of {list(FORMATS)}")
        if "reference" not in meta or "link_names" not in meta:
            raise PolicyFileError(f"{meta_path}: no 'reference' / 'link_names'; re-export the policy with this version")
        _check_metadata(meta, meta_path)
        self.meta = meta
        self.joint_names, self.link_names = tuple(meta["joint_names"]), tuple(meta["link_names"])
        self.base_index = self.link_names.index(meta["base_link"])
        self.policy_hz, self.dt = float(meta["policy_hz"]), 1.0 / float(meta["policy_hz"])
        self.stiffness, self.damping = np.asarray(meta["stiffness"]), np.asarray(meta["damping"])
        self.effort = np.asarray(meta["joint_effort"])
        self.joint_lower, self.joint_upper = np.asarray(meta["joint_lower"]), np.asarray(meta["joint_upper"])
        self.layout = {k: slice(*v) for k, v in meta["observation_layout"].items()}
        self.obs_dim = max(s.stop for s in self.layout.values())
        self.offsets = np.asarray(meta["target_frames"], float) * self.dt
        try:
            self.clips, self.speeds = references(meta["reference"])
        except (KeyError, TypeError, ValueError) as e:
            raise PolicyFileError(
                f"{meta_path}: 'reference' is not a clip or a family of clips ({type(e).__name__}: {e})"
            ) from e
        self.clip = 0  # the clip followed now (of a family: the one nearest the command's speed)
        self.session = ort.InferenceSession(
            str(export_dir / "policy.onnx"), providers=providers or ["CPUExecutionProvider"]
        )
        self.t = 0.0
        self.ref_t0 = 0.0
        self.command = np.zeros(2)
        self.base_yaw = 0.0  # the robot's heading at the last observation (a stand command keeps it)
        self._anchor_xy, self._anchor_root, self._anchor_rot = np.zeros(2), np.zeros(3), np.eye(3)

    @property
    def reference(self) -> Reference:
        """The clip followed now."""
        return self.clips[self.clip]

    def reference_for(self, command: tuple[float, float]) -> Reference:
        """The clip a command starts on: of a family, the one whose speed is nearest the command's."""
        return self.clips[self._select(command)]

    def _select(self, command: tuple[float, float]) -> int:
        if self.speeds is None:
            return 0
        speed = float(np.hypot(*np.asarray(command, float).reshape(2)))
        return int(np.argmin(np.abs(np.asarray(self.speeds) - speed)))

    # ------------------------------------------------------------------ the reference path
    def reset(
        self,
        base_pos: np.ndarray,
        *,
        command: tuple[float, float],
        ref_time: float = 0.0,
        base_yaw: float | None = None,
    ) -> None:
        """Start an episode: the clip of ``command`` (:meth:`reference_for`) at ``ref_time`` [s], its
        root path laid from ``base_pos`` (x, y); ``base_yaw`` [rad]: the robot's heading (by default
        the clip's there, as a robot started on the clip's pose has)."""
        self.t, self.ref_t0 = 0.0, float(ref_time)
        self.clip = self._select(command)
        now = self.reference.evaluate(self.ref_t0)
        self.base_yaw = _yaw(now["root_quat"]) if base_yaw is None else float(base_yaw)
        self._anchor_xy = np.asarray(base_pos, float)[:2].copy()
        self._anchor_root = now["root_pos"].copy()
        self.set_command(command)

    def set_command(self, command: tuple[float, float], *, base_yaw: float | None = None) -> None:
        """A new planar velocity command [m/s], world frame; the path is re-laid from where it is now.
        A 0 m/s command (stand still) keeps the robot's heading: ``base_yaw`` [rad], or by default
        the heading at the last :meth:`observation`."""
        if base_yaw is not None:
            self.base_yaw = float(base_yaw)
        now = self.reference.evaluate(self.ref_t0 + self.t)
        self._anchor_xy = self._ref_root_xy(now["root_pos"])
        clip = self._select(command)
        if clip != self.clip:  # over to the family's clip nearer the new speed, at the same phase
            self.ref_t0 = now["phase"] * self.clips[clip].period - self.t
            self.clip = clip
            now = self.reference.evaluate(self.ref_t0 + self.t)
        self._anchor_root = now["root_pos"].copy()
        self.command = np.asarray(command, float).reshape(2).copy()
        moving = float(np.hypot(*self.command)) > 1e-6
        self._anchor_rot = _yaw_matrix(math.atan2(self.command[1], self.command[0]) if moving else self.base_yaw)

    def _ref_root_xy(self, clip_root: np.ndarray) -> np.ndarray:
        d = clip_root - self._anchor_root
        d[2] = 0.0
        return self._anchor_xy + (self._anchor_rot @ d)[:2]

    # ------------------------------------------------------------------ observation and policy
    def observation(self, s: RobotState) -> np.ndarray:
        """The env's observation vector for state ``s`` at the controller's current time."""
        base = s.link_pos[self.base_index]
        self.base_yaw = _yaw(s.link_quat[self.base_index])
        rot = _yaw_matrix(self.base_yaw)
        inv = rot.T
        now = self.reference.evaluate(self.ref_t0 + self.t)
        ref_rot = _yaw_matrix(_yaw(now["root_quat"]))
        ref_root_now = np.r_[self._ref_root_xy(now["root_pos"]), now["root_pos"][2] + s.ground_height]
        tau = self.ref_t0 + self.t
        ahead = [self.reference.evaluate(tau + o) for o in self.offsets]
        ref_q = np.concatenate([a["joint_pos"] for a in ahead])
        ref_root = []
        for a in ahead:
            d = a["root_pos"] - now["root_pos"]
            d[2] = 0.0
            ref_root.append(inv @ (ref_root_now + self._anchor_rot @ d - base))
        parts = {
            "body_pos": (s.link_pos - base) @ rot,  # rows: inv @ v
            "body_rot6d": (_rot6d(s.link_quat) @ rot),
            "body_lin_vel": s.link_lin_vel @ rot,
            "body_ang_vel": s.link_ang_vel @ rot,
            "joint_pos": s.joint_pos,
            "joint_vel": s.joint_vel,
            "ref_joint_pos": ref_q,
            "ref_root_pos": np.concatenate(ref_root),
            "ref_root_lin_vel": ref_rot.T @ now["root_lin_vel"],
            "command": (inv @ np.r_[self.command, 0.0])[:2],
            "phase": np.array([math.sin(2 * math.pi * now["phase"]), math.cos(2 * math.pi * now["phase"])]),
        }
        obs = np.zeros(self.obs_dim, dtype=np.float32)
        for name, value in parts.items():
            sl = self.layout[name]
            value = np.asarray(value, np.float32).reshape(-1)
            if value.size != sl.stop - sl.start:
                raise PolicyFileError(
                    f"observation part '{name}': {value.size} values, policy.json expects {sl.stop - sl.start}"
                )
            obs[sl] = value
        return obs

    def act(self, observation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(action in [-1, 1], PD targets [rad]) for one observation vector."""
        action, targets = self.session.run(None, {"observation": observation.reshape(1, -1).astype(np.float32)})
        return action[0], targets[0]

    def step(self, state: RobotState) -> np.ndarray:
        """PD targets [rad] to hold for the next 1 / policy_hz s; advances the controller's clock."""
        _, targets = self.act(self.observation(state))
        self.t += self.dt
        return targets
