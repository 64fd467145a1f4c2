"""What importing a BVH walk costs: the median seconds of ``--repeats`` imports of each file.

An import finds the limbs, picks a cycle and plants the feet, which solves each leg's angles frame
by frame (Gauss-Newton on the robot's forward kinematics): on a CPU nearly all of its time. Given
no files, it writes a three-cycle take of the generated walk (humanoid16 at 0.4 m/s) in four
conventions (Bandai-Namco-like at 30 fps, z-up metres, Mixamo inches, CMU units mirrored) and
imports those, the takes ``tests/test_bvh.py`` imports.

    python bench/bvh_import.py                          # the four generated takes
    python bench/bvh_import.py walk.bvh --robot g1      # files of one's own
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from humanoid_rl.motion import GaitParams, generate_walk
from humanoid_rl.motion.bvh import import_bvh
from humanoid_rl.motion.bvh_export import export_bvh
from humanoid_rl.robot import load_robot_spec

CONVENTIONS = {  # tests/test_bvh.py writes these too
    # what real files do: Bandai Namco's rest pose along +x, cm, 6 channels on every joint, a root above the hips
    "bandai": dict(names="bandai", rest="x", units="cm", up="y", positions="all", root_above_hips=True),
    "z_up_metres_t_pose": dict(names="lafan", rest="t-pose", units="m", up="z"),
    "inches_mixamo": dict(names="mixamo", rest="down", units="inch", up="y"),
    "cmu_units_left_handed": dict(names="cmu", rest="t-pose", units="cmu", up="y", mirror=True),
}


def long_walk(spec, fps: float, cycles: int = 3):
    """The generated walk as a long take that starts and ends mid-stride."""
    one = generate_walk(spec, GaitParams(fps=fps))
    n = one.num_frames - 1
    step = one.root_pos[-1] - one.root_pos[0]
    root = np.concatenate([one.root_pos[:n] + k * step for k in range(cycles)])
    cut = slice(n // 3, len(root) - n // 5)
    joints, quat = np.tile(one.joint_pos[:n], (cycles, 1)), np.tile(one.root_quat[:n], (cycles, 1))
    return dataclasses.replace(one, loop="none", root_pos=root[cut], root_quat=quat[cut], joint_pos=joints[cut])


def _generated(folder: Path) -> list[Path]:
    spec = load_robot_spec("humanoid16")
    paths = []
    for name, kw in CONVENTIONS.items():
        path = folder / f"{name}.bvh"
        export_bvh(long_walk(spec, fps=30.0 if name == "bandai" else 60.0), spec, path, size=1.5, **kw)
        paths.append(path)
    return paths


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="*", help="BVH files (default: the four generated takes)")
    p.add_argument("--robot", default="humanoid16")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", help="the rows as JSON")
    args = p.parse_args(argv)
    spec = load_robot_spec(args.robot)
    with tempfile.TemporaryDirectory() as tmp:
        files = [Path(f) for f in args.files] or _generated(Path(tmp))
        rows = []
        for path in files:
            seconds = []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                clip, _ = import_bvh(path, spec, cycle="auto")
                seconds.append(time.perf_counter() - t0)
            rows.append({"file": path.name, "frames": clip.num_frames, "seconds": statistics.median(seconds)})
            print(f"{path.name:<32} {clip.num_frames:>6} frames {rows[-1]['seconds']:8.2f} s")
    print(f"{'all':<32} {'':>13} {sum(r['seconds'] for r in rows):8.2f} s")
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
