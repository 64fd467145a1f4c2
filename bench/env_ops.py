"""Torch operations per env step of the training collector: the host-side cost that the GPU
cannot hide (each is a kernel launch or at least a dispatch) besides the captured physics graph.

Counts the top-level ``aten::`` calls (not the ones nested inside another) while TorchRL's
collector steps the training env (observation normalization, reward transform, policy) for a few
batches, with and without the env's auto-reset; on a GPU also the CUDA kernel launches.

    python bench/env_ops.py --device cpu
    python bench/env_ops.py --device cuda:0 --worlds 4096
"""

from __future__ import annotations

import argparse
import json
import tempfile
import warnings

import torch
import warp as wp
from torchrl.collectors import Collector

from humanoid_rl.agents import Trainer
from humanoid_rl.config import compose_config


def count(device: str, worlds: int, autoreset: bool, steps: int, batches: int, overrides: list[str]) -> dict:
    cfg = compose_config(
        ["+experiment=ppo", f"device={device.split(':')[0]}", f"env.num_envs={worlds}", f"env.autoreset={autoreset}"]
        + overrides
    )
    trainer = Trainer(cfg, tempfile.mkdtemp(prefix="env_ops_"))
    collector = Collector(
        trainer.env,
        trainer.actor,
        frames_per_batch=worlds * steps,
        total_frames=-1,
        device=trainer.device,
        storing_device=trainer.device,
        auto_register_policy_transforms=False,
        track_traj_ids=False,
    )
    batches_it = iter(collector)
    batch = next(batches_it)  # warm-up (lazy allocations, first resets)
    acts = [torch.profiler.ProfilerActivity.CPU] + (
        [torch.profiler.ProfilerActivity.CUDA] if device.startswith("cuda") else []
    )
    with torch.profiler.profile(activities=acts) as prof:
        for _ in range(batches):
            batch = next(batches_it)
    events = prof.events()
    top = [
        e
        for e in events
        if e.name.startswith("aten::") and not (e.cpu_parent and e.cpu_parent.name.startswith("aten::"))
    ]
    launches = [
        e for e in events if e.name in ("cudaLaunchKernel", "cuLaunchKernel", "cudaLaunchKernelExC", "cudaGraphLaunch")
    ]
    n = batches * steps
    collector.shutdown()
    return {
        "worlds": worlds,
        "autoreset": autoreset,
        "aten_calls_per_env_step": round(len(top) / n, 1),
        "cuda_launches_per_env_step": round(len(launches) / n, 1) if device.startswith("cuda") else None,
        "batch_keys": len(list(batch.keys(True, True))),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, default=8)
    p.add_argument("--steps", type=int, default=10, help="env steps per collected batch")
    p.add_argument("--batches", type=int, default=3, help="batches counted (after one warm-up batch)")
    p.add_argument("--overrides", nargs="*", default=[])
    p.add_argument("--out", default=None)
    args = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    warnings.filterwarnings("ignore")
    rows = [count(args.device, args.worlds, a, args.steps, args.batches, args.overrides) for a in (False, True)]
    print(f"{'autoreset':>9} | {'aten calls / env step':>21} | {'CUDA launches / env step':>24} | batch keys")
    for r in rows:
        cuda = "-" if r["cuda_launches_per_env_step"] is None else f"{r['cuda_launches_per_env_step']:.0f}"
        print(f"{r['autoreset']!s:>9} | {r['aten_calls_per_env_step']:>21.0f} | {cuda:>24} | {r['batch_keys']}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": args.device, "rows": rows, "overrides": args.overrides}, f, indent=1)


if __name__ == "__main__":
    main()
