"""Simulation core: Newton + Warp only (never imports torchrl)."""

from .config import (
    FrictionRandomization,
    MassRandomization,
    PushRandomization,
    RandomizationConfig,
    SimConfig,
    TerrainConfig,
)
from .robot import RobotSpec
from .simulator import HumanoidSim

__all__ = [
    "FrictionRandomization",
    "HumanoidSim",
    "MassRandomization",
    "PushRandomization",
    "RandomizationConfig",
    "RobotSpec",
    "SimConfig",
    "TerrainConfig",
]
