"""The robot description that is not in the URDF: PD gains, default pose, feet, action scale.

A robot is a URDF plus a yaml (``conf/robot/<name>.yaml``). Per-joint values are given as
``fnmatch`` patterns over joint names (first match wins), so one line can set both legs. The
joint order itself comes from the URDF as Newton imports it; nothing here repeats it.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_rl import PROJECT_ROOT

__all__ = ["RobotSpec", "UrdfJoint", "read_urdf_joints"]

_KEYS = {
    "name",
    "urdf",
    "base_link",
    "feet",
    "end_effectors",
    "spawn_height",
    "action_scale",
    "armature",
    "stiffness",
    "damping",
    "default_pose",
    "sole_spheres",
}
_OPTIONAL = {"default_pose", "sole_spheres"}


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    lower: float
    upper: float
    effort: float
    velocity: float


def read_urdf_joints(path: Path) -> tuple[list[UrdfJoint], set[str]]:
    """The revolute/prismatic joints (file order) and all link names of a URDF, with limit checks."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise ValueError(f"cannot read URDF {path}: {e}") from e
    links = {link.get("name") for link in root.iter("link")}
    joints = []
    for j in root.iter("joint"):
        if j.get("type") not in ("revolute", "prismatic"):
            continue
        limit = j.find("limit")
        if limit is None or any(limit.get(k) is None for k in ("lower", "upper", "effort", "velocity")):
            raise ValueError(f"URDF {path}: joint '{j.get('name')}' needs <limit lower upper effort velocity>")
        lo, hi, eff, vel = (float(limit.get(k)) for k in ("lower", "upper", "effort", "velocity"))
        if not lo < hi or eff <= 0 or vel <= 0:
            raise ValueError(
                f"URDF {path}: joint '{j.get('name')}' has limits lower={lo} upper={hi} effort={eff} velocity={vel}; "
                "expected lower < upper and positive effort and velocity"
            )
        joints.append(UrdfJoint(j.get("name"), lo, hi, eff, vel))
    return joints, links


def _per_joint(table: Any, joints: list[str], *, field: str, source: str, default: float | None) -> tuple[float, ...]:
    """Resolve ``{pattern: value}`` to one value per joint; unknown patterns and gaps are errors."""
    if isinstance(table, int | float):
        table = {"*": table}
    if not isinstance(table, Mapping):
        raise ValueError(f"{source}: '{field}' must be a number or a mapping of joint-name patterns to numbers")
    for pattern in table:
        if not fnmatch.filter(joints, str(pattern)):
            raise ValueError(f"{source}: '{field}' pattern '{pattern}' matches no joint; joints are {joints}")
    values = []
    for joint in joints:
        match = next((v for p, v in table.items() if fnmatch.fnmatchcase(joint, str(p))), default)
        if match is None:
            raise ValueError(f"{source}: '{field}' has no value for joint '{joint}'")
        values.append(float(match))
    return tuple(values)


def _sole_spheres(value: Any, source: str) -> tuple[int, int, float, float] | None:
    """``sole_spheres: {grid: [nx, ny], radius: r, below: d}`` (or null) as (nx, ny, r, d)."""
    if value is None:
        return None
    expected = "null or {grid: [nx, ny], radius: r, below: d} with whole nx, ny >= 1, r > 0 and d >= 0 (m)"
    if not isinstance(value, Mapping) or set(value) != {"grid", "radius", "below"}:
        raise ValueError(f"{source}: sole_spheres must be {expected}; got {value!r}")
    grid, radius, below = value["grid"], value["radius"], value["below"]
    ok_grid = isinstance(grid, Sequence) and len(grid) == 2 and all(isinstance(n, int) and n >= 1 for n in grid)
    ok_sizes = all(isinstance(v, (int, float)) for v in (radius, below)) and radius > 0 and below >= 0
    if not (ok_grid and ok_sizes):
        raise ValueError(f"{source}: sole_spheres must be {expected}; got {dict(value)!r}")
    return int(grid[0]), int(grid[1]), float(radius), float(below)


