"""The simulation core on the CPU Warp device with a few worlds."""

from __future__ import annotations

import dataclasses

import newton
import numpy as np
import pytest
import torch
import warp as wp
from sims import NO_RANDOMIZATION, make_sim, zero_gains

from humanoid_rl.sim import FrictionRandomization, MassRandomization, RandomizationConfig, SimConfig, TerrainConfig
from humanoid_rl.sim.simulator import _spheres_for_soles
from humanoid_rl.sim.terrain import rough_heights

ALL = torch.ones(4, dtype=torch.bool)


def upright(sim) -> torch.Tensor:
    """z of the base's up axis: 1 when upright."""
    x, y = sim.root_quat[:, 0], sim.root_quat[:, 1]
    return 1 - 2 * (x * x + y * y)


def run(sim, seconds: float) -> None:
    for _ in range(round(seconds * sim.cfg.policy_hz)):
        sim.step()


def ever(sim, flag: str, seconds: float) -> torch.Tensor:
    """Step for ``seconds``; per world, whether ``sim.<flag>`` was true after any step."""
    seen = torch.zeros(sim.world_count, dtype=torch.bool, device=sim.device)
    for _ in range(round(seconds * sim.cfg.policy_hz)):
        sim.step()
        seen |= getattr(sim, flag)
    return seen


def test_views_are_zero_copy_and_shaped(flat_sim):
    sim = flat_sim
    n, j, b = 4, 16, sim.bodies_per_world
    assert sim.joint_pos.shape == (n, j) and sim.body_pos.shape == (n, b, 3) and sim.joint_torque.shape == (n, j)
    assert sim.joint_names[:5] == ("left_hip_yaw", "left_hip_roll", "left_hip_pitch", "left_knee", "left_ankle_pitch")
    assert len(sim.joint_names) == 16 and "left_hand" in sim.body_names and "torso" in sim.body_names
    assert sim.body_pos.data_ptr() != 0
    sim.reset(ALL, random_xy=False)
    z = sim.root_pos[:, 2].clone()
    sim.step()
    assert not torch.equal(z, sim.root_pos[:, 2])  # the same tensor object sees the new state


def test_stands_for_two_seconds_at_the_default_pose(flat_sim):
    sim = flat_sim
    sim.reset(ALL, random_xy=False)
    for _ in range(round(2.5 * sim.cfg.policy_hz)):
        sim.step()
        assert not sim.fallen.any()
    assert (sim.root_pos[:, 2] > 0.7).all()
    assert (upright(sim) > 0.98).all()
    assert sim.foot_contact.all()
    assert not sim.invalid.any()
    # PD holds the pose: the knees carry the body's weight with torques of several N m
    knee = sim.joint_torque[:, sim.joint_names.index("left_knee")]
    assert (knee.abs() > 2.0).all()


def test_falls_without_gains_and_fallen_becomes_true(spec):
    sim = make_sim(zero_gains(spec), 2)
    sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
    assert ever(sim, "fallen", 3.0).all()
    assert (sim.root_pos[:, 2] < 0.4).all()


def test_masked_reset_changes_only_masked_worlds(flat_sim):
    sim = flat_sim
    sim.reset(ALL, random_xy=False)
    sim.push(ALL, torch.tensor([[0.3, 0.0, 0.0]]).expand(4, 3))
    run(sim, 0.3)
    before_q, before_body = sim._q.clone(), sim.body_pos.clone()
    mask = torch.tensor([True, False, True, False])
    sim.reset(mask, random_xy=True)
    assert torch.equal(sim._q[~mask], before_q[~mask])
    assert torch.equal(sim.body_pos[~mask], before_body[~mask])
    assert torch.allclose(sim.joint_pos[mask], sim.default_joint_pos.expand(2, -1))
    assert (sim.root_pos[mask, :2].abs() <= sim.terrain_cfg.spawn_xy_range).all()
    assert not torch.allclose(sim.root_pos[0, :2], sim.root_pos[2, :2])  # random x, y per world
    assert torch.allclose(sim.root_lin_vel[mask], torch.zeros(2, 3))
    # forward kinematics ran for the reset worlds: the base body sits where the root was put
    assert torch.allclose(sim.body_pos[mask, sim.base_id], sim.root_pos[mask], atol=1e-5)


