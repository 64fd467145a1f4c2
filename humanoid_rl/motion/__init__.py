"""Reference motion: clip files, kinematics, the gait generator and the batched reference."""

from .clip import Clip, ClipError, load_clip, save_clip
from .gait import GaitParams, clip_report, generate_stand, generate_walk, plausibility_problems
from .kinematics import Kinematics

__all__ = [
    "Clip",
    "ClipError",
    "GaitParams",
    "Kinematics",
    "clip_report",
    "generate_stand",
    "generate_walk",
    "load_clip",
    "plausibility_problems",
    "save_clip",
]
