"""The robot: its description file (URDF or MJCF) and its yaml, below every other layer.

The simulation core, the motion tools, the rewards and the deployment all read a :class:`RobotSpec`;
this package imports nothing else of the project.
"""

from .description import DescribedJoint, is_mjcf, read_description
from .roles import ROLES, resolve_roles
from .spec import RobotSpec, load_robot_spec

__all__ = ["ROLES", "DescribedJoint", "RobotSpec", "is_mjcf", "load_robot_spec", "read_description", "resolve_roles"]
