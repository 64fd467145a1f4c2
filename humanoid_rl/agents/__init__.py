"""The agent and its training: networks, losses, the update, progress, checkpoints, logs, the runner.

One job a module: ``networks`` (actor and critic), ``losses`` (PPO, VPG, advantages), ``update``
(one batch's epochs and minibatches, the learning rate), ``progress`` (returns, the best, the early
stop), ``checkpoint`` (atomic save, safe load, resume), ``logs`` (loggers and the text log),
``config`` (``train.*``), ``distributed`` (torchrun), ``runner`` (the loop that ties them).
"""

from .checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from .config import TrainConfig
from .losses import AlgoConfig, make_loss
from .networks import NetworkConfig, make_actor, make_critic
from .runner import Trainer

__all__ = [
    "AlgoConfig",
    "CheckpointError",
    "NetworkConfig",
    "TrainConfig",
    "Trainer",
    "load_checkpoint",
    "make_actor",
    "make_critic",
    "make_loss",
    "save_checkpoint",
]
