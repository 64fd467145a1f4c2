"""What a run writes besides checkpoints: TorchRL's loggers (TensorBoard, CSV, wandb), the text log's
lines, and a continued run's logs made to read as if it had never stopped.

Only rank 0 logs: the runner makes its :class:`RunLogs` there alone.
"""

from __future__ import annotations

import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from torchrl.record.loggers import Logger

from humanoid_rl.errors import ConfigError

__all__ = ["LoggerConfig", "RunLogs", "log_iteration", "log_time_to_walk", "log_walking_test", "make_loggers"]

log = logging.getLogger("humanoid_rl.train")


@dataclass(frozen=True)
class LoggerConfig:
    backends: tuple[str, ...] = ("tensorboard", "csv")  # and/or wandb
    project: str = "humanoid_rl"  # wandb project
    wandb_mode: str = "online"

    def __post_init__(self) -> None:
        bad = sorted(set(self.backends) - {"tensorboard", "csv", "wandb"})
        if bad:
            raise ConfigError(f"logger.backends: unknown {bad}; known: ['csv', 'tensorboard', 'wandb']")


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


class RunLogs:
    """A run directory's config files, TorchRL loggers and, for a continued run, its own ``train.log``."""

    def __init__(self, cfg: LoggerConfig, run_dir: Path, config: dict[str, Any], *, resumed_at: int | None) -> None:
        run_dir.mkdir(parents=True, exist_ok=True)
        # a resumed run keeps the config it started with and records the one it resumed with
        name = f"config_resumed_at_{resumed_at}.yaml" if resumed_at is not None else "config.yaml"
        (run_dir / name).write_text(yaml.safe_dump(config, sort_keys=False))
        self.handler: logging.FileHandler | None = None
        if resumed_at is not None and not _logs_to(run_dir / "train.log"):
            # the continued run's lines also go to that run's own log (unless Hydra's job log is that file)
            self.handler = logging.FileHandler(run_dir / "train.log")
            self.handler.setFormatter(logging.Formatter("[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"))
            log.addHandler(self.handler)
        self.loggers = make_loggers(cfg, run_dir, exp_name=run_dir.name, config=config)
        if resumed_at is not None:
            _continue_logs(self.loggers, run_dir, resumed_at)

    def scalars(self, m: dict[str, float], step: int) -> None:
        for lg in self.loggers:
            for k, v in m.items():
                lg.log_scalar(k, v, step=step)

    def close(self) -> None:
        """Stop writing the continued run's ``train.log`` (the loggers flush as they go)."""
        if self.handler is not None:
            log.removeHandler(self.handler)
            self.handler.close()
            self.handler = None


def log_iteration(m: dict[str, float], *, iteration: int, max_iterations: int, best: tuple[float, int]) -> None:
    """The text log's line of one iteration."""
    log.info(
        "iter %d/%d | episode return %.2f (best %.2f @ %d), length %.2f s, %.1f falls/min | step reward %.3f | "
        "actor %.4g critic %.4g | %s env-steps/s (collect %.2f s, update %.2f s)",
        iteration,
        max_iterations,
        m["episode/return_mean"],
        *best,
        m["episode/length_s"],
        m["episode/falls_per_min"],
        m["reward/mean"],
        m.get("loss/actor", math.nan),
        m["loss/critic"],
        f"{m['perf/env_steps_per_s']:,.0f}",
        m["perf/collect_s"],
        m["perf/update_s"],
    )


def log_walking_test(out: dict[str, float], *, iteration: int, first: dict[str, float] | None) -> None:
    """The text log's line of an in-training walking test (``out``: its ``walk/*`` metrics)."""
    stopped = out.get("walk/stopped_at_s", math.nan)
    verdict = "WALKING" if out["walk/passed"] else "not walking"
    if math.isfinite(stopped):
        verdict += f" (it could no longer pass by {stopped:.0f} s of the test: ended there)"
    log.info(
        "walking test at iteration %d: %s | fall rate %.3f, velocity error %.3f m/s (stride-averaged %.3f), "
        "heading error %.1f deg (%.1f s)%s",
        iteration,
        verdict,
        out["walk/fall_rate"],
        out["walk/velocity_error"],
        out["walk/cycle_velocity_error"],
        out["walk/heading_error_deg"],
        out["walk/test_s"],
        ""
        if first is None
        else " | first passed at iteration {iteration}, after {train_minutes:.1f} min of training".format(**first),
    )


def log_time_to_walk(first: dict[str, float] | None) -> None:
    """The text log's line of when the walking test was first passed (none if it never was)."""
    if first is not None:
        log.info(
            "time to walk: the walking test was first passed at iteration %(iteration)d, "
            "%(frames)d frames, %(train_minutes).1f min of training",
            first,
        )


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


def _logs_to(path: Path) -> bool:
    """Whether a file handler of this module's logger or its ancestors already writes ``path``."""
    target = os.path.abspath(path)
    logger: logging.Logger | None = log
    while logger is not None:
        if any(isinstance(h, logging.FileHandler) and h.baseFilename == target for h in logger.handlers):
            return True
        logger = logger.parent if logger.propagate else None
    return False
