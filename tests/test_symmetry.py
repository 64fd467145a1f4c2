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


@pytest.fixture(scope="module")
def mirrored_trainer(tmp_path_factory):
    """A tiny PPO run with both symmetry switches on, and a batch its actor collected (advantages in)."""
    import torch

    from humanoid_rl.agents import Trainer
    from humanoid_rl.agents.losses import compute_advantage
    from humanoid_rl.agents.update import UPDATE_KEYS
    from humanoid_rl.config import compose_config

    over = ["device=cpu", "+size=tiny", "+experiment=ppo", "train.max_iterations=2", "seed=5"]
    over += ["algo.symmetry.augment=true", "algo.symmetry.loss_coeff=0.5"]
    trainer = Trainer(compose_config(over), tmp_path_factory.mktemp("mirrored"))
    with torch.no_grad():
        batch = trainer.env.rollout(8, trainer.actor, break_when_any_done=False)  # VecNorm has statistics
        batch.set(("next", "observation"), torch.nan_to_num(batch.get(("next", "observation"))))
        compute_advantage(trainer.algo, trainer.policy_update.estimator, batch)
    return trainer, batch.reshape(-1).select(*UPDATE_KEYS)


def test_a_minibatch_is_updated_on_with_its_mirrored_twin(mirrored_trainer):
    """algo.symmetry.augment: the twin's raw observation is the mirrored raw observation (through the
    normalization's statistics), its action the mirrored action; what the update learns towards is
    copied; the twin of the twin is the original."""
    import torch

    from humanoid_rl.envs.symmetry import action_mirror, observation_mirror

    trainer, mb = mirrored_trainer
    mirror = trainer.policy_update.mirror
    mirror.refresh()
    assert mirror.loc is not None  # the normalization's statistics are used, not the normalized values alone
    obs_map, act_map = observation_mirror(trainer.base_env), action_mirror(trainer.base_env)
    both = mirror.augment(mb)
    n = mb.shape[0]
    assert both.shape[0] == 2 * n and torch.equal(both[:n]["observation"], mb["observation"])
    raw = (mb["observation"] * mirror.scale + mirror.loc).double().numpy()
    twin_raw = (both[n:]["observation"] * mirror.scale + mirror.loc).double().numpy()
    assert np.allclose(twin_raw, obs_map(raw), atol=1e-4)
    assert np.allclose(both[n:]["action"].numpy(), act_map(mb["action"].numpy()))
    assert np.allclose(both[n:]["loc"].numpy(), act_map(mb["loc"].numpy()))
    assert np.allclose(both[n:]["scale"].numpy(), np.abs(act_map(mb["scale"].numpy())))
    for key in ("action_log_prob", "state_value", "advantage", "value_target"):
        assert torch.equal(both[n:][key], mb[key]), key
    again = mirror.augment(both[n:])[n:]
    torch.testing.assert_close(again["observation"], mb["observation"], atol=1e-4, rtol=1e-4)


def test_the_mirror_loss_is_zero_for_a_symmetric_policy_and_trains_an_actor_towards_one(mirrored_trainer):
    import copy

    import torch

    trainer, mb = mirrored_trainer
    mirror = trainer.policy_update.mirror
    mirror.refresh()
    actor = copy.deepcopy(trainer.actor)
    start = mirror.loss(actor, mb)
    assert start > 0  # a random actor is not its own mirror image
    params = list(actor.parameters())
    optim = torch.optim.Adam(params, lr=1e-3)
    for _ in range(100):
        optim.zero_grad()
        mirror.loss(actor, mb).backward()
        optim.step()
    assert mirror.loss(actor, mb) < 0.2 * start
    last = [m for m in actor.modules() if isinstance(m, torch.nn.Linear)][-1]  # a constant mean of 0: symmetric
    with torch.no_grad():
        last.weight.zero_(), last.bias.zero_()
    assert mirror.loss(actor, mb) == 0


def test_a_robot_whose_action_scales_differ_left_and_right_is_refused(mirrored_trainer):
    from humanoid_rl.agents.symmetry import SymmetryConfig, minibatch_mirror
    from humanoid_rl.errors import ConfigError

    trainer, _ = mirrored_trainer
    base = trainer.base_env
    saved = base.action_scale.clone()
    try:
        base.action_scale[1] *= 2  # the left hip roll moves twice as far as the right one
        with pytest.raises(
            ConfigError, match=r"algo.symmetry: the robot's action scales are not the same left and right"
        ):
            minibatch_mirror(base, SymmetryConfig(augment=True), obs_norm=None, device="cpu")
    finally:
        base.action_scale.copy_(saved)


