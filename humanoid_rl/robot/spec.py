"""The robot description that is not in its description file: PD gains, default pose, feet, roles.

A robot is a description file, URDF or MJCF (meshes allowed), plus a yaml (``conf/robot/<name>.yaml``).
Per-joint values are given as ``fnmatch`` patterns over joint names (first match wins), so one line
can set both legs. The joint order itself comes from the description file as Newton imports it;
nothing here repeats it. Which joint plays which part of a gait is the yaml's ``roles``
(:mod:`humanoid_rl.robot.roles`).
"""

from __future__ import annotations

import dataclasses
import fnmatch
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.errors import RobotError

from .description import is_mjcf, read_description
from .roles import resolve_roles

__all__ = ["RobotSpec", "load_robot_spec"]

_KEYS = {
    "name",
    "description",
    "base_link",
    "feet",
    "end_effectors",
    "spawn_height",
    "action_scale",
    "armature",
    "stiffness",
    "damping",
    "effort",
    "default_pose",
    "sole_spheres",
    "roles",
    "collision_shapes",
}
# `urdf` is the description's key in configs written before MJCF support (checkpoints carry them)
_ALIASES = {"urdf": "description"}
_OPTIONAL = {"default_pose", "sole_spheres", "roles", "effort", "collision_shapes"}


def load_robot_spec(robot: str | Path) -> RobotSpec:
    """A robot yaml by name (``conf/robot/<name>.yaml``) or by path."""
    path = Path(robot)
    if not path.suffix:
        path = PROJECT_ROOT / "conf" / "robot" / f"{robot}.yaml"
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as e:
        raise RobotError(f"cannot read robot config {path}: {e}") from None
    if not isinstance(data, Mapping):
        raise RobotError(f"robot config {path}: expected a mapping of keys, got {type(data).__name__}")
    data = {k: v for k, v in data.items() if k != "defaults"}  # Hydra's (the robot's own clip), not the robot's
    return RobotSpec.from_dict(data, source=str(path))


def _positive(value: Any, *, field: str, source: str) -> float:
    """A finite number > 0, else an error naming the field."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise RobotError(f"{source}: {field} must be a finite number > 0, got {value!r}")
    return float(value)


def _per_joint(table: Any, joints: list[str], *, field: str, source: str, default: float | None) -> tuple[float, ...]:
    """Resolve ``{pattern: value}`` to one value per joint; unknown patterns and gaps are errors."""
    if isinstance(table, int | float):
        table = {"*": table}
    if not isinstance(table, Mapping):
        raise RobotError(f"{source}: '{field}' must be a number or a mapping of joint-name patterns to numbers")
    for pattern in table:
        if not fnmatch.filter(joints, str(pattern)):
            raise RobotError(f"{source}: '{field}' pattern '{pattern}' matches no joint; joints are {joints}")
    values = []
    for joint in joints:
        match = next((v for p, v in table.items() if fnmatch.fnmatchcase(joint, str(p))), default)
        if match is None:
            raise RobotError(f"{source}: '{field}' has no value for joint '{joint}'")
        if isinstance(match, bool) or not isinstance(match, int | float) or not math.isfinite(match):
            raise RobotError(f"{source}: '{field}' for joint '{joint}' must be a finite number, got {match!r}")
        values.append(float(match))
    return tuple(values)


ACTION_SCALE_RULES = ("effort_over_stiffness",)


def _action_scales(
    value: Any, joints: list[str], *, effort: tuple[float, ...], stiffness: tuple[float, ...], source: str
) -> tuple[float, ...]:
    """Each joint's action scale [rad per unit action]: a number for every joint, a mapping of
    joint-name patterns to numbers, or a rule, ``{rule: effort_over_stiffness, factor: 0.25}``:
    factor x effort / stiffness (mjlab's, so that a full action asks a joint for about ``factor`` of
    its effort whatever its gain)."""
    if isinstance(value, Mapping) and "rule" in value:
        expected = f"{{rule: one of {list(ACTION_SCALE_RULES)}, factor: a number > 0}}"
        if set(value) != {"rule", "factor"} or value["rule"] not in ACTION_SCALE_RULES:
            raise RobotError(f"{source}: action_scale as a rule must be {expected}; got {dict(value)!r}")
        factor = _positive(value["factor"], field="action_scale.factor", source=source)
        soft = [j for j, k in zip(joints, stiffness) if k <= 0]
        if soft:
            raise RobotError(f"{source}: action_scale's rule effort_over_stiffness needs stiffness > 0; {soft} have 0")
        return tuple(factor * e / k for e, k in zip(effort, stiffness))
    scales = _per_joint(value, joints, field="action_scale", source=source, default=None)
    for joint, v in zip(joints, scales):
        _positive(v, field=f"action_scale for joint '{joint}'", source=source)
    return scales


def _sole_spheres(value: Any, source: str) -> tuple[int, int, float, float] | None:
    """``sole_spheres: {grid: [nx, ny], radius: r, below: d}`` (or null) as (nx, ny, r, d)."""
    if value is None:
        return None
    expected = "null or {grid: [nx, ny], radius: r, below: d} with whole nx, ny >= 1, r > 0 and d >= 0 (m)"
    if not isinstance(value, Mapping) or set(value) != {"grid", "radius", "below"}:
        raise RobotError(f"{source}: sole_spheres must be {expected}; got {value!r}")
    grid, radius, below = value["grid"], value["radius"], value["below"]
    ok_grid = isinstance(grid, Sequence) and len(grid) == 2 and all(isinstance(n, int) and n >= 1 for n in grid)
    ok_sizes = all(isinstance(v, (int, float)) for v in (radius, below)) and radius > 0 and below >= 0
    if not (ok_grid and ok_sizes):
        raise RobotError(f"{source}: sole_spheres must be {expected}; got {dict(value)!r}")
    return int(grid[0]), int(grid[1]), float(radius), float(below)


def _patterns(value: Any, *, field: str, source: str) -> tuple[str, ...] | None:
    if value is None:
        return None
    if isinstance(value, str) or not isinstance(value, Sequence) or not value:
        raise RobotError(f"{source}: '{field}' must be a non-empty list of name patterns, got {value!r}")
    return tuple(str(v) for v in value)


def _efforts(table: Any, described: list, *, path: Path, source: str) -> tuple[float, ...]:
    """Each joint's effort limit [N m]: the yaml's ``effort`` where it names the joint, else the file's."""
    names = [j.name for j in described]
    given = _per_joint(table, names, field="effort", source=source, default=math.nan) if table is not None else None
    out = []
    for i, j in enumerate(described):
        value = given[i] if given is not None and not math.isnan(given[i]) else j.effort
        if math.isnan(value):
            raise RobotError(
                f"{source}: joint '{j.name}' has no effort limit in {path} (no actuator force range); give it in "
                "the yaml's 'effort' (N m per joint pattern)"
            )
        if not value > 0:
            raise RobotError(f"{source}: effort {value} for '{j.name}' must be positive")
        out.append(float(value))
    return tuple(out)


