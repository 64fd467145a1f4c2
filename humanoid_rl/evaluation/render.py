"""Headless video of a policy walking, drawn by MuJoCo's offscreen renderer.

The picture is MuJoCo's own rendering of the model that Newton's SolverMuJoCo built (the robot's
geoms and the terrain heightfield), posed from the solver's state of one world each frame. It
needs an OpenGL context without a display: EGL (``MUJOCO_GL=egl``; on a machine without a GPU,
Mesa's software EGL with ``EGL_PLATFORM=surfaceless``) or OSMesa (``MUJOCO_GL=osmesa``). The
camera follows the robot; a green arrow shows the commanded velocity, a blue one the actual
planar base velocity.
"""

from __future__ import annotations

from pathlib import Path

import mujoco  # its GL backend was chosen by humanoid_rl/__init__.py (MUJOCO_GL, default egl)
import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

from humanoid_rl.errors import ConfigError

__all__ = ["WalkRenderer", "render_walk"]

ROBOT_RGBA = (0.85, 0.55, 0.25, 1.0)
GROUND_RGBA = (0.45, 0.5, 0.55, 1.0)


class WalkRenderer:
    """Renders world ``world`` of a :class:`~humanoid_rl.sim.HumanoidSim` with a following camera."""

    def __init__(self, sim, *, width: int, height: int, world: int = 0) -> None:
        self.sim, self.world = sim, world
        self.model = sim.solver.mj_model  # only its visual fields are touched; the solver steps mjw_model
        m = self.model
        if width > m.vis.global_.offwidth or height > m.vis.global_.offheight:
            m.vis.global_.offwidth, m.vis.global_.offheight = (
                max(width, m.vis.global_.offwidth),
                max(height, m.vis.global_.offheight),
            )
        robot = set(range(m.ngeom)) - {i for i in range(m.ngeom) if m.geom_bodyid[i] == 0}
        for g in range(m.ngeom):
            m.geom_rgba[g] = ROBOT_RGBA if g in robot else GROUND_RGBA
        m.vis.headlight.ambient[:] = (0.45, 0.45, 0.45)
        m.vis.headlight.diffuse[:] = (0.6, 0.6, 0.6)
        self.data = mujoco.MjData(m)
        self.renderer = mujoco.Renderer(m, height=height, width=width)
        self.camera = mujoco.MjvCamera()
        self.camera.distance, self.camera.azimuth, self.camera.elevation = 3.0, 135.0, -18.0
        self._lookat: np.ndarray | None = None

    def frame(self, command_xy: np.ndarray | None = None, velocity_xy: np.ndarray | None = None) -> np.ndarray:
        """(height, width, 3) uint8 image of the current state."""
        self.sim._sync()
        self.data.qpos[:] = self.sim.solver.mjw_data.qpos.numpy()[self.world]
        mujoco.mj_forward(self.model, self.data)
        root = self.data.qpos[:3].copy()
        self._lookat = root if self._lookat is None else 0.9 * self._lookat + 0.1 * root  # a steady follow
        self.camera.lookat[:] = (self._lookat[0], self._lookat[1], 0.8 * self._lookat[2])
        self.renderer.update_scene(self.data, camera=self.camera)
        base = root + np.array([0.0, 0.0, 0.45])
        for vec, rgba in ((command_xy, (0.1, 0.8, 0.2, 1.0)), (velocity_xy, (0.2, 0.4, 1.0, 1.0))):
            if vec is not None:
                self._arrow(base, base + np.array([vec[0], vec[1], 0.0]), rgba)
        return self.renderer.render().copy()

    def _arrow(self, start: np.ndarray, end: np.ndarray, rgba) -> None:
        scene = self.renderer.scene
        if scene.ngeom >= scene.maxgeom or np.linalg.norm(end - start) < 1e-3:
            return
        geom = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(
            geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.eye(3).ravel(), np.asarray(rgba, np.float32)
        )
        mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, 0.03, start, end)
        scene.ngeom += 1

    def close(self) -> None:
        self.renderer.close()


@torch.no_grad()
def render_walk(
    env,
    actor,
    *,
    seconds: float,
    fps: int,
    width: int,
    height: int,
    output: str | Path | None,
    frames_dir: str | Path | None = None,
    seed: int = 0,
) -> list[np.ndarray]:
    """Run the deterministic policy for ``seconds`` in world 0 and record ``fps`` frames per second
    into ``output`` (mp4, H.264) and, if given, ``frames_dir/frame_00000.png``..."""
    import imageio.v2 as imageio

    base = env.base_env
    policy_hz = round(1.0 / base.dt)
    if fps <= 0 or policy_hz % fps:
        raise ConfigError(f"fps must divide the policy rate {policy_hz} Hz, got {fps}")
    every, steps = policy_hz // fps, int(round(seconds * policy_hz))
    env.set_seed(seed)
    td = env.reset()
    renderer = WalkRenderer(base.sim, width=width, height=height)
    frames: list[np.ndarray] = []
    if frames_dir is not None:
        Path(frames_dir).mkdir(parents=True, exist_ok=True)
    try:
        with set_exploration_type(ExplorationType.DETERMINISTIC):
            for i in range(steps):
                td = env.step(actor(td))
                if i % every == 0:
                    info = td["next", "info"]
                    img = renderer.frame(info["command"][0].cpu().numpy(), info["base_vel_xy"][0].cpu().numpy())
                    if frames_dir is not None:
                        imageio.imwrite(Path(frames_dir) / f"frame_{len(frames):05d}.png", img)
                    frames.append(img)
                td = step_mdp(td)
    finally:
        renderer.close()
    if output is not None:
        Path(output).parent.mkdir(parents=True, exist_ok=True)
        # H.264 needs even sizes; macro_block_size=1 keeps the requested size exactly when it is
        imageio.mimwrite(output, frames, fps=fps, codec="libx264", quality=8, macro_block_size=2)
    return frames