def test_push_moves_only_the_pushed_world(flat_sim):
    sim = flat_sim
    sim.reset(ALL, random_xy=False)
    start = sim.root_pos.clone()
    mask = torch.tensor([False, True, False, False])
    sim.push(mask, torch.tensor([[0.0, 0.8, 0.0]]).expand(4, 3))
    run(sim, 0.25)
    moved = (sim.root_pos[:, :2] - start[:, :2]).norm(dim=-1)
    assert moved[1] > 0.05
    assert (moved[[0, 2, 3]] < 0.01).all()


def test_scheduled_pushes_follow_the_interval(spec):
    from humanoid_rl.sim import PushRandomization

    cfg = RandomizationConfig(
        friction=FrictionRandomization(enabled=False),
        mass=MassRandomization(enabled=False),
        push=PushRandomization(enabled=True, interval_s=0.2, max_velocity=1.0),
    )
    sim = make_sim(spec, 2, randomization=cfg, seed=3)
    sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
    speeds = []
    for _ in range(30):
        before = sim._qd[:, 0:2].clone()
        sim._apply_scheduled_pushes()
        speeds.append((sim._qd[:, 0:2] - before).norm(dim=-1))
    kicks = (torch.stack(speeds) > 1e-6).sum(0)
    # 30 steps at 60 Hz = 0.5 s: every world is pushed two or three times, never every step
    assert ((kicks >= 2) & (kicks <= 3)).all()


def test_heavier_world_needs_more_torque(flat_sim):
    sim = flat_sim
    scale = torch.ones(4, sim.bodies_per_world)
    scale[2] = 1.4
    sim.set_mass_scale(scale)
    try:
        sim.reset(ALL, random_xy=False)
        run(sim, 1.0)
        knee = sim.joint_torque[:, sim.joint_names.index("left_knee")].abs()
        assert knee[2] > 1.25 * knee[[0, 1, 3]].max()
    finally:
        sim.set_mass_scale(torch.ones(4, sim.bodies_per_world))


def test_friction_randomization_reaches_the_solver_and_changes_sliding(spec):
    cfg = RandomizationConfig(
        friction=FrictionRandomization(enabled=True, range=(0.25, 1.75)),
        mass=MassRandomization(enabled=False),
        push=NO_RANDOMIZATION.push,
    )
    sim = make_sim(spec, 4, randomization=cfg, seed=1)
    mu = sim.friction.cpu().numpy()
    assert ((mu >= 0.25) & (mu <= 1.75)).all() and np.ptp(mu) > 0.1
    geom_mu = sim.solver.mjw_model.geom_friction.numpy()[..., 0]  # (worlds, geoms)
    robot_geoms = geom_mu.max(axis=0) != geom_mu.min(axis=0)
    assert np.allclose(geom_mu[:, robot_geoms].mean(axis=1), mu, atol=1e-6)
    # same low/high pair in two worlds each, then the same sideways shove: the slippery feet slide further
    lo_hi = torch.tensor([0.25, 1.75, 0.25, 1.75])
    shapes = np.flatnonzero(sim.model.shape_body.numpy() >= 0)
    mu_shapes = sim.model.shape_material_mu.numpy()
    mu_shapes[shapes] = lo_hi.cpu().numpy()[sim.model.shape_world.numpy()[shapes]]
    sim.model.shape_material_mu.assign(mu_shapes)
    sim.solver.notify_model_changed(newton.ModelFlags.SHAPE_PROPERTIES)
    sim.reset(ALL, random_xy=False, root_lin_vel=torch.tensor([[0.0, 1.5, 0.0]]).expand(4, 3))
    feet = list(sim.foot_ids)
    start = sim.body_pos[:, feet, 1].clone()
    run(sim, 0.2)
    slide = (sim.body_pos[:, feet, 1] - start).abs().mean(-1)
    assert slide[[0, 2]].min() > 1.3 * slide[[1, 3]].max()


