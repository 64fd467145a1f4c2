"""Simulation core: Newton + Warp only (never imports torchrl)."""

from .build import sim_from_config
from .config import (
    ActionLatency,
    EncoderOffset,
    FrictionRandomization,
    GainRandomization,
    MassRandomization,
    MotorStrength,
    ObservationNoise,
    PayloadRandomization,
    PushRandomization,
    RandomizationConfig,
    SimConfig,
    TerrainConfig,
)
from .simulator import HumanoidSim

__all__ = [
    "ActionLatency",
    "EncoderOffset",
    "FrictionRandomization",
    "GainRandomization",
    "HumanoidSim",
    "MassRandomization",
    "MotorStrength",
    "ObservationNoise",
    "PayloadRandomization",
    "PushRandomization",
    "RandomizationConfig",
    "SimConfig",
    "TerrainConfig",
    "sim_from_config",
]
