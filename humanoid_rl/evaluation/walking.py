"""The walking test: the paper's "Walking?" column (Table 2) as a measurement.

Every world runs one episode of ``seconds`` with the deterministic policy (the Gaussian's mean)
under the training randomization and a fixed command. A world that falls stays fallen: its
episode ends at its first fall (no reset).

Metrics (means over worlds; tracking and imitation errors over the steps where the robot is up,
tracking errors after the first ``settle_s`` seconds, while it turns towards the command):

- ``fall_rate``: fraction of episodes with a fall; ``mean_survival_s``: time to the first fall
  (``seconds`` when none).
- ``velocity_error`` [m/s]: mean |c - v_xy| (commanded minus actual planar base velocity).
- ``cycle_velocity_error`` [m/s]: mean |c - d/T|, d the base's planar displacement over the last
  clip period T: the tracking error of the stride-averaged velocity, without the within-stride
  sway that ``velocity_error`` also counts. Reported, not one of the criteria.
- ``heading_error_deg``: mean |facing - commanded direction|.
- ``joint_rmse_rad``: RMS of joint angle minus the clip's; ``end_effector_error_m``: mean
  distance of the end effectors from the clip's, relative to the base in each one's heading frame.
- A metric with no samples (every robot fell before ``settle_s``) is ``None``.
- ``cost_of_transport``: sum |tau * qdot| dt / (m g d), the mechanical work of the joints per
  weight and planar distance d, per world while up, averaged over worlds that moved > 0.1 m.

``walking`` is true when ``fall_rate <= max_fall_rate``, ``velocity_error <= max_velocity_error``
and ``heading_error_deg <= max_heading_error_deg`` (by default 5%, 0.15 m/s, 15 degrees).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import torch
from torchrl.envs import TransformedEnv
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp
from torchrl.modules import ProbabilisticActor

from humanoid_rl.config import dataclass_from_dict
from humanoid_rl.errors import ConfigError

__all__ = ["WalkingCriteria", "run_walking_test", "walking_test_env_changes"]

GRAVITY = 9.81


@dataclass(frozen=True)
class WalkingCriteria:
    max_fall_rate: float = 0.05
    max_velocity_error: float = 0.15  # m/s
    max_heading_error_deg: float = 15.0
    settle_s: float = 3.0  # tracking errors count after this long


EVAL_KEYS = ("episodes", "seconds", "command", "reset_mode", "seed", "output", "criteria", "course")


def walking_test_env_changes(eval_cfg: dict[str, Any]) -> tuple[dict[str, Any], WalkingCriteria]:
    """From the ``eval`` config section: the changes the test makes to the training env (a fixed
    command, episodes long enough, no auto-reset) and its criteria; unknown keys are named."""
    unknown = sorted(set(eval_cfg) - set(EVAL_KEYS))
    if unknown:
        raise ConfigError(f"unknown key(s) {unknown} in config section 'eval'; known keys: {sorted(EVAL_KEYS)}")
    criteria = dataclass_from_dict(WalkingCriteria, eval_cfg.get("criteria"), where="eval.criteria")
    env_changes: dict[str, Any] = {
        "command": {"fixed": list(eval_cfg["command"]), "resample_s": 0.0},
        "episode_s": float(eval_cfg["seconds"]) + 1.0,
        "autoreset": False,  # a robot that falls stays down: its episode ends at its first fall
    }
    if eval_cfg.get("reset_mode"):
        env_changes["reset_mode"] = eval_cfg["reset_mode"]
    return env_changes, criteria


@torch.no_grad()
def run_walking_test(
    env: TransformedEnv,
    actor: ProbabilisticActor,
    *,
    seconds: float,
    criteria: WalkingCriteria = WalkingCriteria(),
    seed: int = 0,
    trace_world: int = 0,
    stop_when_failed: bool = False,
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Returns ``(metrics, trace)``; ``trace`` holds world ``trace_world``'s time series (for figures).

    ``stop_when_failed``: end the test once it can no longer pass (looked at every second): more
    worlds have fallen than ``criteria.max_fall_rate`` allows (falls only add up), or the velocity or
    heading error is over its limit even if the rest of the test were perfect. The verdict is the
    same, and a policy that falls or wanders costs a fraction of the test. The metrics are then those
    of the seconds run (``stopped_at_s``; None when the test ran to its end)."""
    base = env.base_env
    steps = int(round(seconds / base.dt))
    check = max(1, int(round(1.0 / base.dt)))
    env.set_seed(seed)
    td = env.reset()
    sums = _Sums(base, steps, settle=int(round(criteria.settle_s / base.dt)))
    trace: dict[str, list] = {k: [] for k in TRACE_KEYS}
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(steps):
            td = env.step(actor(td))
            info = td["next", "info"]
            sums.add(i, info)
            for k in TRACE_KEYS:
                trace[k].append(info[k][trace_world].cpu())
            td = step_mdp(td)
            if stop_when_failed and (i + 1) % check == 0 and sums.failed(criteria):
                break
    metrics = {**sums.metrics(seconds), "command": base.command[0].tolist(), "criteria": asdict(criteria)}
    metrics["walking"] = bool(
        metrics["fall_rate"] <= criteria.max_fall_rate
        and metrics["velocity_error"] is not None
        and metrics["velocity_error"] <= criteria.max_velocity_error
        and metrics["heading_error_deg"] <= criteria.max_heading_error_deg
    )
    sim = base.sim
    out_trace = {k: torch.stack(v).numpy() for k, v in trace.items()}
    out_trace["t"] = np.arange(1, sums.steps_run + 1) * base.dt
    out_trace["joint_lower"], out_trace["joint_upper"] = sim.joint_lower.cpu().numpy(), sim.joint_upper.cpu().numpy()
    out_trace["survival_s"] = np.array(float(sums.survival[trace_world].item() * base.dt))
    out_trace["joint_names"] = np.array(sim.joint_names)  # a str array: loads without pickle
    return metrics, out_trace


