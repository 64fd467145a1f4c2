"""Each reward term against a value computed by hand."""

from __future__ import annotations

import math

import pytest
import torch

from humanoid_rl.rewards.terms import (
    alive_reward,
    command_reward,
    end_effector_reward,
    joint_pos_reward,
    joint_vel_reward,
    root_pos_reward,
    root_vel_reward,
)


def test_joint_pos_reward_by_hand():
    q = torch.tensor([[0.1, -0.2, 0.0], [0.0, 0.0, 0.0]])
    q_ref = torch.tensor([[0.0, 0.0, 0.3], [0.0, 0.0, 0.0]])
    # errors 0.01 + 0.04 + 0.09 = 0.14 -> exp(-0.28)
    assert joint_pos_reward(q, q_ref).tolist() == pytest.approx([math.exp(-0.28), 1.0])
    assert joint_pos_reward(q, q_ref, scale=1.0)[0].item() == pytest.approx(math.exp(-0.14))


def test_joint_vel_reward_by_hand():
    qd, qd_ref = torch.tensor([[1.0, 2.0]]), torch.tensor([[0.0, -1.0]])  # 1 + 9 = 10
    assert joint_vel_reward(qd, qd_ref).item() == pytest.approx(math.exp(-1.0))


def test_end_effector_reward_sums_over_effectors_and_axes():
    x = torch.zeros(1, 4, 3)
    x_ref = torch.zeros(1, 4, 3)
    x_ref[0, 2] = torch.tensor([0.05, 0.0, 0.0])
    x_ref[0, 3] = torch.tensor([0.0, 0.05, 0.05])  # 0.0025 * 3 = 0.0075
    assert end_effector_reward(x, x_ref).item() == pytest.approx(math.exp(-40 * 0.0075))


def test_root_and_command_rewards_by_hand():
    p, p_ref = torch.tensor([[0.0, 0.0, 0.7]]), torch.tensor([[0.1, 0.0, 0.72]])  # 0.01 + 0.0004
    assert root_pos_reward(p, p_ref).item() == pytest.approx(math.exp(-20 * 0.0104))
    v, v_ref = torch.tensor([[0.4, 0.0, 0.0]]), torch.tensor([[0.5, 0.1, 0.0]])  # 0.02
    assert root_vel_reward(v, v_ref).item() == pytest.approx(math.exp(-0.04))
    c = torch.tensor([[math.sqrt(3) / 2, 0.5]])
    assert command_reward(torch.zeros(1, 2), c).item() == pytest.approx(math.exp(-2.0))  # |c| = 1
    assert command_reward(c, c).item() == 1.0


def test_alive_reward():
    assert alive_reward(torch.tensor([False, True, False])).tolist() == [1.0, 0.0, 1.0]
