"""Small simulations for the tests, on the suite's device (``conftest.DEVICE``)."""

from __future__ import annotations

import dataclasses

from conftest import DEVICE

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.robot import RobotSpec
from humanoid_rl.sim import (
    FrictionRandomization,
    HumanoidSim,
    MassRandomization,
    PushRandomization,
    RandomizationConfig,
    TerrainConfig,
)

ROBOT_YAML = PROJECT_ROOT / "conf" / "robot" / "humanoid16.yaml"

# a training run of a few seconds on the CPU: 4 worlds, small networks, flat ground (conf/size/tiny.yaml)
TINY_TRAINING = ["device=cpu", "+size=tiny"]

# A checkpoint's rough ground sampled at its bump grid (terrain.resolution=0.4: the same bumps, a
# sixteenth of the samples, MuJoCo's triangles between): on a CPU half the cost of building and
# stepping the 0.1 m default, for the tests of shipped policies where the fine ground is not the subject.
COARSE_GROUND = {"terrain": {"resolution": 0.4}}
# the same as command-line overrides, for make_env and compose_config
COARSE_OVERRIDES = [f"terrain.resolution={COARSE_GROUND['terrain']['resolution']}"]

NO_RANDOMIZATION = RandomizationConfig(
    friction=FrictionRandomization(enabled=False),
    mass=MassRandomization(enabled=False),
    push=PushRandomization(enabled=False),
)


def make_sim(
    spec: RobotSpec,
    world_count: int = 4,
    *,
    terrain: str | TerrainConfig = "flat",
    randomization=NO_RANDOMIZATION,
    **kw,
):
    """A simulator on the test device; ``terrain`` a kind ("flat", "rough": its defaults) or a whole config."""
    return HumanoidSim(
        spec,
        world_count=world_count,
        device=DEVICE,
        terrain=TerrainConfig(kind=terrain) if isinstance(terrain, str) else terrain,
        randomization=randomization,
        **kw,
    )


def zero_gains(spec: RobotSpec) -> RobotSpec:
    return dataclasses.replace(spec, stiffness=(0.0,) * spec.num_joints, damping=(0.0,) * spec.num_joints)


def assert_kinematics_match_mujoco(spec: RobotSpec, frames: int = 3, seed: int = 0) -> None:
    """Our batched forward kinematics of ``spec``'s MJCF tree against MuJoCo's mj_kinematics, on random
    root poses and joint angles within the limits."""
    import mujoco
    import numpy as np

    from humanoid_rl.motion.kinematics import Kinematics

    kin = Kinematics(spec.description, spec.joint_names)
    m = mujoco.MjModel.from_xml_path(str(spec.description))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(seed)
    q = rng.uniform(np.array(spec.joint_lower), np.array(spec.joint_upper), size=(frames, spec.num_joints))
    root_pos, root_quat = rng.normal(size=(frames, 3)), rng.normal(size=(frames, 4))
    root_quat /= np.linalg.norm(root_quat, axis=1, keepdims=True)
    tf = kin.link_transforms(root_pos, root_quat, q)
    for f in range(frames):
        d.qpos[:3], d.qpos[3:7] = root_pos[f], root_quat[f, [3, 0, 1, 2]]
        for name, value in zip(spec.joint_names, q[f]):
            d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]] = value
        mujoco.mj_kinematics(m, d)
        for i, link in enumerate(kin.link_names):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, link)
            np.testing.assert_allclose(tf[f, i, :3, 3], d.xpos[b], atol=1e-9)
            np.testing.assert_allclose(tf[f, i, :3, :3], d.xmat[b].reshape(3, 3), atol=1e-9)


def offscreen_gl_problem() -> str | None:
    """Why MuJoCo cannot render offscreen here (no EGL/OSMesa library), or None when it can."""
    import mujoco

    try:
        ctx = mujoco.GLContext(16, 16)
        ctx.make_current()
        ctx.free()
        return None
    except Exception as e:  # no EGL/OSMesa library on this machine
        return f"no offscreen OpenGL ({type(e).__name__}: {e}); install Mesa's EGL (libegl-mesa0) or set MUJOCO_GL"
