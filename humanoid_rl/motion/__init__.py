"""Reference motion: clip files, kinematics, the gait generator and the batched reference."""

from .clip import Clip, ClipError, load_clip, save_clip
from .gait import (
    MAX_JOINT_SPEED,
    GaitParams,
    clip_report,
    generate_stand,
    generate_walk,
    import_report,
    plausibility_problems,
)
from .kinematics import Kinematics

__all__ = [
    "MAX_JOINT_SPEED",
    "Clip",
    "ClipError",
    "GaitParams",
    "Kinematics",
    "clip_report",
    "generate_stand",
    "generate_walk",
    "import_report",
    "load_clip",
    "plausibility_problems",
    "save_clip",
]
