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
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Returns ``(metrics, trace)``; ``trace`` holds world ``trace_world``'s time series (for figures)."""
    base = env.base_env
    sim, n, dt = base.sim, base.batch_size[0], base.dt
    steps = int(round(seconds / dt))
    settle = int(round(criteria.settle_s / dt))
    env.set_seed(seed)
    td = env.reset()
    start_xy = sim.root_pos[:, :2].clone()
    up = torch.ones(n, dtype=torch.bool, device=base.device)
    survival = torch.full((n,), float(steps), device=base.device)
    z = lambda: torch.zeros(n, device=base.device)  # noqa: E731
    vel_sum, head_sum, track_n = z(), z(), z()
    jsq_sum, ee_sum, imit_n, work = z(), z(), z(), z()
    last_xy = start_xy.clone()
    # planar base positions of the last K steps (one clip period), oldest first at slot (i + 1) % K
    cycle = max(1, int(round(float(base.ref.period_of(base.clip_index[:1])[0]) / dt)))  # of the clip the command picked
    ring = start_xy.unsqueeze(0).repeat(cycle, 1, 1)  # slot 0 holds the start, "step -1"
    cyc_sum, cyc_n = z(), z()
    keys = ("joint_pos", "joint_torque", "heading", "command_heading", "base_vel_xy", "command", "root_pos")
    trace: dict[str, list] = {k: [] for k in keys}
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for i in range(steps):
            td = env.step(actor(td))
            info = td["next", "info"]
            fell = info["fallen"] | info["invalid"]
            survival = torch.where(up & fell, torch.full_like(survival, float(i)), survival)
            up = up & ~fell
            w = up.float()
            if i >= settle:
                vel_sum += w * info["velocity_error"]
                head_sum += w * info["heading_error"].abs()
                track_n += w
            jsq_sum += w * (info["joint_pos"] - info["ref_joint_pos"]).square().mean(-1)
            ee_sum += w * (info["ee_pos"] - info["ref_ee_pos"]).norm(dim=-1).mean(-1)
            imit_n += w
            work += w * (info["joint_torque"] * info["joint_vel"]).abs().sum(-1) * dt
            last_xy = torch.where(up[:, None], info["root_pos"][:, :2], last_xy)
            xy, slot = info["root_pos"][:, :2], (i + 1) % cycle
            if i >= settle and i >= cycle - 1:  # the window [i - K, i] is whole; up now means up all along it
                cyc_sum += w * (base.command - (xy - ring[slot]) / (cycle * dt)).norm(dim=-1)
                cyc_n += w
            ring[slot] = xy
            for k in keys:
                trace[k].append(info[k][trace_world].cpu())
            td = step_mdp(td)
    fallen = survival < steps
    safe = lambda a, b: (a.sum() / b.sum()).item() if b.sum() > 0 else None  # noqa: E731  (None: never up then)
    distance = (last_xy - start_xy).norm(dim=-1)
    moved = distance > 0.1
    cot = work / (sim.world_mass * GRAVITY * distance.clamp_min(1e-6))
    metrics: dict[str, Any] = {
        "episodes": n,
        "seconds": seconds,
        "fall_rate": fallen.float().mean().item(),
        "mean_survival_s": (survival * dt).mean().item(),
        "velocity_error": safe(vel_sum, track_n),
        "cycle_velocity_error": safe(cyc_sum, cyc_n),
        "heading_error_deg": _maybe(math.degrees, safe(head_sum, track_n)),
        "joint_rmse_rad": _maybe(math.sqrt, safe(jsq_sum, imit_n)),
        "end_effector_error_m": safe(ee_sum, imit_n),
        "cost_of_transport": cot[moved].mean().item() if moved.any() else None,
        "mean_distance_m": distance.mean().item(),
        "mean_speed_m_s": (distance / (survival * dt).clamp_min(dt)).mean().item(),
        "command": base.command[0].tolist(),
        "criteria": asdict(criteria),
    }
    metrics["walking"] = bool(
        metrics["fall_rate"] <= criteria.max_fall_rate
        and metrics["velocity_error"] is not None
        and metrics["velocity_error"] <= criteria.max_velocity_error
        and metrics["heading_error_deg"] <= criteria.max_heading_error_deg
    )
    out_trace = {k: torch.stack(v).numpy() for k, v in trace.items()}
    out_trace["t"] = np.arange(1, steps + 1) * dt
    out_trace["joint_lower"], out_trace["joint_upper"] = sim.joint_lower.cpu().numpy(), sim.joint_upper.cpu().numpy()
    out_trace["survival_s"] = np.array(float(survival[trace_world].item() * dt))
    out_trace["joint_names"] = np.array(sim.joint_names)  # a str array: loads without pickle
    return metrics, out_trace


def _maybe(f, x):
    return None if x is None else f(x)
