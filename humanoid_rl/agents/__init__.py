"""Actor/critic modules, the PPO and VPG losses, checkpoints and the training loop."""

from .checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from .losses import AlgoConfig, make_loss
from .networks import NetworkConfig, make_actor, make_critic
from .trainer import TrainConfig, Trainer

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
