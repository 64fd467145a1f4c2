"""The update of one collected batch: the paper's "policy trainer" (Fig. 1, step 3).

GAE (or VPG's reward-to-go), then epochs of minibatches drawn from a ``TensorDictReplayBuffer``
(``LazyTensorStorage`` on the training device, ``SamplerWithoutReplacement``) through the loss
module. By default the critic is trained first and the advantages recomputed with it before the
actor's epochs (§3.1: "the critic is first trained because the training of policy π^A requires the
latest version of π^C"); ``algo.update=joint`` is the usual joint PPO update. The learning rate is
constant, linear, or adaptive on the KL (rsl_rl's rule); a step whose gradient is not finite is
skipped and counted, on the device.
"""

from __future__ import annotations

import functools
import logging
import warnings
from typing import Any

import torch
from tensordict import TensorDictBase
from torchrl.data import LazyTensorStorage, SamplerWithoutReplacement, TensorDictReplayBuffer
from torchrl.envs import TransformedEnv
from torchrl.modules import ProbabilisticActor, ValueOperator

from humanoid_rl.envs.training import obs_norm_of

from .config import TrainConfig
from .distributed import DistInfo, all_reduce_grads, mean_over_ranks
from .losses import CRITIC_LOSS_KEYS, AlgoConfig, compute_advantage, critic_loss, make_loss
from .symmetry import minibatch_mirror

__all__ = ["UPDATE_KEYS", "PolicyUpdate"]

log = logging.getLogger("humanoid_rl.train")

# What the update reads of a batch once its advantages are computed: the losses' inputs, and the
# collecting policy's loc/scale for the adaptive learning rate's KL.
UPDATE_KEYS = ("observation", "action", "action_log_prob", "loc", "scale", "state_value", "advantage", "value_target")