def test_nan_in_one_world_is_reported_for_that_world_only_and_reset_clears_it(flat_sim):
    sim = flat_sim
    sim.reset(ALL, random_xy=False)
    run(sim, 0.1)
    sim._qd[1, 8] = float("nan")
    sim.step()
    assert sim.invalid.tolist() == [False, True, False, False]
    others = torch.tensor([0, 2, 3])
    assert torch.isfinite(sim._q[others]).all() and torch.isfinite(sim.body_pos[others]).all()
    sim.reset(sim.invalid.clone(), random_xy=False)
    run(sim, 0.5)
    assert not sim.invalid.any()
    assert torch.isfinite(sim._q).all()
    assert not sim.fallen.any()


def test_graph_capture_matches_the_uncaptured_loop(spec):
    a = make_sim(spec, 2, seed=0)
    b = make_sim(spec, 2, seed=0, sim=SimConfig(graph_capture=False))
    assert (a.graph is not None) == a.wp_device.is_cuda  # a CPU graph is recorded at the first step
    for sim in (a, b):
        sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
        sim.push(torch.ones(2, dtype=torch.bool), torch.tensor([[0.2, -0.1, 0.0]]).expand(2, 3))
        run(sim, 0.5)
    assert a.graph is not None and b.graph is None
    assert torch.allclose(a._q, b._q, atol=1e-5)


def test_a_description_file_is_parsed_once_while_it_stays_as_it_is(spec, tmp_path):
    """Each build copies the parse of the robot's description that the process made first, unless
    the file changed since: a changed file is read again, and the change is in the model."""
    from humanoid_rl.sim.simulator import _parsed_description

    urdf = tmp_path / "robot.urdf"
    urdf.write_text(spec.description.read_text())
    mine = dataclasses.replace(spec, description=urdf)
    before = _parsed_description.cache_info()
    a, b = make_sim(mine, 1), make_sim(mine, 1)
    after = _parsed_description.cache_info()
    assert (after.misses - before.misses, after.hits - before.hits) == (1, 1)
    assert np.array_equal(a.model.body_mass.numpy(), b.model.body_mass.numpy())
    heavier = urdf.read_text().replace('<mass value="2.64"/>', '<mass value="3.64"/>', 1)
    assert heavier != urdf.read_text()
    urdf.write_text(heavier)
    c = make_sim(mine, 1)
    assert _parsed_description.cache_info().misses - after.misses == 1
    assert np.isclose(c.model.body_mass.numpy().sum() - a.model.body_mass.numpy().sum(), 1.0)


def test_rough_ground_heights_and_contact(spec):
    for resolution in (0.1, 0.4):  # samples between the bumps, or at the bump grid itself
        cfg = TerrainConfig(kind="rough", seed=4, resolution=resolution)
        h = rough_heights(cfg)
        assert h.shape == (round(cfg.size / cfg.resolution) + 1,) * 2
        assert h.min() >= -cfg.height_range and h.max() <= cfg.height_range and np.ptp(h) > 1.5 * cfg.height_range
        # walkable slopes: at most the full range over one bump, however finely it is sampled
        slope = np.abs(np.diff(h, axis=1)).max() / cfg.resolution
        assert 0.5 * (2 * cfg.height_range / cfg.bump_size) < slope <= 2 * cfg.height_range / cfg.bump_size + 1e-9
    cfg = TerrainConfig(kind="rough", seed=4)
    sim = make_sim(spec, 4, terrain="rough")
    sim.reset(torch.ones(4, dtype=torch.bool))
    run(sim, 0.4)
    assert sim.foot_contact.any(dim=-1).all()  # the heightfield is a counterpart of the contact sensor
    # the sampled ground height is where MuJoCo puts it: a sole in contact rests on it
    feet = list(sim.foot_ids)
    sole_centre = sim.body_pos[:, feet] + torch.tensor([0.025, 0.0, -0.05])  # feet barely rotate here
    gap = sole_centre[..., 2] - sim.ground_height(sole_centre[..., :2])
    assert gap[sim.foot_contact].abs().max() < 0.02
    assert sim.ground_height(torch.tensor([[cfg.size / 2 + 10.0, 0.0]])).item() < -cfg.height_range


