"""Shared fixtures: the robot spec and small CPU simulations (kernels compile once into Warp's cache)."""

from __future__ import annotations

import dataclasses
import os

import pytest
import torch
import warp as wp
import yaml

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.sim import (
    FrictionRandomization,
    HumanoidSim,
    MassRandomization,
    PushRandomization,
    RandomizationConfig,
    RobotSpec,
    TerrainConfig,
)

wp.config.log_level = wp.LOG_WARNING

# The suite runs on the CPU Warp device; HUMANOID_RL_TEST_DEVICE=cuda:0 runs it on a GPU instead.
DEVICE = os.environ.get("HUMANOID_RL_TEST_DEVICE", "cpu")
if DEVICE != "cpu":
    torch.set_default_device(DEVICE)

ROBOT_YAML = PROJECT_ROOT / "conf" / "robot" / "humanoid16.yaml"

NO_RANDOMIZATION = RandomizationConfig(
    friction=FrictionRandomization(enabled=False),
    mass=MassRandomization(enabled=False),
    push=PushRandomization(enabled=False),
)


@pytest.fixture(scope="session")
def robot_dict() -> dict:
    return yaml.safe_load(ROBOT_YAML.read_text())


@pytest.fixture(scope="session")
def spec(robot_dict) -> RobotSpec:
    return RobotSpec.from_dict(robot_dict, source=str(ROBOT_YAML))


def make_sim(spec: RobotSpec, world_count: int = 4, *, terrain: str = "flat", randomization=NO_RANDOMIZATION, **kw):
    return HumanoidSim(
        spec, world_count=world_count, device=DEVICE, terrain=TerrainConfig(kind=terrain), randomization=randomization, **kw
    )


@pytest.fixture(scope="session")
def flat_sim(spec) -> HumanoidSim:
    """Four worlds on flat ground without randomization; tests reset the worlds they use."""
    return make_sim(spec, 4)


def zero_gains(spec: RobotSpec) -> RobotSpec:
    return dataclasses.replace(spec, stiffness=(0.0,) * spec.num_joints, damping=(0.0,) * spec.num_joints)
