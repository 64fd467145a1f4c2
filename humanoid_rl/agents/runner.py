"""The training loop of the paper's Fig. 1, from TorchRL parts: the runner that owns it.

1. Rollout generator: a ``torchrl.collectors.Collector`` steps the env (observation normalized by
   ``VecNorm``; ``envs/training.py`` builds it) with the stochastic actor for ``steps_per_env``
   steps of every world.
2. Rollout sampler and policy trainer: :class:`~humanoid_rl.agents.update.PolicyUpdate` (the
   replay buffer, GAE, the losses' epochs and minibatches, the learning rate).
3. The runner (here): iterations until a stop (the cap, ``train.max_minutes``, the early stop,
   ``train.stop_after_walking``, SIGTERM / Ctrl-C), the progress it is judged by
   (:mod:`~humanoid_rl.agents.progress`), checkpoints and resume
   (:mod:`~humanoid_rl.agents.checkpoint`), logs (:mod:`~humanoid_rl.agents.logs`) and the walking
   test during training.

Only rank 0 logs and writes checkpoints. Everything the loop reads comes in as plain values.
"""

from __future__ import annotations

import logging
import signal
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch
from torchrl.collectors import Collector
from torchrl.envs import VecNorm
from tqdm import tqdm

from humanoid_rl.config import dataclass_from_dict, resolve_device
from humanoid_rl.envs import resolve_num_envs
from humanoid_rl.envs.training import build_train_env, obs_norm_of
from humanoid_rl.errors import ConfigError
from humanoid_rl.faults import kill_point

from .checkpoint import (
    CheckpointError,
    check_compatible,
    checkpoint_to_resume,
    load_checkpoint,
    restore_rng,
    rng_state,
    save_checkpoint,
)
from .config import TrainConfig
from .distributed import DistInfo, broadcast_params, init_distributed, max_over_ranks
from .logs import LoggerConfig, RunLogs, log_iteration, log_time_to_walk, log_walking_test
from .losses import AlgoConfig
from .networks import NetworkConfig, make_actor, make_critic
from .progress import Progress
from .update import PolicyUpdate

__all__ = ["Trainer"]

log = logging.getLogger("humanoid_rl.train")


