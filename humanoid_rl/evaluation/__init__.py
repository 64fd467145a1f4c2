"""Evaluating trained policies: loading a checkpoint into an env, the walking test, figures."""

from .policy import LoadedPolicy, load_policy
from .walking import WalkingCriteria, run_walking_test, walking_test_env_changes

__all__ = ["LoadedPolicy", "WalkingCriteria", "load_policy", "run_walking_test", "walking_test_env_changes"]