@dataclass(frozen=True)
class RobotSpec:
    """Everything the simulation needs to know about one robot. Per-joint tuples follow ``joint_names``."""

    name: str
    urdf: Path
    joint_names: tuple[str, ...]
    base_link: str
    feet: tuple[str, ...]
    end_effectors: tuple[str, ...]
    stiffness: tuple[float, ...]  # N m / rad
    damping: tuple[float, ...]  # N m s / rad
    default_joint_pos: tuple[float, ...]  # rad
    joint_lower: tuple[float, ...]  # rad, from the URDF
    joint_upper: tuple[float, ...]
    joint_effort: tuple[float, ...]  # N m, from the URDF
    armature: float  # kg m^2 added to every joint
    action_scale: float  # rad per unit action
    spawn_height: float  # m, base height above the ground at the default pose
    # (nx, ny, radius, below): an nx x ny grid of sphere studs under each foot's box sole, their
    # lowest points `below` metres under it (the box still collides); None: the box alone
    sole_spheres: tuple[int, int, float, float] | None = None

    @classmethod
    def from_dict(
        cls, data: Mapping[str, Any], *, source: str = "robot config", root: Path = PROJECT_ROOT
    ) -> RobotSpec:
        """Validate a robot yaml (as a mapping) against its URDF; ``source`` names it in errors."""
        unknown = sorted(set(data) - _KEYS)
        if unknown:
            raise ValueError(f"{source}: unknown key(s) {unknown}; known keys: {sorted(_KEYS)}")
        missing = sorted(k for k in _KEYS - _OPTIONAL if k not in data)
        if missing:
            raise ValueError(f"{source}: missing key(s) {missing}")
        urdf = Path(data["urdf"])
        urdf = urdf if urdf.is_absolute() else root / urdf
        if not urdf.is_file():
            raise ValueError(f"{source}: urdf '{data['urdf']}' not found (looked for {urdf})")
        urdf_joints, links = read_urdf_joints(urdf)
        # File order here; the simulator reorders the spec to Newton's depth-first joint order.
        names = [j.name for j in urdf_joints]
        if data["base_link"] not in links:
            raise ValueError(f"{source}: base_link '{data['base_link']}' is not a link of {urdf}")
        for key in ("feet", "end_effectors"):
            bad = [link for link in data[key] if link not in links]
            if bad:
                raise ValueError(f"{source}: {key} {bad} are not links of {urdf}; links are {sorted(links)}")
        default = _per_joint(data.get("default_pose", {}), names, field="default_pose", source=source, default=0.0)
        for j, q in zip(urdf_joints, default):
            if not j.lower <= q <= j.upper:
                raise ValueError(
                    f"{source}: default_pose {q} for '{j.name}' is outside its limits [{j.lower}, {j.upper}]"
                )
        spec = cls(
            name=str(data["name"]),
            urdf=urdf,
            joint_names=tuple(names),
            base_link=str(data["base_link"]),
            feet=tuple(data["feet"]),
            end_effectors=tuple(data["end_effectors"]),
            stiffness=_per_joint(data["stiffness"], names, field="stiffness", source=source, default=None),
            damping=_per_joint(data["damping"], names, field="damping", source=source, default=None),
            default_joint_pos=default,
            joint_lower=tuple(j.lower for j in urdf_joints),
            joint_upper=tuple(j.upper for j in urdf_joints),
            joint_effort=tuple(j.effort for j in urdf_joints),
            armature=float(data["armature"]),
            action_scale=float(data["action_scale"]),
            spawn_height=float(data["spawn_height"]),
            sole_spheres=_sole_spheres(data.get("sole_spheres"), source),
        )
        if min(spec.stiffness) < 0 or min(spec.damping) < 0 or spec.armature < 0:
            raise ValueError(f"{source}: stiffness, damping and armature must be >= 0")
        return spec

    @property
    def num_joints(self) -> int:
        return len(self.joint_names)

    def reordered(self, joint_names: list[str] | tuple[str, ...]) -> RobotSpec:
        """The same spec with every per-joint tuple in ``joint_names`` order (the simulator's)."""
        if sorted(joint_names) != sorted(self.joint_names):
            raise ValueError(
                f"{self.urdf}: simulated joints {list(joint_names)} differ from the URDF's {list(self.joint_names)}"
            )
        idx = [self.joint_names.index(n) for n in joint_names]
        per_joint = ("stiffness", "damping", "default_joint_pos", "joint_lower", "joint_upper", "joint_effort")
        return dataclasses.replace(
            self, joint_names=tuple(joint_names), **{f: tuple(getattr(self, f)[i] for i in idx) for f in per_joint}
        )
