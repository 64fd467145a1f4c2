"""The clip file: plain text for ``np.loadtxt(path, comments="#")``, described in ``clips/README.md``.

Header lines ``# key: value`` (``robot``, ``fps``, ``loop``, ``feet``, ``columns``), then one row
per frame: root position [m], root orientation (unit quaternion, **w first** in the file), then
the joint angles [rad] in the order the ``columns`` header names them. With ``loop: wrap`` the
last row closes the cycle: the same joint angles as the first row, the root one stride further.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.errors import InputError
from humanoid_rl.files import write_text_atomic
from humanoid_rl.robot import read_description

__all__ = ["Clip", "ClipError", "load_clip", "robot_path", "save_clip"]

ROOT_COLUMNS = ("root_x", "root_y", "root_z", "root_qw", "root_qx", "root_qy", "root_qz")
REQUIRED = ("robot", "fps", "loop", "feet", "columns")
LOOP_TOLERANCE = 1e-3  # rad: a wrapping clip's last row must repeat the first row's angles


def robot_path(urdf: Path) -> str:
    """How a clip header names a URDF: relative to the project root when it lies inside it."""
    try:
        return str(Path(urdf).resolve().relative_to(PROJECT_ROOT))
    except ValueError:
        return str(urdf)


class ClipError(InputError):
    """A clip file that cannot be used; the message names the file, line and column."""


@dataclass
class Clip:
    """One reference motion. Quaternions here are x, y, z, w (Newton's order)."""

    robot: str  # URDF path as written in the header (relative to the project root)
    fps: float
    loop: str  # "wrap" or "none"
    feet: tuple[str, str]
    joint_names: tuple[str, ...]
    root_pos: np.ndarray  # (F, 3) [m], world frame
    root_quat: np.ndarray  # (F, 4) x, y, z, w
    joint_pos: np.ndarray  # (F, J) [rad]
    header: dict[str, str] = field(default_factory=dict)  # any further header lines
    source: str = "<memory>"

    @property
    def num_frames(self) -> int:
        return self.joint_pos.shape[0]

    @property
    def duration(self) -> float:
        """Seconds from the first row to the last (one cycle for a wrapping clip)."""
        return (self.num_frames - 1) / self.fps

    @property
    def urdf_path(self) -> Path:
        p = Path(self.robot)
        return p if p.is_absolute() else PROJECT_ROOT / p


def save_clip(clip: Clip, path: str | Path, *, comments: list[str] | tuple[str, ...] = ()) -> None:
    """Write ``clip``; ``comments`` become free-text ``#`` lines after the header. The file appears whole
    or not at all (written beside it, then renamed): an interrupted import leaves no half-written clip."""
    lines = [
        f"# robot: {clip.robot}",
        f"# fps: {clip.fps:g}",
        f"# loop: {clip.loop}",
        f"# feet: {' '.join(clip.feet)}",
        *(f"# {k}: {v}" for k, v in clip.header.items() if k not in REQUIRED),
        f"# columns: {' '.join(ROOT_COLUMNS + clip.joint_names)}",
        *(f"#   {c}" for c in comments),
    ]
    wxyz = clip.root_quat[:, [3, 0, 1, 2]]
    data = np.concatenate([clip.root_pos, wxyz, clip.joint_pos], axis=1)
    body = "\n".join(" ".join(f"{v:.6f}" for v in row) for row in data)
    write_text_atomic(path, "\n".join(lines) + "\n" + body + "\n")


def load_clip(
    path: str | Path,
    *,
    joint_limits: dict[str, tuple[float, float]] | None = None,
    urdf_joints: list[str] | None = None,
) -> Clip:
    """Read and validate a clip. ``urdf_joints`` (names) and ``joint_limits`` (name -> [lo, hi] rad)
    come from the robot; when omitted they are read from the URDF that the header names."""
    path = Path(path)
    name = str(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise ClipError(f"{name}: cannot read clip: {e}") from e
    except UnicodeDecodeError as e:
        raise ClipError(f"{name}: not a clip (a text file): byte {e.start} is not UTF-8") from None
    header, rows = _split_lines(text)
    columns, fps, feet = _check_header(header, rows, name)
    joints = tuple(columns[len(ROOT_COLUMNS) :])
    if urdf_joints is None or joint_limits is None:
        urdf = Path(header["robot"])
        urdf = urdf if urdf.is_absolute() else PROJECT_ROOT / urdf
        if not urdf.is_file():
            raise ClipError(f"{name}: '# robot: {header['robot']}' not found (looked for {urdf})")
        parsed, _ = read_description(urdf)
        urdf_joints = [j.name for j in parsed]
        joint_limits = {j.name: (j.lower, j.upper) for j in parsed}
    extra, absent = sorted(set(joints) - set(urdf_joints)), sorted(set(urdf_joints) - set(joints))
    if extra or absent or len(set(joints)) != len(joints):
        raise ClipError(
            f"{name}: '# columns:' joints do not match the robot's: not in the URDF {extra}, missing {absent}"
            + (", duplicated names" if len(set(joints)) != len(joints) else "")
        )
    data = _parse_rows(rows, columns, name)
    _check_rows(data, rows, joints, joint_limits, name)
    quat = data[:, 3:7] / np.linalg.norm(data[:, 3:7], axis=1, keepdims=True)
    clip = Clip(
        robot=header["robot"],
        fps=fps,
        loop=header["loop"],
        feet=feet,  # type: ignore[arg-type]
        joint_names=joints,
        root_pos=data[:, 0:3],
        root_quat=quat[:, [1, 2, 3, 0]],
        joint_pos=data[:, len(ROOT_COLUMNS) :],
        header={k: v for k, v in header.items() if k not in REQUIRED},
        source=name,
    )
    if clip.loop == "wrap":
        gap = np.abs(clip.joint_pos[-1] - clip.joint_pos[0]).max()
        turn = 1 - abs(float(np.dot(clip.root_quat[-1], clip.root_quat[0])))
        if gap > LOOP_TOLERANCE or turn > 1e-6:
            raise ClipError(
                f"{name}:{rows[-1][0]}: with '# loop: wrap' the last row must repeat the first row's joint angles "
                f"and orientation (it closes the cycle); largest joint difference {gap:.4f} rad"
            )
    return clip


def _split_lines(text: str) -> tuple[dict[str, str], list[tuple[int, list[str]]]]:
    """The ``# key: value`` header (before the first row) and the data rows as (line number, fields)."""
    header: dict[str, str] = {}
    rows: list[tuple[int, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            if sep and key.strip() and " " not in key.strip() and not rows:
                header[key.strip()] = value.strip()
            continue
        rows.append((lineno, stripped.split()))
    return header, rows


def _check_header(header: dict[str, str], rows: list, name: str) -> tuple[list[str], float, tuple[str, ...]]:
    """The header's columns, fps and feet, each checked; the clip needs two rows at least."""
    missing = [k for k in REQUIRED if k not in header]
    if missing:
        raise ClipError(f"{name}: missing header line(s) {', '.join(f'# {k}: ...' for k in missing)}")
    columns = header["columns"].split()
    if tuple(columns[: len(ROOT_COLUMNS)]) != ROOT_COLUMNS:
        raise ClipError(f"{name}: '# columns:' must start with {' '.join(ROOT_COLUMNS)}, got {' '.join(columns[:7])}")
    try:
        fps = float(header["fps"])
    except ValueError:
        raise ClipError(f"{name}: '# fps: {header['fps']}' is not a number") from None
    if not fps > 0:
        raise ClipError(f"{name}: '# fps: {header['fps']}' must be positive")
    if header["loop"] not in ("wrap", "none"):
        raise ClipError(f"{name}: '# loop: {header['loop']}' must be 'wrap' or 'none'")
    feet = tuple(header["feet"].split())
    if len(feet) != 2:
        raise ClipError(f"{name}: '# feet:' must name two links (left, right), got {header['feet']!r}")
    if len(rows) < 2:
        raise ClipError(f"{name}: needs at least two frames, found {len(rows)}")
    return columns, fps, feet


def _parse_rows(rows: list[tuple[int, list[str]]], columns: list[str], name: str) -> np.ndarray:
    """(rows, columns) finite numbers; a short row or a bad value is named by line and column."""
    data = np.empty((len(rows), len(columns)))
    for r, (lineno, values) in enumerate(rows):
        if len(values) != len(columns):
            raise ClipError(f"{name}:{lineno}: expected {len(columns)} columns, found {len(values)}")
        for c, v in enumerate(values):
            try:
                x = float(v)
            except ValueError:
                raise ClipError(f"{name}:{lineno}: column {c + 1} ({columns[c]}): {v!r} is not a number") from None
            if not math.isfinite(x):
                raise ClipError(f"{name}:{lineno}: column {c + 1} ({columns[c]}): {v} is not finite")
            data[r, c] = x
    return data


def _check_rows(data: np.ndarray, rows: list, joints: tuple[str, ...], joint_limits: dict, name: str) -> None:
    """Unit root quaternions and joint angles inside their limits, row by row."""
    for r, (lineno, _) in enumerate(rows):
        norm = np.linalg.norm(data[r, 3:7])
        if abs(norm - 1) > 1e-3:
            raise ClipError(f"{name}:{lineno}: root quaternion (columns 4-7) has norm {norm:.4f}, expected 1")
        for c, joint in enumerate(joints):
            lo, hi = joint_limits[joint]
            q = data[r, len(ROOT_COLUMNS) + c]
            if not lo - 1e-6 <= q <= hi + 1e-6:
                raise ClipError(
                    f"{name}:{lineno}: column {len(ROOT_COLUMNS) + c + 1} ({joint}): {q} rad is outside the joint "
                    f"limits [{lo}, {hi}]"
                )