TRACE_KEYS = ("joint_pos", "joint_torque", "heading", "command_heading", "base_vel_xy", "command", "root_pos")


class _Sums:
    """Per world, over the test's steps: whether it is still up, when it fell, and the sums of the
    metrics (module docstring) while it is up."""

    def __init__(self, base, steps: int, *, settle: int) -> None:
        n, dev = base.batch_size[0], base.device
        self.base, self.steps, self.settle = base, steps, settle
        self.steps_run = 0
        self.start_xy = base.sim.root_pos[:, :2].clone()
        self.last_xy = self.start_xy.clone()
        self.up = torch.ones(n, dtype=torch.bool, device=dev)
        self.survival = torch.full((n,), float(steps), device=dev)
        z = lambda: torch.zeros(n, device=dev)  # noqa: E731
        self.vel, self.head, self.track_n = z(), z(), z()
        self.jsq, self.ee, self.imit_n, self.work = z(), z(), z(), z()
        self.cyc, self.cyc_n = z(), z()
        # planar base positions of the last K steps (one clip period), oldest first at slot (i + 1) % K
        period = float(base.ref.period_of(base.clip_index[:1])[0])  # of the clip the command picked
        self.cycle = max(1, int(round(period / base.dt)))
        self.ring = self.start_xy.unsqueeze(0).repeat(self.cycle, 1, 1)  # slot 0 holds the start, "step -1"

    def add(self, i: int, info) -> None:
        """Step ``i``'s info (the env's ``("next", "info")``)."""
        dt, fell = self.base.dt, info["fallen"] | info["invalid"]
        self.steps_run = i + 1
        self.survival = torch.where(self.up & fell, torch.full_like(self.survival, float(i)), self.survival)
        self.up = self.up & ~fell
        w = self.up.float()
        if i >= self.settle:
            self.vel += w * info["velocity_error"]
            self.head += w * info["heading_error"].abs()
            self.track_n += w
        self.jsq += w * (info["joint_pos"] - info["ref_joint_pos"]).square().mean(-1)
        self.ee += w * (info["ee_pos"] - info["ref_ee_pos"]).norm(dim=-1).mean(-1)
        self.imit_n += w
        self.work += w * (info["joint_torque"] * info["joint_vel"]).abs().sum(-1) * dt
        self.last_xy = torch.where(self.up[:, None], info["root_pos"][:, :2], self.last_xy)
        xy, slot = info["root_pos"][:, :2], (i + 1) % self.cycle
        if i >= self.settle and i >= self.cycle - 1:  # the window [i - K, i] is whole; up now means up all along it
            self.cyc += w * (self.base.command - (xy - self.ring[slot]) / (self.cycle * dt)).norm(dim=-1)
            self.cyc_n += w
        self.ring[slot] = xy

    def failed(self, criteria: WalkingCriteria) -> bool:
        """Whether the test can no longer pass, whatever the steps left bring (one host sync): more worlds
        have fallen than ``max_fall_rate`` allows, or the velocity or heading error summed so far is
        over its limit even if every world still up tracked perfectly to the end (the errors are >= 0,
        so the final mean is at least the sum so far over the most samples it can still have)."""
        n = self.base.batch_size[0]
        left = self.steps - max(self.steps_run, self.settle)  # tracked steps still to come
        most = self.track_n.sum() + self.up.float().sum() * left
        bounds = torch.stack([(~self.up).sum().float(), self.vel.sum() / most, self.head.sum() / most])
        falls, vel, head = bounds.tolist()
        return (
            falls > criteria.max_fall_rate * n
            or vel > criteria.max_velocity_error
            or math.degrees(head) > criteria.max_heading_error_deg
        )

    def metrics(self, seconds: float) -> dict[str, Any]:
        """The test's metrics over the steps run (those of the module docstring)."""
        dt, n = self.base.dt, self.base.batch_size[0]
        survival = torch.minimum(self.survival, torch.tensor(float(self.steps_run), device=self.survival.device))
        safe = lambda a, b: (a.sum() / b.sum()).item() if b.sum() > 0 else None  # noqa: E731  (None: never up then)
        distance = (self.last_xy - self.start_xy).norm(dim=-1)
        moved = distance > 0.1
        cot = self.work / (self.base.sim.world_mass * GRAVITY * distance.clamp_min(1e-6))
        return {
            "episodes": n,
            "seconds": seconds,
            "fall_rate": (~self.up).float().mean().item(),
            "mean_survival_s": (survival * dt).mean().item(),
            "velocity_error": safe(self.vel, self.track_n),
            "cycle_velocity_error": safe(self.cyc, self.cyc_n),
            "heading_error_deg": _maybe(math.degrees, safe(self.head, self.track_n)),
            "joint_rmse_rad": _maybe(math.sqrt, safe(self.jsq, self.imit_n)),
            "end_effector_error_m": safe(self.ee, self.imit_n),
            "cost_of_transport": cot[moved].mean().item() if moved.any() else None,
            "mean_distance_m": distance.mean().item(),
            "mean_speed_m_s": (distance / (survival * dt).clamp_min(dt)).mean().item(),
            "stopped_at_s": None if self.steps_run == self.steps else self.steps_run * dt,
        }


def _maybe(f, x):
    return None if x is None else f(x)
