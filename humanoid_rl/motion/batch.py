"""Import a whole motion-capture dataset: every BVH file of a folder onto one robot, side by side.

:func:`import_folder` runs :func:`humanoid_rl.motion.bvh.import_bvh` on each file in its own process
(``jobs`` at a time), writes one clip per file that passes the check (:func:`plausibility_problems`,
joint speed and stance-foot error included) and a table of every file, as ``import.csv`` and
``import.md``: what was detected (up, forward, units), the cycle, speed, slide, clearance, the
fastest joint, the stance-foot error and the verdict, with the reason for a refusal. A file that
makes the importer fail is a row (``failed`` and the error), never the end of the batch; an
interrupted batch writes the table of what it finished, and no clip is ever half written. With the
table come its pictures: histograms of speed, slide and the fastest joint (``import.png``) and the
best and worst plausible clip by their fastest joint (``best.png``, ``worst.png``).
"""

from __future__ import annotations

import csv
import dataclasses
import glob
import io
import multiprocessing
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from humanoid_rl.errors import InputError
from humanoid_rl.files import write_text_atomic
from humanoid_rl.robot import RobotSpec, load_robot_spec

from .clip import ClipError, save_clip
from .gait import import_report, plausibility_problems

__all__ = [
    "ImportRow",
    "bvh_files",
    "family_from_table",
    "import_folder",
    "import_one",
    "summary",
    "write_figures",
    "write_table",
]


@dataclass
class ImportRow:
    """One file's line of the table (units in the field names; empty where the import did not get there)."""

    source: str
    verdict: str = ""  # plausible | refused (the check, or the file makes no clip) | failed (the importer broke)
    reason: str = ""
    clip: str = ""  # the clip written, relative to the output folder
    frames_in_file: int | str = ""
    file_fps: float | str = ""
    up: str = ""
    forward: str = ""
    units: str = ""
    cycle_frames: str = ""  # first-last, at the clip's fps
    speed_m_s: float | str = ""
    period_s: float | str = ""
    max_stance_slide_mm: float | str = ""
    swing_clearance_m: float | str = ""
    fastest_joint: str = ""
    max_joint_speed_rad_s: float | str = ""
    max_stance_error_mm: float | str = ""


def bvh_files(inputs: list[str]) -> list[Path]:
    """The BVH files that ``inputs`` name: files, folders (every ``*.bvh`` below, in name order) and globs."""
    out: list[Path] = []
    for item in inputs:
        p = Path(item)
        if p.is_dir():
            out += sorted(q for q in p.rglob("*") if q.suffix.lower() == ".bvh" and q.is_file())
        elif p.is_file():
            out.append(p)
        else:
            matched = sorted(Path(m) for m in glob.glob(item, recursive=True) if Path(m).is_file())
            if not matched:
                raise ClipError(f"{item}: no such file or folder, and no file matches it as a pattern")
            out += matched
    seen: set[Path] = set()
    return [p for p in out if not (p.resolve() in seen or seen.add(p.resolve()))]


def _clip_name(path: Path, taken: set[str]) -> str:
    name = f"{path.stem}.txt"
    if name in taken:  # the same name in two folders: the folder's name goes in front
        name = f"{path.parent.name}_{path.stem}.txt"
    taken.add(name)
    return name


