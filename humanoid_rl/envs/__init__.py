"""The TorchRL environment: specs, resets, steps, observations, terminations."""

from __future__ import annotations

from collections.abc import Sequence

from torchrl.envs import TransformedEnv

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.motion import load_clip
from humanoid_rl.motion.reference import ReferenceMotion
from humanoid_rl.rewards import RewardConfig, WalkReward
from humanoid_rl.sim import sim_from_config
from humanoid_rl.sim.config import dataclass_from_dict

from .walk_env import CommandConfig, EnvConfig, HumanoidWalkEnv

__all__ = ["CommandConfig", "EnvConfig", "HumanoidWalkEnv", "env_from_config", "make_env"]


def env_from_config(cfg: dict, *, num_envs: int, device: str | None = None) -> TransformedEnv:
    """The fully transformed env from a plain config mapping (see ``conf/config.yaml``)."""
    sim = sim_from_config(cfg, world_count=num_envs, device=device)
    path = cfg["clip"]["path"]
    clip = load_clip(path if str(path).startswith("/") else PROJECT_ROOT / path)
    ref = ReferenceMotion(clip, device=sim.device, joint_names=sim.joint_names, link_names=sim.body_names)
    env = HumanoidWalkEnv(sim, ref, dataclass_from_dict(EnvConfig, cfg.get("env"), where="env"), seed=int(cfg.get("seed", 0)))
    return TransformedEnv(env, WalkReward(RewardConfig.from_dict(cfg["reward"])))


def make_env(*, num_envs: int, device: str | None = None, overrides: Sequence[str] = ()) -> TransformedEnv:
    """Compose the Hydra config with ``overrides`` and build the env: what training, evaluation,
    notebooks and tests use."""
    from humanoid_rl.config import compose_config

    return env_from_config(compose_config(overrides), num_envs=num_envs, device=device)
