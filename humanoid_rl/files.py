"""Files written whole or not at all: a text goes to a temporary file beside its target, then is
renamed over it, so a reader (or a run killed mid-write) never sees half of it, and jobs finishing
together each replace the file whole."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["write_text_atomic"]


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
