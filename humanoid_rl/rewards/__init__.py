"""Reward terms (pure torch functions) and the TorchRL transform that composes them. Never imports newton."""

from .terms import (
    alive_reward,
    command_reward,
    end_effector_reward,
    joint_pos_reward,
    joint_vel_reward,
    root_pos_reward,
    root_vel_reward,
)
from .transforms import IMITATION_TERMS, RewardConfig, WalkReward

__all__ = [
    "IMITATION_TERMS",
    "RewardConfig",
    "WalkReward",
    "alive_reward",
    "command_reward",
    "end_effector_reward",
    "joint_pos_reward",
    "joint_vel_reward",
    "root_pos_reward",
    "root_vel_reward",
]
