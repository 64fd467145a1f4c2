"""The training loop of the paper's Fig. 1, from TorchRL parts.

1. Rollout generator: a ``torchrl.collectors.Collector`` steps the env (observation normalized by
   ``VecNorm``) with the stochastic actor for ``steps_per_env`` steps of every world.
2. Rollout sampler: the batch goes into a ``TensorDictReplayBuffer`` (``LazyTensorStorage`` on the
   training device, ``SamplerWithoutReplacement``), which hands out the minibatches of each epoch.
3. Policy trainer: GAE (or VPG's reward-to-go) then the loss module. By default the critic is
   trained first and the advantages recomputed with it before the actor's epochs (§3.1:
   "the critic is first trained because the training of policy π^A requires the latest version
   of π^C"); ``algo.update=joint`` is the usual joint PPO update.

Only rank 0 logs and writes checkpoints. Everything the loop reads comes in as plain values.
"""

from __future__ import annotations

import functools
import logging
import math
import os
import signal
import threading
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch
import yaml
from tensordict import TensorDictBase
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, SamplerWithoutReplacement, TensorDictReplayBuffer
from torchrl.envs import VecNorm
from torchrl.record.loggers import Logger
from tqdm import tqdm

from humanoid_rl.config import dataclass_from_dict, register_dataclass, resolve_device
from humanoid_rl.envs import resolve_num_envs
from humanoid_rl.envs.training import ObsNormConfig, build_train_env
from humanoid_rl.errors import ConfigError
from humanoid_rl.faults import kill_point

from .checkpoint import CheckpointError, check_compatible, load_checkpoint, save_checkpoint
from .distributed import DistInfo, all_reduce_grads, broadcast_params, init_distributed, max_over_ranks, mean_over_ranks
from .losses import CRITIC_LOSS_KEYS, AlgoConfig, compute_advantage, critic_loss, make_loss
from .networks import NetworkConfig, make_actor, make_critic

__all__ = ["EarlyStopConfig", "LoggerConfig", "TrainConfig", "Trainer", "make_loggers"]

log = logging.getLogger("humanoid_rl.train")

RETURN_WINDOW = 10  # iterations over which ended episodes' returns are averaged for progress


@register_dataclass
@dataclass(frozen=True)
class EarlyStopConfig:
    """Stop when the smoothed mean reward has not improved by ``min_delta`` for ``patience`` iterations."""

    patience: int = 500  # iterations; <= 0: never stop early
    min_delta: float = 0.002
    smoothing: float = 0.9  # exponential moving average of the iteration's mean reward


@dataclass(frozen=True)
class TrainConfig:
    max_iterations: int | str = "auto"  # auto: 30000 on a GPU (§3.1's cap), 60 on a CPU
    max_minutes: float | None = None  # stop (saving last.pt) once this invocation has trained this long
    steps_per_env: int = 24  # env steps of every world per iteration
    lr: float = 1e-3  # Adam (§4.2)
    lr_schedule: str = "constant"  # constant | linear (to 0 at max_iterations) | adaptive (on the KL)
    desired_kl: float = 0.01  # adaptive: the learning rate follows the KL of each actor step towards this
    max_grad_norm: float = 1.0
    checkpoint_every: int = 100  # iterations; the best by mean reward is kept besides
    log_every: int = 10  # iterations between lines in the text log
    progress: bool = True  # the progress bar
    resume: str | None = (
        None  # a run directory (or a checkpoint file) to continue; "auto": this run's own last.pt if any
    )
    init_policy: str | None = None  # a new run's actor and observation normalization start from this checkpoint's
    critic_warmup: int = 0  # iterations at a run's start in which only the critic learns (init_policy's fresh critic)
    evaluate: bool = False  # the entry point runs the walking test on best.pt afterwards
    walk_test_every: int = 0  # iterations between walking tests (eval.*) of the current actor during training; 0: none
    stop_after_walking: int | None = None  # stop this many iterations after the walking test first passed; None: don't
    compile_policy: bool = False  # the collector runs the actor through torch.compile (TorchRL's compile_policy)
    cudagraph_policy: bool = False  # ... or replays it as a CUDA graph (TorchRL's cudagraph_policy; CUDA only)
    compile_update: bool = False  # the update's losses and KL through torch.compile (forward and backward fused)
    stagger_episodes: bool = (
        True  # the first episodes end at random times, so the worlds' time-outs don't come together
    )
    early_stop: EarlyStopConfig = field(default_factory=EarlyStopConfig)
    obs_norm: ObsNormConfig = field(default_factory=ObsNormConfig)

    def __post_init__(self) -> None:
        if self.lr_schedule not in ("constant", "linear", "adaptive"):
            raise ConfigError(f"train.lr_schedule must be 'constant', 'linear' or 'adaptive', got {self.lr_schedule!r}")
        if not self.desired_kl > 0:
            raise ConfigError(f"train.desired_kl must be > 0, got {self.desired_kl}")
        if not (self.max_iterations == "auto" or (isinstance(self.max_iterations, int) and self.max_iterations >= 1)):
            raise ConfigError(f"train.max_iterations must be 'auto' or an int >= 1, got {self.max_iterations!r}")
        if self.max_minutes is not None and not self.max_minutes > 0:
            raise ConfigError(f"train.max_minutes must be > 0 or null, got {self.max_minutes!r}")
        if self.steps_per_env < 1:
            raise ConfigError(f"train.steps_per_env must be >= 1, got {self.steps_per_env}")
        if self.critic_warmup < 0:
            raise ConfigError(f"train.critic_warmup must be >= 0, got {self.critic_warmup}")
        if self.walk_test_every < 0:
            raise ConfigError(f"train.walk_test_every must be >= 0, got {self.walk_test_every}")
        if self.stop_after_walking is not None and (self.stop_after_walking < 0 or self.walk_test_every == 0):
            raise ConfigError(
                f"train.stop_after_walking must be null or >= 0 with train.walk_test_every > 0, got "
                f"{self.stop_after_walking} (walk_test_every={self.walk_test_every})"
            )


