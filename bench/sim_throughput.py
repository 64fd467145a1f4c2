"""Simulation throughput against world count: physics-steps/s and env-steps/s, captured or not.

An env-step is one policy step (1/60 s) of one world: ``substeps`` physics steps, the contact
sensor, the flags, scheduled pushes, and a masked reset of fallen or invalid worlds. The robots
get random PD targets around the default pose, so they move, fall and are reset as in training.

    python bench/sim_throughput.py --device cpu --worlds 1 4 16 64 256
    python bench/sim_throughput.py --device cuda:0 --worlds 256 1024 4096 16384 --out bench.json
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import warnings

import torch
import warp as wp

from humanoid_rl.config import compose_config
from humanoid_rl.sim import sim_from_config


def card_name(device: str) -> str:
    """The GPU's name for cuda devices, the processor's otherwise (benchmarks record it)."""
    wp.init()
    return wp.get_device(device).name if device.startswith("cuda") else platform.processor() or "cpu"


def measure(cfg: dict, worlds: int, device: str, capture: bool, seconds: float) -> dict:
    cfg = {**cfg, "sim": {**cfg["sim"], "graph_capture": capture}}
    if device.startswith("cuda"):
        torch.cuda.synchronize()
        free_before = torch.cuda.mem_get_info()[0]
    t0 = time.perf_counter()
    sim = sim_from_config(cfg, world_count=worlds, device=device)
    build_s = time.perf_counter() - t0
    sim.reset(torch.ones(worlds, dtype=torch.bool, device=sim.device))
    gen = torch.Generator(device=sim.device).manual_seed(0)

    def one_step():
        noise = torch.randn(worlds, sim.num_joints, generator=gen, device=sim.device) * 0.3
        sim.set_joint_targets(sim.default_joint_pos + noise)
        sim.step()
        sim.reset(sim.fallen | sim.invalid)

    for _ in range(5):  # warm-up: kernels load, first launches
        one_step()
    host_syncs = None
    if device.startswith("cuda"):
        # torch reports every host synchronization it makes (an .item(), a data-dependent shape)
        torch.cuda.synchronize()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            torch.cuda.set_sync_debug_mode("warn")
            for _ in range(5):
                one_step()
            torch.cuda.set_sync_debug_mode("default")
        host_syncs = sum("synchroniz" in str(w.message) for w in caught)
    sync = torch.cuda.synchronize if device.startswith("cuda") else (lambda: None)
    sync()
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds or steps < 5:
        one_step()
        steps += 1
        if steps % 10 == 0:
            sync()
    sync()
    elapsed = time.perf_counter() - t0
    env_steps = steps * worlds / elapsed
    row = {
        "worlds": worlds,
        "capture": capture,
        "env_steps_per_s": env_steps,
        "physics_steps_per_s": env_steps * sim.cfg.substeps,
        "build_s": build_s,
    }
    if device.startswith("cuda"):
        row["gpu_mem_mb"] = (free_before - torch.cuda.mem_get_info()[0]) / 2**20
        row["torch_host_syncs_in_5_steps"] = host_syncs
    return row


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, nargs="+", default=[1, 4, 16, 64, 256])
    p.add_argument("--seconds", type=float, default=3.0, help="timed stepping per row")
    p.add_argument("--capture", choices=["both", "on", "off"], default="both")
    p.add_argument("--overrides", nargs="*", default=[], help="Hydra overrides, e.g. terrain=flat")
    p.add_argument("--out", help="write the rows as JSON here")
    args = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    cfg = compose_config(args.overrides)
    modes = {"both": [True, False], "on": [True], "off": [False]}[args.capture]
    card = card_name(args.device)
    print(f"device {args.device} ({card}), overrides {args.overrides}, torch threads {torch.get_num_threads()}")
    print(
        f"{'worlds':>7} {'capture':>7} {'env-steps/s':>12} "
        f"{'physics-steps/s':>16} {'build s':>8} {'GPU MB':>8} {'syncs':>6}"
    )
    rows = []
    for worlds in args.worlds:
        for capture in modes:
            row = measure(cfg, worlds, args.device, capture, args.seconds)
            rows.append(row)
            mem = (
                f"{row['gpu_mem_mb']:8.0f} {row['torch_host_syncs_in_5_steps']:6d}"
                if "gpu_mem_mb" in row
                else f"{'-':>8} {'-':>6}"
            )
            print(
                f"{worlds:7d} {str(capture):>7} {row['env_steps_per_s']:12,.0f} {row['physics_steps_per_s']:16,.0f}"
                f" {row['build_s']:8.1f} {mem}",
                flush=True,
            )
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": args.device, "card": card, "overrides": args.overrides, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
