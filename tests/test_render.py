"""The headless video (``python -m humanoid_rl.play``) draws every robot: humanoid16's collision
shapes, the G1's meshes (its MJCF's visual geoms, which the solver's own model leaves out), the
T1's collision shapes (its MJCF's group 3, which MuJoCo hides by default). One frame of each, with
the robot and with its geoms made transparent: the pixels that differ are the robot's."""

from __future__ import annotations

import numpy as np
import pytest
from sims import make_sim

from humanoid_rl.robot import load_robot_spec


def _gl_problem() -> str | None:
    try:
        import mujoco

        ctx = mujoco.GLContext(16, 16)
        ctx.make_current()
        ctx.free()
        return None
    except Exception as e:  # no EGL/OSMesa library on this machine
        return f"no offscreen OpenGL ({type(e).__name__}: {e}); install Mesa's EGL (libegl-mesa0) or set MUJOCO_GL"


@pytest.mark.parametrize("robot, meshes", [("humanoid16", False), ("g1", True), ("t1", False)])
def test_a_video_frame_shows_the_robot(robot, meshes):
    problem = _gl_problem()
    if problem:
        pytest.skip(problem)
    from humanoid_rl.evaluation.render import WalkRenderer

    sim = make_sim(load_robot_spec(robot), world_count=1, terrain="rough")
    renderer = WalkRenderer(sim, width=160, height=120)
    try:
        m = renderer.model
        assert (m.nmesh > 0) == meshes
        shown = renderer.frame().astype(int)
        robot_geoms = m.geom_bodyid != 0
        m.geom_rgba[robot_geoms, 3] = 0.0
        hidden = renderer.frame().astype(int)
    finally:
        renderer.close()
    robot_pixels = np.abs(shown - hidden).sum(-1) > 30
    # the camera follows the base from 3 m: a standing robot covers a few percent of the frame
    assert robot_pixels.mean() > 0.01, f"{robot}: {robot_pixels.mean():.4f} of the frame is robot"
    r, g, b = shown[robot_pixels].T
    assert np.mean(r > b) > 0.9  # and it is the robot's orange, not the grey ground
