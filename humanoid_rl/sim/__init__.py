"""Simulation core: Newton + Warp only (never imports torchrl)."""

from .build import sim_from_config
from .config import (
    FrictionRandomization,
    MassRandomization,
    PushRandomization,
    RandomizationConfig,
    SimConfig,
    TerrainConfig,
)
from .simulator import HumanoidSim

__all__ = [
    "FrictionRandomization",
    "HumanoidSim",
    "MassRandomization",
    "PushRandomization",
    "RandomizationConfig",
    "SimConfig",
    "TerrainConfig",
    "sim_from_config",
]
