"""Env-steps/s of the full transformed env (observations, reference, reward terms, resets) against
the raw simulation core at the same world count, in the same process.

    python bench/env_throughput.py --device cpu --worlds 16 256
    python bench/env_throughput.py --device cuda:0 --worlds 1024 4096
"""

from __future__ import annotations

import argparse
import json
import time

import torch
import warp as wp

from humanoid_rl.config import compose_config
from humanoid_rl.envs import env_from_config
from sim_throughput import measure as measure_sim


def measure_env(cfg: dict, worlds: int, device: str, seconds: float) -> dict:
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
    sync()
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds or steps < 5:
        td = one_step(td)
        steps += 1
    sync()
    return {"worlds": worlds, "env_steps_per_s": steps * worlds / (time.perf_counter() - t0)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, nargs="+", default=[16, 256])
    p.add_argument("--seconds", type=float, default=3.0)
    p.add_argument("--overrides", nargs="*", default=[])
    p.add_argument("--out")
    args = p.parse_args()
    wp.config.log_level = wp.LOG_WARNING
    cfg = compose_config(args.overrides)
    print(f"device {args.device}, overrides {args.overrides}")
    print(f"{'worlds':>7} {'sim env-steps/s':>16} {'env env-steps/s':>16} {'env / sim':>9}")
    rows = []
    for worlds in args.worlds:
        raw = measure_sim(cfg, worlds, args.device, True, args.seconds)["env_steps_per_s"]
        full = measure_env(cfg, worlds, args.device, args.seconds)["env_steps_per_s"]
        rows.append({"worlds": worlds, "sim_env_steps_per_s": raw, "env_env_steps_per_s": full, "ratio": full / raw})
        print(f"{worlds:7d} {raw:16,.0f} {full:16,.0f} {full / raw:9.2f}", flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"device": args.device, "overrides": args.overrides, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
