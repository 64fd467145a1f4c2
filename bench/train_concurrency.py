"""How many training processes one card should run side by side: the aggregate iterations per
second (and samples/s) of P processes training at once, and their memory, for each P asked for.

Each process is one job of the sweep being planned (by default a cell of ``+experiment=ablation``:
PPO on the paper's reward), with its own seed. It builds its Trainer, trains ``--warmup``
iterations (kernel loading, graph capture, the first updates), then waits until every process is
warm; all start their ``--iterations`` timed iterations together. The aggregate rate is the
iterations all processes made over the wall time from that start to the last one's end; the
per-process rate is over each one's own iteration time (the trainer's ``train_seconds``).

Memory: on a GPU, the card's used memory (``nvidia-smi``) at its peak during the timed
iterations, less what was in use before the processes started, and each process's share as
``nvidia-smi`` lists it; on a CPU, each process's peak resident set.

    python bench/train_concurrency.py --device cpu --worlds 16 --processes 1 2 --iterations 3
    python bench/train_concurrency.py --device cuda:0 --worlds 8192 --processes 1 2 4 --out concurrency.json
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import queue as queue_mod
import resource
import subprocess
import tempfile
import time

DEFAULT_OVERRIDES = ["+experiment=ablation", "algo=ppo", "reward=paper"]


def worker(
    rank: int, overrides: list[str], worlds: int, device: str, warmup: int, iterations: int, ready, go, results
) -> None:
    import warp as wp

    from humanoid_rl.agents import Trainer
    from humanoid_rl.config import compose_config

    wp.config.log_level = wp.LOG_WARNING
    cfg = compose_config(
        [
            *overrides,
            f"device={device}",
            f"env.num_envs={worlds}",
            f"train.max_iterations={warmup}",
            f"seed={rank}",
            "train.progress=false",
            "train.checkpoint_every=1000000",
            "logger.backends=[csv]",
            "train.early_stop.patience=0",
            "train.walk_test_every=0",
            "train.stop_after_walking=null",
            "train.max_minutes=null",
        ]
    )
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir)
        trainer.train()  # the warm-up iterations
        ready.put(rank)
        go.wait()
        trainer.max_iterations = warmup + iterations
        seconds0, t0 = trainer.train_seconds, time.monotonic()
        trainer.train()
        results.put(
            {
                "rank": rank,
                "start": t0,
                "end": time.monotonic(),
                "iterations": trainer.iteration - warmup,
                "iteration_seconds": trainer.train_seconds - seconds0,
                "frames_per_iteration": trainer.frames_per_batch,
                "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            }
        )


def gpu_memory_mb() -> tuple[float, dict[int, float]]:
    """The card's used memory and each compute process's, in MiB, as nvidia-smi reports them."""
    total = subprocess.run(
        ["nvidia-smi", "--query-gpu=memory.used", "--format=csv,noheader,nounits"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()[0]
    apps = subprocess.run(
        ["nvidia-smi", "--query-compute-apps=pid,used_memory", "--format=csv,noheader,nounits"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    per_pid = {int(p): float(m) for p, m in (line.split(",") for line in apps.strip().splitlines() if line.strip())}
    return float(total), per_pid


def measure(
    processes: int, overrides: list[str], worlds: int, device: str, warmup: int, iterations: int, timeout: float
) -> dict:
    on_gpu = device.startswith("cuda")
    ctx = mp.get_context("spawn")  # CUDA and Warp cannot be forked into
    ready, results, go = ctx.Queue(), ctx.Queue(), ctx.Event()
    base_mb = gpu_memory_mb()[0] if on_gpu else 0.0
    procs = [
        ctx.Process(
            target=worker, args=(r, overrides, worlds, device, warmup, iterations, ready, go, results), daemon=True
        )
        for r in range(processes)
    ]
    for p in procs:
        p.start()

    def collect(q, n: int, what: str, poll=None) -> list:
        got, deadline = [], time.monotonic() + timeout
        while len(got) < n:
            try:
                got.append(q.get(timeout=0.5))
                continue
            except queue_mod.Empty:
                pass
            if poll is not None:
                poll()
            dead = [p.exitcode for p in procs if p.exitcode not in (None, 0)]
            if dead or time.monotonic() > deadline:
                for p in procs:
                    p.kill()
                why = f"a process exited with {dead[0]}" if dead else f"none came within {timeout:.0f} s"
                raise RuntimeError(f"{processes} processes of {worlds} worlds: {what}: {why}")
        return got

    collect(ready, processes, "waiting for the warm-up")
    peak = {"total": 0.0, "per_pid": {}}

    def sample_memory() -> None:
        if on_gpu:
            total, per_pid = gpu_memory_mb()
            peak["total"] = max(peak["total"], total)
            for pid, mb in per_pid.items():
                peak["per_pid"][pid] = max(peak["per_pid"].get(pid, 0.0), mb)

    go.set()
    rows = sorted(collect(results, processes, "timed iterations", poll=sample_memory), key=lambda r: r["rank"])
    for p in procs:
        p.join(timeout=60)
    window = max(r["end"] for r in rows) - min(r["start"] for r in rows)
    total_iterations = sum(r["iterations"] for r in rows)
    pids = {p.pid for p in procs}
    return {
        "processes": processes,
        "worlds": worlds,
        "iterations_each": iterations,
        "window_s": window,
        "aggregate_iterations_per_s": total_iterations / window,
        "aggregate_samples_per_s": sum(r["iterations"] * r["frames_per_iteration"] for r in rows) / window,
        "per_process_iterations_per_s": [r["iterations"] / r["iteration_seconds"] for r in rows],
        "gpu_mem_mb": peak["total"] - base_mb if on_gpu else None,
        "gpu_mem_mb_per_process": [mb for pid, mb in peak["per_pid"].items() if pid in pids] if on_gpu else None,
        "max_rss_mb_per_process": [r["max_rss_mb"] for r in rows],
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, default=8192, help="worlds of each process")
    p.add_argument("--processes", type=int, nargs="+", default=[1, 2, 4])
    p.add_argument("--warmup", type=int, default=3, help="iterations before the timed ones")
    p.add_argument("--iterations", type=int, default=10, help="timed iterations of each process")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds to wait for each phase")
    p.add_argument("--overrides", nargs="*", default=DEFAULT_OVERRIDES, help="Hydra overrides of every process")
    p.add_argument("--out", help="write the rows as JSON here")
    args = p.parse_args()
    if min(args.processes) < 1 or args.warmup < 1 or args.iterations < 1:
        p.error("--processes, --warmup and --iterations must be >= 1")
    from sim_throughput import card_name

    card = card_name(args.device)
    print(f"device {args.device} ({card}), {args.worlds} worlds a process, overrides {args.overrides}")
    print(
        f"{'processes':>9} {'it/s (all)':>10} {'samples/s (all)':>16} "
        f"{'it/s each':>22} {'GPU MB':>8} {'RSS MB each':>14}"
    )
    rows = []
    for n in args.processes:
        r = measure(n, args.overrides, args.worlds, args.device, args.warmup, args.iterations, args.timeout)
        rows.append(r)
        each = " ".join(f"{x:.2f}" for x in r["per_process_iterations_per_s"])
        mem = f"{r['gpu_mem_mb']:8.0f}" if r["gpu_mem_mb"] is not None else f"{'-':>8}"
        rss = " ".join(f"{x:.0f}" for x in r["max_rss_mb_per_process"])
        print(
            f"{n:9d} {r['aggregate_iterations_per_s']:10.2f} "
            f"{r['aggregate_samples_per_s']:16,.0f} {each:>22} {mem} {rss:>14}",
            flush=True,
        )
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": args.device, "card": card, "overrides": args.overrides, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
