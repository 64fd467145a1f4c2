"""A checkpoint back into an env and a deterministic actor, as it was trained.

The env is rebuilt from the config stored in the checkpoint (robot, clip, sim, terrain,
randomization, reward), with the changes an evaluation asks for (a fixed command, the episode
length, the number of worlds), and the observation normalizer carries the training statistics,
frozen.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from torchrl.envs import TransformedEnv
from torchrl.modules import ProbabilisticActor

from humanoid_rl.agents import load_checkpoint, make_actor
from humanoid_rl.agents.checkpoint import CheckpointError
from humanoid_rl.agents.networks import NetworkConfig
from humanoid_rl.config import dataclass_from_dict, resolve_device
from humanoid_rl.envs.training import ObsNormConfig, build_train_env, obs_norm_of

__all__ = ["LoadedPolicy", "build_env", "load_policy", "set_obs_norm"]


@dataclass
class LoadedPolicy:
    env: TransformedEnv
    actor: ProbabilisticActor
    config: dict[str, Any]  # the config the env was built from (training's, with the evaluation's changes)
    checkpoint: dict[str, Any]


def load_policy(
    checkpoint: str | Path,
    *,
    num_envs: int,
    device: str = "auto",
    env_changes: dict[str, Any] | None = None,
    config_changes: dict[str, Any] | None = None,
) -> LoadedPolicy:
    """Build the env and actor a checkpoint was trained with.

    ``env_changes`` are merged into the ``env`` section (for example ``{"command": {"fixed": [..]}}``),
    ``config_changes`` into the top level (for example ``{"terrain": {...}}``), each a deep merge.
    """
    device = resolve_device(device)
    device = "cuda:0" if device == "cuda" else device
    best = Path(checkpoint) / "checkpoints" / "best.pt"
    if Path(checkpoint).is_dir() and best.is_file():
        checkpoint = best  # a run directory means its best iteration (§4.2), not its last
    ckpt = load_checkpoint(checkpoint, map_location=device)
    if not ckpt.get("config"):
        raise CheckpointError(f"checkpoint {ckpt['path']} carries no config to rebuild its env from")
    env, cfg = build_env(
        ckpt["config"], num_envs=num_envs, device=device, env_changes=env_changes, config_changes=config_changes
    )
    if list(env.base_env.sim.joint_names) != list(ckpt["robot"]["joint_names"]):
        raise CheckpointError(
            f"checkpoint {ckpt['path']}: its robot's joints do not match the env rebuilt from its config"
        )
    net = dataclass_from_dict(NetworkConfig, cfg["agent"], where="agent")
    actor = make_actor(ckpt["obs_dim"], env.action_spec, net, device=device)
    try:
        actor.load_state_dict(ckpt["actor"])
    except RuntimeError as e:
        raise CheckpointError(f"checkpoint {ckpt['path']}: actor weights do not fit agent config {net}: {e}") from None
    if ckpt.get("obs_norm") is not None:
        set_obs_norm(env, ckpt["obs_norm"])
    actor.eval()
    return LoadedPolicy(env=env, actor=actor, config=cfg, checkpoint=ckpt)


def build_env(
    cfg: dict[str, Any],
    *,
    num_envs: int,
    device: str,
    env_changes: dict[str, Any] | None = None,
    config_changes: dict[str, Any] | None = None,
) -> tuple[TransformedEnv, dict[str, Any]]:
    """The training env of config ``cfg`` (with its observation normalization, all info kept), with
    an evaluation's changes deep-merged in; returns the env and the config it was built from."""
    cfg = _merge(copy.deepcopy(cfg), config_changes or {})
    cfg["env"] = _merge(cfg.get("env") or {}, env_changes or {})
    cfg["device"] = device
    obs_norm = dataclass_from_dict(ObsNormConfig, (cfg.get("train") or {}).get("obs_norm"), where="train.obs_norm")
    env = build_train_env(
        cfg, num_envs=num_envs, device=device, obs_norm=obs_norm, seed=int(cfg.get("seed", 0)), info_keys=None
    )
    return env, cfg


def set_obs_norm(env: TransformedEnv, state: dict[str, Any]) -> None:
    """Give the env's observation normalizer these (training) statistics, frozen."""
    t = obs_norm_of(env)
    if t is not None:
        if not t.frozen:
            env.reset()  # VecNorm allocates its statistics on first use; then they are overwritten
        t.load_state_dict(state)
        t.freeze()


def _merge(base: dict, changes: dict) -> dict:
    out = dict(base)
    for k, v in changes.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out
