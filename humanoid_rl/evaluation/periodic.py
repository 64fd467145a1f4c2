"""The walking test during training (``train.walk_test_every``).

Every N iterations the trainer's current actor (its deterministic mean) takes the walking test
of ``eval.*`` in an env of its own, built once from the training config with the test's changes,
under the observation normalization training has reached (frozen for the test). So a run says
when it first walks, in iterations, frames and minutes of training, without stopping to test
its checkpoints one by one. A test ends as soon as it can no longer pass: more worlds have fallen
than the criteria allow, or the velocity or heading error is over its limit even if the rest of the
test were perfect (``train.walk_test_stop_on_fail``, on by default: the verdict is the same, and the
tests before a run walks, whose robots mostly fall, cost a fraction of their 20 s).
"""

from __future__ import annotations

from typing import Any

from torchrl.modules import ProbabilisticActor

from .policy import build_env, set_obs_norm
from .walking import run_walking_test, walking_test_env_changes

__all__ = ["PeriodicWalkingTest"]


class PeriodicWalkingTest:
    """Called by the trainer as ``test(actor, obs_norm_state) -> metrics`` (those of the walking test)."""

    def __init__(self, cfg: dict[str, Any], *, device: str) -> None:
        eval_cfg = cfg["eval"]
        env_changes, self.criteria = walking_test_env_changes(eval_cfg)
        self.seconds, self.seed = float(eval_cfg["seconds"]), int(eval_cfg["seed"])
        self.stop_when_failed = bool(cfg["train"].get("walk_test_stop_on_fail", True))
        self.env, _ = build_env(cfg, num_envs=int(eval_cfg["episodes"]), device=device, env_changes=env_changes)

    def __call__(self, actor: ProbabilisticActor, obs_norm_state: dict[str, Any] | None) -> dict[str, Any]:
        if obs_norm_state is not None:
            set_obs_norm(self.env, obs_norm_state)
        metrics, _ = run_walking_test(
            self.env,
            actor,
            seconds=self.seconds,
            criteria=self.criteria,
            seed=self.seed,
            stop_when_failed=self.stop_when_failed,
        )
        return metrics
