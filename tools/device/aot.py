"""Compile Warp's CUDA kernels ahead of time on a machine without a GPU, into WARP_CACHE_PATH (stage.sh
sets it; unset, Warp's own cache folder).

    python tools/device/aot.py [--arch 90]     (90: H100/H200, 89: L40/RTX 4090, 80: A100)

Runs a tiny CPU training of each config variant and an evaluation first, so that every module (and
generic overload) the project uses is loaded, then compiles each loaded module for the arch."""

import argparse
import os
import tempfile
import time
from pathlib import Path

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--arch", type=int, default=90, help="CUDA compute capability x 10")
ARCH = parser.parse_args().arch
import warp as wp

if os.environ.get("WARP_CACHE_PATH"):
    wp.config.kernel_cache_dir = os.environ["WARP_CACHE_PATH"]
import warp._src.context as c

from humanoid_rl.agents import Trainer
from humanoid_rl.config import compose_config

# the defaults (every shape collides, sole studs), box soles, the cheaper rough ground (feet or studs
# alone on the heightfield at its bump grid), the Unitree G1 under the sim-to-real randomization (its
# action latency has a kernel of its own) and the Booster T1, so that each config's modules are compiled
for extra in (
    [],
    ["robot.sole_spheres=null"],
    ["sim.ground_contact=feet", "terrain.resolution=0.4"],
    ["sim.ground_contact=studs", "terrain.resolution=0.4"],
    ["robot=g1", "randomization=sim2real"],
    ["robot=t1"],
):
    with tempfile.TemporaryDirectory() as d:
        cfg = compose_config(
            [
                "+experiment=ppo",
                "device=cpu",
                "env.num_envs=4",
                "train.max_iterations=2",
                "train.progress=false",
                "logger.backends=[csv]",
                "train.evaluate=false",
                *extra,
            ]
        )
        Trainer(cfg, d).train()
from humanoid_rl.evaluate import evaluate

ev = {
    "episodes": 2,
    "seconds": 0.2,
    "command": [0.8660254, 0.5],
    "reset_mode": None,
    "seed": 0,
    "output": None,
    "criteria": {"max_fall_rate": 0.05, "max_velocity_error": 0.15, "max_heading_error_deg": 15.0, "settle_s": 0.1},
}
with tempfile.TemporaryDirectory() as d:
    try:
        evaluate("pretrained/ppo_walk.pt", device="cpu", eval_cfg=ev, output=Path(d))
    except Exception as e:
        print("evaluate failed (ignored):", e)
mods = [m for m in list(c.user_modules.values()) if m.execs]
print(len(mods), "modules loaded on CPU", flush=True)
t0 = time.time()
n = 0
for m in mods:
    try:
        wp.compile_aot_module(m, arch=ARCH, use_ptx=False)
        n += 1
    except Exception as e:
        print("skip", m.name, type(e).__name__, str(e)[:200])
print(f"compiled {n} modules for sm_{ARCH} in {time.time() - t0:.0f} s")
