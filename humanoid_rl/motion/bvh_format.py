"""The BVH format: a file's skeleton and motion read (:func:`parse_bvh`), and the forward kinematics of it.

A BVH file is a skeleton (``HIERARCHY``: joints with an ``OFFSET`` from their parent and
``CHANNELS``) and one row of channel values per frame (``MOTION``). The parser here is small on
purpose: the format is a few keywords, and the maintained PyPI parsers add dependencies without
doing the part that matters here, the retargeting (:mod:`humanoid_rl.motion.bvh`). Errors name the
file and the line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .clip import ClipError
from .kinematics import axis_angle_matrix

__all__ = ["AXES", "UNITS", "Bvh", "BvhJoint", "parse_bvh"]

AXES = {"x": 0, "y": 1, "z": 2}

UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inch": 0.0254, "cmu": 0.0254 / 0.45}  # metres per file unit


@dataclass
class BvhJoint:
    name: str
    parent: int  # index into Bvh.joints, -1 for the root
    offset: np.ndarray  # (3,) from the parent joint, in the file's units and axes
    channels: tuple[str, ...]  # e.g. ("Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation")
    end: np.ndarray | None = None  # the End Site offset, if the joint has one


@dataclass
class Bvh:
    joints: list[BvhJoint]
    frame_time: float  # s
    motion: np.ndarray  # (F, total channels)
    source: str = "<memory>"

    def index(self, name: str) -> int:
        for i, j in enumerate(self.joints):
            if j.name == name:
                return i
        raise ClipError(
            f"{self.source}: no joint '{name}' in the BVH hierarchy (it has {[j.name for j in self.joints]})"
        )

    def positions_replace_offsets(self) -> bool:
        """Whether position channels below the root hold a joint's whole local translation (they repeat
        its OFFSET, as most exporters write them) rather than a displacement added to it."""
        col, votes = 0, []
        for j in self.joints:
            cols = [col + k for k, ch in enumerate(j.channels) if ch.endswith("position")]
            col += len(j.channels)
            if j.parent < 0 or len(cols) != 3 or np.linalg.norm(j.offset) < 1e-6:
                continue
            v = self.motion[:, cols]
            votes.append(np.median(np.linalg.norm(v - j.offset, axis=1)) < np.median(np.linalg.norm(v, axis=1)))
        return bool(votes) and sum(votes) * 2 >= len(votes)

    def global_transforms(self) -> tuple[np.ndarray, np.ndarray]:
        """(F, J, 3, 3) rotations and (F, J, 3) positions of every joint, in the file's axes and units."""
        f = len(self.motion)
        rot = np.zeros((f, len(self.joints), 3, 3))
        pos = np.zeros((f, len(self.joints), 3))
        replace = self.positions_replace_offsets()
        col = 0
        for i, j in enumerate(self.joints):
            local_rot = np.broadcast_to(np.eye(3), (f, 3, 3)).copy()
            local_pos = np.broadcast_to(j.offset, (f, 3)).copy()
            for ch in j.channels:
                v = self.motion[:, col]
                col += 1
                axis = AXES[ch[0].lower()]
                if ch.endswith("position"):
                    local_pos[:, axis] = v if j.parent < 0 or replace else local_pos[:, axis] + v
                else:
                    local_rot = local_rot @ axis_angle_matrix(np.eye(3)[axis], np.radians(v))
            if j.parent < 0:
                rot[:, i], pos[:, i] = local_rot, local_pos
            else:
                rot[:, i] = rot[:, j.parent] @ local_rot
                pos[:, i] = pos[:, j.parent] + np.einsum("fij,fj->fi", rot[:, j.parent], local_pos)
        return rot, pos

    def children(self, i: int) -> list[int]:
        return [k for k, j in enumerate(self.joints) if j.parent == i]


