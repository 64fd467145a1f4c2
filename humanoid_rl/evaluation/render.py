"""Headless video of a policy walking, drawn by MuJoCo's offscreen renderer.

The picture is MuJoCo's own rendering, posed from the solver's state of one world each frame, of
what the live viewer draws: for a robot whose MJCF has meshes (the G1), that description itself
with the solver's ground added (the solver's own model holds only the collision shapes); otherwise
the model that Newton's SolverMuJoCo built (the robot's collision shapes and the ground), every geom
group shown (an MJCF's collision geoms are in group 3, which MuJoCo hides by default). It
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

from humanoid_rl.errors import ConfigError

__all__ = ["WalkRenderer", "render_walk"]

ROBOT_RGBA = (0.85, 0.55, 0.25, 1.0)
GROUND_RGBA = (0.45, 0.5, 0.55, 1.0)


def _mesh_model(sim) -> tuple[mujoco.MjModel, np.ndarray, np.ndarray] | None:
    """For a robot described by an MJCF with meshes: that description compiled with the solver's
    ground geoms (plane, heightfield) added, and the (render, solver) qpos addresses that pose it from
    the solver's state (the free joint's 7, then each hinge by name). None for any other robot."""
    desc = sim.robot.description
    if not sim.robot.is_mjcf:
        return None
    spec = mujoco.MjSpec.from_file(str(desc))
    if not any(g.type == mujoco.mjtGeom.mjGEOM_MESH for g in spec.geoms):
        return None
    solver = sim.solver.mj_model
    for g in range(solver.ngeom):
        if solver.geom_bodyid[g] != 0:
            continue
        kind = solver.geom_type[g]
        geom = dict(pos=solver.geom_pos[g], quat=solver.geom_quat[g], size=solver.geom_size[g])
        if kind == mujoco.mjtGeom.mjGEOM_HFIELD:
            h = solver.geom_dataid[g]
            nrow, ncol = int(solver.hfield_nrow[h]), int(solver.hfield_ncol[h])
            start = int(solver.hfield_adr[h])
            spec.add_hfield(
                name=f"ground{g}",
                size=solver.hfield_size[h],
                nrow=nrow,
                ncol=ncol,
                userdata=solver.hfield_data[start : start + nrow * ncol].tolist(),
            )
            spec.worldbody.add_geom(type=kind, hfieldname=f"ground{g}", **geom)
        elif kind == mujoco.mjtGeom.mjGEOM_PLANE:
            spec.worldbody.add_geom(type=kind, **geom)
    model = spec.compile()
    solver_adr = {solver.joint(j).name.split("/")[-1]: int(solver.jnt_qposadr[j]) for j in range(solver.njnt)}
    dst, src = [], []
    for j in range(model.njnt):
        adr = int(model.jnt_qposadr[j])
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            free = next(a for k, a in enumerate(solver.jnt_qposadr) if solver.jnt_type[k] == mujoco.mjtJoint.mjJNT_FREE)
            dst += range(adr, adr + 7)
            src += range(int(free), int(free) + 7)
        elif model.joint(j).name in solver_adr:
            dst.append(adr)
            src.append(solver_adr[model.joint(j).name])
    return model, np.asarray(dst), np.asarray(src)


class WalkRenderer:
    """Renders world ``world`` of a :class:`~humanoid_rl.sim.HumanoidSim` with a following camera."""

    def __init__(self, sim, *, width: int, height: int, world: int = 0) -> None:
        self.sim, self.world = sim, world
        meshes = _mesh_model(sim)
        if meshes is None:  # only its visual fields are touched; the solver steps mjw_model
            self.model, self._dst, self._src = sim.solver.mj_model, slice(None), slice(None)
        else:
            self.model, self._dst, self._src = meshes
        m = self.model
        if width > m.vis.global_.offwidth or height > m.vis.global_.offheight:
            m.vis.global_.offwidth, m.vis.global_.offheight = (
                max(width, m.vis.global_.offwidth),
                max(height, m.vis.global_.offheight),
            )
        robot = set(range(m.ngeom)) - {i for i in range(m.ngeom) if m.geom_bodyid[i] == 0}
        for g in range(m.ngeom):
            m.geom_rgba[g] = ROBOT_RGBA if g in robot else GROUND_RGBA
            m.geom_matid[g] = -1  # the colour above, not a description's material
        self.option = mujoco.MjvOption()
        self.option.geomgroup[:] = 1  # every group: an MJCF's collision geoms are in group 3
        if meshes is not None:  # the description's meshes (its visual geoms), not its collision geoms
            self.option.geomgroup[3] = 0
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
        self.data.qpos[self._dst] = self.sim.solver.mjw_data.qpos.numpy()[self.world][self._src]
        mujoco.mj_forward(self.model, self.data)
        root = self.data.qpos[:3].copy()
        self._lookat = root if self._lookat is None else 0.9 * self._lookat + 0.1 * root  # a steady follow
        self.camera.lookat[:] = (self._lookat[0], self._lookat[1], 0.8 * self._lookat[2])
        self.renderer.update_scene(self.data, camera=self.camera, scene_option=self.option)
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
    from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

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