@dataclass(frozen=True)
class LoggerConfig:
    backends: tuple[str, ...] = ("tensorboard", "csv")  # and/or wandb
    project: str = "humanoid_rl"  # wandb project
    wandb_mode: str = "online"

    def __post_init__(self) -> None:
        bad = sorted(set(self.backends) - {"tensorboard", "csv", "wandb"})
        if bad:
            raise ConfigError(f"logger.backends: unknown {bad}; known: ['csv', 'tensorboard', 'wandb']")


# What the update reads of a batch once its advantages are computed: the losses' inputs, and the
# collecting policy's loc/scale for the adaptive learning rate's KL.
UPDATE_KEYS = ("observation", "action", "action_log_prob", "loc", "scale", "state_value", "advantage", "value_target")


def make_loggers(cfg: LoggerConfig, run_dir: Path, *, exp_name: str, config: dict) -> list[Logger]:
    out: list[Logger] = []
    for backend in cfg.backends:
        if backend == "tensorboard":
            from torchrl.record.loggers import TensorboardLogger

            out.append(TensorboardLogger(exp_name="tensorboard", log_dir=str(run_dir)))
        elif backend == "csv":
            from torchrl.record.loggers import CSVLogger

            out.append(CSVLogger(exp_name="csv", log_dir=str(run_dir)))
        else:
            try:
                from torchrl.record.loggers import WandbLogger

                out.append(WandbLogger(exp_name=exp_name, project=cfg.project, mode=cfg.wandb_mode, config=config))
            except ImportError as e:
                raise ImportError(
                    "logger.backends includes wandb, but wandb is not installed: pip install wandb"
                ) from e
    return out


