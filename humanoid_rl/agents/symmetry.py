"""Left-right symmetry in the update: mirrored twins of each minibatch, and a mirror loss.

A humanoid's walk is its own mirror image, so a collected step (observation, action) reflected left
to right (``humanoid_rl.envs.symmetry``'s maps, from the joint roles and the kinematics) is as
valid an experience. Two ways to use that, as rsl_rl's symmetry module has them, each a switch of
``algo.symmetry``:

- ``augment``: each minibatch is updated on together with its mirrored twin (observation and action
  mirrored; the policy's loc mirrored and its scale permuted; the old log-probability, the value,
  the advantage and the target copied), so every sample counts twice;
- ``loss_coeff``: the actor is also pulled towards a symmetric policy, by
  ``loss_coeff * mean((mu(mirror(o)) - mirror(mu(o)))^2)`` (the second term held fixed).

The batch's observations are normalized (TorchRL's ``VecNorm``): they are mirrored as raw values,
``x' = (M(x * scale + loc) - loc) / scale`` with the statistics at the update's start.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from tensordict import TensorDictBase
from torchrl.envs import VecNorm

from humanoid_rl.config import register_dataclass
from humanoid_rl.envs.symmetry import action_mirror, observation_mirror
from humanoid_rl.errors import ConfigError
from humanoid_rl.motion.mirror import Mirror

__all__ = ["MinibatchMirror", "SymmetryConfig", "minibatch_mirror"]


@register_dataclass
@dataclass(frozen=True)
class SymmetryConfig:
    augment: bool = False  # each minibatch with its mirrored twin (twice the samples an update)
    loss_coeff: float = 0.0  # the mirror loss's weight; 0: none

    def __post_init__(self) -> None:
        if not self.loss_coeff >= 0:
            raise ConfigError(f"algo.symmetry.loss_coeff must be >= 0, got {self.loss_coeff}")

    @property
    def enabled(self) -> bool:
        return self.augment or self.loss_coeff > 0


class MinibatchMirror:
    """Mirrors the update's minibatches (normalized observations, actions, the policy's loc and scale)."""

    def __init__(
        self, observation: Mirror, action: Mirror, *, cfg: SymmetryConfig, obs_norm: VecNorm | None, device
    ) -> None:
        self.cfg, self.obs_norm = cfg, obs_norm
        self.obs_index = torch.tensor(observation.index, device=device)
        self.obs_sign = torch.tensor(observation.sign, device=device)
        self.act_index = torch.tensor(action.index, device=device)
        self.act_sign = torch.tensor(action.sign, device=device)
        self.loc: torch.Tensor | None = None
        self.scale: torch.Tensor | None = None

    def refresh(self) -> None:
        """Take the observation normalization's current statistics (once an update)."""
        if self.obs_norm is not None and self.obs_norm._td is not None:  # no statistics before the first step
            self.loc = self.obs_norm.loc["observation"]
            self.scale = self.obs_norm.scale["observation"]

    def observation(self, x: torch.Tensor) -> torch.Tensor:
        """Normalized observations (..., D) mirrored."""
        if self.loc is None:
            return x[..., self.obs_index] * self.obs_sign
        raw = x * self.scale + self.loc
        return (raw[..., self.obs_index] * self.obs_sign - self.loc) / self.scale

    def action(self, a: torch.Tensor) -> torch.Tensor:
        """Actions, or the policy's mean (..., J), mirrored."""
        return a[..., self.act_index] * self.act_sign

    def augment(self, mb: TensorDictBase) -> TensorDictBase:
        """``mb`` followed by its mirrored twin (twice as long)."""
        twin = mb.clone(recurse=False)
        twin.set("observation", self.observation(mb["observation"]))
        twin.set("action", self.action(mb["action"]))
        if "loc" in mb.keys():
            twin.set("loc", self.action(mb["loc"]))
            twin.set("scale", mb["scale"][..., self.act_index])
        return torch.cat([mb, twin], 0)

    def loss(self, actor, mb: TensorDictBase) -> torch.Tensor:
        """The mirror loss on ``mb``'s observations (weighted by ``loss_coeff``)."""
        obs = mb["observation"]
        mu = actor.get_dist(mb.select("observation")).base_dist.loc
        mirrored = mb.select("observation").clone(recurse=False)
        mirrored.set("observation", self.observation(obs))
        mu_twin = actor.get_dist(mirrored).base_dist.loc
        return self.cfg.loss_coeff * (mu_twin - self.action(mu).detach()).square().mean()


def minibatch_mirror(env, cfg: SymmetryConfig, *, obs_norm: VecNorm | None, device) -> MinibatchMirror | None:
    """``cfg``'s mirror of the minibatches of ``env`` (the base env: its robot and observation layout),
    or None when ``algo.symmetry`` is off."""
    if not cfg.enabled:
        return None
    action = action_mirror(env)
    scale = env.action_scale.cpu()
    if not torch.equal(scale[list(action.index)], scale):  # a twin's action must move its joint as far
        raise ConfigError(
            f"algo.symmetry: the robot's action scales are not the same left and right ({scale.tolist()} "
            f"against their twins' {scale[list(action.index)].tolist()}): a mirrored action would not be the "
            "mirror image"
        )
    return MinibatchMirror(observation_mirror(env), action, cfg=cfg, obs_norm=obs_norm, device=device)
