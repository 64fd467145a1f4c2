"""Files written whole or not at all: a text or a figure goes to a temporary file beside its
target, then is renamed over it, so a reader (or a run killed mid-write) never sees half of it, and
jobs finishing together each replace the file whole."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["save_figure", "write_text_atomic"]


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    return _written_whole(path, lambda tmp: tmp.write_text(text))


def save_figure(fig, path: str | os.PathLike, *, dpi: int) -> Path:
    """A matplotlib figure laid out tightly (``tight_layout``) and written whole to ``path``, in the
    format its suffix names (PNG without one). The layout is made once: ``tight_layout`` leaves a
    placeholder layout engine on the figure, and with one there ``savefig`` draws the whole figure
    once more before it renders it (a walk's two figures: 4 draws instead of 2, ``savefig`` 1.85 s
    instead of 1.44 s under cProfile, 2026-12-24); the placeholder is removed first, and the pixels
    are the same."""
    fig.tight_layout()
    fig.set_layout_engine(None)
    fmt = Path(path).suffix.lstrip(".") or "png"
    return _written_whole(path, lambda tmp: fig.savefig(tmp, dpi=dpi, format=fmt))


def _written_whole(path: str | os.PathLike, write) -> Path:
    """``write(tmp)`` into a temporary file beside ``path``, then renamed over it."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