def import_one(path: Path, robot: str | RobotSpec, out_dir: Path, clip_name: str, kind: str = "walk") -> ImportRow:
    """Import one file (the cleanest gait cycle, feet planted) and write its clip if it passes; never raises
    for a bad file: the row says what went wrong."""
    from .bvh import import_bvh

    row = ImportRow(source=str(path))
    try:
        spec = load_robot_spec(robot) if isinstance(robot, str) else robot
        clip, info = import_bvh(path, spec, cycle="auto")
        row.frames_in_file, row.file_fps = int(info["frames_in_file"]), round(float(info["file_fps"]), 2)
        row.up, row.forward, row.units = str(info["up"]), str(info["forward"]), str(info["units"])
        first, last = info["cycle_frames"]
        row.cycle_frames = f"{first}-{last}"
        report = import_report(clip, spec, info)
        q = np.concatenate([clip.joint_pos, clip.joint_pos[:1]])
        row.fastest_joint = clip.joint_names[int(np.abs(np.diff(q, axis=0)).max(0).argmax())]
        for f in fields(ImportRow):
            if f.name in report:
                setattr(row, f.name, round(float(report[f.name]), 4))
        problems = plausibility_problems(report, walking=kind == "walk")
        if problems:
            row.verdict = "refused"
            row.reason = problems[0] + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else "")
            return row
        comments = ["measured:", *(f"  {k} = {v:.4f}" for k, v in report.items())]
        save_clip(clip, out_dir / clip_name, comments=comments)
        row.verdict, row.clip = "plausible", clip_name
    except InputError as e:  # the file cannot make a clip (no gait cycle, no knees, a broken file): refused
        row.verdict, row.reason = "refused", _short(str(e), path)
    except Exception as e:  # noqa: BLE001 - the importer broke on it: a row of the table, not the end of the batch
        row.verdict, row.reason = "failed", f"{type(e).__name__}: {_short(str(e), path)}"
    return row


def _short(message: str, path: Path) -> str:
    """An error's message in a few words: without the file's name (the row has it) and the advice after ';'."""
    text = message.splitlines()[0] if message else ""
    for prefix in (f"{path}: ", f"{path.name}: "):
        text = text.removeprefix(prefix)
    return text.split("; ")[0][:200]


def write_table(rows: list[ImportRow], out_dir: Path, robot: str) -> tuple[Path, Path]:
    """``import.csv`` and ``import.md`` of ``rows`` in ``out_dir`` (each written whole, then renamed)."""
    names = [f.name for f in fields(ImportRow)]
    csv_path, md_path = out_dir / "import.csv", out_dir / "import.md"
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=names)
    w.writeheader()
    w.writerows(asdict(r) for r in rows)
    write_text_atomic(csv_path, buf.getvalue())
    counts = summary(rows)
    lines = [
        f"# BVH import onto {robot}: {len(rows)} files",
        "",
        ", ".join(f"{n} {v}" for v, n in counts["verdicts"].items()),
        "",
        "| " + " | ".join(names) + " |",
        "| " + " | ".join("---" for _ in names) + " |",
    ]
    for r in rows:
        lines.append("| " + " | ".join(str(getattr(r, n)).replace("|", "/") for n in names) + " |")
    if counts["reasons"]:
        lines += ["", "Refused or failed, by reason:", ""]
        lines += [f"- {n} x {reason}" for reason, n in counts["reasons"].most_common()]
    write_text_atomic(md_path, "\n".join(lines) + "\n")
    return csv_path, md_path


def _reason_kind(reason: str) -> str:
    """A refusal's reason without its numbers: what the totals are grouped by."""
    text = reason.split(" (and ")[0]
    return "".join(c for c in text if not (c.isdigit() or c == ".")).replace("  ", " ").strip()


def summary(rows: list[ImportRow]) -> dict[str, Counter]:
    """How many files got each verdict, and how many were refused or failed for each kind of reason."""
    return {
        "verdicts": Counter(r.verdict for r in rows),
        "reasons": Counter(_reason_kind(r.reason) for r in rows if r.verdict != "plausible"),
    }


