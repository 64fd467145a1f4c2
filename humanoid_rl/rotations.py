"""Rotation helpers that every layer may use, on numpy arrays and torch tensors alike.

Quaternions are ``x, y, z, w`` (Newton's order) everywhere in the project; only the clip file
stores ``w, x, y, z``. (The deploy controller keeps a numpy copy of its own: it runs on a robot's
computer without the project installed.)
"""

from __future__ import annotations

import sys

import numpy as np

__all__ = ["quat_to_matrix"]


def quat_to_matrix(q):
    """(..., 4) unit quaternions x, y, z, w -> (..., 3, 3) rotation matrices: a torch tensor for a
    tensor (same dtype and device), else a float64 numpy array."""
    torch = sys.modules.get("torch")  # a tensor means torch is loaded; numpy callers never load it
    if torch is not None and isinstance(q, torch.Tensor):
        stack = torch.stack
    else:
        q, stack = np.asarray(q, dtype=np.float64), np.stack
    x, y, z, w = (q[..., i] for i in range(4))
    rows = (
        (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )
    return stack([stack(row, -1) for row in rows], -2)
