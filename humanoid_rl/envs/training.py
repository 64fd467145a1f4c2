"""The env as training and evaluation use it: :func:`humanoid_rl.envs.env_from_config` plus the
observation normalization and the info entries kept.

Training, the walking test, the viewer and the export all build their env here, so a policy sees
the same observations (normalized by the same TorchRL ``VecNorm``) wherever it runs.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass

from torchrl.envs import ExcludeTransform, TransformedEnv, VecNorm

from humanoid_rl.config import register_dataclass

from . import env_from_config

__all__ = ["TRAIN_INFO_KEYS", "ObsNormConfig", "build_train_env", "obs_norm_of"]

# the info entries training keeps once the reward has used them (the trainer's episode metrics read them)
TRAIN_INFO_KEYS = ("velocity_error", "heading_error")


@register_dataclass
@dataclass(frozen=True)
class ObsNormConfig:
    enabled: bool = True
    decay: float = 0.9999  # VecNorm's running-statistics decay, per collected step


def build_train_env(
    cfg: dict,
    *,
    num_envs: int,
    device: str,
    obs_norm: ObsNormConfig,
    seed: int,
    info_keys: Sequence[str] | None = TRAIN_INFO_KEYS,
) -> TransformedEnv:
    """The env of :func:`humanoid_rl.envs.env_from_config` plus what training adds: observation
    normalization, and dropping the info entries other than ``info_keys`` once the reward has
    used them (so the collector neither copies them into the batch nor, under auto-reset,
    rewrites them at done steps); ``info_keys=None`` keeps them all (the walking test reads them).
    (Episode returns and lengths are summed by the trainer from the collected rewards, which works
    the same with and without the env's auto-reset.)"""
    env = env_from_config({**cfg, "seed": seed}, num_envs=num_envs, device=device)
    if info_keys is not None:
        dropped = [("info", k) for k in env.observation_spec["info"].keys() if k not in info_keys]
        env.append_transform(ExcludeTransform(*dropped))
    if obs_norm.enabled:
        # The first VecNorm (sums over the batch): VecNormV2 synchronizes the host with the GPU on
        # every step, which would stall the simulation pipeline.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            env.append_transform(VecNorm(in_keys=["observation"], decay=obs_norm.decay, new_api=False))
    return env


def obs_norm_of(env: TransformedEnv) -> VecNorm | None:
    """The observation normalization :func:`build_train_env` added to ``env``, or None (disabled)."""
    return next((t for t in env.transform if isinstance(t, VecNorm)), None)
