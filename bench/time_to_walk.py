"""Time to walk: named configs trained from scratch until the walking test first passes, K at a time.

Each (config, seed) trains in its own run directory with ``train.walk_test_every`` and
``train.stop_after_walking=0``, so it stops at its first pass, or at the cap (``--cap-iterations``).
A run resumes where it stopped (``train.resume=auto``): the same command again, on the same machine
or with the run directories carried to another, goes on with the unfinished runs and skips the
finished ones, so a cap longer than one command's time limit is made in several calls
(``--call-minutes`` bounds each; ``--wall-minutes`` bounds the whole command, so that runs one after
another fit a machine's time limit and the table is written). ``--parallel K`` trains K runs side by
side on the card (one process each; ``bench/train_concurrency.py`` says what K costs); the headline time to walk is made
with ``--parallel 1``, alone on the card. The table (``--out``, markdown, and the same as JSON
beside it) has, per run: iterations, frames and training minutes at the first pass (or the cap),
how many runs shared the device, and the walking test's figures at the pass; and per config the
median over its seeds.

    python bench/time_to_walk.py --configs bench/time_to_walk.yaml --seeds 0 1 2 --device cuda \\
        --parallel 1 --cap-iterations 400 --call-minutes 9 --runs runs/ttw --out runs/ttw/table.md
    python bench/time_to_walk.py --configs CONFIGS.yaml --seeds 0 --device cpu --size tiny \\
        --cap-iterations 2 --walk-test-every 1 --runs /tmp/ttw --out /tmp/ttw/table.md      (CPU, CI)

``--configs`` is a yaml mapping each config's name to its list of Hydra overrides (added to
``+experiment=ppo``); ``bench/time_to_walk.yaml`` lists the baseline and the levers.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from humanoid_rl.agents.checkpoint import CheckpointError, load_checkpoint  # noqa: E402


def _args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--configs", required=True, help="yaml: {name: [overrides...]}")
    p.add_argument("--only", nargs="+", help="run only these of its configs")
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--device", default="cuda")
    p.add_argument("--size", help="a conf/size preset (tiny: the CPU check)")
    p.add_argument("--parallel", type=int, default=1, help="runs side by side on the device")
    p.add_argument("--cap-iterations", type=int, default=400, help="a run that has not walked by then stops")
    p.add_argument("--walk-test-every", type=int, default=25, help="iterations between in-training walking tests")
    p.add_argument(
        "--call-minutes",
        type=float,
        default=None,
        help="each run's train.max_minutes in this call: its training loop, walking tests included",
    )
    p.add_argument(
        "--wall-minutes",
        type=float,
        default=None,
        help="this command's whole wall time: a batch starts only with time left for its start, some training "
        "and its end, and trains at most until then; the table is written either way",
    )
    p.add_argument("--runs", default="runs/time_to_walk", help="the folder of the run directories")
    p.add_argument("--out", default=None, help="the table (markdown; .json beside it); default: RUNS/table.md")
    p.add_argument("--extra", nargs="*", default=[], help="overrides added to every config (eval.episodes=...)")
    return p.parse_args(argv)


def _state(run: Path) -> dict | None:
    """What the run's newest checkpoint says: iteration, frames, minutes, the first pass; None if none."""
    for name in ("last.pt", "walking.pt"):
        try:
            ckpt = load_checkpoint(run / "checkpoints" / name)
        except CheckpointError:
            continue
        progress = ckpt.get("progress") or {}
        return {
            "iteration": int(ckpt["iteration"]),
            "frames": int(ckpt["frames"]),
            "train_minutes": float(progress.get("train_seconds", 0.0)) / 60,
            "first_walking": progress.get("first_walking"),
        }
    return None


def _done(state: dict | None, cap: int) -> bool:
    return state is not None and (state["first_walking"] is not None or state["iteration"] >= cap)


# what a run spends outside train.max_minutes: imports, building the worlds, loading the kernels, the last
# checkpoint (about 25 s on a card, docs/performance.md), with room to spare
RUN_OVERHEAD_MINUTES = 0.75
SHORTEST_TRAINING_MINUTES = 0.5  # a batch that would train less than this is not started


def _minutes_for_batch(args, started: float) -> float | None:
    """train.max_minutes for the next batch: --call-minutes, shortened to what --wall-minutes leaves;
    0 when too little is left to start one."""
    if args.wall_minutes is None:
        return args.call_minutes
    left = args.wall_minutes - (time.time() - started) / 60 - RUN_OVERHEAD_MINUTES
    if left < SHORTEST_TRAINING_MINUTES:
        return 0.0
    return left if args.call_minutes is None else min(args.call_minutes, left)


def _command(args, overrides: list[str], seed: int, run: Path, minutes: float | None) -> list[str]:
    """The run's training command; ``minutes`` (train.max_minutes) from :func:`_minutes_for_batch`."""
    cmd = [sys.executable, "-m", "humanoid_rl.train", "+experiment=ppo"]
    cmd += [f"+size={args.size}"] if args.size else []
    cmd += [
        f"device={args.device}",
        f"seed={seed}",
        f"hydra.run.dir={run}",
        "train.resume=auto",
        f"train.max_iterations={args.cap_iterations}",
        f"train.walk_test_every={args.walk_test_every}",
        "train.stop_after_walking=0",
        "train.early_stop.patience=0",
        f"train.checkpoint_every={args.walk_test_every}",
        "train.progress=false",
    ]
    if minutes:
        cmd.append(f"train.max_minutes={minutes:.3f}")
    return cmd + list(overrides) + list(args.extra)


