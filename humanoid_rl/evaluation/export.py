"""The trained actor for deployment: ONNX and TorchScript, with what a controller must know.

The exported graph is self-contained: raw observation (the env's ``observation`` vector, before
normalization) -> the training normalization (VecNorm's statistics, frozen) -> the actor's mean
(the deterministic policy) -> ``action`` clamped to [-1, 1] and ``joint_targets`` [rad] =
offset + action_scale x action, clamped to the joint limits (what the PD controllers track). The
offset is the clip's pose now, read from the observation's ``ref_joint_pos`` (``action_offset:
reference``, the default), or the default pose (``default``).
``policy.json`` (also stored in the ONNX file's metadata under ``humanoid_rl``) holds the joint
and link order, PD gains, default pose, action offset and scale, joint limits and efforts,
armature, sole studs, policy rate, the physics settings, the observation layout (name -> [start,
stop) in the vector, with its frames), the normalization, and the clip's rows (``reference``; a
policy trained on a family of clips, ``clip=family``, carries each clip's rows and speed), so
that ``humanoid_rl/deploy/controller.py`` can drive a robot from this folder alone.

:mod:`humanoid_rl.export` is its command (``python -m humanoid_rl.export checkpoint=... out=exported/``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import torch
from torch import nn

from humanoid_rl.envs.training import obs_norm_of

__all__ = ["ExportedPolicy", "export_policy"]


class ExportedPolicy(nn.Module):
    """``offset_slice``: where in the observation the pose the action adds to is (the clip's pose
    now); None: the action adds to ``default_pos``."""

    def __init__(
        self,
        mean_net: nn.Module,
        loc: torch.Tensor,
        scale: torch.Tensor,
        default_pos: torch.Tensor,
        action_scale: torch.Tensor,
        lower: torch.Tensor,
        upper: torch.Tensor,
        offset_slice: slice | None = None,
    ) -> None:
        super().__init__()
        self.mean_net = mean_net
        for name, t in (
            ("obs_loc", loc),
            ("obs_scale", scale),
            ("default_pos", default_pos),
            ("lower", lower),
            ("upper", upper),
            ("action_scale", action_scale),  # (J,) rad per unit action
        ):
            self.register_buffer(name, t.detach().clone().float())
        self.offset_start = -1 if offset_slice is None else offset_slice.start
        self.offset_stop = -1 if offset_slice is None else offset_slice.stop

    def forward(self, observation: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        action = self.mean_net((observation - self.obs_loc) / self.obs_scale).clamp(-1.0, 1.0)
        offset = self.default_pos if self.offset_start < 0 else observation[:, self.offset_start : self.offset_stop]
        targets = torch.maximum(torch.minimum(offset + self.action_scale * action, self.upper), self.lower)
        return action, targets


def export_policy(checkpoint: str | Path, out_dir: str | Path) -> dict[str, Path]:
    """Writes ``policy.onnx``, ``policy.pt`` (TorchScript) and ``policy.json`` into ``out_dir``."""
    import onnx

    from humanoid_rl.evaluation.policy import load_policy

    # The env gives the observation layout, its normalization and the robot's numbers; the ground is not
    # exported (its config is, below), so the env is built on flat ground: a rough one costs Newton a
    # collision mesh of the whole heightfield first (about 1.7 s on a CPU for the default 0.1 m field).
    policy = load_policy(checkpoint, num_envs=1, device="cpu", config_changes={"terrain": {"kind": "flat"}})
    env, actor = policy.env, policy.actor
    base, sim = env.base_env, env.base_env.sim
    obs_dim = env.observation_spec["observation"].shape[-1]
    norm = obs_norm_of(env)
    if norm is not None:
        on = norm.to_observation_norm()  # TorchRL's own loc/scale of the running statistics
        loc, scale = on.loc.reshape(-1), on.scale.reshape(-1)
    else:
        loc, scale = torch.zeros(obs_dim), torch.ones(obs_dim)
    mean_net = actor.module[0].module[0]  # TensorDictModule(Sequential(MLP, scale)) -> the MLP
    offset = _offset_slice(base)
    scales = torch.tensor(sim.robot.action_scale)
    model = ExportedPolicy(
        mean_net, loc, scale, sim.default_joint_pos, scales, sim.joint_lower, sim.joint_upper, offset
    ).eval()

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = _metadata(policy, loc, scale)
    example = torch.zeros(2, obs_dim)
    program = torch.onnx.export(
        model,
        (example,),
        dynamo=True,
        input_names=["observation"],
        output_names=["action", "joint_targets"],
        dynamic_shapes=({0: torch.export.Dim("batch")},),
    )
    program.save(str(out_dir / "policy.onnx"))
    proto = onnx.load(str(out_dir / "policy.onnx"))
    proto.metadata_props.add(key="humanoid_rl", value=json.dumps(meta))
    onnx.save(proto, str(out_dir / "policy.onnx"))
    torch.jit.save(torch.jit.trace(model, (example,)), str(out_dir / "policy.pt"))
    (out_dir / "policy.json").write_text(json.dumps(meta, indent=1))
    return {"onnx": out_dir / "policy.onnx", "torchscript": out_dir / "policy.pt", "metadata": out_dir / "policy.json"}


def _offset_slice(base) -> slice | None:
    """The observation entries holding the clip's joint angles now (frame 0), or None."""
    if base.cfg.action_offset != "reference":
        return None
    j = base.sim.num_joints
    start = base.observation_layout["ref_joint_pos"].start + j * list(base.cfg.target_frames).index(0)
    return slice(start, start + j)


