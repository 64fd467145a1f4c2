"""What building a simulator costs, by step: the median of ``--builds`` builds after a first one.

Every env, walking test, export check and test builds a :class:`HumanoidSim`; on a CPU a build of
a few worlds takes longer than stepping them for seconds. The table splits a build into the named
steps of ``HumanoidSim.__init__`` (the robot from its URDF, the model's finalize, MuJoCo's solver,
the start-up randomization, the step's graph capture) and the rest; then the first step, apart
(``first_step``: on the CPU the step's graph is recorded there, ``record``). The first build of a
process also loads the kernels and is left out.

    python bench/sim_build.py --device cpu --worlds 4 --overrides "terrain.resolution=0.4" "terrain=flat"
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import newton
import warp as wp

from humanoid_rl.config import compose_config
from humanoid_rl.sim import sim_from_config
from humanoid_rl.sim.simulator import HumanoidSim

STEPS = ("_build_robot", "_init_solver", "_randomize_dynamics", "_capture")


def _timed(seconds: dict[str, float]):
    """Wrap the named steps and the model's finalize so that each adds its time to ``seconds``."""

    def wrap(owner, name, key):
        inner = getattr(owner, name)

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                seconds[key] = seconds.get(key, 0.0) + time.perf_counter() - t0

        setattr(owner, name, timed)

    for step in STEPS:
        wrap(HumanoidSim, step, step.lstrip("_"))
    wrap(HumanoidSim, "_record", "record")
    wrap(newton.ModelBuilder, "finalize", "finalize")


SECONDS: dict[str, float] = {}  # what the wrapped steps of the build under way took


def measure(overrides: list[str], worlds: int, device: str, builds: int) -> dict:
    cfg = compose_config(overrides)
    sim_from_config(cfg, world_count=worlds, device=device)  # loads the kernels
    rows = []
    for _ in range(builds):
        SECONDS.clear()
        t0 = time.perf_counter()
        sim = sim_from_config(cfg, world_count=worlds, device=device)
        total = time.perf_counter() - t0
        built = {"total": total, **SECONDS, "rest": total - sum(SECONDS.values())}
        SECONDS.clear()
        t0 = time.perf_counter()
        sim.step()
        sim._sync()
        rows.append({**built, "first_step": time.perf_counter() - t0, "record": SECONDS.get("record", 0.0)})
    return {k: statistics.median(r[k] for r in rows) for k in rows[0]}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu")
    p.add_argument("--worlds", type=int, default=4)
    p.add_argument("--builds", type=int, default=5)
    p.add_argument("--overrides", nargs="*", default=[""], help="one config per argument, overrides split by spaces")
    p.add_argument("--out", help="the rows as JSON")
    args = p.parse_args(argv)
    wp.config.log_level = wp.LOG_WARNING
    _timed(SECONDS)
    out = []
    cols = ("total", "build_robot", "finalize", "init_solver", "randomize_dynamics", "capture", "rest")
    cols += ("first_step", "record")
    print(f"{'config':<40} " + " ".join(f"{c:>18}" for c in cols))
    for config in args.overrides:
        row = {"config": config or "(default)", "worlds": args.worlds, "device": args.device}
        row |= measure(config.split(), args.worlds, args.device, args.builds)
        out.append(row)
        print(f"{row['config']:<40} " + " ".join(f"{row.get(c, 0.0):18.3f}" for c in cols), flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