@dataclass(frozen=True)
class RobotSpec:
    """Everything the simulation needs to know about one robot. Per-joint tuples follow ``joint_names``."""

    name: str
    description: Path  # the URDF or MJCF
    joint_names: tuple[str, ...]
    base_link: str
    feet: tuple[str, ...]
    end_effectors: tuple[str, ...]
    stiffness: tuple[float, ...]  # N m / rad
    damping: tuple[float, ...]  # N m s / rad
    default_joint_pos: tuple[float, ...]  # rad
    joint_lower: tuple[float, ...]  # rad, from the description
    joint_upper: tuple[float, ...]
    joint_effort: tuple[float, ...]  # N m, from the description or the yaml's `effort`
    armature: tuple[float, ...]  # kg m^2 added to each joint (reflected rotor inertia)
    action_scale: tuple[float, ...]  # rad per unit action, per joint
    spawn_height: float  # m, base height above the ground at the default pose
    # (nx, ny, radius, below): an nx x ny grid of sphere studs under each foot's box sole, their
    # lowest points `below` metres under it (the box still collides); None: the box alone
    sole_spheres: tuple[int, int, float, float] | None = None
    roles: Mapping[str, str] = dataclasses.field(default_factory=dict)  # role -> joint name
    # fnmatch patterns naming the collision shapes that collide (by the shape's own name, an MJCF
    # geom's, or by its link's); None: every collision shape of the description
    collision_shapes: tuple[str, ...] | None = None

    @classmethod
    def from_dict(
        cls, data: Mapping[str, Any], *, source: str = "robot config", root: Path = PROJECT_ROOT
    ) -> RobotSpec:
        """Validate a robot yaml (as a mapping) against its description file; ``source`` names it in errors."""
        both = [(old, new) for old, new in _ALIASES.items() if old in data and new in data]
        if both:
            raise RobotError(f"{source}: give '{both[0][1]}' or its old name '{both[0][0]}', not both")
        data = {_ALIASES.get(k, k): v for k, v in data.items()}
        unknown = sorted(set(data) - _KEYS)
        if unknown:
            raise RobotError(f"{source}: unknown key(s) {unknown}; known keys: {sorted(_KEYS)}")
        missing = sorted(k for k in _KEYS - _OPTIONAL if k not in data)
        if missing:
            raise RobotError(f"{source}: missing key(s) {missing}")
        for key in ("name", "description", "base_link"):
            if not isinstance(data[key], str) or not data[key]:
                raise RobotError(f"{source}: {key} must be a name (a string), got {data[key]!r}")
        for key in ("feet", "end_effectors"):
            if not isinstance(data[key], (list, tuple)) or not all(isinstance(v, str) for v in data[key]):
                raise RobotError(f"{source}: {key} must be a list of link names, got {data[key]!r}")
        spawn_height = _positive(data["spawn_height"], field="spawn_height", source=source)
        path = Path(str(data["description"]))
        path = path if path.is_absolute() else root / path
        if not path.is_file():
            raise RobotError(f"{source}: description '{data['description']}' not found (looked for {path})")
        described, links = read_description(path)
        # File order here; the simulator reorders the spec to Newton's depth-first joint order.
        names = [j.name for j in described]
        if data["base_link"] not in links:
            raise RobotError(f"{source}: base_link '{data['base_link']}' is not a link of {path}")
        for key in ("feet", "end_effectors"):
            bad = [link for link in data[key] if link not in links]
            if bad:
                raise RobotError(f"{source}: {key} {bad} are not links of {path}; links are {sorted(links)}")
        default = _per_joint(data.get("default_pose", {}), names, field="default_pose", source=source, default=0.0)
        for j, q in zip(described, default):
            if not j.lower <= q <= j.upper:
                raise RobotError(
                    f"{source}: default_pose {q} for '{j.name}' is outside its limits [{j.lower}, {j.upper}]"
                )
        stiffness = _per_joint(data["stiffness"], names, field="stiffness", source=source, default=None)
        effort = _efforts(data.get("effort"), described, path=path, source=source)
        spec = cls(
            name=str(data["name"]),
            description=path,
            joint_names=tuple(names),
            base_link=str(data["base_link"]),
            feet=tuple(data["feet"]),
            end_effectors=tuple(data["end_effectors"]),
            stiffness=stiffness,
            damping=_per_joint(data["damping"], names, field="damping", source=source, default=None),
            default_joint_pos=default,
            joint_lower=tuple(j.lower for j in described),
            joint_upper=tuple(j.upper for j in described),
            joint_effort=effort,
            armature=_per_joint(data["armature"], names, field="armature", source=source, default=None),
            action_scale=_action_scales(data["action_scale"], names, effort=effort, stiffness=stiffness, source=source),
            spawn_height=spawn_height,
            sole_spheres=_sole_spheres(data.get("sole_spheres"), source),
            roles=resolve_roles(data.get("roles"), names, source=source),
            collision_shapes=_patterns(data.get("collision_shapes"), field="collision_shapes", source=source),
        )
        if min(spec.stiffness) < 0 or min(spec.damping) < 0 or min(spec.armature) < 0:
            raise RobotError(f"{source}: stiffness, damping and armature must be >= 0")
        if len(spec.feet) != 2:
            raise RobotError(f"{source}: feet must name two links (left, right), got {list(spec.feet)}")
        return spec

    @property
    def is_mjcf(self) -> bool:
        return is_mjcf(self.description)

    def joint(self, role: str) -> str | None:
        """The joint that plays ``role`` (:data:`humanoid_rl.robot.roles.ROLES`), or None if none does."""
        return self.roles.get(role)

    @property
    def num_joints(self) -> int:
        return len(self.joint_names)

    def reordered(self, joint_names: list[str] | tuple[str, ...]) -> RobotSpec:
        """The same spec with every per-joint tuple in ``joint_names`` order (the simulator's)."""
        if sorted(joint_names) != sorted(self.joint_names):
            raise RobotError(
                f"{self.description}: simulated joints {list(joint_names)} differ from the file's "
                f"{list(self.joint_names)}"
            )
        idx = [self.joint_names.index(n) for n in joint_names]
        per_joint = (
            "stiffness",
            "damping",
            "default_joint_pos",
            "joint_lower",
            "joint_upper",
            "joint_effort",
            "armature",
            "action_scale",
        )
        return dataclasses.replace(
            self, joint_names=tuple(joint_names), **{f: tuple(getattr(self, f)[i] for i in idx) for f in per_joint}
        )