def test_sole_spheres_are_studs_under_the_box_soles(spec):
    assert spec.sole_spheres == (2, 2, 0.015, 0.004)  # the robot config's default: 2 x 2 corner studs
    studs = dataclasses.replace(spec, sole_spheres=(3, 2, 0.015, 0.004))
    box, sim = make_sim(dataclasses.replace(spec, sole_spheres=None), 2), make_sim(studs, 2)
    # each foot keeps its box and gets 3 x 2 spheres; the feet keep their mass
    assert sim.solver.mjw_model.ngeom == box.solver.mjw_model.ngeom + 2 * 6
    assert torch.equal(wp.to_torch(sim.model.body_mass), wp.to_torch(box.model.body_mass))
    # like the URDF's shapes, the studs don't collide with the robot itself (a stud catching the other foot)
    m = sim.model
    body, flags, world = m.shape_body.numpy(), m.shape_flags.numpy(), m.shape_world.numpy()
    colliders = [
        i
        for i in range(m.shape_count)
        if body[i] >= 0 and world[i] == 0 and flags[i] & newton.ShapeFlags.COLLIDE_SHAPES
    ]
    left = [i for i in colliders if m.shape_type.numpy()[i] == newton.GeoType.SPHERE and body[i] == sim.foot_ids[0]]
    assert len(left) == 6
    assert all(m.shape_collision_filter_contains(a, b) for a in left for b in colliders if a != b)
    for s in (box, sim):
        s.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
        run(s, 2.0)
        assert s.foot_contact.all() and not s.fallen.any()
    # the robot stands on the studs: 4 mm higher than on the box soles (MuJoCo's soft contacts sink ~1 mm)
    lift = sim.root_pos[:, 2] - box.root_pos[:, 2]
    assert ((lift > 0.003) & (lift < 0.005)).all(), lift
    bare = newton.ModelBuilder()
    bare.add_body(label="left_foot")  # a foot without a box
    with pytest.raises(ValueError, match="sole_spheres needs link 'left_foot' to have exactly one box"):
        _spheres_for_soles(bare, studs)


def test_config_rejects_unknown_keys():
    from humanoid_rl.config import dataclass_from_dict

    with pytest.raises(ValueError, match=r"unknown key\(s\) \['substep'\] in config section 'sim'"):
        dataclass_from_dict(SimConfig, {"substep": 4}, where="sim")
    cfg = dataclass_from_dict(RandomizationConfig, {"push": {"interval_s": 2.0}}, where="randomization")
    assert cfg.push.interval_s == 2.0 and cfg.friction.enabled
    with pytest.raises(ValueError, match="randomization.mass"):
        dataclass_from_dict(RandomizationConfig, {"mass": {"rnage": [1, 2]}}, where="randomization")
    with pytest.raises(ValueError, match=r"randomization.friction.range must be \[low, high\]"):
        dataclass_from_dict(RandomizationConfig, {"friction": {"range": [1.5, 0.5]}}, where="randomization")
    with pytest.raises(ValueError, match="friction=0"):
        TerrainConfig(friction=0)


def test_mass_pattern_that_matches_no_link_is_an_error(spec):
    cfg = RandomizationConfig(mass=MassRandomization(links=("pelvis", "*_wing")), push=NO_RANDOMIZATION.push)
    with pytest.raises(ValueError, match=r"\['\*_wing'\] match no link"):
        make_sim(spec, 1, randomization=cfg)


