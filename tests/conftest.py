"""Shared fixtures: the robot spec and small CPU simulations (kernels compile once into Warp's cache)."""

from __future__ import annotations

import dataclasses
import logging
import os
import sys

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


def run_entry_point(main, *args: str) -> None:
    """Run a Hydra entry point (``humanoid_rl.train.main``, ``humanoid_rl.evaluate.main``) in this
    process as ``python -m`` runs it, with these command-line arguments: the same argument parsing,
    config composition, sweeps and launchers, without a new interpreter's 15 s of imports. A failed
    job exits (SystemExit), as on the command line. The logging handlers Hydra installs (console and
    the run's log file) are closed and removed afterwards."""
    from hydra.core.global_hydra import GlobalHydra

    root = logging.getLogger()
    handlers, level, argv = root.handlers[:], root.level, sys.argv
    sys.argv = [main.__module__, *args]
    try:
        main()
    finally:
        sys.argv = argv
        for h in root.handlers:
            if h not in handlers:
                h.close()
        root.handlers[:] = handlers
        root.setLevel(level)
        GlobalHydra.instance().clear()
