"""Cold-compile cost of the simulation core's kernels under a Warp option, in a fresh kernel cache.

    python bench/cold_compile.py --option enable_backward=false [--terrain rough] [--worlds 2]

Prints one JSON line: the option, the build time with the cold compile (every kernel module the
build and the first steps load), and the step time afterwards. Run each option in its own process
(Warp's options and cache are per process); docs/performance.md has the measured table.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import yaml


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--option", action="append", default=[], help="wp.config NAME=VALUE (VALUE as YAML: false, null, 1)")
    p.add_argument("--terrain", default="rough")
    p.add_argument("--worlds", type=int, default=2)
    p.add_argument("--device", default="cpu")
    a = p.parse_args()
    cache = tempfile.mkdtemp(prefix="cold_compile_")
    os.environ["WARP_CACHE_PATH"] = cache
    import warp as wp

    wp.config.kernel_cache_dir = cache
    wp.config.log_level = wp.LOG_WARNING
    options = {}
    for item in a.option:
        name, _, value = item.partition("=")
        if not hasattr(wp.config, name):
            raise SystemExit(f"--option {item}: wp.config has no '{name}'")
        options[name] = yaml.safe_load(value)
    from humanoid_rl import PROJECT_ROOT
    from humanoid_rl.robot import RobotSpec
    from humanoid_rl.sim import HumanoidSim, TerrainConfig

    path = PROJECT_ROOT / "conf" / "robot" / "humanoid16.yaml"
    spec = RobotSpec.from_dict(yaml.safe_load(path.read_text()), source=str(path))
    for name, value in options.items():
        setattr(wp.config, name, value)
    t0 = time.perf_counter()
    sim = HumanoidSim(spec, world_count=a.worlds, device=a.device, terrain=TerrainConfig(kind=a.terrain))
    for _ in range(3):
        sim.step()
    t1 = time.perf_counter()
    for _ in range(100):
        sim.step()
    wp.synchronize()
    t2 = time.perf_counter()
    print(
        json.dumps(
            {
                "options": options,
                "terrain": a.terrain,
                "worlds": a.worlds,
                "build_and_first_steps_s": round(t1 - t0, 1),
                "step_ms": round((t2 - t1) * 10, 2),
            }
        )
    )


if __name__ == "__main__":
    main()
