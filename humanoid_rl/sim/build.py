"""Build a :class:`HumanoidSim` from a plain mapping shaped like ``conf/config.yaml``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from humanoid_rl.config import dataclass_from_dict, resolve_device
from humanoid_rl.robot import RobotSpec

from .config import RandomizationConfig, SimConfig, TerrainConfig
from .simulator import HumanoidSim

__all__ = ["sim_from_config"]


def sim_from_config(cfg: Mapping[str, Any], *, world_count: int, device: str | None = None) -> HumanoidSim:
    """``cfg`` has the sections ``robot``, ``sim``, ``terrain``, ``randomization`` (plain dicts)."""
    return HumanoidSim(
        RobotSpec.from_dict(cfg["robot"], source=f"robot config '{cfg['robot'].get('name', '?')}'"),
        world_count=world_count,
        device=resolve_device(device or cfg.get("device", "auto")),
        sim=dataclass_from_dict(SimConfig, cfg.get("sim"), where="sim"),
        terrain=dataclass_from_dict(TerrainConfig, cfg.get("terrain"), where="terrain"),
        randomization=dataclass_from_dict(RandomizationConfig, cfg.get("randomization"), where="randomization"),
        seed=int(cfg.get("seed", 0)),
    )
