"""A robot description file as the project needs it: the 1-DOF joints (in file order) with their
limits, and the link names. URDF is read as XML; MJCF is compiled by MuJoCo itself, so includes,
defaults and meshes resolve as MuJoCo resolves them.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from humanoid_rl.errors import RobotError

__all__ = ["DescribedJoint", "is_mjcf", "read_description"]


@dataclass(frozen=True)
class DescribedJoint:
    name: str
    lower: float  # rad (or m)
    upper: float
    effort: float  # N m (or N); nan where the file gives none (an MJCF without actuators)


def is_mjcf(path: Path) -> bool:
    """An MJCF (``.xml``, root ``<mujoco>``) rather than a URDF."""
    return Path(path).suffix.lower() == ".xml"


def read_description(path: Path) -> tuple[list[DescribedJoint], set[str]]:
    """The revolute/prismatic (hinge/slide) joints in file order and all link (body) names."""
    path = Path(path)
    return _read_mjcf(path) if is_mjcf(path) else _read_urdf(path)


def _read_urdf(path: Path) -> tuple[list[DescribedJoint], set[str]]:
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise RobotError(f"cannot read URDF {path}: {e}") from e
    links = {link.get("name") for link in root.iter("link")}
    joints = []
    for j in root.iter("joint"):
        if j.get("type") not in ("revolute", "prismatic"):
            continue
        limit = j.find("limit")
        if limit is None or any(limit.get(k) is None for k in ("lower", "upper", "effort", "velocity")):
            raise RobotError(f"URDF {path}: joint '{j.get('name')}' needs <limit lower upper effort velocity>")
        lo, hi, eff, vel = (float(limit.get(k)) for k in ("lower", "upper", "effort", "velocity"))
        if not lo < hi or eff <= 0 or vel <= 0:
            raise RobotError(
                f"URDF {path}: joint '{j.get('name')}' has limits lower={lo} upper={hi} effort={eff} velocity={vel}; "
                "expected lower < upper and positive effort and velocity"
            )
        joints.append(DescribedJoint(j.get("name"), lo, hi, eff))
    return joints, links


def _read_mjcf(path: Path) -> tuple[list[DescribedJoint], set[str]]:
    import mujoco

    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except (ValueError, OSError) as e:  # MuJoCo's compiler says what and where
        raise RobotError(f"cannot compile MJCF {path}: {e}") from e
    name = lambda kind, i: mujoco.mj_id2name(model, kind, i)  # noqa: E731
    links = {name(mujoco.mjtObj.mjOBJ_BODY, b) for b in range(1, model.nbody)}  # body 0 is the world
    one_dof = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    joints = []
    for j in range(model.njnt):
        if int(model.jnt_type[j]) not in one_dof:
            continue
        jname = name(mujoco.mjtObj.mjOBJ_JOINT, j)
        if not model.jnt_limited[j]:
            raise RobotError(f"MJCF {path}: joint '{jname}' needs a range (limited joints only)")
        lo, hi = (float(v) for v in model.jnt_range[j])
        if not lo < hi:
            raise RobotError(f"MJCF {path}: joint '{jname}' has range [{lo}, {hi}]; expected lower < upper")
        effort = math.nan
        if model.jnt_actfrclimited[j]:
            effort = float(max(abs(v) for v in model.jnt_actfrcrange[j]))
        else:
            for a in range(model.nu):
                if model.actuator_trnid[a, 0] == j and model.actuator_forcelimited[a]:
                    effort = float(max(abs(v) for v in model.actuator_forcerange[a]))
        joints.append(DescribedJoint(jname, lo, hi, effort))
    return joints, links
