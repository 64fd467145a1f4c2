"""The steering test: a course of commands that change mid-episode.

A course (``conf/course/<name>.yaml``) is a list of segments, each held for ``seconds``: a speed
(m/s, or ``slow`` / ``fast`` for the lowest and highest training speed, ``env.command.speed_range``)
and a turn (degrees, left > 0) of the commanded direction relative to the previous segment's
(a speed of 0 is a stop: it keeps the direction for the next segment, and counts no heading). The
first segment's direction is the robot's start heading (world +x). Every world runs the course once
with the deterministic policy under the training randomization; a world that falls stays fallen.

Metrics, in the walking test's shape (``metrics.json``), plus one entry per segment:

- ``fall_rate``, ``mean_survival_s``: as the walking test's.
- ``velocity_error`` [m/s] and ``heading_error_deg``: means over the steps of every segment after
  its first ``settle_s`` seconds (the time to follow the change is not counted; it is reported).
- per segment: the command, its errors after settling, ``settle_s_mean`` (mean time after the
  change until the heading error first falls within ``criteria.max_heading_error_deg`` and the
  velocity error within ``criteria.max_velocity_error``; a world that does not settle within the
  segment counts its whole length) and ``unsettled`` (the fraction of worlds up at the end of the
  segment that never settled); ``mean_turn_settle_s``: the settle time averaged over the turns.

``walking`` (here: the course is followed) is true when the walking test's three criteria hold for
these numbers. A new command reaches the policy one policy step (1/60 s) after it changes.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import torch
import yaml
from torchrl.envs import TransformedEnv
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp
from torchrl.modules import ProbabilisticActor

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.errors import ConfigError

from .walking import WalkingCriteria

__all__ = ["Course", "CourseSegment", "load_course", "run_course"]

COURSE_DIR = PROJECT_ROOT / "conf" / "course"


@dataclass(frozen=True)
class CourseSegment:
    seconds: float
    speed: float | str  # m/s, or "slow" / "fast": the training's lowest / highest command speed
    turn_deg: float = 0.0  # the commanded direction's change from the previous segment's, left > 0

    def speed_mps(self, speed_range: tuple[float, float]) -> float:
        return {"slow": speed_range[0], "fast": speed_range[1]}.get(self.speed, self.speed)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Course:
    name: str
    segments: tuple[CourseSegment, ...]
    settle_s: float = 2.0  # seconds after each change that the errors do not count

    @property
    def seconds(self) -> float:
        return sum(s.seconds for s in self.segments)


def load_course(name: str | Path) -> Course:
    """A course by name (``conf/course/<name>.yaml``) or path; errors name the file and the entry."""
    path = Path(name)
    if path.suffix not in (".yaml", ".yml"):
        path = COURSE_DIR / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in COURSE_DIR.glob("*.yaml"))
        raise ConfigError(f"eval.course: no course '{name}' ({path} not found); courses in {COURSE_DIR}: {known}")
    data = yaml.safe_load(path.read_text()) or {}
    unknown = sorted(set(data) - {"settle_s", "segments"})
    if unknown or not isinstance(data.get("segments"), list) or not data["segments"]:
        raise ConfigError(
            f"{path}: expected 'segments' (a non-empty list) and optionally 'settle_s'; unknown keys {unknown}"
        )
    segments = []
    for i, seg in enumerate(data["segments"]):
        where = f"{path}: segments[{i}]"
        if (
            not isinstance(seg, dict)
            or set(seg) - {"seconds", "speed", "turn_deg"}
            or not {"seconds", "speed"} <= set(seg)
        ):
            raise ConfigError(f"{where}: expected {{seconds, speed[, turn_deg]}}, got {seg!r}")
        speed = seg["speed"]
        if not (speed in ("slow", "fast") or (isinstance(speed, (int, float)) and speed >= 0)):
            raise ConfigError(f"{where}: speed must be a number >= 0 (m/s), 'slow' or 'fast', got {speed!r}")
        if not (isinstance(seg["seconds"], (int, float)) and seg["seconds"] > 0):
            raise ConfigError(f"{where}: seconds must be > 0, got {seg['seconds']!r}")
        segments.append(
            CourseSegment(
                float(seg["seconds"]),
                speed if isinstance(speed, str) else float(speed),
                float(seg.get("turn_deg", 0.0)),
            )
        )
    course = Course(path.stem, tuple(segments), float(data.get("settle_s", 2.0)))
    if any(course.settle_s >= s.seconds for s in course.segments):
        raise ConfigError(f"{path}: settle_s={course.settle_s} must be shorter than every segment")
    return course


@torch.no_grad()
def run_course(
    env: TransformedEnv,
    actor: ProbabilisticActor,
    course: Course,
    *,
    speed_range: tuple[float, float],
    criteria: WalkingCriteria = WalkingCriteria(),
    seed: int = 0,
) -> dict[str, Any]:
    base = env.base_env
    env.set_seed(seed)
    td = env.reset()
    start_xy = base.sim.root_pos[:, :2].clone()
    run = _Run(base, course.seconds)
    heading, segments = 0.0, []
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for k, seg in enumerate(course.segments):
            heading += math.radians(seg.turn_deg)
            td, record = run.segment(env, actor, td, seg, heading, seg.speed_mps(speed_range), course, criteria)
            segments.append({"index": k, **record})
    turns = [s["settle_s_mean"] for s in segments if s["turn_deg"] != 0]
    distance = (base.sim.root_pos[:, :2] - start_xy).norm(dim=-1)
    metrics: dict[str, Any] = {
        "course": course.name,
        "episodes": base.batch_size[0],
        "seconds": course.seconds,
        "fall_rate": (run.survival < course.seconds).float().mean().item(),
        "mean_survival_s": run.survival.mean().item(),
        "velocity_error": (run.vel / run.count).item() if run.count > 0 else None,
        "heading_error_deg": math.degrees((run.head / run.head_count).item()) if run.head_count > 0 else None,
        "mean_turn_settle_s": sum(turns) / len(turns) if turns else None,
        "mean_distance_m": distance.mean().item(),
        "settle_s": course.settle_s,
        "criteria": asdict(criteria),
        "segments": segments,
    }
    metrics["walking"] = bool(
        metrics["fall_rate"] <= criteria.max_fall_rate
        and metrics["velocity_error"] is not None
        and metrics["velocity_error"] <= criteria.max_velocity_error
        and (metrics["heading_error_deg"] is None or metrics["heading_error_deg"] <= criteria.max_heading_error_deg)
    )
    return metrics


class _Run:
    """The course so far, per world: whether it is up, when it fell, and the errors summed over segments."""

    def __init__(self, base, seconds: float) -> None:
        n, dev = base.batch_size[0], base.device
        self.base, self.t = base, 0.0
        self.up = torch.ones(n, dtype=torch.bool, device=dev)
        self.survival = torch.full((n,), seconds, device=dev)
        self.vel, self.head, self.count, self.head_count = (torch.zeros((), device=dev) for _ in range(4))

    def segment(self, env, actor, td, seg: CourseSegment, heading: float, speed: float, course, criteria):
        """Drive one segment's command; returns the next tensordict and the segment's record."""
        base, dt, dev = self.base, self.base.dt, self.base.device
        n = base.batch_size[0]
        command = torch.tensor([speed * math.cos(heading), speed * math.sin(heading)], device=dev)
        base.set_command(command.expand(n, 2))
        steps, settle = int(round(seg.seconds / dt)), int(round(course.settle_s / dt))
        settled_at = torch.full((n,), seg.seconds, device=dev)
        standing = speed == 0.0  # a stop has no direction: only its velocity error (the speed) counts
        max_head = math.radians(criteria.max_heading_error_deg)
        vel, head, cnt = (torch.zeros(n, device=dev) for _ in range(3))
        for i in range(steps):
            td = env.step(actor(td))
            info = td["next", "info"]
            fell = info["fallen"] | info["invalid"]
            self.survival = torch.where(self.up & fell, torch.full_like(self.survival, self.t + i * dt), self.survival)
            self.up = self.up & ~fell
            on_track = (standing | (info["heading_error"].abs() <= max_head)) & (
                info["velocity_error"] <= criteria.max_velocity_error
            )
            first = self.up & on_track & (settled_at >= seg.seconds)
            settled_at = torch.where(first, torch.full_like(settled_at, (i + 1) * dt), settled_at)
            if i >= settle:
                w = self.up.float()
                vel += w * info["velocity_error"]
                head += 0.0 if standing else w * info["heading_error"].abs()
                cnt += w
            td = step_mdp(td)
        self.t += seg.seconds
        self.vel, self.head, self.count = self.vel + vel.sum(), self.head + head.sum(), self.count + cnt.sum()
        self.head_count = self.head_count + (0.0 if standing else cnt.sum())
        alive = self.up.float().sum().clamp_min(1.0)
        return td, {
            "seconds": seg.seconds,
            "speed": speed,
            "turn_deg": seg.turn_deg,
            "heading_deg": math.degrees(heading),
            "command": command.tolist(),
            "velocity_error": (vel.sum() / cnt.sum()).item() if cnt.sum() > 0 else None,
            "heading_error_deg": math.degrees((head.sum() / cnt.sum()).item())
            if cnt.sum() > 0 and not standing
            else None,
            "settle_s_mean": (settled_at * self.up).sum().item() / alive.item(),
            "unsettled": ((settled_at >= seg.seconds) & self.up).float().sum().item() / alive.item(),
            "fallen_by_end": (~self.up).float().mean().item(),
        }
