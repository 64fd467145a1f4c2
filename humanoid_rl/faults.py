"""Named moments where a fault-injection harness may kill this process (``bench/faults.py``).

``HUMANOID_RL_KILL_AT=NAME:N`` makes the process SIGKILL itself the N-th time it reaches the point
``NAME`` (1 = the first). The points are ``checkpoint_write`` (a checkpoint's bytes are on disk under
a temporary name, not yet renamed into place), ``after_collect`` (a batch is collected, the update
not yet begun) and ``walking_test`` (inside the periodic walking test). Unset, a point costs one
dictionary lookup.
"""

from __future__ import annotations

import os
import signal

__all__ = ["kill_point"]

_seen: dict[str, int] = {}


def kill_point(name: str) -> None:
    """SIGKILL this process here if ``HUMANOID_RL_KILL_AT`` names this point and its count is reached."""
    target = os.environ.get("HUMANOID_RL_KILL_AT")
    if not target:
        return
    where, _, count = target.partition(":")
    if where != name:
        return
    _seen[name] = _seen.get(name, 0) + 1
    if _seen[name] >= int(count or 1):
        os.kill(os.getpid(), signal.SIGKILL)
