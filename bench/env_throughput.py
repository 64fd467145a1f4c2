"""Env-steps/s of the full transformed env (observations, reference, reward terms, resets) against
the raw simulation core at the same world count, in the same process.

    python bench/env_throughput.py --device cpu --worlds 16 256
    python bench/env_throughput.py --device cuda:0 --worlds 1024 4096
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import torch
import warp as wp
from sim_throughput import card_name
from sim_throughput import measure as measure_sim

from humanoid_rl.config import compose_config
from humanoid_rl.envs import env_from_config


def measure_env(cfg: dict, worlds: int, device: str, seconds: float, profile_steps: int = 0) -> dict:
    env = env_from_config(cfg, num_envs=worlds, device=device)
    sync = torch.cuda.synchronize if device.startswith("cuda") else (lambda: None)
    gen = torch.Generator(device=env.device).manual_seed(0)
    td = env.reset()

    def one_step(td):
        td["action"] = torch.rand(worlds, env.action_spec.shape[-1], generator=gen, device=env.device) * 2 - 1
        _, td = env.step_and_maybe_reset(td)
        return td

    for _ in range(5):
        td = one_step(td)
    row = {"worlds": worlds}
    if device.startswith("cuda"):
        sync()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            torch.cuda.set_sync_debug_mode("warn")
            for _ in range(5):
                td = one_step(td)
            torch.cuda.set_sync_debug_mode("default")
        row["torch_host_syncs_in_5_steps"] = sum("synchroniz" in str(w.message) for w in caught)
    if profile_steps:
        acts = [torch.profiler.ProfilerActivity.CPU] + (
            [torch.profiler.ProfilerActivity.CUDA] if device.startswith("cuda") else []
        )
        sync()
        with torch.profiler.profile(activities=acts) as prof:
            for _ in range(profile_steps):
                td = one_step(td)
            sync()
        key = "self_device_time_total" if device.startswith("cuda") else "self_cpu_time_total"
        row["profile"] = prof.key_averages().table(sort_by=key, row_limit=25)
    sync()
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds or steps < 5:
        td = one_step(td)
        steps += 1
    sync()
    row["env_steps_per_s"] = steps * worlds / (time.perf_counter() - t0)
    return row


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, nargs="+", default=[16, 256])
    p.add_argument("--seconds", type=float, default=3.0)
    p.add_argument("--overrides", nargs="*", default=[])
    p.add_argument("--profile", type=int, default=0, help="profile this many env steps at the largest world count")
    p.add_argument("--out")
    args = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    cfg = compose_config(args.overrides)
    card = card_name(args.device)
    print(f"device {args.device} ({card}), overrides {args.overrides}")
    print(f"{'worlds':>7} {'sim env-steps/s':>16} {'env env-steps/s':>16} {'env / sim':>9} {'env syncs/5':>11}")
    rows, profile = [], None
    for worlds in args.worlds:
        raw = measure_sim(cfg, worlds, args.device, True, args.seconds)["env_steps_per_s"]
        prof = args.profile if worlds == max(args.worlds) else 0
        env_row = measure_env(cfg, worlds, args.device, args.seconds, prof)
        full, syncs = env_row["env_steps_per_s"], env_row.get("torch_host_syncs_in_5_steps", "-")
        profile = env_row.pop("profile", profile)
        rows.append({"sim_env_steps_per_s": raw, "env_env_steps_per_s": full, "ratio": full / raw, **env_row})
        print(f"{worlds:7d} {raw:16,.0f} {full:16,.0f} {full / raw:9.2f} {syncs!s:>11}", flush=True)
    if profile:
        print(f"\nprofile of {args.profile} env steps at {max(args.worlds)} worlds:\n{profile}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": args.device, "card": card, "overrides": args.overrides, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
