"""PPO and VPG from TorchRL's loss modules, and the advantages they are trained on.

- PPO (paper §2.1.2): ``ClipPPOLoss`` (clip epsilon 0.2, eq. 6-10) on GAE advantages with
  gamma 0.99 (§4.2 has 0.998). The advantage of eq. 7 is GAE with lambda = 1; lambda is configurable.
- VPG (§2.1.1): ``ReinforceLoss`` on the discounted reward-to-go (eq. 3-5), with no baseline by
  default as in the paper (``baseline: true`` subtracts the critic's value). TorchRL's
  ReinforceLoss always trains a critic; without a baseline it only serves the logged explained
  variance and the bootstrap of rollouts cut by the iteration's horizon (a truncated reward-to-go
  would otherwise favour the first steps of each rollout).

Both losses write ``loss_*`` entries; :data:`CRITIC_LOSS_KEYS` names the critic's, so one update
function serves both (the critic-first update steps those before the others). :func:`critic_loss`
gives the critic's entry alone, for the critic phase of that update (no actor pass).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.modules import ProbabilisticActor, ValueOperator
from torchrl.objectives import ClipPPOLoss, LossModule, ReinforceLoss
from torchrl.objectives.value import GAE

from humanoid_rl.errors import ConfigError

from .symmetry import SymmetryConfig

__all__ = ["ALGOS", "CRITIC_LOSS_KEYS", "AlgoConfig", "compute_advantage", "critic_loss", "make_loss"]

ALGOS = ("ppo", "vpg")
CRITIC_LOSS_KEYS = ("loss_critic", "loss_value")  # ClipPPOLoss, ReinforceLoss


@dataclass(frozen=True)
class AlgoConfig:
    name: str = "ppo"  # ppo | vpg
    gamma: float = 0.99  # §4.2 has 0.998
    lmbda: float = 0.95  # GAE lambda (PPO); VPG's reward-to-go is lambda = 1
    clip_epsilon: float = 0.2  # eq. 6 (PPO)
    entropy_coeff: float = 0.0  # the fixed covariance of eq. 14 has a constant entropy
    critic_coeff: float = 1.0
    normalize_advantage: bool = True
    baseline: bool = False  # VPG: subtract the critic's value from the reward-to-go
    update: str = "critic_first"  # critic_first (§3.1) | joint
    epochs: int = 5  # passes over each iteration's batch
    minibatches: int = 4  # per epoch
    symmetry: SymmetryConfig = field(default_factory=SymmetryConfig)  # mirrored twins, the mirror loss

    def __post_init__(self) -> None:
        if self.name not in ALGOS:
            raise ConfigError(f"algo.name must be one of {list(ALGOS)}, got {self.name!r}")
        if self.update not in ("critic_first", "joint"):
            raise ConfigError(f"algo.update must be 'critic_first' or 'joint', got {self.update!r}")
        if not 0 < self.gamma <= 1 or not 0 <= self.lmbda <= 1:
            raise ConfigError(f"algo.gamma must be in (0, 1] and algo.lmbda in [0, 1], got {self.gamma}, {self.lmbda}")
        if self.epochs < 1 or self.minibatches < 1:
            raise ConfigError(f"algo.epochs and algo.minibatches must be >= 1, got {self.epochs}, {self.minibatches}")


def make_loss(
    cfg: AlgoConfig, actor: ProbabilisticActor, critic: ValueOperator, *, auto_reset_env: bool = False
) -> tuple[LossModule, GAE]:
    """The loss module and the advantage estimator that feeds it. ``auto_reset_env``: the env resets
    done worlds itself, so their "next" observation is invalid and a truncated episode is
    bootstrapped from the value of its last state (TorchRL's GAE option of that name).

    Both losses run the actor and the critic as they are (``functional=False``), on the parameters
    the optimizers step. TorchRL's default functional mode puts the parameters it holds into the
    modules and takes them out again around every forward pass. Without it the losses and gradients
    are the same bit for bit, a minibatch's losses take 1.1-1.8 ms less on the CPU (15-18% of them
    with the tiny test networks) and torch.compile traces half as much (``train.compile_update``)."""
    if cfg.name == "ppo":
        loss = ClipPPOLoss(
            # no entropy term at coefficient 0: TorchRL checks its finiteness on the host every actor step
            actor,
            critic,
            functional=False,
            clip_epsilon=cfg.clip_epsilon,
            entropy_bonus=cfg.entropy_coeff > 0,
            entropy_coeff=cfg.entropy_coeff,
            critic_coeff=cfg.critic_coeff,
            loss_critic_type="l2",
            normalize_advantage=cfg.normalize_advantage,
            log_explained_variance=True,
        )
        advantage = GAE(
            gamma=cfg.gamma, lmbda=cfg.lmbda, value_network=critic, average_gae=False, auto_reset_env=auto_reset_env
        )
    else:
        loss = ReinforceLoss(actor, critic, loss_critic_type="l2", functional=False)
        advantage = GAE(
            gamma=cfg.gamma, lmbda=1.0, value_network=critic, average_gae=False, auto_reset_env=auto_reset_env
        )
    return loss, advantage


@torch.no_grad()
def compute_advantage(cfg: AlgoConfig, estimator: GAE, batch: TensorDictBase) -> TensorDictBase:
    """Writes ``advantage`` and ``value_target`` (and ``state_value``) into ``batch`` [N, T]."""
    estimator(batch)
    if cfg.name == "vpg":
        if not cfg.baseline:  # eq. 4: the reward-to-go itself
            batch.set("advantage", batch.get("value_target").clone())
        if cfg.normalize_advantage:
            adv = batch.get("advantage")
            batch.set("advantage", (adv - adv.mean()) / adv.std().clamp_min(1e-8))
    return batch


def critic_loss(loss: LossModule, batch: TensorDictBase) -> TensorDict:
    """The critic's ``loss_*`` entry of ``loss(batch)``, the same value, without the actor's forward
    pass (TorchRL's ``loss_critic``, mean-reduced as the loss module's forward reduces it)."""
    key = "loss_critic" if isinstance(loss, ClipPPOLoss) else "loss_value"
    value = loss.loss_critic(batch)[0]
    return TensorDict({key: value.mean()}, batch_size=[])
