"""The TorchRL environment: specs, resets, steps, observations, terminations."""

from __future__ import annotations

from collections.abc import Sequence

from torchrl.envs import TransformedEnv

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.config import dataclass_from_dict, resolve_device
from humanoid_rl.errors import ConfigError
from humanoid_rl.motion import load_clip
from humanoid_rl.motion.reference import ReferenceFamily, ReferenceMotion
from humanoid_rl.rewards import RewardConfig, WalkReward
from humanoid_rl.sim import sim_from_config

from .walk_env import CommandConfig, EnvConfig, HumanoidWalkEnv

__all__ = [
    "CommandConfig",
    "EnvConfig",
    "HumanoidWalkEnv",
    "env_from_config",
    "make_env",
    "reference_from_config",
    "resolve_num_envs",
]

AUTO_NUM_ENVS = {"cuda": 8192, "cpu": 64}  # what ``env.num_envs: auto`` means where it runs (docs/performance.md)


def resolve_num_envs(num_envs: int | str, device: str) -> int:
    """``auto``: thousands of worlds on a GPU, a handful on a CPU; else an int >= 1."""
    if num_envs == "auto":
        return AUTO_NUM_ENVS["cuda" if str(device).startswith("cuda") else "cpu"]
    if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
        raise ConfigError(f"env.num_envs must be 'auto' or an int >= 1, got {num_envs!r}")
    return num_envs


def reference_from_config(clip_cfg: dict, sim) -> ReferenceMotion | ReferenceFamily:
    """The reference of config section ``clip``: one clip (``path``), or a family of clips at
    several speeds (``family``: a list of ``{path, speed}``), each world following the one nearest
    its command's speed (``conf/clip/family.yaml``)."""
    _check_clip_config(clip_cfg)

    def load(path) -> ReferenceMotion:
        clip = load_clip(path if str(path).startswith("/") else PROJECT_ROOT / path)
        return ReferenceMotion(clip, device=sim.device, joint_names=sim.joint_names, link_names=sim.body_names)

    if "path" in clip_cfg:
        return load(clip_cfg["path"])
    family = clip_cfg["family"]
    return ReferenceFamily([load(m["path"]) for m in family], [float(m["speed"]) for m in family])


def _check_clip_config(clip_cfg: dict) -> None:
    """Config section ``clip``: its keys and its shape, a :class:`ConfigError` naming what is wrong
    (the clip files themselves are read, and checked, as the reference is built)."""
    unknown = sorted(set(clip_cfg) - {"path", "family", "command_speed", "stand_fraction"})
    if unknown:
        raise ConfigError(
            f"unknown key(s) {unknown} in config section 'clip'; known "
            "keys: ['command_speed', 'family', 'path', 'stand_fraction']"
        )
    if ("path" in clip_cfg) == ("family" in clip_cfg):
        raise ConfigError(
            "config section 'clip' needs either 'path' (a clip file) or "
            "'family' (a list of {path, speed}); see clips/README.md"
        )
    family = clip_cfg.get("family")
    bad = [m for m in family or [] if not isinstance(m, dict) or set(m) != {"path", "speed"}]
    if "family" in clip_cfg and (not family or bad):
        raise ConfigError(f"clip.family must be a list of {{path, speed}} entries, got {bad or family!r}")


def env_from_config(cfg: dict, *, num_envs: int | None = None, device: str | None = None) -> TransformedEnv:
    """The fully transformed env from a plain config mapping (see ``conf/config.yaml``);
    ``num_envs`` defaults to the config's ``env.num_envs``."""
    env_cfg = dict(cfg.get("env") or {})
    cfg_num_envs = env_cfg.pop("num_envs", "auto")
    device = resolve_device(device or cfg.get("device", "auto"))
    num_envs = resolve_num_envs(cfg_num_envs if num_envs is None else num_envs, device)
    # the sections used after the simulator, checked before it is built: a wrong key is named at
    # once, not after the seconds of building the worlds
    env_config = dataclass_from_dict(EnvConfig, env_cfg, where="env")
    reward_config = RewardConfig.from_dict(cfg["reward"])
    _check_clip_config(cfg.get("clip") or {})
    sim = sim_from_config(cfg, world_count=num_envs, device=device)
    ref = reference_from_config(cfg.get("clip") or {}, sim)
    env = HumanoidWalkEnv(sim, ref, env_config, seed=int(cfg.get("seed", 0)))
    return TransformedEnv(env, WalkReward(reward_config))


def make_env(
    *, num_envs: int | None = None, device: str | None = None, overrides: Sequence[str] = ()
) -> TransformedEnv:
    """Compose the Hydra config with ``overrides`` and build the env: what training, evaluation,
    notebooks and tests use."""
    from humanoid_rl.config import compose_config

    return env_from_config(compose_config(overrides), num_envs=num_envs, device=device)
