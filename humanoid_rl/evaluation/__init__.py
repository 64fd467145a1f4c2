"""Evaluating trained policies: loading a checkpoint into an env, the walking test, figures.

The names below load their modules on first use, so that ``humanoid_rl.evaluation.figures`` (the
training curves, read from a run's CSV files) imports without torch and the simulator."""

from importlib import import_module

_MODULE_OF = {
    "LoadedPolicy": ".policy",
    "load_policy": ".policy",
    "WalkingCriteria": ".walking",
    "run_walking_test": ".walking",
    "walking_test_env_changes": ".walking",
}
__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(_MODULE_OF[name], __name__), name)