def test_another_urdf_and_yaml_work_without_code_changes(tmp_path, robot_dict):
    """A robot whose URDF lists its joints in another order, with renamed joints, builds and stands."""
    import re

    from humanoid_rl import PROJECT_ROOT
    from humanoid_rl.robot import RobotSpec

    text = (PROJECT_ROOT / "assets" / "humanoid16.urdf").read_text()
    joints = re.findall(r"  <joint .*?</joint>\n", text, flags=re.S)
    arms_first = [j for j in joints if "shoulder" in j or "elbow" in j or "hand" in j or "torso" in j]
    legs = [j for j in joints if j not in arms_first]
    body = text.replace("".join(joints), "".join(arms_first + legs)).replace('_knee"', '_knee_joint"')
    urdf = tmp_path / "variant.urdf"
    urdf.write_text(body)
    stiffness = {k.replace("*_knee", "*_knee_joint"): v for k, v in robot_dict["stiffness"].items()}
    damping = {k.replace("*_knee", "*_knee_joint"): v for k, v in robot_dict["damping"].items()}
    pose = {k.replace("*_knee", "*_knee_joint"): v for k, v in robot_dict["default_pose"].items()}
    variant = RobotSpec.from_dict(
        {
            **robot_dict,
            "name": "variant",
            "description": str(urdf),
            "stiffness": stiffness,
            "damping": damping,
            "default_pose": pose,
        },
        source="variant.yaml",
    )
    sim = make_sim(variant, 2)
    assert sim.joint_names[0] == "left_shoulder_pitch" and "left_knee_joint" in sim.joint_names
    knee = sim.joint_names.index("left_knee_joint")
    assert sim.default_joint_pos[knee].item() == pytest.approx(0.4)
    assert sim.robot.stiffness[knee] == robot_dict["stiffness"]["*_knee"]
    sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
    run(sim, 1.0)
    assert not sim.fallen.any() and (upright(sim) > 0.98).all()


def test_buffer_overflow_flags_the_world_but_iteration_limits_do_not(spec):
    # One solver iteration: the iteration-limit bit is set nearly every step, the state stays valid.
    sim = make_sim(spec, 2, sim=SimConfig(iterations=1, ls_iterations=1))
    sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
    limited = False
    for _ in range(30):
        sim.step()
        limited |= bool((sim._overflow != 0).any())
        assert not sim.invalid.any()
    assert limited
    # Room for the contacts of a standing robot only: a limp robot lying down overflows it.
    sim = make_sim(zero_gains(spec), 2, sim=SimConfig(nconmax=8, njmax=64))
    sim.reset(torch.ones(2, dtype=torch.bool), random_xy=False)
    assert ever(sim, "invalid", 3.0).all()


def test_gain_randomization_scales_each_worlds_pd_loops_in_the_solver(spec):
    from humanoid_rl.sim import GainRandomization

    cfg = dataclasses.replace(NO_RANDOMIZATION, gains=GainRandomization(enabled=True, stiffness=(0.8, 1.2)))
    sim = make_sim(spec, 4, randomization=cfg)
    scale = sim.gain_scale.cpu().numpy()
    assert ((scale >= 0.8) & (scale <= 1.2)).all() and np.ptp(scale[:, 0]) > 0.05 and np.ptp(scale[:, 1]) > 0.05
    gain = sim.solver.mjw_model.actuator_gainprm.numpy()[..., 0]  # (worlds, actuators): kp
    bias = sim.solver.mjw_model.actuator_biasprm.numpy()  # [0, -kp, -kd]
    kp, kd = np.asarray(spec.reordered(sim.joint_names).stiffness), np.asarray(spec.reordered(sim.joint_names).damping)
    for w in range(4):  # MuJoCo's actuator order may differ from ours: compare the sorted gains
        np.testing.assert_allclose(np.sort(gain[w]), np.sort(kp * scale[w, 0]), rtol=1e-5)
        np.testing.assert_allclose(np.sort(-bias[w, :, 2]), np.sort(kd * scale[w, 1]), rtol=1e-5)
    plain = make_sim(spec, 1, randomization=NO_RANDOMIZATION)
    np.testing.assert_allclose(
        np.sort(plain.solver.mjw_model.actuator_gainprm.numpy()[0, :, 0]), np.sort(kp), rtol=1e-6
    )