def _shared_by(run: Path) -> int:
    """The most runs that trained side by side with this one in any call (1: it had the device alone)."""
    f = run / "shared_by.txt"
    return int(f.read_text()) if f.is_file() else 0


def _row(name: str, seed: int, run: Path, cap: int) -> dict:
    state = _state(run)
    row = {"config": name, "seed": seed, "shared_by": _shared_by(run)}
    if state is None:
        return row | {"status": "not started"}
    walked = state["first_walking"]
    if walked is not None:
        figures = {k: walked.get(k) for k in ("fall_rate", "velocity_error", "heading_error_deg")}
        return row | {
            "status": "walked",
            "iterations": walked["iteration"],
            "frames": walked["frames"],
            "minutes": round(walked["train_minutes"], 2),
            **figures,
        }
    status = "capped" if state["iteration"] >= cap else "unfinished"
    return row | {
        "status": status,
        "iterations": state["iteration"],
        "frames": state["frames"],
        "minutes": round(state["train_minutes"], 2),
    }


def _table(rows: list[dict], args) -> str:
    cols = [
        "config",
        "seed",
        "status",
        "iterations",
        "frames",
        "minutes",
        "shared_by",
        "fall_rate",
        "velocity_error",
        "heading_error_deg",
    ]
    lines = [
        f"# Time to walk ({args.device}, {args.parallel} run(s) at a time, cap {args.cap_iterations} iterations, "
        f"walking test every {args.walk_test_every})",
        "",
        "| " + " | ".join(cols) + " |",
        "| " + " | ".join("---" for _ in cols) + " |",
    ]
    for r in rows:
        cells = [r.get(c, "") for c in cols]
        lines.append("| " + " | ".join(f"{c:.3g}" if isinstance(c, float) else str(c) for c in cells) + " |")
    lines += [
        "",
        "| config | on the card | seeds walked | median minutes to walk | median iterations |",
        "| --- | --- | --- | --- | --- |",
    ]
    for (name, card), mine in _groups(rows).items():
        walked = [r for r in mine if r.get("status") == "walked"]
        if len(walked) == len(mine):
            minutes = f"{statistics.median(r['minutes'] for r in walked):.2f}"
            iters = f"{statistics.median(r['iterations'] for r in walked):g}"
        else:  # a seed that has not walked: the median is not known yet
            minutes, iters = "not all walked", "-"
        lines.append(f"| {name} | {card} | {len(walked)} of {len(mine)} | {minutes} | {iters} |")
    return "\n".join(lines) + "\n"


def _groups(rows: list[dict]) -> dict[tuple[str, str], list[dict]]:
    """The rows by config and by whether each run had the card alone: a median is over runs of one
    kind only, since minutes on a shared card are not minutes alone (the headline is alone)."""
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        card = "alone" if r["shared_by"] <= 1 else "shared"
        groups.setdefault((r["config"], card), []).append(r)
    return groups


def main(argv=None) -> int:
    args = _args(argv)
    configs = yaml.safe_load(Path(args.configs).read_text())
    if not isinstance(configs, dict) or not all(isinstance(v, list) for v in configs.values()):
        raise SystemExit(f"{args.configs}: expected a mapping of config name to a list of overrides")
    if args.only:
        configs = {k: configs[k] for k in args.only}
    runs = Path(args.runs)
    runs.mkdir(parents=True, exist_ok=True)
    jobs = [(name, seed, runs / f"{name}_s{seed}") for name in configs for seed in args.seeds]
    todo = [j for j in jobs if not _done(_state(j[2]), args.cap_iterations)]
    print(f"{len(jobs)} runs, {len(todo)} to train, {args.parallel} at a time", flush=True)
    for name, seed, run in jobs:
        if args.parallel == 1 and (name, seed, run) not in todo and _shared_by(run) > 1:
            print(
                f"  {name} seed {seed} finished sharing the device with {_shared_by(run) - 1} other run(s): "
                f"it stays a shared run; for one alone, name another --runs folder",
                flush=True,
            )
    started = time.time()
    while todo:
        minutes = _minutes_for_batch(args, started)
        if minutes == 0.0:
            left = f"{len(todo)} run(s) not started"
            print(f"  --wall-minutes={args.wall_minutes:g} leaves too little time: {left}", flush=True)
            break
        batch, todo = todo[: args.parallel], todo[args.parallel :]
        procs = []
        for name, seed, run in batch:
            run.mkdir(parents=True, exist_ok=True)
            (run / "shared_by.txt").write_text(str(max(_shared_by(run), len(batch))))
            log = open(run / "stdout.log", "ab")
            cmd = _command(args, configs[name], seed, run, minutes)
            procs.append((name, seed, subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT), log))
        t0 = time.time()
        for name, seed, proc, log in procs:
            rc = proc.wait()
            log.close()
            print(f"  {name} seed {seed}: exit {rc} after {time.time() - t0:.0f} s", flush=True)
    rows = [_row(name, seed, run, args.cap_iterations) for name, seed, run in jobs]
    out = Path(args.out) if args.out else runs / "table.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(_table(rows, args))
    out.with_suffix(".json").write_text(json.dumps(rows, indent=1))
    print(out.read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
