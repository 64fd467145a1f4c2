"""A motion capture's conventions, read from where its keypoints are: the up axis (the one along which
the shoulders stand above the ankles), the facing (the hip line's normal), the handedness (a mirrored
file has its toes pointing backwards against that facing) and the units (the ones that make the legs
human: m, cm, mm, inches or CMU's 0.0564 m). Each can be given instead.
"""

from __future__ import annotations

import re

import numpy as np

from .bvh_format import AXES, UNITS
from .clip import ClipError
from .limbs import SIDES

__all__ = ["axis_vector", "detect_conventions"]


def _axis_name(v: np.ndarray) -> str:
    k = int(np.argmax(np.abs(v)))
    return ("+" if v[k] > 0 else "-") + "xyz"[k]


def axis_vector(name: str, what: str) -> np.ndarray:
    m = re.fullmatch(r"([+-]?)([xyz])", name.strip().lower())
    if not m:
        raise ClipError(f"--{what} '{name}' must be an axis: x, y, z, -x, -y or -z")
    return np.eye(3)[AXES[m.group(2)]] * (-1.0 if m.group(1) == "-" else 1.0)


def detect_conventions(
    points: dict[str, np.ndarray], *, up: str | None = None, forward: str | None = None, units: str | None = None
) -> dict[str, object]:
    """The file's up axis, facing, handedness and units from its keypoints (module docstring, step 3);
    a given ``up``, ``forward`` (the file axis the subject faces at the start; a hip line facing the
    other way then means a mirrored file) or ``units`` wins.

    Returns ``axes`` (3, 3) with ours = axes @ file's (rows: our x, y, z), ``metres`` per file unit, and
    what was found, for the report."""
    ankles = (points["left_ankle"] + points["right_ankle"]) / 2
    shoulders = (points["left_shoulder"] + points["right_shoulder"]) / 2
    if up is None:
        up_v = np.eye(3)[np.argmax(np.abs((shoulders - ankles).mean(0)))]
        up_v = up_v * np.sign((shoulders - ankles).mean(0) @ up_v)
    else:
        up_v = axis_vector(up, "up")
    n0 = max(1, len(ankles) // 10)  # the first tenth of the take
    left = points["left_hip"] - points["right_hip"]
    facing_each = np.cross(left, up_v)  # per frame: the subject may turn
    facing = facing_each[:n0].mean(0)
    facing -= up_v * (facing @ up_v)
    mirrored = False
    if "left_toe" in points and "right_toe" in points:
        # the toes point behind the hips' facing in a mirrored file (its left is on the right)
        along = [np.sum((points[f"{s}_toe"] - points[f"{s}_ankle"]) * facing_each, -1) for s in SIDES]
        mirrored = bool(np.median(np.concatenate(along)) < 0)
    if forward is not None:  # the way the subject faces, told: a hip line that says otherwise is mirrored
        fwd = axis_vector(forward, "forward")
        if abs(fwd @ up_v) > 0.5:
            raise ClipError(f"--forward {forward} is the up axis {_axis_name(up_v)}")
        mirrored = bool(facing @ fwd < 0)
    else:
        fwd = -facing if mirrored else facing
    fwd = fwd - up_v * (fwd @ up_v)
    fwd /= np.linalg.norm(fwd)
    y = np.cross(up_v, fwd)
    axes = np.stack([fwd, -y if mirrored else y, up_v])
    leg = np.median(
        np.mean(
            [
                np.linalg.norm(points[f"{s}_knee"] - points[f"{s}_hip"], axis=1)
                + np.linalg.norm(points[f"{s}_ankle"] - points[f"{s}_knee"], axis=1)
                for s in SIDES
            ],
            axis=0,
        )
    )
    if units is None:
        units = min(UNITS, key=lambda u: abs(np.log(leg * UNITS[u] / 0.85)))  # a human's hip-knee-ankle: ~0.85 m
    elif units not in UNITS:
        raise ClipError(f"--units '{units}' must be one of {list(UNITS)}")
    return {
        "axes": axes,
        "metres": UNITS[units],
        "up": _axis_name(up_v),
        "forward": _axis_name(fwd),
        "mirrored": mirrored,
        "units": units,
        "leg_length_m": float(leg * UNITS[units]),
    }
