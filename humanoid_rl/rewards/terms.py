"""The paper's reward terms (Table 1, eq. 13, eq. 15) as pure functions of tensors.

Each takes (N, ...) tensors and returns (N,): the squared error is summed over every non-batch
dimension, then ``exp(-scale * error)``. The scales default to the paper's values.
"""

from __future__ import annotations

import torch
from torch import Tensor

__all__ = [
    "alive_reward",
    "command_reward",
    "end_effector_reward",
    "joint_pos_reward",
    "joint_vel_reward",
    "root_pos_reward",
    "root_vel_reward",
]


def _exp_error(x: Tensor, x_ref: Tensor, scale: float) -> Tensor:
    err = (x_ref - x).square()
    return torch.exp(-scale * err.reshape(err.shape[0], -1).sum(-1))


def joint_pos_reward(q: Tensor, q_ref: Tensor, *, scale: float = 2.0) -> Tensor:
    """exp(-2 sum_i (q_ref_i - q_i)^2); q, q_ref: (N, J) [rad] -> (N,)."""
    return _exp_error(q, q_ref, scale)


def joint_vel_reward(qd: Tensor, qd_ref: Tensor, *, scale: float = 0.1) -> Tensor:
    """exp(-0.1 sum_i (qd_ref_i - qd_i)^2); qd, qd_ref: (N, J) [rad/s] -> (N,)."""
    return _exp_error(qd, qd_ref, scale)


def end_effector_reward(x: Tensor, x_ref: Tensor, *, scale: float = 40.0) -> Tensor:
    """exp(-40 sum_e |x_ref_e - x_e|^2); x, x_ref: (N, E, 3) [m] -> (N,)."""
    return _exp_error(x, x_ref, scale)


def root_pos_reward(p: Tensor, p_ref: Tensor, *, scale: float = 20.0) -> Tensor:
    """exp(-20 |p_ref - p|^2); p, p_ref: (N, 3) [m] -> (N,)."""
    return _exp_error(p, p_ref, scale)


def root_vel_reward(v: Tensor, v_ref: Tensor, *, scale: float = 2.0) -> Tensor:
    """exp(-2 |v_ref - v|^2); v, v_ref: (N, 3) [m/s] -> (N,)."""
    return _exp_error(v, v_ref, scale)


def command_reward(v: Tensor, v_cmd: Tensor, *, scale: float = 2.0) -> Tensor:
    """exp(-2 |v_cmd - v|^2) (eq. 13); v, v_cmd: (N, 2) planar base velocity [m/s] -> (N,)."""
    return _exp_error(v, v_cmd, scale)


def alive_reward(fallen: Tensor) -> Tensor:
    """1 where not fallen, 0 where fallen (eq. 15); fallen: (N,) bool -> (N,)."""
    return (~fallen.bool()).to(torch.get_default_dtype())
