"""An entry point's imports of the stack (torch, Warp, Newton, MuJoCo-Warp, TorchRL), made without
Python's cyclic garbage collector walking them as they load.

Importing what training needs makes about 1.3 million objects (modules, classes, functions, the
kernels Warp reads from Newton and MuJoCo-Warp) that live as long as the process. While they pile
up, the collector walks all of them again and again: 11 full collections, 2-3 s of an 11-15 s
import on a 2-core CPU (2026-12-24, ``bench/startup.py``). Under :func:`heavy_imports` the
collector is paused while the modules load, and then every object the process holds (what the
imports made, and the little an entry point holds before them) is frozen: ``gc.freeze`` leaves
them out of every later collection. Only an import that loaded new modules freezes: the second run
of an entry point in one process (a sweep's jobs, a notebook) leaves the collector as it found it.
"""

from __future__ import annotations

import gc
import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["heavy_imports"]


@contextmanager
def heavy_imports() -> Iterator[None]:
    """Run the ``import`` statements inside with the garbage collector paused; if they loaded new
    modules, freeze the heap after them."""
    was_enabled, loaded = gc.isenabled(), len(sys.modules)
    gc.disable()
    try:
        yield
    finally:
        if len(sys.modules) > loaded:
            gc.freeze()
        if was_enabled:
            gc.enable()
