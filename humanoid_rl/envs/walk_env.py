"""HumanoidWalkEnv: the TorchRL environment over the simulation core and a reference clip.

The one place where Newton's names become TorchRL keys. Everything the policy sees is in the
robot's local heading frame (origin at the base, x along its facing direction, z up; paper
§3.2.1). The reward is left to the transforms in :mod:`humanoid_rl.rewards`, which read the
per-step quantities this env writes under ``"info"``.

Frames of the compared quantities (written under ``info``):
- ``joint_pos`` / ``ref_joint_pos``, ``joint_vel`` / ``ref_joint_vel``: joint space.
- ``ee_pos`` / ``ref_ee_pos``: end effectors relative to the base, in each one's heading frame.
- ``root_pos`` / ``ref_root_pos``: world frame. The reference root trajectory is the clip's, laid
  from the world's start position along the command's direction (re-laid from where it is when
  the command changes), its height above the ground under the robot.
- ``root_lin_vel`` / ``ref_root_lin_vel``: base velocity in each one's heading frame.
- ``base_vel_xy`` / ``command``: planar base velocity and the command, world frame [m/s].

Diagnostics for evaluation and plots, also under ``info``: ``fallen``, ``invalid``, ``heading`` and
``command_heading`` [rad, world], ``velocity_error`` (|command - planar base velocity| [m/s]),
``heading_error`` (facing minus commanded direction, wrapped to [-pi, pi)), ``joint_torque`` [N m]
and the clip ``phase``.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from humanoid_rl.config import register_dataclass
from humanoid_rl.errors import ConfigError
from humanoid_rl.motion.gait import sole_corners_world
from humanoid_rl.motion.kinematics import Kinematics
from humanoid_rl.motion.reference import (
    ReferenceFamily,
    ReferenceFrame,
    ReferenceMotion,
    heading_yaw,
    quat_to_rot6d,
    rotate,
    rotate_inv,
    yaw_matrix,
)
from humanoid_rl.sim import HumanoidSim

log = logging.getLogger(__name__)

__all__ = ["CommandConfig", "EnvConfig", "HumanoidWalkEnv"]


@register_dataclass
@dataclass(frozen=True)
class CommandConfig:
    """The velocity command c(t): a planar velocity in the world frame (direction and speed)."""

    speed_range: tuple[float, float] = (0.3, 0.5)  # m/s
    direction_range: tuple[float, float] = (-math.pi / 3, math.pi / 3)  # rad from direction_frame's x
    resample_s: float = 5.0  # re-drawn this often during training; <= 0: never
    fixed: tuple[float, float] | None = None  # evaluation: this command for every world, never re-drawn
    # "world": directions from world +x; "heading": from the robot's facing direction when drawn, so
    # a robot that has turned away is asked to turn back as often as further (courses of commands)
    direction_frame: str = "world"
    # training: this fraction of the drawn commands is 0 m/s, standing still (with a family of clips
    # that holds a stand, conf/clip/family.yaml)
    stand_fraction: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.stand_fraction <= 1.0:
            raise ConfigError(f"env.command.stand_fraction must be in [0, 1], got {self.stand_fraction!r}")
        lo, hi = self.speed_range
        if not 0 <= lo <= hi:
            raise ConfigError(
                f"env.command.speed_range must be [low, high] with 0 <= low <= high, got {list(self.speed_range)}"
            )
        if self.direction_frame not in ("world", "heading"):
            raise ConfigError(f"env.command.direction_frame must be 'world' or 'heading', got {self.direction_frame!r}")


@dataclass(frozen=True)
class EnvConfig:
    episode_s: float = 20.0  # truncation
    reset_mode: str = "reference"  # "reference": DeepMimic's RSI at a random phase; "zero": the paper's start
    target_frames: tuple[int, ...] = (0, 6)  # reference poses shown to the policy, in frames ahead (60 Hz)
    # reset done worlds inside the step (TorchRL's native auto-reset): no host sync to ask whether
    # any world is done; the "next" observation of a done step is then invalid (NaN) in rollouts
    autoreset: bool = True
    # what the action is added to: "reference": the clip's joint angles now (a residual on the
    # clip); "default": the robot's default pose. PD target = offset + action_scale * action.
    action_offset: str = "reference"
    command: CommandConfig = field(default_factory=CommandConfig)

    def __post_init__(self) -> None:
        if self.reset_mode not in ("reference", "zero"):
            raise ConfigError(f"env.reset_mode must be 'reference' or 'zero', got {self.reset_mode!r}")
        if self.action_offset not in ("reference", "default"):
            raise ConfigError(f"env.action_offset must be 'reference' or 'default', got {self.action_offset!r}")
        if self.action_offset == "reference" and 0 not in self.target_frames:
            raise ConfigError(
                f"env.action_offset=reference needs frame 0 in env.target_frames (the policy must see the pose "
                f"its action is added to), got {list(self.target_frames)}"
            )


class HumanoidWalkEnv(EnvBase):
    """``batch_size=[N]`` worlds; action: 16 PD targets in [-1, 1] around the clip's pose now
    (``action_offset: reference``) or the default pose (``default``), x ``robot.action_scale`` rad."""

    def __init__(
        self,
        sim: HumanoidSim,
        reference: ReferenceMotion | ReferenceFamily,
        cfg: EnvConfig | None = None,
        *,
        seed: int = 0,
    ):
        super().__init__(device=sim.device, batch_size=torch.Size([sim.world_count]))
        if isinstance(reference, ReferenceMotion):  # one clip: every world follows it
            reference = ReferenceFamily([reference], [0.0])
        self.sim, self.ref, self.cfg = sim, reference, cfg or EnvConfig()
        if reference.joint_names != sim.joint_names or reference.link_names != sim.body_names:
            raise ConfigError("the reference must be built in the simulator's joint and body order")
        n, dev = sim.world_count, sim.device
        self.generator = torch.Generator(device=dev).manual_seed(seed)
        self.dt = sim.cfg.policy_dt
        self.ee_ids = torch.tensor(sim.end_effector_ids, device=dev)
        self.action_scale = torch.tensor(sim.robot.action_scale, device=dev)  # (J,) rad per unit action
        self.obs_noise = sim.rand_cfg.observation_noise
        enc = sim.rand_cfg.encoder_offset
        # each world's encoder error [rad]: observed angle = true + error; the PD loop closes on the observed
        # one. None when off: the step then adds nothing
        self.encoder_offset: torch.Tensor | None = None
        if enc.enabled:
            u = torch.rand(n, sim.num_joints, generator=self.generator, device=dev)
            self.encoder_offset = (2 * u - 1) * enc.range
        # the paper's start stands at zero angles: its base height puts the lowest sole on the ground
        kin = Kinematics(sim.robot.description, sim.joint_names)
        zero = np.zeros((1, sim.num_joints))
        lowest = sole_corners_world(kin, sim.robot.feet, np.zeros((1, 3)), np.array([[0, 0, 0, 1.0]]), zero)[
            ..., 2
        ].min()
        self._zero_pose_root = torch.tensor([0.0, 0.0, float(-lowest) + 0.005], device=dev).expand(n, 3)
        fixed = self.cfg.command.fixed
        self._fixed_command = (
            None if fixed is None else torch.tensor(fixed, device=dev, dtype=torch.float32).expand(n, 2)
        )
        self._check_terrain_reach(sim)
        # per-world episode state
        self.t = torch.zeros(n, device=dev)  # s since reset
        self.episode_limit = torch.full((n,), float(self.cfg.episode_s), device=dev)  # truncation time [s]
        self.ref_t0 = torch.zeros(n, device=dev)  # clip time at reset
        self.clip_index = torch.zeros(n, dtype=torch.long, device=dev)  # the family's clip each world follows
        self.command = torch.zeros(n, 2, device=dev)  # world frame [m/s]
        self.since_command = torch.zeros(n, device=dev)
        self.anchor_xy = torch.zeros(n, 2, device=dev)  # where the reference path was laid from
        self.anchor_yaw = torch.zeros(n, device=dev)
        self.anchor_rot = yaw_matrix(self.anchor_yaw)  # (N, 3, 3) of anchor_yaw, kept with it
        self.anchor_root = torch.zeros(n, 3, device=dev)  # the clip's root at the anchor
        self.invalid_resets = torch.zeros((), dtype=torch.long, device=dev)  # worlds reset for NaN/overflow
        self.invalid_actions = torch.zeros((), dtype=torch.long, device=dev)  # non-finite actions, held at 0
        self._offsets = torch.tensor(self.cfg.target_frames, device=dev, dtype=torch.float32) * self.dt
        self._action_offset = sim.default_joint_pos.expand(n, -1).clone()  # refreshed by every observation
        self._make_specs()
        if self.cfg.autoreset:  # read by EnvBase.step_and_maybe_reset (and passed on by TransformedEnv)
            self._torchrl_native_autoreset = True

    # ------------------------------------------------------------------ specs
    def _obs_layout(self) -> list[tuple[str, int]]:
        b, j, k = self.sim.bodies_per_world, self.sim.num_joints, len(self.cfg.target_frames)
        return [
            ("body_pos", b * 3),
            ("body_rot6d", b * 6),
            ("body_lin_vel", b * 3),
            ("body_ang_vel", b * 3),
            ("joint_pos", j),
            ("joint_vel", j),
            ("ref_joint_pos", k * j),
            ("ref_root_pos", k * 3),
            ("ref_root_lin_vel", 3),
            ("command", 2),
            ("phase", 2),
        ]

    @property
    def observation_layout(self) -> dict[str, slice]:
        """Name -> slice of the flat ``observation`` vector."""
        out, start = {}, 0
        for name, size in self._obs_layout():
            out[name] = slice(start, start + size)
            start += size
        return out

    def _make_specs(self) -> None:
        n, dev, j = self.sim.world_count, self.device, self.sim.num_joints
        e, obs_dim = len(self.sim.end_effector_ids), sum(size for _, size in self._obs_layout())
        u = lambda *shape, dtype=torch.float32: Unbounded(shape=(n, *shape), dtype=dtype, device=dev)  # noqa: E731
        info = Composite(
            joint_pos=u(j),
            ref_joint_pos=u(j),
            joint_vel=u(j),
            ref_joint_vel=u(j),
            ee_pos=u(e, 3),
            ref_ee_pos=u(e, 3),
            root_pos=u(3),
            ref_root_pos=u(3),
            root_lin_vel=u(3),
            ref_root_lin_vel=u(3),
            base_vel_xy=u(2),
            command=u(2),
            heading=u(),
            command_heading=u(),
            velocity_error=u(),
            heading_error=u(),
            joint_torque=u(j),
            phase=u(),
            fallen=Categorical(2, shape=(n,), dtype=torch.bool, device=dev),
            invalid=Categorical(2, shape=(n,), dtype=torch.bool, device=dev),
            shape=(n,),
            device=dev,
        )
        self.observation_spec = Composite(observation=u(obs_dim), info=info, shape=(n,), device=dev)
        self.action_spec = Bounded(-1.0, 1.0, shape=(n, j), device=dev)
        self.reward_spec = Unbounded(shape=(n, 1), device=dev)
        flag = lambda: Categorical(2, shape=(n, 1), dtype=torch.bool, device=dev)  # noqa: E731
        self.done_spec = Composite(done=flag(), terminated=flag(), truncated=flag(), shape=(n,), device=dev)

    # ------------------------------------------------------------------ commands and the reference path
    def _draw(self) -> tuple[torch.Tensor, torch.Tensor] | None:
        """Speeds (N,) [m/s] and directions (N,) [rad from direction_frame's x] drawn from
        env.command's ranges; None for a fixed command."""
        n, c = self.sim.world_count, self.cfg.command
        if c.fixed is not None:
            return None
        r = lambda lo_hi: lo_hi[0] + (lo_hi[1] - lo_hi[0]) * torch.rand(n, generator=self.generator, device=self.device)  # noqa: E731
        speed, angle = r(c.speed_range), r(c.direction_range)
        if c.stand_fraction > 0:
            speed = torch.where(r((0.0, 1.0)) < c.stand_fraction, torch.zeros_like(speed), speed)
        return speed, angle

    def _commands(self, drawn: tuple[torch.Tensor, torch.Tensor] | None) -> torch.Tensor:
        """(N, 2) commands [m/s, world frame] of :meth:`_draw`'s draws, from the robots' headings now."""
        if drawn is None:
            return self._fixed_command
        speed, angle = drawn
        if self.cfg.command.direction_frame == "heading":
            angle = angle + heading_yaw(self.sim.root_quat)
        return torch.stack([speed * torch.cos(angle), speed * torch.sin(angle)], -1)

    def _draw_commands(self, mask: torch.Tensor, now_root: torch.Tensor) -> None:
        """New commands where ``mask``; ``now_root`` (N, 3) is the clip's root at the current time."""
        self._lay_command(mask, self._commands(self._draw()), now_root)

    def set_command(self, command: torch.Tensor, mask: torch.Tensor | None = None) -> None:
        """Give the worlds in ``mask`` (all by default) the planar command ``command`` (N, 2) [m/s,
        world frame] from now on; their reference path is re-laid from where it is, along it (as when
        training re-draws a command). Evaluation drives courses of commands through this."""
        n = self.sim.world_count
        mask = torch.ones(n, dtype=torch.bool, device=self.device) if mask is None else mask.to(self.device)
        self._lay_command(mask, command.to(self.device, torch.float32).expand(n, 2), self._reference_now().root_pos)

    def _reference_now(self) -> ReferenceFrame:
        return self.ref.evaluate(self.ref_t0 + self.t, self.clip_index)

    def _lay_command(self, mask: torch.Tensor, new: torch.Tensor, now_root: torch.Tensor) -> None:
        """Command ``new`` (N, 2) where ``mask``; ``now_root`` (N, 3) is the clip's root now. The
        reference path is re-laid from where it is now, along the new direction. With a family of
        clips, a world whose new speed is nearer another clip's goes over to that clip at the same
        phase of its cycle (the caller evaluates the reference anew)."""
        n = self.sim.world_count
        m = mask.view(n, 1)
        self.anchor_xy = torch.where(m, self._ref_root_xy(now_root), self.anchor_xy)
        if self.ref.size > 1:
            index = torch.where(mask, self.ref.select(new.norm(dim=-1)), self.clip_index)
            tau = self.ref_t0 + self.t
            phase = self.ref.phase(tau, self.clip_index)
            self.ref_t0 = torch.where(index != self.clip_index, phase * self.ref.period_of(index) - self.t, self.ref_t0)
            self.clip_index = index
            now_root = self._reference_now().root_pos
        self.anchor_root = torch.where(m, now_root, self.anchor_root)
        # a standing command (speed 0) has no direction: the reference keeps the robot's heading
        speed = new.norm(dim=-1)
        yaw = torch.where(speed > 1e-6, torch.atan2(new[:, 1], new[:, 0]), heading_yaw(self.sim.root_quat))
        self.anchor_yaw = torch.where(mask, yaw, self.anchor_yaw)
        self.anchor_rot = yaw_matrix(self.anchor_yaw)
        self.command = torch.where(m, new, self.command)
        self.since_command = torch.where(mask, torch.zeros_like(self.since_command), self.since_command)

    def _ref_root_xy(self, now_root: torch.Tensor) -> torch.Tensor:
        """World x, y of the reference root along the current path, given the clip's root now."""
        delta = now_root - self.anchor_root
        delta = torch.cat([delta[:, :2], torch.zeros_like(delta[:, 2:])], -1)
        return self.anchor_xy + rotate(self.anchor_rot, delta)[:, :2]

    # ------------------------------------------------------------------ observation
    def _observe(self, now=None, *, observation: bool = True, info: bool = True) -> TensorDict:
        """Observation and info from the simulator and the reference ``now`` (evaluated if None).

        ``observation`` / ``info``: which of the two to compute (the auto-reset step needs the info
        of the state before its resets and the observation of the state after them)."""
        sim, n = self.sim, self.sim.world_count
        root_pos = sim.root_pos
        now = self._reference_now() if now is None else now
        yaw = heading_yaw(sim.root_quat)
        rot, ref_rot = yaw_matrix(yaw), yaw_matrix(heading_yaw(now.root_quat))
        ref_z = now.root_pos[:, 2] + sim.ground_height(root_pos[:, :2])
        f = _Frames(
            yaw=yaw,
            rot=rot,
            ref_root_now=torch.cat([self._ref_root_xy(now.root_pos), ref_z[:, None]], -1),
            ref_lin_vel=rotate_inv(ref_rot, now.root_lin_vel),
            ref_rot=ref_rot,
            body_pos=rotate_inv(rot, sim.body_pos - root_pos[:, None]),
        )
        out = TensorDict({}, batch_size=[n], device=self.device)
        if observation:
            out["observation"] = self._observation(now, f)
            if self.cfg.action_offset == "reference":  # the next action adds to the pose the policy sees now
                self._action_offset = now.joint_pos
        if info:
            out["info"] = self._info(now, f)
        return out

    def _observation(self, now: ReferenceFrame, f: _Frames) -> torch.Tensor:
        sim, n = self.sim, self.sim.world_count
        root_pos, body_pos = sim.root_pos, f.body_pos
        nb = sim.bodies_per_world
        # each body's rotation matrix's first two columns, turned into the heading frame
        body_rot = rotate_inv(f.rot, quat_to_rot6d(sim.body_quat).view(n, nb * 2, 3)).view(n, nb, 6)
        body_lin = rotate_inv(f.rot, sim.body_lin_vel)
        body_ang = rotate_inv(f.rot, sim.body_ang_vel)
        tau = self.ref_t0 + self.t
        k = self._offsets.numel()
        index = self.clip_index.repeat_interleave(k) if self.ref.size > 1 else self.clip_index  # one clip: not read
        ahead = self.ref.evaluate((tau[:, None] + self._offsets).reshape(-1), index)
        ref_q = ahead.joint_pos.view(n, k, -1)
        # reference root ahead, in the robot's heading frame relative to its base
        d = ahead.root_pos.view(n, k, 3) - now.root_pos[:, None]
        d[..., 2] = 0.0
        ref_root_ahead = f.ref_root_now[:, None] + rotate(self.anchor_rot, d)
        ref_root_local = rotate_inv(f.rot, ref_root_ahead - root_pos[:, None])
        cmd3 = torch.cat([self.command, torch.zeros(n, 1, device=self.device)], -1)
        cmd_local = rotate_inv(f.rot, cmd3)[:, :2]
        phase = now.phase * (2 * math.pi)
        joint_pos, joint_vel = sim.joint_pos, sim.joint_vel
        if self.encoder_offset is not None:
            joint_pos = joint_pos + self.encoder_offset
        if self.obs_noise.enabled:  # what the sensors add (randomization.observation_noise)
            noise = self.obs_noise
            joint_pos = joint_pos + self._uniform(joint_pos, noise.joint_pos)
            joint_vel = joint_vel + self._uniform(joint_vel, noise.joint_vel)
            body_ang = body_ang + self._uniform(body_ang, noise.ang_vel)
            body_rot = body_rot + self._uniform(body_rot, noise.orientation)
        obs = torch.cat(
            [
                body_pos.reshape(n, -1),
                body_rot.reshape(n, -1),
                body_lin.reshape(n, -1),
                body_ang.reshape(n, -1),
                joint_pos,
                joint_vel,
                ref_q.reshape(n, -1),
                ref_root_local.reshape(n, -1),
                f.ref_lin_vel,
                cmd_local,
                torch.stack([torch.sin(phase), torch.cos(phase)], -1),
            ],
            -1,
        )
        return torch.where(sim.invalid[:, None], torch.zeros_like(obs), obs)  # a broken world shows no NaN

    def _uniform(self, like: torch.Tensor, half_width: float) -> torch.Tensor:
        """Noise uniform in +-``half_width``, shaped like ``like``."""
        return (2 * torch.rand(like.shape, generator=self.generator, device=like.device) - 1) * half_width

    def _info(self, now: ReferenceFrame, f: _Frames) -> TensorDict:
        sim, n = self.sim, self.sim.world_count
        root_pos, invalid = sim.root_pos, sim.invalid
        ee = f.body_pos[:, self.ee_ids]
        ref_ee = rotate_inv(f.ref_rot, now.link_pos[:, self.ee_ids] - now.root_pos[:, None])
        cmd_heading = torch.atan2(self.command[:, 1], self.command[:, 0])
        # read from the simulator, so NaN in a broken world: zeroed there (nan_to_num also copies them)
        robot = {
            "joint_pos": sim.joint_pos,
            "joint_vel": sim.joint_vel,
            "ee_pos": ee,
            "root_pos": root_pos,
            "ref_root_pos": f.ref_root_now,  # its height follows the ground under the robot
            "root_lin_vel": rotate_inv(f.rot, sim.root_lin_vel),
            "base_vel_xy": sim.root_lin_vel[:, :2],
            "heading": f.yaw,
            "velocity_error": (self.command - sim.root_lin_vel[:, :2]).norm(dim=-1),
            "heading_error": torch.remainder(f.yaw - cmd_heading + math.pi, 2 * math.pi) - math.pi,
            "joint_torque": sim.joint_torque,
        }
        return TensorDict(
            {
                **{k: torch.nan_to_num(v) for k, v in robot.items()},
                "ref_joint_pos": now.joint_pos,
                "ref_joint_vel": now.joint_vel,
                "ref_ee_pos": ref_ee,
                "ref_root_lin_vel": f.ref_lin_vel,
                "command": self.command.clone(),
                "command_heading": cmd_heading,
                "phase": now.phase,
                "fallen": sim.fallen.clone(),
                "invalid": invalid.clone(),
            },
            batch_size=[n],
            device=self.device,
        )

    # ------------------------------------------------------------------ EnvBase
    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        n, dev = self.sim.world_count, self.device
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict["_reset"].view(n).to(dev)
        else:
            mask = torch.ones(n, dtype=torch.bool, device=dev)
        now = self._reset_worlds(mask)
        out = self._observe(now)
        flag = torch.zeros(n, 1, dtype=torch.bool, device=dev)
        out.update({"done": flag, "terminated": flag.clone(), "truncated": flag.clone()})
        return out

    def _reset_worlds(self, mask: torch.Tensor):
        """Reset the worlds in ``mask`` (N,) and their episode state; returns the reference now."""
        n, dev, sim = self.sim.world_count, self.device, self.sim
        self.invalid_resets += (mask & sim.invalid).sum()
        u = torch.rand(n, generator=self.generator, device=dev) if self.cfg.reset_mode == "reference" else None
        drawn = self._draw()  # the new episode's command speed picks its clip (in a family)
        speed = drawn[0] if drawn is not None else self._fixed_command.norm(dim=-1)
        self.clip_index = torch.where(mask, self.ref.select(speed), self.clip_index)
        if self.cfg.reset_mode == "reference":
            t0 = u * self.ref.period_of(self.clip_index)
            start = self.ref.evaluate(t0, self.clip_index)
            sim.reset(
                mask,
                joint_pos=start.joint_pos,
                joint_vel=start.joint_vel,
                root_pos=torch.cat([torch.zeros(n, 2, device=dev), start.root_pos[:, 2:]], -1),
                root_quat=start.root_quat,
                root_lin_vel=start.root_lin_vel,
                root_ang_vel=start.root_ang_vel,
            )
        else:
            t0 = torch.zeros(n, device=dev)
            zeros = torch.zeros(n, sim.num_joints, device=dev)
            sim.reset(mask, joint_pos=zeros, root_pos=self._zero_pose_root)
        self.t = torch.where(mask, torch.zeros_like(self.t), self.t)
        self.episode_limit = torch.where(mask, torch.full_like(self.t, self.cfg.episode_s), self.episode_limit)
        self.ref_t0 = torch.where(mask, t0, self.ref_t0)
        # the reference path starts under the robot's new base
        now = self._reference_now()
        self.anchor_xy = torch.where(mask[:, None], sim.root_pos[:, :2], self.anchor_xy)
        self.anchor_root = torch.where(mask[:, None], now.root_pos, self.anchor_root)
        # the command, in a heading-frame direction from the new pose; the path from the anchor along it
        self._lay_command(mask, self._commands(drawn), now.root_pos)
        return now

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        sim, n = self.sim, self.sim.world_count
        action = tensordict["action"]
        self.invalid_actions += (~torch.isfinite(action)).any(-1).sum()
        # a non-finite action (a broken policy output) holds the offset pose: the physics would clamp NaN
        # targets to a joint limit, a jerk that no policy asked for
        action = torch.nan_to_num(action, nan=0.0, posinf=0.0, neginf=0.0).clamp(-1.0, 1.0)
        targets = (self._action_offset + self.action_scale * action).clamp(sim.joint_lower, sim.joint_upper)
        if self.encoder_offset is not None:
            targets = targets - self.encoder_offset  # the servo closes its loop on the measured angle
        sim.set_joint_targets(targets)
        sim.step()
        self.t = self.t + self.dt
        self.since_command = self.since_command + self.dt
        now = self._reference_now()
        c = self.cfg.command
        if c.fixed is None and c.resample_s > 0:
            self._draw_commands(self.since_command >= c.resample_s, now.root_pos)
            if self.ref.size > 1:  # some worlds may have gone over to another clip
                now = self._reference_now()
        out = self._observe(now, observation=not self.cfg.autoreset)
        terminated = (sim.fallen | sim.invalid).view(n, 1)
        truncated = (self.t >= self.episode_limit).view(n, 1) & ~terminated
        if self.cfg.autoreset:
            # the transition's info (and so its reward) is the pre-reset one; the observation is
            # taken after the done worlds' resets (which leave the other worlds bit-identical), so
            # a done world's is already its next episode's first
            now = self._reset_worlds((terminated | truncated).view(n))
            out.set("observation", self._observe(now, info=False)["observation"])
        out.update(
            {
                "reward": torch.zeros(n, 1, device=self.device),
                "done": terminated | truncated,
                "terminated": terminated,
                "truncated": truncated,
            }
        )
        return out

    def stagger_episodes(self) -> None:
        """Spread the current episodes' time limits uniformly over (0, ``episode_s``], so worlds that
        were reset together (at the start of training, after a resume) do not all time out together
        ever after (legged_gym draws its first episode lengths the same way). A world's next
        episode gets the full ``episode_s`` again."""
        u = torch.rand(self.sim.world_count, generator=self.generator, device=self.device)
        self.episode_limit = (1.0 - u) * self.cfg.episode_s

    def _check_terrain_reach(self, sim: HumanoidSim) -> None:
        """Warn when a robot that follows its command for a whole episode can walk off the rough
        heightfield (onto the flat catch plane around it): the episode then ends on flat ground."""
        tc = sim.terrain_cfg
        if tc.kind != "rough":
            return
        c = self.cfg.command
        speed = math.hypot(*c.fixed) if c.fixed is not None else max(c.speed_range)
        reach = tc.spawn_xy_range + speed * self.cfg.episode_s
        if reach > tc.size / 2:
            log.warning(
                "terrain.size=%g m: a robot spawned within +-%g m (terrain.spawn_xy_range) that walks %.2f m/s for "
                "env.episode_s=%g s gets up to %.1f m from the centre, off the heightfield (+-%g m) onto flat ground; "
                "terrain.size >= %.0f keeps it on rough ground",
                tc.size,
                tc.spawn_xy_range,
                speed,
                self.cfg.episode_s,
                reach,
                tc.size / 2,
                2 * math.ceil(reach),
            )

    def _set_seed(self, seed: int | None) -> None:
        """The random streams start again from ``seed`` and the push timers from where the build left
        them: a walking test seeded alike in a used env (the one during training) is the same test
        as in a fresh one."""
        seed = 0 if seed is None else int(seed)
        self.generator.manual_seed(seed)
        self.sim.generator.manual_seed(seed + 1)
        self.sim.restart_push_schedule()


@dataclass
class _Frames:
    """What the observation and the info share at one state: the robot's facing angle and heading
    frame, the reference's heading frame, the reference root on its path and its velocity, the
    bodies in the robot's heading frame."""

    yaw: torch.Tensor  # (N,) [rad]
    rot: torch.Tensor  # (N, 3, 3): heading frame -> world
    ref_rot: torch.Tensor  # (N, 3, 3): the reference's heading frame -> world
    ref_root_now: torch.Tensor  # (N, 3) world
    ref_lin_vel: torch.Tensor  # (N, 3) the reference root's velocity in its heading frame
    body_pos: torch.Tensor  # (N, B, 3) heading frame, relative to the base
