"""Small simulations for the tests, on the suite's device (``conftest.DEVICE``)."""

from __future__ import annotations

import dataclasses

from conftest import DEVICE

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.robot import RobotSpec
from humanoid_rl.sim import (
    FrictionRandomization,
    HumanoidSim,
    MassRandomization,
    PushRandomization,
    RandomizationConfig,
    TerrainConfig,
)

ROBOT_YAML = PROJECT_ROOT / "conf" / "robot" / "humanoid16.yaml"

# a training run of a few seconds on the CPU: 4 worlds, small networks, flat ground (conf/size/tiny.yaml)
TINY_TRAINING = ["device=cpu", "+size=tiny"]

NO_RANDOMIZATION = RandomizationConfig(
    friction=FrictionRandomization(enabled=False),
    mass=MassRandomization(enabled=False),
    push=PushRandomization(enabled=False),
)


def make_sim(spec: RobotSpec, world_count: int = 4, *, terrain: str = "flat", randomization=NO_RANDOMIZATION, **kw):
    return HumanoidSim(
        spec,
        world_count=world_count,
        device=DEVICE,
        terrain=TerrainConfig(kind=terrain),
        randomization=randomization,
        **kw,
    )


def zero_gains(spec: RobotSpec) -> RobotSpec:
    return dataclasses.replace(spec, stiffness=(0.0,) * spec.num_joints, damping=(0.0,) * spec.num_joints)
