"""Left-right mirror maps from the joint roles and the kinematics, on humanoid16, the Unitree G1 and the
Booster T1; and the walking env's observation and action mirrored with them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from humanoid_rl.errors import RobotError
from humanoid_rl.motion.kinematics import Kinematics
from humanoid_rl.motion.mirror import REFLECT, joint_mirror, link_mirror
from humanoid_rl.robot import load_robot_spec


@pytest.mark.parametrize("robot", ["humanoid16", "g1", "t1"])
def test_a_mirrored_pose_is_the_reflection_of_the_pose(robot):
    """Forward kinematics of the mirrored angles puts every link where the reflection of its twin was:
    the twins, the signs and the links all agree with the robot's own kinematics."""
    spec = load_robot_spec(robot)
    joints = joint_mirror(spec)
    kin = Kinematics(spec.description, spec.joint_names)
    links = link_mirror(spec, kin.link_names)
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    q = np.random.default_rng(0).uniform(lo, hi, size=(16, spec.num_joints))
    q = np.clip(q, lo, hi)
    q = q[np.all((joints(q) >= lo - 1e-9) & (joints(q) <= hi + 1e-9), axis=1)]  # twins whose limits allow it
    assert len(q) >= 1
    root = np.zeros((len(q), 3)), np.tile([0.0, 0.0, 0.0, 1.0], (len(q), 1))
    pos = kin.link_transforms(*root, q)[..., :3, 3]
    mirrored = kin.link_transforms(*root, joints(q))[..., :3, 3]
    assert np.allclose(mirrored, pos[:, list(links)] @ REFLECT, atol=1e-4)  # (the G1 model: to 0.02 mm)
    # a map applied twice is no map; the default pose is its own mirror image; left and right swap
    ramp = np.arange(spec.num_joints, dtype=float)
    assert np.array_equal(joints(joints(ramp)), ramp)
    assert np.allclose(joints(np.asarray(spec.default_joint_pos)), spec.default_joint_pos)
    names = spec.joint_names
    for side, other in (("left", "right"), ("right", "left")):
        for part, sign in (("hip_pitch", 1.0), ("hip_roll", -1.0), ("knee", 1.0)):
            i = names.index(spec.joint(f"{side}_{part}"))
            assert (names[joints.index[i]], joints.sign[i]) == (spec.joint(f"{other}_{part}"), sign)
    feet = [kin.link_names.index(f) for f in spec.feet]
    assert [links[f] for f in feet] == feet[::-1]


def test_an_asymmetric_robot_is_refused(tmp_path):
    spec = load_robot_spec("humanoid16")
    urdf = spec.description.read_text()
    assert 'name="right_knee"' in urdf
    # the right knee bent about another axis: no longer the left one's mirror image
    start = urdf.index('name="right_knee"')
    axis = urdf.index("<axis", start)
    end = urdf.index("/>", axis)
    bent = urdf[:axis] + '<axis xyz="1 0 0"' + urdf[end:]
    path = tmp_path / "lopsided.urdf"
    path.write_text(bent)
    with pytest.raises(RobotError, match="'right_knee' is not the mirror image of 'left_knee'"):
        joint_mirror(dataclasses.replace(spec, description=path))


def test_the_observation_mirror_is_a_signed_permutation_that_undoes_itself():
    from humanoid_rl.config import compose_config
    from humanoid_rl.envs import env_from_config
    from humanoid_rl.envs.symmetry import action_mirror, observation_mirror

    env = env_from_config(compose_config(["terrain=flat", "randomization=none"]), num_envs=2, device="cpu")
    base = env.base_env
    obs_map, act_map = observation_mirror(base), action_mirror(base)
    obs = env.reset()["observation"].cpu().numpy().astype(np.float64)
    assert sorted(obs_map.index) == list(range(obs.shape[-1])) and set(np.abs(obs_map.sign)) == {1.0}
    assert np.allclose(obs_map(obs_map(obs)), obs)
    assert sorted(act_map.index) == list(range(base.sim.num_joints))
    layout = base.observation_layout
    joint_block = obs[..., layout["joint_pos"]]
    assert np.allclose(obs_map(obs)[..., layout["joint_pos"]], act_map(joint_block))
    assert np.allclose(obs_map(obs)[..., layout["command"]], obs[..., layout["command"]] * [1, -1])
    env.close()
