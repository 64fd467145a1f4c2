"""humanoid_rl: teach a simulated 16-joint humanoid to walk from a reference clip (Newton + TorchRL)."""

from pathlib import Path

__all__ = ["PROJECT_ROOT", "__version__"]

__version__ = "0.1.0"

# Config files name assets relative to the project root (the folder holding conf/ and assets/).
PROJECT_ROOT = Path(__file__).resolve().parents[1]

# MuJoCo picks its OpenGL backend when it is first imported (Newton imports it early). Videos are
# rendered offscreen, so default to EGL, with Mesa's surfaceless platform for machines without a
# GPU or display; set MUJOCO_GL (egl, osmesa, glfw) yourself to choose otherwise.
import os as _os  # noqa: E402

_os.environ.setdefault("MUJOCO_GL", "egl")
if _os.environ["MUJOCO_GL"] == "egl":
    _os.environ.setdefault("EGL_PLATFORM", "surfaceless")
