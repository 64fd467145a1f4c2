"""Kill a CPU training run at random moments, many times, resuming it each time: what survives.

A short training run (4 worlds, small networks, a checkpoint every ``--checkpoint-every``
iterations, CSV and TensorBoard logs, the periodic walking test on) is started with
``train.resume=auto`` and killed, again and again, until it has been killed ``--kills`` times; then it
runs to its end. Each kill is one of:

- ``sigkill``: SIGKILL at a random moment once the run has logged a new iteration;
- ``checkpoint_write``, ``after_collect``, ``walking_test``: SIGKILL at that named point
  (:mod:`humanoid_rl.faults`), the N-th time it is reached (N random): inside a checkpoint write,
  between collection and update, inside the walking test;
- ``sigterm``, ``sigint``: SIGTERM or Ctrl-C's SIGINT at a random moment; the run should save
  ``last.pt`` and exit 143 / 130 without a traceback.

After each kill it measures: the iterations lost (the last iteration logged before the kill less the
one the next start resumes from), whether every checkpoint in the run still loads, and half-written
files left behind. At the end: whether the CSV and TensorBoard logs hold exactly one row per
iteration, and how far the final policy is from that of the same run made without kills.

    python bench/faults.py --kills 20 --out runs/faults.json          # the long version (minutes)
    python bench/faults.py --kinds checkpoint_write sigterm --iterations 6 --no-reference   # two faults, quickly
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
KINDS = ("sigkill", "checkpoint_write", "after_collect", "walking_test", "sigterm", "sigint")
TINY = [
    "+experiment=ppo",
    "+size=tiny",  # conf/size/tiny.yaml: 4 worlds on flat ground, small networks
    "device=cpu",
    "train.evaluate=false",
    "train.walk_test_every=2",
    "eval.episodes=2",
    "eval.seconds=1.0",
    "logger.backends=[csv,tensorboard]",
    "seed=0",
]


def train_command(run: Path, iterations: int, checkpoint_every: int) -> list[str]:
    return [
        sys.executable,
        "-m",
        "humanoid_rl.train",
        *TINY,
        f"train.max_iterations={iterations}",
        f"train.checkpoint_every={checkpoint_every}",
        "train.resume=auto",
        f"hydra.run.dir={run}",
    ]


def csv_steps(run: Path, name: str = "episode/return_mean") -> list[int]:
    path = run / "csv" / "scalars" / f"{name}.csv"
    if not path.is_file():
        return []
    steps = []
    for line in path.read_text().splitlines():
        try:
            steps.append(int(line.split(",")[0]))
        except ValueError:
            continue
    return steps


def tensorboard_steps(run: Path, name: str = "episode/return_mean") -> list[int]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run / "tensorboard"), size_guidance={"scalars": 0})
    acc.Reload()
    return [e.step for e in acc.Scalars(name)] if name in acc.Tags()["scalars"] else []


def checkpoint_health(run: Path) -> tuple[int, int, list[str], int | None]:
    """(checkpoints, unreadable ones, their errors, last.pt's iteration)."""
    from humanoid_rl.agents.checkpoint import CheckpointError, load_checkpoint

    files = sorted((run / "checkpoints").glob("*.pt"))
    bad, errors, last = 0, [], None
    for f in files:
        try:
            ckpt = load_checkpoint(f)
            if f.name == "last.pt":
                last = int(ckpt["iteration"])
        except CheckpointError as e:
            bad += 1
            errors.append(str(e))
    return len(files), bad, errors, last


def kill_once(run: Path, kind: str, rng: random.Random, args, log) -> dict:
    """Start (or resume) the run and kill it one way; what the kill did."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    if kind in ("checkpoint_write", "after_collect", "walking_test"):
        env["HUMANOID_RL_KILL_AT"] = f"{kind}:{rng.randint(1, 3)}"
    before = csv_steps(run)
    proc = subprocess.Popen(
        train_command(run, args.iterations, args.checkpoint_every), cwd=ROOT, env=env, stdout=log, stderr=log
    )
    t0 = time.monotonic()
    if kind in ("sigkill", "sigterm", "sigint"):
        # once the run logs an iteration it had not logged before, a random moment later
        while proc.poll() is None and len(csv_steps(run)) <= len(before) and time.monotonic() - t0 < 300:
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 1.5))
        if proc.poll() is None:
            proc.send_signal({"sigkill": signal.SIGKILL, "sigterm": signal.SIGTERM, "sigint": signal.SIGINT}[kind])
    rc = proc.wait(timeout=600)
    reached = max(csv_steps(run), default=0)
    files, bad, errors, last = checkpoint_health(run)
    leftovers = sorted(p.name for p in (run / "checkpoints").glob(".*.tmp"))
    return {
        "kind": kind,
        "kill_at": env.get("HUMANOID_RL_KILL_AT"),
        "exit_status": rc,
        "seconds": round(time.monotonic() - t0, 1),
        "iteration_reached": reached,
        "last_checkpoint": last,
        "checkpoints": files,
        "unreadable": bad,
        "errors": errors,
        "half_written_files": leftovers,
    }


def final_actor(run: Path) -> dict[str, torch.Tensor]:
    from humanoid_rl.agents.checkpoint import load_checkpoint

    return load_checkpoint(run / "checkpoints" / "last.pt")["actor"]


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--iterations", type=int, default=24, help="the run's train.max_iterations")
    p.add_argument("--checkpoint-every", type=int, default=2)
    p.add_argument("--seed", type=int, default=0, help="of the kill schedule")
    p.add_argument("--dir", type=Path, default=None, help="where the runs go (default: a temporary folder)")
    p.add_argument("--out", type=Path, default=None, help="write the measurements as JSON here")
    p.add_argument(
        "--kinds",
        nargs="+",
        choices=KINDS,
        default=None,
        help="these kills in this order (default: each kind in turn, shuffled)",
    )
    p.add_argument("--no-reference", action="store_true", help="skip the run without kills (and the policy comparison)")
    args = p.parse_args(argv)
    import tempfile

    base = args.dir or Path(tempfile.mkdtemp(prefix="faults_"))
    base.mkdir(parents=True, exist_ok=True)
    run, reference = base / "killed", base / "reference"
    rng = random.Random(args.seed)
    log = open(base / "runs.log", "ab")
    kills = []
    if args.kinds:
        kinds = list(args.kinds)
    else:
        kinds = [KINDS[i % len(KINDS)] for i in range(args.kills)]
        rng.shuffle(kinds)
    for kind in kinds:
        if (run / "checkpoints" / "last.pt").is_file():
            from humanoid_rl.agents.checkpoint import load_checkpoint

            if int(load_checkpoint(run / "checkpoints" / "last.pt")["iteration"]) >= args.iterations:
                break  # the run has finished: no more to kill
        resumed_from = checkpoint_health(run)[3] or 0
        k = kill_once(run, kind, rng, args, log)
        k["resumed_from"] = resumed_from
        k["iterations_lost"] = max(0, k["iteration_reached"] - (k["last_checkpoint"] or 0))
        kills.append(k)
        print(
            f"{len(kills):2d} {kind:16s} exit {k['exit_status']:4d}  resumed from {resumed_from:3d}, reached "
            f"{k['iteration_reached']:3d}, last.pt {k['last_checkpoint']}, lost {k['iterations_lost']}, "
            f"unreadable {k['unreadable']}"
        )
    rc = subprocess.run(train_command(run, args.iterations, args.checkpoint_every), cwd=ROOT, stdout=log, stderr=log)
    diff = scale = None
    ref_ok = True
    if not args.no_reference:
        ref = subprocess.run(
            train_command(reference, args.iterations, args.checkpoint_every), cwd=ROOT, stdout=log, stderr=log
        )
        ref_ok = ref.returncode == 0
        a, b = final_actor(run), final_actor(reference)
        diff = max(float((a[k] - b[k]).abs().max()) for k in a)
        scale = max(float(b[k].abs().max()) for k in b)
    steps, tb = csv_steps(run), tensorboard_steps(run)
    want = list(range(1, args.iterations + 1))
    graceful = [k for k in kills if k["kind"] in ("sigterm", "sigint")]
    out = {
        "kills": len(kills),
        "survived": sum(1 for k in kills if k["unreadable"] == 0) if rc.returncode == 0 else 0,
        "finished": rc.returncode == 0 and ref_ok,
        "iterations": args.iterations,
        "checkpoint_every": args.checkpoint_every,
        "iterations_lost_max": max((k["iterations_lost"] for k in kills), default=0),
        "iterations_lost_mean": sum(k["iterations_lost"] for k in kills) / max(1, len(kills)),
        "unreadable_checkpoints": sum(k["unreadable"] for k in kills),
        "temporary_files_left_by_kills": sum(1 for k in kills if k["half_written_files"]),
        "temporary_files_at_the_end": len(list((run / "checkpoints").glob(".*.tmp"))),
        "graceful_stops": len(graceful),
        "graceful_stops_clean": sum(1 for k in graceful if k["exit_status"] in (130, 143, 0)),
        "csv_rows": {"duplicated": len(steps) - len(set(steps)), "missing": len(set(want) - set(steps))},
        "tensorboard_rows": {"duplicated": len(tb) - len(set(tb)), "missing": len(set(want) - set(tb))},
        "final_policy_max_abs_diff": diff,
        "final_policy_max_abs_param": scale,
        "kill_log": kills,
        "run_dir": str(base),
    }
    print(json.dumps({k: v for k, v in out.items() if k != "kill_log"}, indent=1))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
