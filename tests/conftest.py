"""Shared fixtures and hooks. This file imports no simulation at the top: pytest-xdist's controller
process loads it too, and runs no test. The simulation helpers are in ``sims.py``."""

from __future__ import annotations

import atexit
import gc
import logging
import os
import sys

import pytest

try:
    import fcntl  # the lock of warp_kernels (Linux, macOS); without it each worker compiles on its own
except ImportError:
    fcntl = None

# A worker's heap holds millions of objects (torch, Warp's kernels, Newton, sympy): the full garbage
# collection the interpreter makes as it exits took 3.2 s of a core (2026-12-24). Frozen objects are
# left out of it; registered here, before the stack is imported, this runs last of the exit handlers.
atexit.register(gc.freeze)

# The suite runs on the CPU Warp device; HUMANOID_RL_TEST_DEVICE=cuda:0 runs it on a GPU instead.
DEVICE = os.environ.get("HUMANOID_RL_TEST_DEVICE", "cpu")

# One torch thread in each worker and in the processes tests start (set here, before the workers
# start, so they inherit it): the workers already fill every core, and torch's extra threads only
# spin-wait for a core. On a 2-core machine, with one busy process beside it, the shipped policy's
# short walk took 16-17 s and 39-40 s of CPU with one thread, 21-23 s and 46-50 s with two (2026-12-23).
os.environ.setdefault("OMP_NUM_THREADS", "1")

# The largest of Warp's modules that building the default env compiles (a cold build on a 2-core
# CPU logs each with its time: 30 s for the first, 85 s for the twelve, one after another; 2026-12-18).
SLOW_WARP_MODULES = (
    "newton._src.solvers.mujoco.kernels",
    "newton._src.sim.articulation",
    "mujoco_warp._src.forward",
    "mujoco_warp._src.smooth",
    "mujoco_warp._src.set_const",
    "mujoco_warp._src.derivative",
    "mujoco_warp._src.passive",
    "newton._src.geometry.bvh",
    "mujoco_warp._src.solver",
    "newton._src.sensors.sensor_contact",
    "mujoco_warp._src.support",
    "mujoco_warp._src.constraint",
)


def pytest_configure(config) -> None:
    if DEVICE != "cpu":
        import torch

        torch.set_default_device(DEVICE)


@pytest.fixture(scope="session", autouse=True)
def warp_kernels() -> None:
    """Warp quiet, and :data:`SLOW_WARP_MODULES` loaded before the first test. On an empty kernel
    cache the first worker compiles them on every core at once, while the others wait for its lock
    and then load them from the cache; otherwise each worker would compile all of them itself, one
    after another, at the same time as the others."""
    import warp as wp

    import humanoid_rl.envs  # noqa: F401  (imports the modules)

    wp.config.log_level = wp.LOG_WARNING
    wp.init()
    modules = [wp.get_module(name) for name in SLOW_WARP_MODULES if name in sys.modules]
    with open(os.path.join(wp.config.kernel_cache_dir, "humanoid_rl_tests.lock"), "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        wp.force_load(device=DEVICE, modules=modules, max_workers=os.cpu_count() or 1)


@pytest.fixture(scope="session")
def robot_dict() -> dict:
    import yaml
    from sims import ROBOT_YAML

    return yaml.safe_load(ROBOT_YAML.read_text())


@pytest.fixture(scope="session")
def spec(robot_dict):
    from sims import ROBOT_YAML

    from humanoid_rl.robot import RobotSpec

    return RobotSpec.from_dict(robot_dict, source=str(ROBOT_YAML))


@pytest.fixture(scope="session")
def flat_sim(spec):
    """Four worlds on flat ground without randomization; tests reset the worlds they use."""
    from sims import make_sim

    return make_sim(spec, 4)


@pytest.fixture(scope="session")
def shipped_export(tmp_path_factory):
    """``pretrained/ppo_walk.pt`` exported for deployment (``policy.onnx``, ``policy.json``) once per
    worker, for the tests that read it (the exported files' bad-input tests, which share an
    ``xdist_group`` so that one worker exports it): an export costs several seconds of ONNX tracing.
    Tests copy what they change; none writes here."""
    from humanoid_rl import PROJECT_ROOT
    from humanoid_rl.evaluation.export import export_policy

    out = tmp_path_factory.mktemp("shipped_export")
    export_policy(str(PROJECT_ROOT / "pretrained" / "ppo_walk.pt"), out)
    return out


@pytest.hookimpl(wrapper=True)
def pytest_collection(session):
    """Collecting imports the test modules and with them the stack: with the garbage collector
    paused, as the entry points import it (``humanoid_rl.startup``; 2-3 s less of each worker's import)."""
    from humanoid_rl.startup import heavy_imports

    with heavy_imports():
        return (yield)


def pytest_collection_modifyitems(config, items) -> None:
    """The tests of a module that share a module-scoped fixture run in one pytest-xdist worker (an
    ``xdist_group`` named after it, unless the test has one), so that the fixture is made once, not
    once in each worker. The longest tests (marker ``duration``, seconds on two cores) start first,
    so that the workers finish together: a worker holds its next few tests, and a long one among a
    worker's last would keep the run going after the other has finished."""
    for item in items:
        shared = _module_fixture(item)
        if shared and not item.get_closest_marker("xdist_group"):
            item.add_marker(pytest.mark.xdist_group(f"{item.module.__name__}.{shared}"))
    seconds = lambda item: item.get_closest_marker("duration").args[0] if item.get_closest_marker("duration") else 0  # noqa: E731
    items.sort(key=lambda item: -seconds(item))


def _module_fixture(item) -> str | None:
    """The first module-scoped fixture that ``item`` uses, itself or through another fixture."""
    info = getattr(item, "_fixtureinfo", None)
    for name in getattr(item, "fixturenames", ()):
        defs = info.name2fixturedefs.get(name) if info is not None else None
        if defs and defs[-1].scope == "module":
            return name
    return None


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


def heavy_imports_of(code: str) -> list[str]:
    """Run ``code`` in a fresh interpreter at the project root and return which of torch, Warp,
    Newton, TorchRL and MuJoCo it left loaded (the seconds each new process of that path pays)."""
    import json
    import subprocess

    from humanoid_rl import PROJECT_ROOT

    heavy = ("torch", "warp", "newton", "torchrl", "mujoco")
    probe = f"\nimport json, sys; print(json.dumps([m for m in {heavy!r} if m in sys.modules]))"
    out = subprocess.run(
        [sys.executable, "-c", code + probe], capture_output=True, text=True, check=True, cwd=PROJECT_ROOT
    )
    return json.loads(out.stdout.strip().splitlines()[-1])
