"""Joint roles: which joint of a robot plays which part in a human gait.

The gait generator, the retargeting and the importers speak of roles (``left_knee``,
``right_ankle_roll``, ``waist_yaw``), not of joint names, so they work on any humanoid whose
yaml says which joint plays which role (``roles: {left_knee: left_knee_joint, ...}``, each value a
joint name or an ``fnmatch`` pattern that matches exactly one joint). A robot may lack a role (no
waist, one-joint ankles) or have joints with no role; those hold the default pose. A yaml without
``roles`` gets each role whose name is one of its joint names (the 16-joint humanoid's convention).
"""

from __future__ import annotations

import fnmatch
from collections.abc import Mapping, Sequence
from typing import Any

from humanoid_rl.errors import RobotError

__all__ = ["ARM_ROLES", "LEG_ROLES", "ROLES", "WAIST_ROLES", "resolve_roles"]

LEG_ROLES = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_ROLES = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_roll", "wrist_pitch", "wrist_yaw")
WAIST_ROLES = ("waist_yaw", "waist_roll", "waist_pitch")
ROLES = (
    *(f"{side}_{r}" for side in ("left", "right") for r in LEG_ROLES),
    *WAIST_ROLES,
    *(f"{side}_{r}" for side in ("left", "right") for r in ARM_ROLES),
)


def resolve_roles(table: Any, joints: Sequence[str], *, source: str) -> dict[str, str]:
    """``{role: joint name}`` from the yaml's ``roles`` table (or, when it is None, from joint names
    that are role names); an unknown role, a pattern matching no joint or several, or a joint given
    two roles is an error naming the role and the joints."""
    if table is None:
        return {role: role for role in ROLES if role in joints}
    if not isinstance(table, Mapping):
        raise RobotError(f"{source}: 'roles' must be a mapping of role to joint name or pattern, got {table!r}")
    unknown = sorted(set(table) - set(ROLES))
    if unknown:
        raise RobotError(f"{source}: roles {unknown} are not roles; known roles: {list(ROLES)}")
    out: dict[str, str] = {}
    for role, pattern in table.items():
        matches = fnmatch.filter(joints, str(pattern))
        if len(matches) != 1:
            raise RobotError(
                f"{source}: roles.{role} '{pattern}' matches {len(matches)} joints {matches}; expected exactly one "
                f"of {list(joints)}"
            )
        out[role] = matches[0]
    taken: dict[str, str] = {}
    for role, joint in out.items():
        if joint in taken:
            raise RobotError(f"{source}: joint '{joint}' has two roles, {taken[joint]} and {role}")
        taken[joint] = role
    return {role: out[role] for role in ROLES if role in out}
