"""humanoid_rl: teach a simulated 16-joint humanoid to walk from a reference clip (Newton + TorchRL)."""

from pathlib import Path

__all__ = ["PROJECT_ROOT", "__version__"]

__version__ = "0.1.0"

# Config files name assets relative to the project root (the folder holding conf/ and assets/).
PROJECT_ROOT = Path(__file__).resolve().parents[1]