def test_payload_randomization_reaches_the_solvers_base_mass_and_centre_of_mass(spec):
    from humanoid_rl.sim import PayloadRandomization

    plain = make_sim(spec, 1, randomization=NO_RANDOMIZATION)
    cfg = dataclasses.replace(NO_RANDOMIZATION, payload=PayloadRandomization(enabled=True, mass=(1.0, 3.0), com=0.04))
    sim = make_sim(spec, 4, randomization=cfg)
    added, shift = sim.payload[:, 0].cpu().numpy(), sim.payload[:, 1:].cpu().numpy()
    assert ((added >= 1.0) & (added <= 3.0)).all() and (np.abs(shift) <= 0.04).all() and np.ptp(added) > 0.1
    np.testing.assert_allclose(sim.world_mass.cpu().numpy(), float(plain.world_mass[0]) + added, rtol=1e-5)
    m = sim.solver.mjw_model
    base = int(
        np.argmax(np.isclose(plain.solver.mjw_model.body_mass.numpy()[0], plain.model.body_mass.numpy()[plain.base_id]))
    )
    np.testing.assert_allclose(
        m.body_mass.numpy()[:, base], plain.model.body_mass.numpy()[plain.base_id] + added, rtol=1e-5
    )
    ipos0 = plain.solver.mjw_model.body_ipos.numpy()[0, base]
    np.testing.assert_allclose(m.body_ipos.numpy()[:, base], ipos0 + shift, atol=1e-6)
    with pytest.raises(ValueError, match=r"randomization.payload.mass \[-50.0, -40.0\] would leave the base"):
        make_sim(spec, 1, randomization=dataclasses.replace(cfg, payload=PayloadRandomization(True, (-50.0, -40.0))))


def test_action_latency_holds_the_previous_targets_for_each_worlds_lag(spec):
    """Two worlds from the same rest pose get the same new knee target; the one whose lag is 3 of
    the 4 substeps has moved its knee less after one policy step than the one without a lag."""
    from humanoid_rl.sim import ActionLatency

    cfg = dataclasses.replace(NO_RANDOMIZATION, latency=ActionLatency(enabled=True, max_substeps=3))
    sim = make_sim(spec, 8, randomization=cfg)
    lags = sim.latency_substeps.cpu()
    assert lags.min() >= 0 and lags.max() <= 3 and len(set(lags.tolist())) > 1  # drawn per world
    sim.latency_substeps.copy_(torch.tensor([0, 3] * 4, dtype=torch.int32))
    sim.reset(torch.ones(8, dtype=torch.bool), random_xy=False)
    knee = sim.joint_names.index("left_knee")
    before = sim.joint_pos[:, knee].clone()
    targets = sim.default_joint_pos.expand(8, -1).clone()
    targets[:, knee] += 0.5
    sim.set_joint_targets(targets)
    sim.step()
    moved = (sim.joint_pos[:, knee] - before).cpu()
    assert (moved[0::2] > 0).all() and (moved[1::2] < 0.7 * moved[0::2]).all(), moved
    torch.testing.assert_close(sim._applied_targets, targets)  # by the last substep every lag is over
    none = make_sim(spec, 1, randomization=NO_RANDOMIZATION)
    assert none.latency_substeps.tolist() == [0] and none.joint_targets.data_ptr() == none._applied_targets.data_ptr()


def test_the_robots_efforts_limit_its_joints_in_the_solver_and_motor_strength_scales_them():
    """The G1's MJCF has no actuators: its yaml's efforts (knee 139 N m) are the solver's torque
    limits, not Newton's default of 1e6; ``randomization.motor_strength`` scales them per world."""
    from humanoid_rl.robot import load_robot_spec
    from humanoid_rl.sim import MotorStrength

    g1 = load_robot_spec("g1")
    plain = make_sim(g1, 1)
    knee = g1.reordered(plain.joint_names).joint_effort[plain.joint_names.index("left_knee_joint")]
    assert knee == 139.0
    limits = plain.solver.mjw_model.jnt_actfrcrange.numpy()  # (worlds or 1, joints, 2)
    assert limits[0, 1:, 1].max() == pytest.approx(139.0) and limits[0, 1:, 1].min() == pytest.approx(
        5.0
    )  # 0: the free joint
    cfg = dataclasses.replace(NO_RANDOMIZATION, motor_strength=MotorStrength(enabled=True, range=(0.5, 0.9)))
    sim = make_sim(g1, 3, randomization=cfg)
    scale = sim.effort_scale.cpu().numpy()
    assert ((scale >= 0.5) & (scale <= 0.9)).all() and np.ptp(scale) > 0.02
    upper = sim.solver.mjw_model.jnt_actfrcrange.numpy()[..., 1]  # (worlds, joints)
    np.testing.assert_allclose(upper[:, 1:].max(axis=1), 139.0 * scale, rtol=1e-5)