class Trainer:
    """Builds everything from the resolved config (plain dict) and runs :meth:`train`."""

    def __init__(self, cfg: dict[str, Any], run_dir: str | Path) -> None:
        self.cfg, self.run_dir = cfg, Path(run_dir)
        device = self._init_device(str(cfg.get("device", "auto")))
        if not self.dist.is_main:
            log.setLevel(logging.WARNING)  # one voice: rank 0 reports
        self.algo = dataclass_from_dict(AlgoConfig, cfg["algo"], where="algo")
        self.tcfg = dataclass_from_dict(TrainConfig, cfg["train"], where="train")
        self.net_cfg = dataclass_from_dict(NetworkConfig, cfg["agent"], where="agent")
        self.log_cfg = dataclass_from_dict(LoggerConfig, cfg.get("logger"), where="logger")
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
        obs_dim = self.env.observation_spec["observation"].shape[-1]
        self.actor = make_actor(obs_dim, self.env.action_spec, self.net_cfg, device=device)
        self.critic = make_critic(
            obs_dim, self.net_cfg, value_scale=1.0 / max(1.0 - self.algo.gamma, 1e-3), device=device
        )
        broadcast_params([self.actor, self.critic], self.dist)
        self.autoreset = bool(self.base_env.cfg.autoreset)
        self.loss_module, self.estimator = make_loss(self.algo, self.actor, self.critic, auto_reset_env=self.autoreset)
        self._init_update()
        self.frames_per_batch = self.num_envs * self.tcfg.steps_per_env
        self.minibatch = max(1, self.frames_per_batch // self.algo.minibatches)
        self.buffer = TensorDictReplayBuffer(
            storage=LazyTensorStorage(self.frames_per_batch, device=self.device),
            sampler=SamplerWithoutReplacement(),
            batch_size=self.minibatch,
        )
        self.robot_id = {"name": cfg["robot"].get("name", "?"), "joint_names": list(self.base_env.sim.joint_names)}
        self.obs_dim, self.action_dim = obs_dim, self.env.action_spec.shape[-1]

        self._init_progress()
        self._start_or_resume()
        self.loggers: list[Logger] = self._open_loggers(cfg) if self.dist.is_main else []

    def _init_device(self, device: str) -> str:
        """The training device (``auto`` resolved; under torchrun, this rank's GPU) and the process group."""
        device = resolve_device(device)
        if device == "cuda":
            device = "cuda:0"
        self.dist: DistInfo = init_distributed(device)
        if self.dist.enabled and device.startswith("cuda"):
            device = f"cuda:{self.dist.local_rank}"
        self.device = torch.device(device)
        return device

    def _init_update(self) -> None:
        """The optimizers, the learning-rate schedule and the minibatch step's loss functions."""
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
            lam = (lambda it: max(0.0, 1.0 - it / self.max_iterations)) if linear else (lambda it: 1.0)
            self.schedulers = [torch.optim.lr_scheduler.LambdaLR(o, lam) for o in (self.actor_optim, self.critic_optim)]
        # the minibatch step's torch work outside the optimizer: the critic and actor losses and the
        # adaptive rate's KL, eager or compiled (torch.compile; backward through AOTAutograd)
        self._actor_loss = self.loss_module
        self._critic_loss = functools.partial(critic_loss, self.loss_module)
        self._kl = self._policy_kl
        if self.tcfg.compile_update:
            self._actor_loss, self._critic_loss, self._kl = (
                torch.compile(f) for f in (self._actor_loss, self._critic_loss, self._kl)
            )

    def _init_progress(self) -> None:
        """The progress state: what a checkpoint carries besides the weights."""
        self.iteration = 0  # completed iterations
        self.frames = 0
        self.best_reward = -math.inf
        self.best_iteration = 0
        self.ema: float | None = None
        self.ema_best = -math.inf
        self.since_improved = 0
        self._skipped_steps = torch.zeros((), dtype=torch.int64, device=self.device)  # counted on the device
        self.train_seconds = 0.0  # wall-clock of collecting and updating, over all invocations
        self.recent_episodes: list[tuple[float, float]] = []  # (sum of returns, count) per recent iteration
        self.episode_return = torch.zeros(self.num_envs, device=self.device)  # of each world's current episode
        self.episode_steps = torch.zeros(self.num_envs, device=self.device)
        self.resumed_from: str | None = None
        # the walking test during training (train.walk_test_every): set by the entry point, which
        # builds it from the evaluation layer; called as walk_test(actor, obs_norm_state) -> metrics
        self.walk_test: Callable[[Any, dict | None], dict[str, Any]] | None = None
        self.first_walking: dict[str, float] | None = None  # when the walking test was first passed

    def _start_or_resume(self) -> None:
        """Continue from ``train.resume``, or start afresh (from ``train.init_policy``'s actor if given)."""
        resume = self.tcfg.resume
        for stale in (self.run_dir / "checkpoints").glob(".*.tmp"):  # a write a killed run never finished
            log.info("removing %s, a checkpoint write that never finished", stale)
            stale.unlink(missing_ok=True)
        if resume == "auto":  # continue this run directory from its newest checkpoint, else start it
            resume = _newest_checkpoint(self.run_dir / "checkpoints")
        if resume:
            self._resume(resume)  # a continued run already holds what init_policy gave it
        elif list((self.run_dir / "checkpoints").glob("*.pt")):
            raise FileExistsError(  # never overwrite a user's checkpoints by starting afresh over them
                f"run directory {self.run_dir} already holds checkpoints: pass train.resume={self.run_dir} to continue "
                "that run, or choose another hydra.run.dir"
            )
        elif self.tcfg.init_policy:
            self._init_policy(self.tcfg.init_policy)

    def _open_loggers(self, cfg: dict[str, Any]) -> list[Logger]:
        """Rank 0 writes the config, the continued run's text log and the TorchRL loggers."""
        self.run_dir.mkdir(parents=True, exist_ok=True)
        # a resumed run keeps the config it started with and records the one it resumed with
        name = f"config_resumed_at_{self.iteration}.yaml" if self.resumed_from else "config.yaml"
        (self.run_dir / name).write_text(yaml.safe_dump(cfg, sort_keys=False))
        if self.resumed_from and not _logs_to(self.run_dir / "train.log"):
            # the continued run's lines also go to that run's own log (unless Hydra's job log is that file)
            handler = logging.FileHandler(self.run_dir / "train.log")
            handler.setFormatter(logging.Formatter("[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"))
            log.addHandler(handler)
            self._log_handler = handler
        loggers = make_loggers(self.log_cfg, self.run_dir, exp_name=self.run_dir.name, config=cfg)
        if self.resumed_from:
            _continue_logs(loggers, self.run_dir, self.iteration)
        return loggers

    # ------------------------------------------------------------------ checkpoints
    def state(self) -> dict[str, Any]:
        obs_norm = self._obs_norm()
        rng = {
            "torch": torch.get_rng_state(),
            "env": self.base_env.generator.get_state(),
            "sim": self.base_env.sim.generator.get_state(),
        }
        if self.device.type == "cuda":
            rng["cuda"] = torch.cuda.get_rng_state(self.device)
        return {
            "iteration": self.iteration,
            "frames": self.frames,
            "robot": self.robot_id,
            "obs_dim": self.obs_dim,
            "action_dim": self.action_dim,
            "algo": self.algo.name,
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "obs_norm": obs_norm.state_dict() if obs_norm is not None else None,
            "actor_optim": _optim_state(self.actor_optim),
            "critic_optim": _optim_state(self.critic_optim),
            "schedulers": [s.state_dict() for s in self.schedulers],
            "progress": {
                "best_reward": self.best_reward,
                "best_iteration": self.best_iteration,
                "ema": self.ema,
                "recent_episodes": [list(x) for x in self.recent_episodes],
                "ema_best": self.ema_best,
                "since_improved": self.since_improved,
                "skipped_updates": self.skipped_updates,
                "train_seconds": self.train_seconds,
                "first_walking": self.first_walking,
            },
            "rng": rng,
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
        check_compatible(
            ckpt, robot=self.robot_id, obs_dim=self.obs_dim, action_dim=self.action_dim, algo=self.algo.name
        )
        try:
            self.actor.load_state_dict(ckpt["actor"])
            self.critic.load_state_dict(ckpt["critic"])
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
            obs_norm = self._obs_norm()
            if obs_norm is not None and ckpt.get("obs_norm") is not None:
                obs_norm.load_state_dict(ckpt["obs_norm"])
        except (RuntimeError, KeyError, ValueError) as e:
            raise CheckpointError(
                f"checkpoint {ckpt['path']} does not fit this run's networks ({self.net_cfg}): {e}"
            ) from None
        p = ckpt["progress"]
        self.iteration, self.frames = int(ckpt["iteration"]), int(ckpt["frames"])
        self.best_reward, self.best_iteration = float(p["best_reward"]), int(p["best_iteration"])
        self.ema, self.ema_best = p["ema"], float(p["ema_best"])
        self.since_improved = int(p["since_improved"])
        self._skipped_steps.fill_(int(p["skipped_updates"]))
        self.recent_episodes = [tuple(x) for x in p["recent_episodes"]]
        self.train_seconds = float(p.get("train_seconds", 0.0))
        self.first_walking = p.get("first_walking")
        if self.dist.is_main:  # other ranks keep their own (seed + rank) streams
            rng = ckpt["rng"]
            torch.set_rng_state(rng["torch"].cpu())
            # the env's generators live on the training device: a CPU and a CUDA generator's states
            # differ in size, so a run continued on another kind of device starts new streams there
            gens = {"env": self.base_env.generator, "sim": self.base_env.sim.generator}
            if all(rng[k].numel() == g.get_state().numel() for k, g in gens.items()):
                for k, g in gens.items():
                    g.set_state(rng[k].cpu())  # generator states are CPU byte tensors
            else:
                log.warning(
                    "%s was saved on another kind of device: the env's random streams start afresh", ckpt["path"]
                )
            if "cuda" in rng and self.device.type == "cuda":
                torch.cuda.set_rng_state(rng["cuda"].cpu(), self.device)
        if Path(where).is_dir():
            self.run_dir = Path(where)  # keep writing into the run that is continued
        self.resumed_from = ckpt["path"]

    def _init_policy(self, where: str) -> None:
        """Start the actor and the observation normalization from a checkpoint's (a policy-only one,
        such as pretrained/ppo_walk.pt, or a run's); the critic, the optimizers and the progress
        start fresh, so ``train.critic_warmup`` iterations of critic-only updates usually come first."""
        ckpt = load_checkpoint(where, map_location=self.device)
        check_compatible(
            ckpt, robot=self.robot_id, obs_dim=self.obs_dim, action_dim=self.action_dim, algo=self.algo.name
        )
        try:
            self.actor.load_state_dict(ckpt["actor"])
            obs_norm = self._obs_norm()
            if obs_norm is not None and ckpt.get("obs_norm") is not None:
                obs_norm.load_state_dict(ckpt["obs_norm"])
        except (RuntimeError, KeyError, ValueError) as e:
            raise CheckpointError(
                f"train.init_policy: checkpoint {ckpt['path']} does not fit this run's actor ({self.net_cfg}): {e}"
            ) from None
        log.info(
            "actor and observation normalization from %s (its iteration %d); critic and optimizers start fresh",
            ckpt["path"],
            int(ckpt["iteration"]),
        )

    @property
    def skipped_updates(self) -> int:
        """Gradient steps skipped for a non-finite gradient (counted on the device, read here)."""
        return int(self._skipped_steps)

    def current_lr(self) -> float:
        return float(self.lr) if self.adaptive_lr else self.schedulers[0].get_last_lr()[0]

    def _obs_norm(self) -> VecNorm | None:
        for t in self.env.transform:
            if isinstance(t, VecNorm):
                return t
        return None

    # ------------------------------------------------------------------ the loop
    def train(self) -> dict[str, float]:
        """Run until ``max_iterations`` or the early stop; returns the last iteration's metrics."""
        if self.resumed_from:
            log.info("resumed from %s at iteration %d (%d frames)", self.resumed_from, self.iteration, self.frames)
        log.info(
            "training %s on %s: %d worlds x %d steps = %d frames per iteration, up to %d iterations; run dir %s",
            self.algo.name,
            self.device,
            self.num_envs,
            self.tcfg.steps_per_env,
            self.frames_per_batch,
            self.max_iterations,
            self.run_dir,
        )
        if self.iteration >= self.max_iterations:
            log.info("nothing to do: the checkpoint is at iteration %d >= train.max_iterations", self.iteration)
            return {}
        collector = self._collector()
        if self.tcfg.stagger_episodes:
            self.base_env.stagger_episodes()  # after the collector's reset: all worlds start at t = 0
        bar = tqdm(
            total=self.max_iterations,
            initial=self.iteration,
            disable=not (self.dist.is_main and self.tcfg.progress),
            desc=self.algo.name,
            unit="it",
            dynamic_ncols=True,
        )
        metrics: dict[str, float] = {}
        t_start = t_collect0 = time.perf_counter()
        with _StopOnSignal() as stop:
            try:
                metrics = self._run(collector, bar, t_start, t_collect0, stop)
            finally:
                bar.close()
                collector.shutdown()
        self._finish()
        if stop.signum is not None:
            raise SystemExit(128 + stop.signum)  # the shell's code for a job ended by that signal
        return metrics

    def _run(self, collector, bar, t_start: float, t_collect0: float, signals: _StopOnSignal) -> dict[str, float]:
        """The iterations: collect, update, log and checkpoint, until a stop (the last iteration, the time
        budget, the early stop, or SIGTERM / Ctrl-C at the end of the iteration they came in); returns
        the last iteration's metrics."""
        metrics: dict[str, float] = {}
        for batch in collector:
            kill_point("after_collect")
            t_update0 = time.perf_counter()
            metrics = self._batch_metrics(batch)
            metrics.update(self._update(batch))
            with warnings.catch_warnings():  # the actor's optimizer has not stepped during train.critic_warmup
                warnings.filterwarnings("ignore", message=r"Detected call of `lr_scheduler.step\(\)` before")
                for s in self.schedulers:
                    s.step()
            if self.device.type == "cuda":
                torch.cuda.synchronize(self.device)
            t_end = time.perf_counter()
            self.iteration += 1
            self.frames += self.frames_per_batch * self.dist.world_size
            self.train_seconds += t_end - t_collect0
            metrics.update(self._progress_metrics(t_collect0, t_update0, t_end))
            stop = self._bookkeeping(metrics)
            bar.update(1)
            bar.set_postfix(ret=f"{metrics['episode/return_mean']:.2f}", sps=f"{metrics['perf/env_steps_per_s']:,.0f}")
            budget = self.tcfg.max_minutes
            out_of_time = budget is not None and max_over_ranks(t_end - t_start, self.dist, self.device) >= 60 * budget
            if out_of_time:
                log.info(
                    "stopping at iteration %d: train.max_minutes=%g reached", self.iteration, self.tcfg.max_minutes
                )
            signalled = signals.signum is not None
            if self.dist.world_size > 1:  # every rank stops at the same iteration, whichever got the signal
                signalled = max_over_ranks(float(signalled), self.dist, self.device) > 0
            if signalled:
                log.warning("signalled at iteration %d: stopping with last.pt", self.iteration)
            if stop or out_of_time or self.iteration >= self.max_iterations or signalled:
                break
            t_collect0 = time.perf_counter()
        return metrics

    def _collector(self) -> Collector:
        """TorchRL's collector over the training env, with the actor as its policy."""
        return Collector(
            self.env,
            self.actor,
            frames_per_batch=self.frames_per_batch,
            total_frames=-1,
            device=self.device,
            storing_device=self.device,
            auto_register_policy_transforms=False,
            track_traj_ids=False,  # its bookkeeping asks done.any() every step (a host sync); unused here
            compile_policy=self.tcfg.compile_policy or None,
            cudagraph_policy=self.tcfg.cudagraph_policy or None,
        )

    def _progress_metrics(self, t_collect0: float, t_update0: float, t_end: float) -> dict[str, float]:
        """Timing, rate, progress and health of the iteration that just ended."""
        frames = self.frames_per_batch * self.dist.world_size
        return {
            "perf/collect_s": t_update0 - t_collect0,
            "perf/update_s": t_end - t_update0,
            "perf/env_steps_per_s": frames / (t_end - t_collect0),
            "train/lr": self.current_lr(),
            "train/frames": float(self.frames),
            "train/minutes": self.train_seconds / 60,
            "health/invalid_resets": float(self.base_env.invalid_resets),
            "health/invalid_actions": float(self.base_env.invalid_actions),
            "health/skipped_updates": float(self.skipped_updates),
        }

    def _finish(self) -> None:
        """The last checkpoint, the time to walk, and the continued run's log handler closed."""
        self.save("last.pt")
        if self.first_walking is not None:
            log.info(
                "time to walk: the walking test was first passed at iteration %(iteration)d, "
                "%(frames)d frames, %(train_minutes).1f min of training",
                self.first_walking,
            )
        if getattr(self, "_log_handler", None) is not None:
            log.removeHandler(self._log_handler)
            self._log_handler.close()
            self._log_handler = None

    def _bookkeeping(self, m: dict[str, float]) -> bool:
        """Log, checkpoint, and decide on the early stop (the same decision on every rank).

        Progress is judged by the mean return of the episodes that ended in the last
        ``RETURN_WINDOW`` iterations, not the per-step reward: with reference-state resets a
        world that falls is put back on the clip, where the per-step reward is high, so the
        per-step mean can rise when the policy falls more.
        """
        self.recent_episodes = (self.recent_episodes + [(m.pop("_return_sum"), m["episode/count"])])[-RETURN_WINDOW:]
        total, count = (sum(x) for x in zip(*self.recent_episodes, strict=True))
        if count == 0:
            m["episode/return_mean"] = self.ema if self.ema is not None else 0.0
        else:
            m["episode/return_mean"] = total / count
        reward = m["episode/return_mean"]
        if reward > self.best_reward:
            self.best_reward, self.best_iteration = reward, self.iteration
            self.save("best.pt")
        es = self.tcfg.early_stop
        self.ema = reward if self.ema is None else es.smoothing * self.ema + (1 - es.smoothing) * reward
        if self.ema > self.ema_best + es.min_delta:
            self.ema_best, self.since_improved = self.ema, 0
        else:
            self.since_improved += 1
        m["episode/return_smoothed"], m["episode/return_best"] = self.ema, self.best_reward
        every = self.tcfg.walk_test_every
        if self.walk_test is not None and every > 0 and self.iteration % every == 0:
            m.update(self._walking_test())
        for lg in self.loggers:
            for k, v in m.items():
                lg.log_scalar(k, v, step=self.iteration)
        if self.iteration % self.tcfg.checkpoint_every == 0:
            self.save(f"iter_{self.iteration:06d}.pt")
            self.save("last.pt")
        if self.dist.is_main and (self.iteration % self.tcfg.log_every == 0 or self.iteration == 1):
            log.info(
                "iter %d/%d | episode return %.2f (best %.2f @ %d), length %.2f s, %.1f falls/min | step reward %.3f | "
                "actor %.4g critic %.4g | %s env-steps/s (collect %.2f s, update %.2f s)",
                self.iteration,
                self.max_iterations,
                reward,
                self.best_reward,
                self.best_iteration,
                m["episode/length_s"],
                m["episode/falls_per_min"],
                m["reward/mean"],
                m.get("loss/actor", math.nan),
                m["loss/critic"],
                f"{m['perf/env_steps_per_s']:,.0f}",
                m["perf/collect_s"],
                m["perf/update_s"],
            )
        after = self.tcfg.stop_after_walking
        if (
            after is not None
            and self.first_walking is not None
            and self.iteration >= self.first_walking["iteration"] + after
        ):
            log.info(
                "stopping at iteration %d: train.stop_after_walking=%d after the first pass", self.iteration, after
            )
            return True
        if es.patience > 0 and self.since_improved >= es.patience:
            log.info(
                "early stop at iteration %d: the smoothed mean reward has not improved for %d iterations",
                self.iteration,
                es.patience,
            )
            return True
        return False

    def _walking_test(self) -> dict[str, float]:
        """The walking test of the current actor (see ``walk_test``); a pass saves ``walking.pt``."""
        t0 = time.perf_counter()
        obs_norm = self._obs_norm()
        r = self.walk_test(self.actor, obs_norm.state_dict() if obs_norm is not None else None)
        kill_point("walking_test")
        nan = lambda v: math.nan if v is None else float(v)  # noqa: E731  (None: every robot fell before settling)
        out = {
            "walk/passed": float(r["walking"]),
            "walk/fall_rate": float(r["fall_rate"]),
            "walk/velocity_error": nan(r["velocity_error"]),
            "walk/cycle_velocity_error": nan(r.get("cycle_velocity_error")),
            "walk/heading_error_deg": nan(r["heading_error_deg"]),
            "walk/test_s": time.perf_counter() - t0,
        }
        if r["walking"]:
            if self.first_walking is None:
                self.first_walking = {
                    "iteration": self.iteration,
                    "frames": self.frames,
                    "train_minutes": self.train_seconds / 60,
                    # the test's own figures at that pass (bench/time_to_walk.py tabulates them)
                    **{k.removeprefix("walk/"): v for k, v in out.items() if k != "walk/passed"},
                }
            self.save("walking.pt")  # the latest iteration that passed
        log.info(
            "walking test at iteration %d: %s | fall rate %.3f, velocity error %.3f m/s (stride-averaged %.3f), "
            "heading error %.1f deg (%.1f s)%s",
            self.iteration,
            "WALKING" if r["walking"] else "not walking",
            out["walk/fall_rate"],
            out["walk/velocity_error"],
            out["walk/cycle_velocity_error"],
            out["walk/heading_error_deg"],
            out["walk/test_s"],
            ""
            if self.first_walking is None
            else " | first passed at iteration {iteration}, after {train_minutes:.1f} min of training".format(
                **self.first_walking
            ),
        )
        return out

    @torch.no_grad()
    def _batch_metrics(self, batch: TensorDictBase) -> dict[str, float]:
        nxt = batch["next"]
        done = nxt["done"].squeeze(-1)  # (N, T)
        reward = nxt["reward"].squeeze(-1)
        ended_return, ended_steps = torch.zeros((), device=self.device), torch.zeros((), device=self.device)
        for t in range(done.shape[1]):  # episodes run across iterations: carry each world's sums
            self.episode_return += reward[:, t]
            self.episode_steps += 1
            d = done[:, t]
            ended_return += (self.episode_return * d).sum()
            ended_steps += (self.episode_steps * d).sum()
            self.episode_return = torch.where(d, torch.zeros_like(self.episode_return), self.episode_return)
            self.episode_steps = torch.where(d, torch.zeros_like(self.episode_steps), self.episode_steps)
        n_done = done.sum()
        ended = n_done.clamp_min(1)
        info = nxt["info"]  # NaN at done steps under the env's auto-reset: nanmean
        vals = {
            "reward/mean": reward.mean(),
            "episode/count": n_done.float(),
            "episode/return": ended_return / ended,
            "_return_sum": ended_return,
            "episode/falls_per_min": (nxt["terminated"].squeeze(-1) & done).sum()
            / (done.numel() * self.base_env.dt / 60),
            "episode/length_s": ended_steps / ended * self.base_env.dt,
            "episode/fall_rate": (nxt["terminated"].squeeze(-1) & done).sum() / ended,
            "info/velocity_error": info["velocity_error"].nanmean(),
            "info/heading_error_abs": info["heading_error"].abs().nanmean(),
        }
        for name in nxt["reward_terms"].keys():
            vals[f"reward/{name}"] = nxt["reward_terms", name].nanmean()  # NaN at done steps under auto-reset
        keys = list(vals)
        stacked = mean_over_ranks(torch.stack([v.float() for v in vals.values()]), self.dist).tolist()
        return dict(zip(keys, stacked, strict=True))

    # ------------------------------------------------------------------ the update
    def _update(self, batch: TensorDictBase) -> dict[str, float]:
        algo = self.algo
        if self.autoreset:  # done steps' next observations are NaN: GAE multiplies their value by 0
            batch.set(("next", "observation"), torch.nan_to_num(batch.get(("next", "observation"))))
        action = batch.get("action")
        if not torch.isfinite(action).all():  # one sync an iteration; true only for a broken policy output
            # the env held such a world at its offset pose (action 0): learn from what was applied
            bad = ~torch.isfinite(action).all(-1)
            batch.set("action", torch.where(bad[..., None], torch.zeros_like(action), action))
            with torch.no_grad():
                applied = self.actor.get_dist(batch.select("observation")).log_prob(batch.get("action"))
            batch.set("action_log_prob", torch.where(bad, applied, batch.get("action_log_prob")))
        compute_advantage(algo, self.estimator, batch)
        value, target = batch["state_value"], batch["value_target"]
        explained = 1 - (target - value).var() / target.var().clamp_min(1e-8)
        old_log_prob = batch["action_log_prob"].clone()
        sums: dict[str, torch.Tensor] = {}
        if self.iteration < self.tcfg.critic_warmup:  # the actor stays as it is while a fresh critic learns it
            self._epochs(batch, sums, phase="critic")
        elif algo.update == "critic_first":
            self._epochs(batch, sums, phase="critic")
            compute_advantage(algo, self.estimator, batch)  # with the critic just trained
            self._epochs(batch, sums, phase="actor")
        else:
            for epoch in range(algo.epochs):
                if epoch:
                    compute_advantage(algo, self.estimator, batch)
                self._epochs(batch, sums, phase="both", epochs=1)
        with torch.no_grad():
            flat = batch.reshape(-1)
            dist = self.actor.get_dist(flat.select("observation"))
            new_log_prob = dist.log_prob(flat["action"])
            kl = (old_log_prob.reshape(-1) - new_log_prob).mean()
            entropy = dist.entropy().mean()
            std = dist.base_dist.scale.mean()  # IndependentNormal over the action dimensions
        out = {k: v for k, v in sums.items()}
        out.update(
            {"critic/explained_variance": explained, "policy/kl": kl, "policy/entropy": entropy, "policy/std": std}
        )
        keys = list(out)
        return dict(
            zip(
                keys,
                torch.stack([torch.as_tensor(v, dtype=torch.float32).reshape(()) for v in out.values()]).tolist(),
                strict=True,
            )
        )

    def _epochs(self, batch: TensorDictBase, sums: dict, *, phase: str, epochs: int | None = None) -> None:
        self.buffer.empty()
        self.buffer.extend(batch.reshape(-1).select(*UPDATE_KEYS))  # each key costs an index op per minibatch
        n_steps, acc = 0, {}
        for _ in range(self.algo.epochs if epochs is None else epochs):
            for _ in range(self.algo.minibatches):
                mb = self.buffer.sample()
                if phase != "critic" and self.tcfg.lr_schedule == "adaptive":
                    self._adapt_lr(mb)  # before the loss, which may write the current policy's loc/scale into mb
                losses = self._critic_loss(mb) if phase == "critic" else self._actor_loss(mb)
                self._step(losses, phase)
                for k, v in _loggable(losses, phase).items():
                    acc[k] = acc.get(k, 0.0) + v.detach()
                n_steps += 1
        for k, v in acc.items():
            sums[k] = v / n_steps

    @torch.no_grad()
    def _adapt_lr(self, mb: TensorDictBase) -> None:
        """The adaptive schedule of rsl_rl (the legged-robot PPO of legged_gym): the KL between the
        policy that collected ``mb`` and the current one, Gaussian in closed form; the learning rate
        of both optimizers is divided by 1.5 when it is over twice ``train.desired_kl``, multiplied
        by 1.5 when under half of it, within [1e-5, 1e-2]. All on the device (``self.lr``, the tensor
        both optimizers read): no host sync."""
        kl = mean_over_ranks(self._kl(mb), self.dist)  # every rank takes the same step
        lr, target = self.lr, self.tcfg.desired_kl
        lower, higher = (lr / 1.5).clamp_min(1e-5), (lr * 1.5).clamp_max(1e-2)
        lr.copy_(torch.where(kl > 2 * target, lower, torch.where(kl < target / 2, higher, lr)))

    def _policy_kl(self, mb: TensorDictBase) -> torch.Tensor:
        """Mean KL(collecting policy || current policy) over ``mb``, Gaussians in closed form."""
        new = self.actor.get_dist(mb.select("observation")).base_dist
        mu0, sd0, mu1, sd1 = mb["loc"], mb["scale"], new.loc, new.scale
        return (torch.log(sd1 / sd0) + (sd0.square() + (mu0 - mu1).square()) / (2 * sd1.square()) - 0.5).sum(-1).mean()

    def _step(self, losses: TensorDictBase, phase: str) -> None:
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


def _newest_checkpoint(folder: Path) -> str | None:
    """The training checkpoint of the highest iteration in ``folder`` (``last.pt``, ``iter_*.pt``, or the
    ``best.pt`` a run killed before its first ``last.pt`` leaves), or None if it holds none."""
    newest, best = None, -1
    for path in sorted(folder.glob("*.pt")):
        try:
            ckpt = load_checkpoint(path)
        except CheckpointError as e:
            log.warning("train.resume=auto passes over %s: %s", path, e)
            continue
        if ckpt.get("kind", "training") == "training" and int(ckpt["iteration"]) > best:
            newest, best = str(path), int(ckpt["iteration"])
    return newest


def _continue_logs(loggers: list[Logger], run_dir: Path, iteration: int) -> None:
    """A run continued at ``iteration`` logs one row per iteration, as if never stopped: the rows a stopped
    run wrote after its last checkpoint are dropped (CSV), or hidden (TensorBoard's purge_step)."""
    for path in (run_dir / "csv" / "scalars").rglob("*.csv"):
        keep = []
        for line in path.read_text().splitlines():
            step, _, value = line.partition(",")
            try:  # a row a killed run left half-written is dropped too
                if int(step) <= iteration and value:
                    float(value)
                    keep.append(line)
            except ValueError:
                continue
        path.write_text("".join(f"{line}\n" for line in keep))
    for lg in loggers:
        if type(lg).__name__ == "TensorboardLogger":
            from torch.utils.tensorboard import SummaryWriter

            log_dir = lg.experiment.log_dir
            lg.experiment.close()
            lg.experiment = SummaryWriter(log_dir=log_dir, purge_step=iteration + 1)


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


def _loggable(losses: TensorDictBase, phase: str) -> dict[str, torch.Tensor]:
    """Loss-module outputs under stable names, whatever the algorithm calls them."""
    names = {
        "loss_objective": "loss/actor",
        "loss_actor": "loss/actor",
        "loss_critic": "loss/critic",
        "loss_value": "loss/critic",
        "clip_fraction": "policy/clip_fraction",
    }
    wanted = {"critic": ("loss/critic",), "actor": ("loss/actor", "policy/clip_fraction")}.get(phase)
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


def _logs_to(path: Path) -> bool:
    """Whether a file handler of this module's logger or its ancestors already writes ``path``."""
    target = os.path.abspath(path)
    logger: logging.Logger | None = log
    while logger is not None:
        if any(isinstance(h, logging.FileHandler) and h.baseFilename == target for h in logger.handlers):
            return True
        logger = logger.parent if logger.propagate else None
    return False
