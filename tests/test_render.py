"""The headless video (``python -m humanoid_rl.play``) draws every robot: humanoid16's collision
shapes, the G1's meshes (its MJCF's visual geoms, which the solver's own model leaves out), the
T1's collision shapes (its MJCF's group 3, which MuJoCo hides by default). One frame of each, with
the robot and with its geoms made transparent: the pixels that differ are the robot's.

The three render in one fresh process, one robot after the other (a renderer of its own for each):
an EGL context made after other simulations in a process that had none can fail to load its GL
library (seen with Mesa's surfaceless EGL on a CPU machine), so the frames are not made in the test
worker. A second robot's renderer in the same fresh process is what a user's second ``play`` in one
Python session does."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from sims import offscreen_gl_problem

FRAMES = r"""
import json, sys
import numpy as np
sys.path.insert(0, "tests")
from humanoid_rl.startup import heavy_imports
with heavy_imports():  # as the entry points import the stack
    from sims import make_sim
    from humanoid_rl.evaluation.render import WalkRenderer
    from humanoid_rl.robot import load_robot_spec
    from humanoid_rl.sim import TerrainConfig

for name in sys.argv[1:]:  # rough ground sampled at its bump grid: the same bumps, a sixteenth of the samples
    sim = make_sim(load_robot_spec(name), world_count=1, terrain=TerrainConfig(kind="rough", resolution=0.4))
    renderer = WalkRenderer(sim, width=160, height=120)
    m = renderer.model
    shown = renderer.frame().astype(int)
    m.geom_rgba[m.geom_bodyid != 0, 3] = 0.0
    hidden = renderer.frame().astype(int)
    renderer.close()
    robot = np.abs(shown - hidden).sum(-1) > 30
    r, g, b = shown[robot].T
    row = {"name": name, "meshes": int(m.nmesh), "robot": float(robot.mean()), "orange": float(np.mean(r > b))}
    print(json.dumps(row))
"""

MESHES = {"humanoid16": False, "g1": True, "t1": False}  # does the robot's picture come from meshes


@pytest.fixture(scope="module")
def frames() -> dict[str, dict]:
    problem = offscreen_gl_problem()
    if problem:
        pytest.skip(problem)
    run = subprocess.run([sys.executable, "-c", FRAMES, *MESHES], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = [json.loads(line) for line in run.stdout.splitlines() if line.startswith('{"name"')]
    return {row["name"]: row for row in rows}


@pytest.mark.duration(30)
@pytest.mark.parametrize("robot", list(MESHES))
def test_a_video_frame_shows_the_robot(robot, frames):
    frame = frames[robot]
    assert (frame["meshes"] > 0) == MESHES[robot]
    # the camera follows the base from 3 m: a standing robot covers a few percent of the frame
    assert frame["robot"] > 0.01, f"{robot}: {frame['robot']:.4f} of the frame is robot"
    assert frame["orange"] > 0.9  # and it is the robot's orange, not the grey ground
