"""The training run's settings (``train.*``): how long, how fast, how often; the early stop.

Plain frozen dataclasses built from the config's ``train`` section at the edge
(:func:`humanoid_rl.config.dataclass_from_dict`, which names an unknown key); the runner, the
update and the progress read them, nothing here reads a config.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from humanoid_rl.config import register_dataclass
from humanoid_rl.envs.training import ObsNormConfig
from humanoid_rl.errors import ConfigError

__all__ = ["EarlyStopConfig", "TrainConfig"]


@register_dataclass
@dataclass(frozen=True)
class EarlyStopConfig:
    """Stop when the smoothed mean reward has not improved by ``min_delta`` for ``patience`` iterations."""

    patience: int = 500  # iterations; <= 0: never stop early
    min_delta: float = 0.002
    smoothing: float = 0.9  # exponential moving average of the iteration's mean reward


@dataclass(frozen=True)
class TrainConfig:
    max_iterations: int | str = "auto"  # auto: 30000 on a GPU (§3.1's cap), 60 on a CPU
    max_minutes: float | None = None  # stop (saving last.pt) once this invocation's loop ran this long, tests too
    steps_per_env: int = 24  # env steps of every world per iteration
    lr: float = 1e-3  # Adam (§4.2)
    lr_schedule: str = "constant"  # constant | linear (to 0 at max_iterations) | adaptive (on the KL)
    desired_kl: float = 0.01  # adaptive: the learning rate follows the KL of each actor step towards this
    max_grad_norm: float = 1.0
    checkpoint_every: int = 100  # iterations; the best by mean reward is kept besides
    log_every: int = 10  # iterations between lines in the text log
    progress: bool = True  # the progress bar
    resume: str | None = (
        None  # a run directory (or a checkpoint file) to continue; "auto": this run's own last.pt if any
    )
    init_policy: str | None = None  # a new run's actor and observation normalization start from this checkpoint's
    critic_warmup: int = 0  # iterations at a run's start in which only the critic learns (init_policy's fresh critic)
    evaluate: bool = False  # the entry point runs the walking test on best.pt afterwards
    walk_test_every: int = 0  # iterations between walking tests (eval.*) of the current actor during training; 0: none
    walk_test_stop_on_fail: bool = True  # a walking test ends once it can no longer pass (the same verdict)
    stop_after_walking: int | None = None  # stop this many iterations after the walking test first passed; None: don't
    compile_policy: bool = False  # the collector runs the actor through torch.compile (TorchRL's compile_policy)
    cudagraph_policy: bool = False  # ... or replays it as a CUDA graph (TorchRL's cudagraph_policy; CUDA only)
    compile_update: bool = False  # the update's losses and KL through torch.compile (forward and backward fused)
    stagger_episodes: bool = (
        True  # the first episodes end at random times, so the worlds' time-outs don't come together
    )
    early_stop: EarlyStopConfig = field(default_factory=EarlyStopConfig)
    obs_norm: ObsNormConfig = field(default_factory=ObsNormConfig)

    def __post_init__(self) -> None:
        if self.lr_schedule not in ("constant", "linear", "adaptive"):
            raise ConfigError(f"train.lr_schedule must be 'constant', 'linear' or 'adaptive', got {self.lr_schedule!r}")
        if not self.desired_kl > 0:
            raise ConfigError(f"train.desired_kl must be > 0, got {self.desired_kl}")
        if not (self.max_iterations == "auto" or (isinstance(self.max_iterations, int) and self.max_iterations >= 1)):
            raise ConfigError(f"train.max_iterations must be 'auto' or an int >= 1, got {self.max_iterations!r}")
        if self.max_minutes is not None and not self.max_minutes > 0:
            raise ConfigError(f"train.max_minutes must be > 0 or null, got {self.max_minutes!r}")
        if self.steps_per_env < 1:
            raise ConfigError(f"train.steps_per_env must be >= 1, got {self.steps_per_env}")
        if self.critic_warmup < 0:
            raise ConfigError(f"train.critic_warmup must be >= 0, got {self.critic_warmup}")
        if self.walk_test_every < 0:
            raise ConfigError(f"train.walk_test_every must be >= 0, got {self.walk_test_every}")
        if self.stop_after_walking is not None and (self.stop_after_walking < 0 or self.walk_test_every == 0):
            raise ConfigError(
                f"train.stop_after_walking must be null or >= 0 with train.walk_test_every > 0, got "
                f"{self.stop_after_walking} (walk_test_every={self.walk_test_every})"
            )
