"""The headless video (``python -m humanoid_rl.play``) draws every robot: humanoid16's collision
shapes, the G1's meshes (its MJCF's visual geoms, which the solver's own model leaves out), the
T1's collision shapes (its MJCF's group 3, which MuJoCo hides by default). One frame of each, with
the robot and with its geoms made transparent: the pixels that differ are the robot's.

Each robot renders in a fresh process: an EGL context made after other simulations in the same
process can fail to load its GL library (seen with Mesa's surfaceless EGL on a CPU machine)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from sims import offscreen_gl_problem

FRAME = r"""
import json, sys
import numpy as np
sys.path.insert(0, "tests")
from sims import make_sim
from humanoid_rl.evaluation.render import WalkRenderer
from humanoid_rl.robot import load_robot_spec

sim = make_sim(load_robot_spec(sys.argv[1]), world_count=1, terrain="rough")
renderer = WalkRenderer(sim, width=160, height=120)
m = renderer.model
shown = renderer.frame().astype(int)
m.geom_rgba[m.geom_bodyid != 0, 3] = 0.0
hidden = renderer.frame().astype(int)
renderer.close()
robot = np.abs(shown - hidden).sum(-1) > 30
r, g, b = shown[robot].T
print(json.dumps({"meshes": int(m.nmesh), "robot": float(robot.mean()), "orange": float(np.mean(r > b))}))
"""


@pytest.mark.parametrize("robot, meshes", [("humanoid16", False), ("g1", True), ("t1", False)])
def test_a_video_frame_shows_the_robot(robot, meshes):
    problem = offscreen_gl_problem()
    if problem:
        pytest.skip(problem)
    run = subprocess.run([sys.executable, "-c", FRAME, robot], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    frame = json.loads(run.stdout.strip().splitlines()[-1])
    assert (frame["meshes"] > 0) == meshes
    # the camera follows the base from 3 m: a standing robot covers a few percent of the frame
    assert frame["robot"] > 0.01, f"{robot}: {frame['robot']:.4f} of the frame is robot"
    assert frame["orange"] > 0.9  # and it is the robot's orange, not the grey ground