def import_folder(
    inputs: list[str],
    robot: str,
    out_dir: str | Path,
    *,
    jobs: int = 1,
    kind: str = "walk",
    progress: bool = True,
) -> list[ImportRow]:
    """Import every BVH file ``inputs`` name (module docstring) into ``out_dir``; returns the rows, in
    the files' order. Ctrl-C stops the batch after writing the table of the files that finished."""
    from tqdm import tqdm

    load_robot_spec(robot)  # a wrong robot name fails here, once, not in every row
    files = bvh_files(inputs)
    if not files:
        raise ClipError(f"no .bvh files in {', '.join(inputs)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    taken: set[str] = set()
    names = [_clip_name(p, taken) for p in files]
    rows: dict[int, ImportRow] = {}
    bar = tqdm(total=len(files), desc=f"import onto {robot}", unit="file", disable=not progress)
    # fresh interpreters, not forks of this one (which may hold torch's and Warp's threads)
    pool = ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=multiprocessing.get_context("spawn"))
    try:
        futures = {pool.submit(import_one, p, robot, out, n, kind): i for i, (p, n) in enumerate(zip(files, names))}
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                rows[i] = fut.result()
            except Exception as e:  # noqa: BLE001 - a worker that died (out of memory, killed): still a row
                rows[i] = ImportRow(source=str(files[i]), verdict="failed", reason=f"{type(e).__name__}: {e}"[:300])
            bar.update()
            bar.set_postfix(plausible=sum(r.verdict == "plausible" for r in rows.values()))
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        done = [rows[i] for i in sorted(rows)]
        write_table(done, out, robot)
        raise
    finally:
        bar.close()
        pool.shutdown(wait=True, cancel_futures=True)
    ordered = [rows[i] for i in range(len(files))]
    write_table(ordered, out, robot)
    write_figures(ordered, out, robot)
    return ordered


def write_figures(rows: list[ImportRow], out_dir: Path, robot: str) -> list[Path]:
    """``import.png``, the histograms of the batch (:func:`humanoid_rl.motion.plot.plot_dataset`), and the
    pictures of its best and worst plausible clip by their fastest joint (``best.png``, ``worst.png``)."""
    from .clip import load_clip
    from .plot import plot_clip, plot_dataset

    written = [out_dir / "import.png"]
    plot_dataset(rows, str(written[0]), f"BVH import onto {robot}")
    good = sorted((r for r in rows if r.verdict == "plausible"), key=lambda r: float(r.max_joint_speed_rad_s))
    if good:
        spec = load_robot_spec(robot)
        for name, row in (("best", good[0]), ("worst", good[-1])):
            clip = dataclasses.replace(load_clip(out_dir / row.clip), source=f"{name}: {Path(row.source).name}")
            plot_clip(clip, spec, str(out_dir / f"{name}.png"))
            written.append(out_dir / f"{name}.png")
    return written


def family_from_table(out_dir: str | Path, speeds: list[float]) -> list[dict]:
    """For each of ``speeds`` [m/s], the plausible clip of a batch's table (``out_dir/import.csv``) whose
    speed is nearest it, each clip at most once: ``{path, speed, source}`` entries, slowest first, ``speed``
    being the clip's own (what a family config's ``speed`` means)."""
    out = Path(out_dir)
    table = out / "import.csv"
    if not table.is_file():
        raise ClipError(f"{table}: no such table (python -m humanoid_rl.clips import-bvh FOLDER --out {out} makes it)")
    with open(table, newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("verdict") == "plausible" and (out / r["clip"]).is_file()]
    if not rows:
        raise ClipError(f"{table}: no plausible clip to make a family of")
    picked: list[dict] = []
    for target in sorted(speeds):
        free = [r for r in rows if all(r["clip"] != p["clip"] for p in picked)]
        if not free:
            raise ClipError(f"{table}: {len(rows)} plausible clip(s), fewer than the {len(speeds)} speeds asked for")
        best = min(free, key=lambda r: abs(float(r["speed_m_s"]) - target))
        picked.append(best)
    picked.sort(key=lambda r: float(r["speed_m_s"]))
    return [
        {"path": str((out / r["clip"]).resolve()), "speed": round(float(r["speed_m_s"]), 3), "source": r["source"]}
        for r in picked
    ]