def parse_bvh(text: str, source: str = "<memory>") -> Bvh:
    """Read BVH text; errors name the file and line."""
    tokens = _Tokens(text, source)
    joints: list[BvhJoint] = []
    tokens.take("HIERARCHY")
    tokens.take("ROOT")
    _joint(tokens, joints, -1)
    tokens.take("MOTION")
    tokens.take("Frames:")
    line, n = tokens.take()
    if not n.isdigit() or int(n) < 2:
        raise ClipError(f"{source}:{line}: 'Frames:' must be followed by a whole number of at least 2, found '{n}'")
    tokens.take("Frame")
    tokens.take("Time:")
    frame_time = tokens.number()
    if not 1e-4 <= frame_time <= 10.0:  # 10 kHz to 0.1 Hz; also refuses nan and inf
        raise ClipError(f"{source}: 'Frame Time:' must be 0.0001-10 s per frame, found {frame_time}")
    width = sum(len(j.channels) for j in joints)
    values = tokens.rest()
    if len(values) != int(n) * width:
        raise ClipError(f"{source}: {n} frames of {width} channels need {int(n) * width} numbers, found {len(values)}")
    try:
        motion = np.array([float(t) for _, t in values]).reshape(int(n), width)
    except ValueError:
        bad = next((ln, t) for ln, t in values if not _is_float(t))
        raise ClipError(f"{source}:{bad[0]}: expected a number, found '{bad[1]}'") from None
    if not np.isfinite(motion).all():
        raise ClipError(f"{source}: frame {int(np.argwhere(~np.isfinite(motion))[0, 0])} has a non-finite value")
    return Bvh(joints, frame_time, motion, source)


class _Tokens:
    """The file's whitespace-separated tokens with their line numbers, read in order."""

    def __init__(self, text: str, source: str) -> None:
        self.tokens = [(n, t) for n, line in enumerate(text.splitlines(), 1) for t in line.split()]
        self.source, self.pos = source, 0

    def take(self, expect: str | None = None) -> tuple[int, str]:
        """The next (line, token); ``expect``: the keyword it must be (any case)."""
        if self.pos >= len(self.tokens):
            raise ClipError(f"{self.source}: the file ends early" + (f" (expected '{expect}')" if expect else ""))
        line, tok = self.tokens[self.pos]
        self.pos += 1
        if expect is not None and tok.upper() != expect.upper():
            raise ClipError(f"{self.source}:{line}: expected '{expect}', found '{tok}'")
        return line, tok

    def number(self) -> float:
        line, tok = self.take()
        try:
            return float(tok)
        except ValueError:
            raise ClipError(f"{self.source}:{line}: expected a number, found '{tok}'") from None

    def vector(self) -> np.ndarray:
        return np.array([self.number(), self.number(), self.number()])

    def rest(self) -> list[tuple[int, str]]:
        return self.tokens[self.pos :]


def _joint(tokens: _Tokens, joints: list[BvhJoint], parent: int) -> None:
    """A ``ROOT`` or ``JOINT`` block (its keyword already read) and the joints inside it, into ``joints``."""
    source = tokens.source
    line, name = tokens.take()
    tokens.take("{")
    tokens.take("OFFSET")
    offset = tokens.vector()
    tokens.take("CHANNELS")
    line, n = tokens.take()
    if not n.isdigit():
        raise ClipError(f"{source}:{line}: expected the number of channels, found '{n}'")
    channels = tuple(tokens.take()[1] for _ in range(int(n)))
    bad = [ch for ch in channels if len(ch) < 2 or ch[0].lower() not in AXES or ch[1:].lower() not in _KINDS]
    if bad:
        raise ClipError(f"{source}:{line}: joint '{name}': unknown channel '{bad[0]}' (Xposition ... Zrotation)")
    joints.append(BvhJoint(name, parent, offset, channels))
    me = len(joints) - 1
    while True:
        line, tok = tokens.take()
        key = tok.upper()
        if key == "}":
            return
        if key == "JOINT":
            _joint(tokens, joints, me)
        elif key == "END":
            tokens.take("Site")
            tokens.take("{")
            tokens.take("OFFSET")
            joints[me].end = tokens.vector()
            tokens.take("}")
        else:
            raise ClipError(f"{source}:{line}: expected JOINT, End Site or '}}' in joint '{name}', found '{tok}'")


_KINDS = ("position", "rotation")


def _is_float(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True