class Trainer:
    """Builds everything from the resolved config (plain dict) and runs :meth:`train`."""

    def __init__(self, cfg: dict[str, Any], run_dir: str | Path) -> None:
        self.cfg, self.run_dir = cfg, Path(run_dir)
        self.device, self.dist = training_device(str(cfg.get("device", "auto")))
        device = str(self.device)
        if not self.dist.is_main:
            log.setLevel(logging.WARNING)  # one voice: rank 0 reports
        self.algo = dataclass_from_dict(AlgoConfig, cfg["algo"], where="algo")
        self.tcfg = dataclass_from_dict(TrainConfig, cfg["train"], where="train")
        self.net_cfg = dataclass_from_dict(NetworkConfig, cfg["agent"], where="agent")
        log_cfg = dataclass_from_dict(LoggerConfig, cfg.get("logger"), where="logger")
        on_gpu = self.device.type == "cuda"
        if self.tcfg.cudagraph_policy and not on_gpu:
            raise ConfigError(f"train.cudagraph_policy=true needs a CUDA device; this run is on {self.device}")
        self.num_envs = resolve_num_envs(cfg["env"].get("num_envs", "auto"), device)
        mi = self.tcfg.max_iterations
        self.max_iterations = (30000 if on_gpu else 60) if mi == "auto" else int(mi)
        self.seed = int(cfg.get("seed", 0)) + self.dist.rank
        torch.manual_seed(self.seed)

        self.env = build_train_env(
            cfg, num_envs=self.num_envs, device=device, obs_norm=self.tcfg.obs_norm, seed=self.seed
        )
        self.base_env = self.env.base_env
        self.obs_dim = self.env.observation_spec["observation"].shape[-1]
        self.action_dim = self.env.action_spec.shape[-1]
        self.actor = make_actor(self.obs_dim, self.env.action_spec, self.net_cfg, device=device)
        gamma_scale = 1.0 / max(1.0 - self.algo.gamma, 1e-3)
        self.critic = make_critic(self.obs_dim, self.net_cfg, value_scale=gamma_scale, device=device)
        broadcast_params([self.actor, self.critic], self.dist)
        self.frames_per_batch = self.num_envs * self.tcfg.steps_per_env
        self.policy_update = PolicyUpdate(self.algo, self.tcfg, self.actor, self.critic, self.env, dist=self.dist,
            frames_per_batch=self.frames_per_batch, max_iterations=self.max_iterations, device=self.device)  # fmt: skip
        self.robot_id = {"name": cfg["robot"].get("name", "?"), "joint_names": list(self.base_env.sim.joint_names)}
        self.progress = Progress(self.num_envs, device=self.device)
        self.resumed_from: str | None = None
        # the walking test during training (train.walk_test_every): set by the entry point, which
        # builds it from the evaluation layer; called as walk_test(actor, obs_norm_state) -> metrics
        self.walk_test: Callable[[Any, dict | None], dict[str, Any]] | None = None
        self._start_or_resume()
        resumed_at = self.progress.iteration if self.resumed_from else None
        self.logs = RunLogs(log_cfg, self.run_dir, cfg, resumed_at=resumed_at) if self.dist.is_main else None

    def _start_or_resume(self) -> None:
        """Continue from ``train.resume``, or start afresh (from ``train.init_policy``'s actor if given)."""
        resume = checkpoint_to_resume(self.run_dir / "checkpoints", self.tcfg.resume)
        if resume:
            self._resume(resume)  # a continued run already holds what init_policy gave it
        elif self.tcfg.init_policy:
            ckpt = load_checkpoint(self.tcfg.init_policy, map_location=self.device)
            self._load_actor(ckpt, what="train.init_policy")
            log.info(
                "actor and observation normalization from %s (its iteration %d); critic and optimizers start fresh",
                ckpt["path"],
                int(ckpt["iteration"]),
            )

    # ------------------------------------------------------------------ checkpoints
    def state(self) -> dict[str, Any]:
        obs_norm = self.obs_norm()
        return {
            "iteration": self.progress.iteration,
            "frames": self.progress.frames,
            "robot": self.robot_id,
            "obs_dim": self.obs_dim,
            "action_dim": self.action_dim,
            "algo": self.algo.name,
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "obs_norm": obs_norm.state_dict() if obs_norm is not None else None,
            **self.policy_update.state_dict(),
            "progress": {**self.progress.state_dict(), "skipped_updates": self.policy_update.skipped_updates},
            "rng": rng_state(self._generators(), self.device),
            "config": self.cfg,
        }

    def save(self, name: str) -> Path | None:
        if not self.dist.is_main:
            return None
        return save_checkpoint(self.run_dir / "checkpoints" / name, self.state())

    def _resume(self, where: str) -> None:
        ckpt = load_checkpoint(where, map_location=self.device)
        if ckpt.get("kind", "training") != "training":
            raise CheckpointError(
                f"checkpoint {ckpt['path']} holds a policy alone (no critic, optimizers or progress); "
                "training resumes only from a run's own checkpoints"
            )
        self._load_actor(ckpt, what="train.resume")
        try:
            self.critic.load_state_dict(ckpt["critic"])
            self.policy_update.load_state_dict(ckpt, skipped_updates=int(ckpt["progress"]["skipped_updates"]))
        except (RuntimeError, KeyError, ValueError) as e:
            raise CheckpointError(
                f"train.resume: checkpoint {ckpt['path']} does not fit this run's critic or optimizers: {e}"
            ) from None
        self.progress.load_state_dict(ckpt)
        if self.dist.is_main:  # other ranks keep their own (seed + rank) streams
            restore_rng(ckpt["rng"], self._generators(), self.device, where=ckpt["path"])
        if Path(where).is_dir():
            self.run_dir = Path(where)  # keep writing into the run that is continued
        self.resumed_from = ckpt["path"]

    def _load_actor(self, ckpt: dict[str, Any], *, what: str) -> None:
        """A checkpoint's actor and observation normalization into this run's (``train.init_policy``: a
        policy-only one such as pretrained/ppo_walk.pt, or a run's; the critic, the optimizers and the
        progress then start fresh, so ``train.critic_warmup`` iterations of critic-only updates usually
        come first)."""
        check_compatible(
            ckpt, robot=self.robot_id, obs_dim=self.obs_dim, action_dim=self.action_dim, algo=self.algo.name
        )
        try:
            self.actor.load_state_dict(ckpt["actor"])
            obs_norm = self.obs_norm()
            if obs_norm is not None and ckpt.get("obs_norm") is not None:
                obs_norm.load_state_dict(ckpt["obs_norm"])
        except (RuntimeError, KeyError, ValueError) as e:
            raise CheckpointError(
                f"{what}: checkpoint {ckpt['path']} does not fit this run's actor ({self.net_cfg}): {e}"
            ) from None

    def _generators(self) -> dict[str, torch.Generator]:
        return {"env": self.base_env.generator, "sim": self.base_env.sim.generator}

    def obs_norm(self) -> VecNorm | None:
        return obs_norm_of(self.env)

    # ------------------------------------------------------------------ the loop
    def train(self) -> dict[str, float]:
        """Run until ``max_iterations`` or a stop; returns the last iteration's metrics."""
        p = self.progress
        if self.resumed_from:
            log.info("resumed from %s at iteration %d (%d frames)", self.resumed_from, p.iteration, p.frames)
        shape = f"{self.num_envs} worlds x {self.tcfg.steps_per_env} steps = {self.frames_per_batch} frames"
        log.info("training %s on %s: %s per iteration, up to %d iterations; run dir %s", self.algo.name,
                 self.device, shape, self.max_iterations, self.run_dir)  # fmt: skip
        if p.iteration >= self.max_iterations:
            log.info("nothing to do: the checkpoint is at iteration %d >= train.max_iterations", p.iteration)
            return {}
        collector = make_collector(self.env, self.actor, self.frames_per_batch, device=self.device, train=self.tcfg)
        if self.tcfg.stagger_episodes:
            self.base_env.stagger_episodes()  # after the collector's reset: all worlds start at t = 0
        show = self.dist.is_main and self.tcfg.progress
        bar = tqdm(total=self.max_iterations, initial=p.iteration, disable=not show, desc=self.algo.name, unit="it")
        metrics: dict[str, float] = {}
        with _StopOnSignal() as signals:
            try:
                metrics = self._run(collector, bar, signals)
            finally:
                bar.close()
                collector.shutdown()
        self._finish()
        if signals.signum is not None:
            raise SystemExit(128 + signals.signum)  # the shell's code for a job ended by that signal
        return metrics

    def _run(self, collector: Collector, bar: tqdm, signals: _StopOnSignal) -> dict[str, float]:
        """The iterations: collect, update, log and checkpoint, until a stop (the last iteration, the time
        budget, the early stop, or SIGTERM / Ctrl-C at the end of the iteration they came in)."""
        metrics: dict[str, float] = {}
        p = self.progress
        t_start = t_collect0 = time.perf_counter()
        for batch in collector:
            kill_point("after_collect")
            t_update0 = time.perf_counter()
            metrics = p.batch_metrics(batch, dt=self.base_env.dt, dist=self.dist)
            metrics.update(self.policy_update.run(batch, iteration=p.iteration))
            if self.device.type == "cuda":
                torch.cuda.synchronize(self.device)
            t_end = time.perf_counter()
            p.iteration += 1
            p.frames += self.frames_per_batch * self.dist.world_size
            p.train_seconds += t_end - t_collect0
            metrics.update(self._health(t_collect0, t_update0, t_end))
            stop = self._bookkeeping(metrics)
            bar.update(1)
            bar.set_postfix(ret=f"{metrics['episode/return_mean']:.2f}", sps=f"{metrics['perf/env_steps_per_s']:,.0f}")
            budget = self.tcfg.max_minutes
            out_of_time = budget is not None and max_over_ranks(t_end - t_start, self.dist, self.device) >= 60 * budget
            if out_of_time:
                log.info("stopping at iteration %d: train.max_minutes=%g reached", p.iteration, budget)
            signalled = signals.signum is not None
            if self.dist.world_size > 1:  # every rank stops at the same iteration, whichever got the signal
                signalled = max_over_ranks(float(signalled), self.dist, self.device) > 0
            if signalled:
                log.warning("signalled at iteration %d: stopping with last.pt", p.iteration)
            if stop or out_of_time or p.iteration >= self.max_iterations or signalled:
                break
            t_collect0 = time.perf_counter()
        return metrics

    def _health(self, t_collect0: float, t_update0: float, t_end: float) -> dict[str, float]:
        """Timing, rate, progress and health of the iteration that just ended."""
        env = self.base_env
        return {
            "perf/collect_s": t_update0 - t_collect0,
            "perf/update_s": t_end - t_update0,
            "perf/env_steps_per_s": self.frames_per_batch * self.dist.world_size / (t_end - t_collect0),
            "train/lr": self.policy_update.current_lr(),
            "train/frames": float(self.progress.frames),
            "train/minutes": self.progress.train_seconds / 60,
            "health/invalid_resets": float(env.invalid_resets),
            "health/invalid_actions": float(env.invalid_actions),
            "health/skipped_updates": float(self.policy_update.skipped_updates),
        }

    def _bookkeeping(self, m: dict[str, float]) -> str | None:
        """Fold the iteration into the progress, test walking when due, log and checkpoint; returns why
        the run should stop now (the same on every rank), or None."""
        p, it = self.progress, self.progress.iteration
        if p.record_return(m):
            self.save("best.pt")
        p.smooth(m, self.tcfg.early_stop)
        every = self.tcfg.walk_test_every
        if self.walk_test is not None and every > 0 and it % every == 0:
            m.update(self._walking_test())
        if self.logs is not None:
            self.logs.scalars(m, step=it)
        if it % self.tcfg.checkpoint_every == 0:
            self.save(f"iter_{it:06d}.pt")
            self.save("last.pt")
        if self.dist.is_main and (it % self.tcfg.log_every == 0 or it == 1):
            log_iteration(m, iteration=it, max_iterations=self.max_iterations, best=(p.best_reward, p.best_iteration))
        stop = p.stop_reason(self.tcfg.early_stop, stop_after_walking=self.tcfg.stop_after_walking)
        if stop:
            log.info(stop)
        return stop

    def _walking_test(self) -> dict[str, float]:
        """The walking test of the current actor (see ``walk_test``); a pass saves ``walking.pt``."""
        t0 = time.perf_counter()
        obs_norm = self.obs_norm()
        r = self.walk_test(self.actor, obs_norm.state_dict() if obs_norm is not None else None)
        kill_point("walking_test")
        out = self.progress.walking_test(r, seconds=time.perf_counter() - t0)
        if r["walking"]:
            self.save("walking.pt")  # the latest iteration that passed
        log_walking_test(out, iteration=self.progress.iteration, first=self.progress.first_walking)
        return out

    def _finish(self) -> None:
        """The last checkpoint, the time to walk, and the continued run's log handler closed."""
        self.save("last.pt")
        log_time_to_walk(self.progress.first_walking)
        if self.logs is not None:
            self.logs.close()


