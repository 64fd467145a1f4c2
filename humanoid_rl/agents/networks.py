"""Actor and critic: the Gaussian policy of the paper's eq. 14 and a state-value network.

The actor maps the (normalized) observation to the mean of a Gaussian over the 16 PD-target
actions. Its standard deviation is fixed (eq. 14: "a Gaussian distribution with a fixed
covariance", the default) or a learned state-independent parameter (``std.mode: learned``).
PPO and VPG use the same actor (paper §4.4).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import torch
from tensordict.nn import AddStateIndependentNormalScale, TensorDictModule
from torch import nn
from torchrl.data import TensorSpec
from torchrl.modules import MLP, IndependentNormal, ProbabilisticActor, ValueOperator

from humanoid_rl.config import register_dataclass
from humanoid_rl.errors import ConfigError

__all__ = ["ACTIVATIONS", "NetworkConfig", "StdConfig", "make_actor", "make_critic"]

ACTIVATIONS = {"elu": nn.ELU, "relu": nn.ReLU, "tanh": nn.Tanh, "silu": nn.SiLU}


@register_dataclass
@dataclass(frozen=True)
class StdConfig:
    mode: str = "fixed"  # fixed: eq. 14's fixed covariance; learned: a state-independent parameter
    init: float = 0.25  # in action units (the action is scaled by robot.action_scale rad)

    def __post_init__(self) -> None:
        if self.mode not in ("fixed", "learned"):
            raise ConfigError(f"agent.std.mode must be 'fixed' or 'learned', got {self.mode!r}")
        if not self.init > 0:
            raise ConfigError(f"agent.std.init must be > 0, got {self.init}")


@dataclass(frozen=True)
class NetworkConfig:
    actor_hidden: tuple[int, ...] = (512, 256, 128)
    critic_hidden: tuple[int, ...] = (512, 256, 128)
    activation: str = "elu"
    std: StdConfig = field(default_factory=StdConfig)

    def __post_init__(self) -> None:
        if self.activation not in ACTIVATIONS:
            raise ConfigError(f"agent.activation must be one of {sorted(ACTIVATIONS)}, got {self.activation!r}")


class FixedScale(nn.Module):
    """loc -> (loc, a constant std): the fixed covariance of eq. 14 (a buffer, never trained)."""

    def __init__(self, num_actions: int, std: float) -> None:
        super().__init__()
        self.register_buffer("std", torch.full((num_actions,), float(std)))

    def forward(self, loc: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return loc, self.std.expand_as(loc)


def _mlp(in_dim: int, out_dim: int, hidden: Sequence[int], activation: str, device) -> MLP:
    return MLP(
        in_features=in_dim,
        out_features=out_dim,
        num_cells=list(hidden),
        activation_class=ACTIVATIONS[activation],
        device=device,
    )


def make_actor(obs_dim: int, action_spec: TensorSpec, cfg: NetworkConfig, *, device=None) -> ProbabilisticActor:
    """``observation`` -> ``loc``, ``scale``, a sampled ``action`` and its ``action_log_prob``."""
    n_act = action_spec.shape[-1]
    mean = _mlp(obs_dim, n_act, cfg.actor_hidden, cfg.activation, device)
    with torch.no_grad():  # start near the default pose: small initial means
        mean[-1].weight.mul_(0.01)
        mean[-1].bias.zero_()
    if cfg.std.mode == "fixed":
        scale = FixedScale(n_act, cfg.std.init)
    else:
        scale = AddStateIndependentNormalScale(
            n_act, scale_mapping="exp", init_value=float(torch.tensor(cfg.std.init).log()), device=device
        )
    body = TensorDictModule(nn.Sequential(mean, scale).to(device), in_keys=["observation"], out_keys=["loc", "scale"])
    return ProbabilisticActor(
        body, in_keys=["loc", "scale"], spec=action_spec, distribution_class=IndependentNormal, return_log_prob=True
    )


class OutputScale(nn.Module):
    """x -> scale * x: a fixed unit for a network's output."""

    def __init__(self, scale: float) -> None:
        super().__init__()
        self.scale = float(scale)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.scale * x

    def extra_repr(self) -> str:
        return f"scale={self.scale}"


def make_critic(obs_dim: int, cfg: NetworkConfig, *, value_scale: float = 1.0, device=None) -> ValueOperator:
    """``observation`` -> ``state_value``. The MLP predicts the value in units of ``value_scale``
    (the trainer passes 1 / (1 - gamma), the return of a reward of 1 per step), so a freshly
    initialized critic starts at the right order of magnitude instead of climbing to values of
    hundreds by Adam steps of ~lr."""
    net = nn.Sequential(_mlp(obs_dim, 1, cfg.critic_hidden, cfg.activation, device), OutputScale(value_scale))
    return ValueOperator(net, in_keys=["observation"])
