"""How a run is doing: the episodes that ended in each batch, the best return so far, the smoothed
return the early stop watches, and when the walking test was first passed.

Progress is judged by the mean return of the episodes that ended in the last ``RETURN_WINDOW``
iterations, not the per-step reward: with reference-state resets a world that falls is put back on
the clip, where the per-step reward is high, so the per-step mean can rise when the policy falls
more. :meth:`Progress.state_dict` is what a checkpoint carries of it, under ``progress``.
"""

from __future__ import annotations

import math
from typing import Any

import torch
from tensordict import TensorDictBase

from .config import EarlyStopConfig
from .distributed import DistInfo, mean_over_ranks

__all__ = ["RETURN_WINDOW", "Progress"]

RETURN_WINDOW = 10  # iterations over which ended episodes' returns are averaged for progress


class Progress:
    """The counters of one run (iterations, frames, training time) and the figures it is judged by."""

    def __init__(self, num_envs: int, *, device: torch.device) -> None:
        self.iteration = 0  # completed iterations
        self.frames = 0
        self.best_reward = -math.inf
        self.best_iteration = 0
        self.ema: float | None = None
        self.ema_best = -math.inf
        self.since_improved = 0
        self.train_seconds = 0.0  # wall-clock of collecting and updating, over all invocations
        self.recent_episodes: list[tuple[float, float]] = []  # (sum of returns, count) per recent iteration
        self.first_walking: dict[str, float] | None = None  # when the walking test was first passed
        self.episode_return = torch.zeros(num_envs, device=device)  # of each world's current episode
        self.episode_steps = torch.zeros(num_envs, device=device)

    def state_dict(self) -> dict[str, Any]:
        return {
            "best_reward": self.best_reward,
            "best_iteration": self.best_iteration,
            "ema": self.ema,
            "recent_episodes": [list(x) for x in self.recent_episodes],
            "ema_best": self.ema_best,
            "since_improved": self.since_improved,
            "train_seconds": self.train_seconds,
            "first_walking": self.first_walking,
        }

    def load_state_dict(self, ckpt: dict[str, Any]) -> None:
        """From a training checkpoint (its ``iteration``, ``frames`` and ``progress``)."""
        p = ckpt["progress"]
        self.iteration, self.frames = int(ckpt["iteration"]), int(ckpt["frames"])
        self.best_reward, self.best_iteration = float(p["best_reward"]), int(p["best_iteration"])
        self.ema, self.ema_best = p["ema"], float(p["ema_best"])
        self.since_improved = int(p["since_improved"])
        self.recent_episodes = [tuple(x) for x in p["recent_episodes"]]
        self.train_seconds = float(p.get("train_seconds", 0.0))
        self.first_walking = p.get("first_walking")

    @torch.no_grad()
    def batch_metrics(self, batch: TensorDictBase, *, dt: float, dist: DistInfo) -> dict[str, float]:
        """The batch's reward, its ended episodes (returns carried across iterations per world), falls,
        tracking errors and reward terms, averaged over ranks. ``_return_sum`` is for :meth:`record`."""
        nxt = batch["next"]
        done = nxt["done"].squeeze(-1)  # (N, T)
        reward = nxt["reward"].squeeze(-1)
        zero = torch.zeros((), device=reward.device)
        ended_return, ended_steps = zero.clone(), zero.clone()
        for t in range(done.shape[1]):
            self.episode_return += reward[:, t]
            self.episode_steps += 1
            d = done[:, t]
            ended_return += (self.episode_return * d).sum()
            ended_steps += (self.episode_steps * d).sum()
            self.episode_return = torch.where(d, torch.zeros_like(self.episode_return), self.episode_return)
            self.episode_steps = torch.where(d, torch.zeros_like(self.episode_steps), self.episode_steps)
        n_done = done.sum()
        ended = n_done.clamp_min(1)
        fell = (nxt["terminated"].squeeze(-1) & done).sum()
        info = nxt["info"]  # NaN at done steps under the env's auto-reset: nanmean
        vals = {
            "reward/mean": reward.mean(),
            "episode/count": n_done.float(),
            "episode/return": ended_return / ended,
            "_return_sum": ended_return,
            "episode/falls_per_min": fell / (done.numel() * dt / 60),
            "episode/length_s": ended_steps / ended * dt,
            "episode/fall_rate": fell / ended,
            "info/velocity_error": info["velocity_error"].nanmean(),
            "info/heading_error_abs": info["heading_error"].abs().nanmean(),
        }
        for name in nxt["reward_terms"].keys():
            vals[f"reward/{name}"] = nxt["reward_terms", name].nanmean()  # NaN at done steps under auto-reset
        stacked = mean_over_ranks(torch.stack([v.float() for v in vals.values()]), dist).tolist()
        return dict(zip(vals, stacked, strict=True))

    def record_return(self, m: dict[str, float]) -> bool:
        """Fold an iteration's ended episodes in (``episode/return_mean`` is added to ``m``); returns
        whether its return is the best so far."""
        self.recent_episodes = (self.recent_episodes + [(m.pop("_return_sum"), m["episode/count"])])[-RETURN_WINDOW:]
        total, count = (sum(x) for x in zip(*self.recent_episodes, strict=True))
        if count == 0:
            m["episode/return_mean"] = self.ema if self.ema is not None else 0.0
        else:
            m["episode/return_mean"] = total / count
        best = m["episode/return_mean"] > self.best_reward
        if best:
            self.best_reward, self.best_iteration = m["episode/return_mean"], self.iteration
        return best

    def smooth(self, m: dict[str, float], es: EarlyStopConfig) -> None:
        """The smoothed return the early stop watches (``episode/return_smoothed`` and ``_best`` into ``m``)."""
        reward = m["episode/return_mean"]
        self.ema = reward if self.ema is None else es.smoothing * self.ema + (1 - es.smoothing) * reward
        if self.ema > self.ema_best + es.min_delta:
            self.ema_best, self.since_improved = self.ema, 0
        else:
            self.since_improved += 1
        m["episode/return_smoothed"], m["episode/return_best"] = self.ema, self.best_reward

    def walking_test(self, r: dict[str, Any], *, seconds: float) -> dict[str, float]:
        """A walking test's result as metrics (``walk/*``); its first pass is kept in ``first_walking``."""
        nan = lambda v: math.nan if v is None else float(v)  # noqa: E731  (None: every robot fell before settling)
        out = {
            "walk/passed": float(r["walking"]),
            "walk/fall_rate": float(r["fall_rate"]),
            "walk/velocity_error": nan(r["velocity_error"]),
            "walk/cycle_velocity_error": nan(r.get("cycle_velocity_error")),
            "walk/heading_error_deg": nan(r["heading_error_deg"]),
            "walk/test_s": seconds,
            "walk/stopped_at_s": nan(r.get("stopped_at_s")),  # the test ended once it had failed (NaN: it ran out)
        }
        if r["walking"] and self.first_walking is None:
            self.first_walking = {
                "iteration": self.iteration,
                "frames": self.frames,
                "train_minutes": self.train_seconds / 60,
                # the test's own figures at that pass (bench/time_to_walk.py tabulates them)
                **{k.removeprefix("walk/"): v for k, v in out.items() if k != "walk/passed"},
            }
        return out

    def stop_reason(self, es: EarlyStopConfig, *, stop_after_walking: int | None) -> str | None:
        """Why the run should stop now (``train.stop_after_walking``, the early stop), as a log line, or None."""
        after = stop_after_walking
        walked = self.first_walking is not None and self.iteration >= self.first_walking["iteration"] + (after or 0)
        if after is not None and walked:
            return f"stopping at iteration {self.iteration}: train.stop_after_walking={after} after the first pass"
        if es.patience > 0 and self.since_improved >= es.patience:
            return (
                f"early stop at iteration {self.iteration}: the smoothed mean reward has not improved for "
                f"{es.patience} iterations"
            )
        return None
