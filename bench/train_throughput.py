"""Training throughput against world count: samples/s of whole PPO iterations, the split between
collecting and updating, and the raw simulation core's env-steps/s measured in the same process.

A sample is one env step of one world (a frame). Each row builds a Trainer (no logging to disk
beyond a temporary run directory), runs a few warm-up iterations, then times ``--iterations``
iterations.

    python bench/train_throughput.py --device cpu --worlds 16 64 --iterations 3
    python bench/train_throughput.py --device cuda:0 --worlds 1024 4096 8192 --out train_bench.json

``--profile-update``: after the rows, one update of a collected batch at the largest world count
under ``torch.profiler``: host and device time, kernel launches, host syncs and the top ops (is
the update bound by its launches or by the GPU?).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time

import torch
import warp as wp
from sim_throughput import card_name
from sim_throughput import measure as measure_sim

from humanoid_rl.agents import Trainer
from humanoid_rl.config import compose_config
from humanoid_rl.evaluation.figures import read_scalars


def measure_train(overrides: list[str], worlds: int, device: str, iterations: int, warmup: int) -> dict:
    cfg = compose_config(
        [
            *overrides,
            f"device={device}",
            f"env.num_envs={worlds}",
            f"train.max_iterations={warmup + iterations}",
            "train.progress=false",
            "train.checkpoint_every=1000000",
            "logger.backends=[csv]",
            "train.early_stop.patience=0",
        ]
    )
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir)
        t0 = time.perf_counter()
        trainer.train()
        wall = time.perf_counter() - t0
        s = read_scalars(run_dir)  # every iteration's own timing, as the training loop logged it
        rows = list(zip(s["perf/collect_s"][1], s["perf/update_s"][1], strict=True))
    timed = rows[warmup:]
    collect = sum(r[0] for r in timed) / len(timed)
    update = sum(r[1] for r in timed) / len(timed)
    frames = trainer.frames_per_batch
    return {
        "worlds": worlds,
        "frames_per_iteration": frames,
        "collect_s": collect,
        "update_s": update,
        "samples_per_s": frames / (collect + update),
        "collect_samples_per_s": frames / collect,
        "update_share": update / (collect + update),
        "wall_s": wall,
    }


def profile_update(overrides: list[str], worlds: int, device: str, top: int = 12) -> dict:
    """One PPO update (the trainer's own ``_update``) of one collected batch, profiled after a warm-up one."""
    from torch.autograd import DeviceType
    from torch.profiler import ProfilerActivity, profile

    cfg = compose_config(
        [*overrides, f"device={device}", f"env.num_envs={worlds}", "train.progress=false", "logger.backends=[csv]"]
    )
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir)
        with torch.no_grad():
            batch = trainer.env.rollout(trainer.tcfg.steps_per_env, trainer.actor, break_when_any_done=False)
        cuda = device.startswith("cuda")
        sync = torch.cuda.synchronize if cuda else (lambda: None)
        trainer._update(batch.clone())  # warm-up: allocator, cuBLAS handles, lazy inits
        sync()
        activities = [ProfilerActivity.CPU] + ([ProfilerActivity.CUDA] if cuda else [])
        t0 = time.perf_counter()
        with profile(activities=activities) as prof:
            trainer._update(batch.clone())
            sync()
        wall = time.perf_counter() - t0
    events = prof.key_averages()
    count = lambda name: sum(e.count for e in events if e.key == name)  # noqa: E731
    # top-level aten calls, counted as bench/env_ops.py counts them: each a dispatch, on a GPU mostly a launch
    top_level = sum(
        1
        for e in prof.events()
        if e.name.startswith("aten::") and not (e.cpu_parent and e.cpu_parent.name.startswith("aten::"))
    )
    # the kernels' own time, counted as the profiler's table totals it: an aten op's "self device time" is its
    # kernels' again, so summing every event's would count each kernel twice
    device_us = sum(
        e.self_device_time_total for e in events if e.device_type == DeviceType.CUDA and not e.is_user_annotation
    )
    sort = "self_cuda_time_total" if cuda else "self_cpu_time_total"
    return {
        "worlds": worlds,
        "frames": batch.numel(),
        "wall_s": wall,
        "device_busy_s": device_us / 1e6,
        "aten_calls": top_level,
        "kernel_launches": sum(
            count(k) for k in ("cudaLaunchKernel", "cuLaunchKernel", "cudaLaunchKernelExC", "cudaGraphLaunch")
        ),
        "host_syncs": count("cudaStreamSynchronize") + count("cudaDeviceSynchronize"),
        "top": events.table(sort_by=sort, row_limit=top),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, nargs="+", default=[16, 64])
    p.add_argument("--iterations", type=int, default=5)
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--seconds", type=float, default=3.0, help="timed stepping of the raw simulation core per row")
    p.add_argument("--overrides", nargs="*", default=["+experiment=ppo"])
    p.add_argument("--profile-update", action="store_true", help="profile one update at the largest world count")
    p.add_argument("--out")
    args = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    card = card_name(args.device)
    print(f"device {args.device} ({card}), overrides {args.overrides}")
    print(
        f"{'worlds':>7} {'samples/s':>11} {'collect/s':>11} {'sim core/s':>11} "
        f"{'collect s':>10} {'update s':>9} {'update %':>9}"
    )
    rows = []
    for worlds in args.worlds:
        row = measure_train(args.overrides, worlds, args.device, args.iterations, args.warmup)
        row["sim_env_steps_per_s"] = measure_sim(
            compose_config(args.overrides), worlds, args.device, True, args.seconds
        )["env_steps_per_s"]
        rows.append(row)
        print(
            f"{worlds:7d} {row['samples_per_s']:11,.0f} "
            f"{row['collect_samples_per_s']:11,.0f} {row['sim_env_steps_per_s']:11,.0f}"
            f" {row['collect_s']:10.3f} {row['update_s']:9.3f} {100 * row['update_share']:8.0f}%",
            flush=True,
        )
        if args.device.startswith("cuda"):
            torch.cuda.empty_cache()
    out = {"device": args.device, "card": card, "overrides": args.overrides, "rows": rows}
    if args.profile_update:
        prof = profile_update(args.overrides, max(args.worlds), args.device)
        print(prof.pop("top"))
        print(
            f"one update of {prof['frames']:,} frames ({prof['worlds']} worlds): {prof['wall_s']:.3f} s wall, "
            f"{prof['aten_calls']:,} top-level aten calls, device busy {prof['device_busy_s']:.3f} s, "
            f"{prof['kernel_launches']:,} kernel launches, {prof['host_syncs']} host syncs"
        )
        out["update_profile"] = prof
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