def training_device(device: str) -> tuple[torch.device, DistInfo]:
    """The training device (``auto`` resolved; under torchrun, this rank's GPU) and the process group."""
    device = resolve_device(device)
    if device == "cuda":
        device = "cuda:0"
    dist = init_distributed(device)
    if dist.enabled and device.startswith("cuda"):
        device = f"cuda:{dist.local_rank}"
    return torch.device(device), dist


def make_collector(env, actor, frames_per_batch: int, *, device: torch.device, train: TrainConfig) -> Collector:
    """The rollout generator: TorchRL's collector over the training env, with the actor as its policy."""
    return Collector(
        env,
        actor,
        frames_per_batch=frames_per_batch,
        total_frames=-1,
        device=device,
        storing_device=device,
        auto_register_policy_transforms=False,
        track_traj_ids=False,  # its bookkeeping asks done.any() every step (a host sync); unused here
        compile_policy=train.compile_policy or None,
        cudagraph_policy=train.cudagraph_policy or None,
    )


class _StopOnSignal:
    """While training, the first SIGTERM or SIGINT (Ctrl-C) asks the run to stop at the end of the
    iteration under way, so that its last checkpoint and its logs agree; a second one interrupts at
    once (the checkpoints on disk stay whole: their writes are atomic). Only the main thread can set
    signal handlers; elsewhere the signals keep their usual effect."""

    def __enter__(self) -> _StopOnSignal:
        self.signum: int | None = None
        self.previous: dict[int, Any] = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGTERM, signal.SIGINT):
                self.previous[sig] = signal.signal(sig, self._on_signal)
        return self

    def _on_signal(self, signum, frame) -> None:
        if self.signum is not None:
            raise KeyboardInterrupt
        self.signum = signum

    def __exit__(self, *exc) -> None:
        for sig, handler in self.previous.items():
            signal.signal(sig, handler)