class PolicyUpdate:
    """The losses, optimizers and learning-rate schedule of one actor and critic; :meth:`run` updates
    them on one batch [worlds, steps] collected from ``env`` (the training env: its auto-reset, its
    observation normalization and, under ``algo.symmetry``, its mirror maps)."""

    def __init__(
        self,
        algo: AlgoConfig,
        train: TrainConfig,
        actor: ProbabilisticActor,
        critic: ValueOperator,
        env: TransformedEnv,
        *,
        frames_per_batch: int,
        max_iterations: int,
        device: torch.device,
        dist: DistInfo,
    ) -> None:
        self.algo, self.tcfg, self.actor, self.critic = algo, train, actor, critic
        self.autoreset, self.device, self.dist = bool(env.base_env.cfg.autoreset), device, dist
        self.mirror = minibatch_mirror(env.base_env, algo.symmetry, obs_norm=obs_norm_of(env), device=device)
        self.loss_module, self.estimator = make_loss(algo, actor, critic, auto_reset_env=self.autoreset)
        self._init_optimizers(max_iterations)
        # the minibatch step's torch work outside the optimizer: the critic and actor losses and the
        # adaptive rate's KL, eager or compiled (torch.compile; backward through AOTAutograd)
        self.actor_loss = self.loss_module
        self.critic_loss = functools.partial(critic_loss, self.loss_module)
        self.kl = self.policy_kl
        if train.compile_update:
            self.actor_loss, self.critic_loss, self.kl = (
                torch.compile(f) for f in (self.actor_loss, self.critic_loss, self.kl)
            )
        self.minibatch = max(1, frames_per_batch // algo.minibatches)
        self.buffer = TensorDictReplayBuffer(
            storage=LazyTensorStorage(frames_per_batch, device=device),
            sampler=SamplerWithoutReplacement(),
            batch_size=self.minibatch,
        )
        self._skipped_steps = torch.zeros((), dtype=torch.int64, device=device)  # counted on the device

    def _init_optimizers(self, max_iterations: int) -> None:
        self.actor_params = list(self.actor.parameters())
        self.critic_params = list(self.critic.parameters())
        # fused Adam: one kernel per step for all of a network's tensors (28 aten calls for the foreach one).
        # The adaptive schedule keeps the rate in one tensor on the training device, shared by both
        # optimizers and steered there, so an actor step needs no host sync; constant and linear use LambdaLR.
        self.adaptive_lr = self.tcfg.lr_schedule == "adaptive"
        self.lr: float | torch.Tensor = (
            torch.tensor(self.tcfg.lr, device=self.device) if self.adaptive_lr else self.tcfg.lr
        )
        self.actor_optim = torch.optim.Adam(self.actor_params, lr=self.lr, fused=True)
        self.critic_optim = torch.optim.Adam(self.critic_params, lr=self.lr, fused=True)
        self.schedulers: list[torch.optim.lr_scheduler.LRScheduler] = []
        if not self.adaptive_lr:
            linear = self.tcfg.lr_schedule == "linear"
            lam = (lambda it: max(0.0, 1.0 - it / max_iterations)) if linear else (lambda it: 1.0)
            self.schedulers = [torch.optim.lr_scheduler.LambdaLR(o, lam) for o in (self.actor_optim, self.critic_optim)]

    # ------------------------------------------------------------------ state
    @property
    def skipped_updates(self) -> int:
        """Gradient steps skipped for a non-finite gradient (counted on the device, read here)."""
        return int(self._skipped_steps)

    def current_lr(self) -> float:
        return float(self.lr) if self.adaptive_lr else self.schedulers[0].get_last_lr()[0]

    def state_dict(self) -> dict[str, Any]:
        """The optimizers' and the schedule's state, under a checkpoint's keys."""
        return {
            "actor_optim": _optim_state(self.actor_optim),
            "critic_optim": _optim_state(self.critic_optim),
            "schedulers": [s.state_dict() for s in self.schedulers],
        }

    def load_state_dict(self, ckpt: dict[str, Any], *, skipped_updates: int = 0) -> None:
        """Continue from a checkpoint's optimizers and schedule; a run that changed schedule keeps the
        saved rate where it can (adaptive) and starts a constant or linear one afresh."""
        for optim, key in ((self.actor_optim, "actor_optim"), (self.critic_optim, "critic_optim")):
            optim.load_state_dict(ckpt[key])
            for group in optim.param_groups:  # loading restores the saved groups' flags: keep this run's
                group.update(fused=True, foreach=None)
        if self.adaptive_lr:  # the saved rate, back into the one tensor both optimizers share
            self.lr.fill_(float(self.actor_optim.param_groups[0]["lr"]))
            for group in self.actor_optim.param_groups + self.critic_optim.param_groups:
                group["lr"] = self.lr
        elif len(ckpt["schedulers"]) == len(self.schedulers):
            for s, sd in zip(self.schedulers, ckpt["schedulers"], strict=True):
                s.load_state_dict(sd)
        else:
            log.warning(
                "%s was trained with the adaptive learning rate: the %s schedule starts afresh",
                ckpt["path"],
                self.tcfg.lr_schedule,
            )
        self._skipped_steps.fill_(skipped_updates)

    # ------------------------------------------------------------------ the update
    def run(self, batch: TensorDictBase, *, iteration: int) -> dict[str, float]:
        """Update on ``batch`` (the ``iteration``-th, counted from 0), then step the schedule; returns the
        update's figures (losses, explained variance, KL, entropy, std)."""
        self._repair(batch)
        if self.mirror is not None:
            self.mirror.refresh()
        compute_advantage(self.algo, self.estimator, batch)
        value, target = batch["state_value"], batch["value_target"]
        explained = 1 - (target - value).var() / target.var().clamp_min(1e-8)
        old_log_prob = batch["action_log_prob"].clone()
        sums: dict[str, torch.Tensor] = {}
        if iteration < self.tcfg.critic_warmup:  # the actor stays as it is while a fresh critic learns it
            self._epochs(batch, sums, phase="critic")
        elif self.algo.update == "critic_first":
            self._epochs(batch, sums, phase="critic")
            compute_advantage(self.algo, self.estimator, batch)  # with the critic just trained
            self._epochs(batch, sums, phase="actor")
        else:
            for epoch in range(self.algo.epochs):
                if epoch:
                    compute_advantage(self.algo, self.estimator, batch)
                self._epochs(batch, sums, phase="both", epochs=1)
        out = {**sums, "critic/explained_variance": explained, **self._policy_figures(batch, old_log_prob)}
        with warnings.catch_warnings():  # the actor's optimizer has not stepped during train.critic_warmup
            warnings.filterwarnings("ignore", message=r"Detected call of `lr_scheduler.step\(\)` before")
            for s in self.schedulers:
                s.step()
        values = torch.stack([torch.as_tensor(v, dtype=torch.float32).reshape(()) for v in out.values()]).tolist()
        return dict(zip(out, values, strict=True))

    def _repair(self, batch: TensorDictBase) -> None:
        """What the env left undefined, made harmless: auto-reset's NaN next observations (GAE multiplies
        their value by 0), and a non-finite action, which the env held at its offset pose (action 0):
        the update learns from what was applied."""
        if self.autoreset:
            batch.set(("next", "observation"), torch.nan_to_num(batch.get(("next", "observation"))))
        action = batch.get("action")
        if not torch.isfinite(action).all():  # one sync an iteration; true only for a broken policy output
            bad = ~torch.isfinite(action).all(-1)
            batch.set("action", torch.where(bad[..., None], torch.zeros_like(action), action))
            with torch.no_grad():
                applied = self.actor.get_dist(batch.select("observation")).log_prob(batch.get("action"))
            batch.set("action_log_prob", torch.where(bad, applied, batch.get("action_log_prob")))

    @torch.no_grad()
    def _policy_figures(self, batch: TensorDictBase, old_log_prob: torch.Tensor) -> dict[str, torch.Tensor]:
        """How far the update moved the policy (KL from the collecting one), its entropy and std."""
        flat = batch.reshape(-1)
        dist = self.actor.get_dist(flat.select("observation"))
        kl = (old_log_prob.reshape(-1) - dist.log_prob(flat["action"])).mean()
        std = dist.base_dist.scale.mean()  # IndependentNormal over the action dimensions
        return {"policy/kl": kl, "policy/entropy": dist.entropy().mean(), "policy/std": std}

    def _epochs(self, batch: TensorDictBase, sums: dict, *, phase: str, epochs: int | None = None) -> None:
        self.buffer.empty()
        self.buffer.extend(batch.reshape(-1).select(*UPDATE_KEYS))  # each key costs an index op per minibatch
        n_steps, acc = 0, {}
        for _ in range(self.algo.epochs if epochs is None else epochs):
            for _ in range(self.algo.minibatches):
                mb = self.buffer.sample()
                if phase != "critic" and self.adaptive_lr:
                    self._adapt_lr(mb)  # before the loss, which may write the current policy's loc/scale into mb
                losses = self._losses(mb, phase)
                self.step(losses, phase)
                for k, v in _loggable(losses, phase).items():
                    acc[k] = acc.get(k, 0.0) + v.detach()
                n_steps += 1
        for k, v in acc.items():
            sums[k] = v / n_steps

    def _losses(self, mb: TensorDictBase, phase: str) -> TensorDictBase:
        """The loss module's entries on ``mb`` (with its mirrored twin under ``algo.symmetry.augment``),
        and the mirror loss in the actor's phases under ``algo.symmetry.loss_coeff``."""
        mirror = self.mirror
        batch = mirror.augment(mb) if mirror is not None and mirror.cfg.augment else mb
        losses = self.critic_loss(batch) if phase == "critic" else self.actor_loss(batch)
        if phase != "critic" and mirror is not None and mirror.cfg.loss_coeff > 0:
            losses.set("loss_symmetry", mirror.loss(self.actor, mb))
        return losses

    @torch.no_grad()
    def _adapt_lr(self, mb: TensorDictBase) -> None:
        """The adaptive schedule of rsl_rl (the legged-robot PPO of legged_gym): the KL between the
        policy that collected ``mb`` and the current one, Gaussian in closed form; the learning rate
        of both optimizers is divided by 1.5 when it is over twice ``train.desired_kl``, multiplied
        by 1.5 when under half of it, within [1e-5, 1e-2]. All on the device (``self.lr``, the tensor
        both optimizers read): no host sync."""
        kl = mean_over_ranks(self.kl(mb), self.dist)  # every rank takes the same step
        lr, target = self.lr, self.tcfg.desired_kl
        lower, higher = (lr / 1.5).clamp_min(1e-5), (lr * 1.5).clamp_max(1e-2)
        lr.copy_(torch.where(kl > 2 * target, lower, torch.where(kl < target / 2, higher, lr)))

    def policy_kl(self, mb: TensorDictBase) -> torch.Tensor:
        """Mean KL(collecting policy || current policy) over ``mb``, Gaussians in closed form."""
        new = self.actor.get_dist(mb.select("observation")).base_dist
        mu0, sd0, mu1, sd1 = mb["loc"], mb["scale"], new.loc, new.scale
        return (torch.log(sd1 / sd0) + (sd0.square() + (mu0 - mu1).square()) / (2 * sd1.square()) - 0.5).sum(-1).mean()

    def step(self, losses: TensorDictBase, phase: str) -> None:
        """One gradient step on the ``loss_*`` entries of ``phase``; skipped (and counted) if the
        gradient is not finite, on every rank alike (the norm is taken after the all-reduce). The
        skip is decided on the device (fused Adam's ``found_inf``, as AMP's GradScaler uses it), so a
        step needs no host sync."""
        critic_keys = [k for k in losses.keys() if k in CRITIC_LOSS_KEYS]
        actor_keys = [k for k in losses.keys() if k.startswith("loss_") and k not in CRITIC_LOSS_KEYS]
        keys, optims, params = {
            "critic": (critic_keys, [self.critic_optim], self.critic_params),
            "actor": (actor_keys, [self.actor_optim], self.actor_params),
            "both": (
                critic_keys + actor_keys,
                [self.actor_optim, self.critic_optim],
                self.actor_params + self.critic_params,
            ),
        }[phase]
        total = sum(losses[k] for k in keys)
        for o in optims:
            o.zero_grad(set_to_none=True)
        total.backward()
        all_reduce_grads(params, self.dist)
        norm = torch.nn.utils.clip_grad_norm_(params, self.tcfg.max_grad_norm)
        bad = ~torch.isfinite(norm)
        self._skipped_steps += bad
        found_inf = bad.to(torch.float32)
        for o in optims:
            o.found_inf = found_inf  # fused Adam leaves weights, moments and step count alone where it is 1
            o.step()


def _loggable(losses: TensorDictBase, phase: str) -> dict[str, torch.Tensor]:
    """Loss-module outputs under stable names, whatever the algorithm calls them."""
    names = {
        "loss_objective": "loss/actor",
        "loss_actor": "loss/actor",
        "loss_critic": "loss/critic",
        "loss_value": "loss/critic",
        "clip_fraction": "policy/clip_fraction",
        "loss_symmetry": "loss/symmetry",
    }
    wanted = {"critic": ("loss/critic",), "actor": ("loss/actor", "policy/clip_fraction", "loss/symmetry")}.get(phase)
    out = {}
    for k, name in names.items():
        if k in losses.keys() and (wanted is None or name in wanted):
            out[name] = losses[k]
    return out


def _optim_state(optim: torch.optim.Optimizer) -> dict[str, Any]:
    """An optimizer's state dict with its learning rates as plain floats (the adaptive schedule's is a tensor)."""
    sd = optim.state_dict()
    sd["param_groups"] = [{**g, "lr": float(g["lr"])} for g in sd["param_groups"]]
    return sd