def test_a_run_with_both_symmetry_switches_trains_on_twice_the_samples(mirrored_trainer):
    trainer, _ = mirrored_trainer
    sizes = []
    loss = trainer.policy_update.actor_loss

    def recording(mb):
        sizes.append(mb.shape[0])
        return loss(mb)

    trainer.policy_update.actor_loss = recording
    m = trainer.train()
    assert trainer.progress.iteration == 2 and m["loss/symmetry"] > 0 and np.isfinite(m["loss/actor"])
    assert set(sizes) == {2 * trainer.policy_update.minibatch}


@pytest.mark.parametrize("robot", ["humanoid16", "g1", "t1"])
def test_the_mirror_image_of_a_state_is_observed_as_the_mirrored_observation(robot):
    """The observation mirror against the simulator: world 1 is put in the mirror image of world 0's
    state after some random steps (root at (x, -y, z), quaternion (-x, y, -z, w), velocities reflected,
    the joints by the action mirror, the command (vx, -vy)), and what the env observes of it is the
    mirror of world 0's observation, block by block; half a cycle on in the clip, the reference's
    blocks and the phase are too (the generated walks of humanoid16 and the G1 are symmetric; the T1's,
    from motion capture, is not, so only its other blocks are compared). The G1's and the T1's bodies
    are not exactly symmetric: their centres of mass move to 6 mm/s apart."""
    import torch

    from humanoid_rl.config import compose_config
    from humanoid_rl.envs import env_from_config
    from humanoid_rl.envs.symmetry import action_mirror, observation_mirror

    env = env_from_config(
        compose_config([f"robot={robot}", "terrain=flat", "randomization=none"]), num_envs=2, device="cpu"
    )
    base, sim = env.base_env, env.base_env.sim
    td = env.reset()
    g = torch.Generator().manual_seed(0)
    for _ in range(10):
        td["action"] = torch.randn(2, sim.num_joints, generator=g) * 0.3
        td = env.step(td)["next"]
    obs_map, act_map = observation_mirror(base), action_mirror(base)
    index, sign = torch.tensor(act_map.index), torch.tensor(act_map.sign, dtype=torch.float32)
    assert torch.equal(base.action_scale[index], base.action_scale)  # a twin's action moves its joint as far
    m = torch.tensor([1.0, -1.0, 1.0])
    q0, qd0 = sim._q[0].clone(), sim._qd[0].clone()
    both = lambda v: torch.stack([v, v])  # noqa: E731  (world 0's row is not reset)
    sim.reset(
        torch.tensor([False, True]),
        joint_pos=both(sim.joint_pos[0][index] * sign),
        joint_vel=both(sim.joint_vel[0][index] * sign),
        root_pos=both(q0[:3] * m),
        root_quat=both(q0[3:7] * torch.tensor([-1.0, 1.0, -1.0, 1.0])),
        root_lin_vel=both(qd0[:3] * m),
        root_ang_vel=both(-qd0[3:6] * m),
        random_xy=False,
    )
    base.command[1] = base.command[0] * torch.tensor([1.0, -1.0])
    base.ref_t0[1], base.t[1] = base.ref_t0[0] + float(base.ref.period_of(base.clip_index[:1])[0]) / 2, base.t[0]
    obs = base._observe(info=False)["observation"].numpy().astype(np.float64)
    mirrored = obs_map(obs[0])
    layout = base.observation_layout
    state = ["body_pos", "body_rot6d", "body_lin_vel", "body_ang_vel", "joint_pos", "joint_vel", "command"]
    reference = ["ref_joint_pos", "ref_root_lin_vel", "phase"] if robot != "t1" else ["phase"]
    assert np.abs(obs[1][layout["body_pos"]] - obs[0][layout["body_pos"]]).max() > 0.1  # the twin is another pose
    for name in state + reference:
        err = np.abs(obs[1][layout[name]] - mirrored[layout[name]]).max()
        assert err < (1e-2 if robot != "humanoid16" else 1e-5), (name, err)
    env.close()