def _metadata(policy, loc: torch.Tensor, scale: torch.Tensor) -> dict[str, Any]:
    base = policy.env.base_env
    sim, robot = base.sim, base.sim.robot
    offset = _offset_slice(base)
    if offset is None:
        targets = "rad: default_joint_pos + action_scale * action, within limits"
    else:
        targets = (
            f"rad: observation[{offset.start}:{offset.stop}] (the clip's joint angles now) + action_scale * action, "
            "within limits"
        )
    return {
        "format": "humanoid_rl.policy/2",
        "checkpoint": policy.checkpoint["path"],
        "iteration": policy.checkpoint["iteration"],
        "robot": robot.name,
        "description": str(robot.description),
        "joint_names": list(sim.joint_names),
        "link_names": list(sim.body_names),
        "base_link": robot.base_link,
        "feet": list(robot.feet),
        "joint_effort": list(robot.joint_effort),
        "armature": list(robot.armature),
        "sole_spheres": None if robot.sole_spheres is None else list(robot.sole_spheres),
        "stiffness": list(robot.stiffness),
        "damping": list(robot.damping),
        "default_joint_pos": list(robot.default_joint_pos),
        "action_scale": list(robot.action_scale),  # rad per unit action, per joint (joint_names order)
        "action_offset": base.cfg.action_offset,
        "action_offset_observation": None if offset is None else [offset.start, offset.stop],
        "joint_lower": sim.joint_lower.tolist(),
        "joint_upper": sim.joint_upper.tolist(),
        "policy_hz": 1.0 / base.dt,
        "observation_layout": {k: [v.start, v.stop] for k, v in base.observation_layout.items()},
        "observation_frames": (
            "heading frame of the base (x along its facing direction, z up); see humanoid_rl/envs/walk_env.py"
        ),
        "target_frames": list(base.cfg.target_frames),
        "clip": _clip_paths(policy.config["clip"]),
        "obs_loc": loc.tolist(),
        "obs_scale": scale.tolist(),
        # the clip's rows (joint_names order; of a family, each clip's), so a controller needs no clip file
        "reference": base.ref.frames(),
        "physics": {
            "substeps": sim.cfg.substeps,
            "iterations": sim.cfg.iterations,
            "ls_iterations": sim.cfg.ls_iterations,
            "friction": sim.terrain_cfg.friction,
            "terrain": dict(policy.checkpoint["config"].get("terrain") or {}),  # as trained, not the flat one above
        },
        "outputs": {"action": "[-1, 1] per joint", "joint_targets": targets},
    }


def _clip_paths(clip_cfg: dict) -> str | list[str] | None:
    """The clip file, or each file of a family."""
    if "family" in clip_cfg:
        return [m["path"] for m in clip_cfg["family"]]
    return clip_cfg.get("path")
