"""The Unitree G1 end to end on the CPU: an MJCF with meshes and 29 joints, described by roles.

The robot is mjlab's G1 (``assets/g1/``, ``conf/robot/g1.yaml``); nothing here is the project's own
robot. Each step a user takes with a new robot is checked on it: the description loads, the
kinematics agree with MuJoCo's, it stands, it has a clip, the env passes TorchRL's spec check, it
trains, and its exported policy runs in plain MuJoCo through the deploy controller.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.motion import clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.kinematics import Kinematics
from humanoid_rl.robot import ROLES, RobotSpec, load_robot_spec

G1_XML = PROJECT_ROOT / "assets" / "g1" / "g1.xml"


@pytest.fixture(scope="module")
def g1() -> RobotSpec:
    return load_robot_spec("g1")


def test_the_g1_loads_with_every_role_and_its_yaml_efforts(g1):
    assert g1.is_mjcf and g1.num_joints == 29
    assert set(g1.roles) == set(ROLES)  # legs with 2-joint ankles, a 3-joint waist, 7-joint arms
    assert g1.joint("left_knee") == "left_knee_joint" and g1.joint("waist_pitch") == "waist_pitch_joint"
    knee = g1.joint_names.index("left_knee_joint")
    assert g1.joint_effort[knee] == 139 and g1.armature[knee] == pytest.approx(0.025102)
    assert g1.joint_lower[knee] == pytest.approx(-0.087267) and g1.joint_upper[knee] == pytest.approx(2.8798)


def test_mjcf_kinematics_match_mujocos_own(g1):
    """Our batched forward kinematics of the MJCF tree against MuJoCo's mj_kinematics, random poses."""
    from sims import assert_kinematics_match_mujoco

    assert_kinematics_match_mujoco(g1)
    kin = Kinematics(g1.description, g1.joint_names)
    # the feet are 7 capsules each: 14 sole points, 1 cm radius under the capsules' axes at z = -0.025
    sole = kin.sole_points("left_ankle_roll_link")
    assert sole.shape == (14, 3) and np.allclose(sole[:, 2], -0.035)


def test_the_g1_on_stiff_servos_stands_on_its_default_pose_for_2_s():
    from sims import make_sim

    sim = make_sim(load_robot_spec("g1_stiff"), 2)
    sim.reset(torch.ones(2, dtype=torch.bool))
    start = sim.root_pos[:, 2].clone()
    for _ in range(120):  # 2 s at 60 Hz
        sim.set_joint_targets(sim.default_joint_pos.expand(2, -1))
        sim.step()
        assert not (sim.fallen | sim.invalid).any()
    assert ((sim.root_pos[:, 2] - start).abs() < 0.02).all()  # settled on its feet, not sinking
    assert ((sim.joint_pos - sim.default_joint_pos).abs().max() < 0.05).item()


def test_the_g1s_generated_clip_is_plausible(g1):
    clip = load_clip(PROJECT_ROOT / "clips" / "g1_walk.txt")
    report = clip_report(clip, g1)
    assert plausibility_problems(report) == []
    assert report["speed_m_s"] == pytest.approx(1.0, abs=1e-3)
    assert report["arm_leg_correlation"] < -0.5  # the arms swing against the legs, found by role


@pytest.mark.duration(60)
def test_the_g1_env_passes_its_spec_check_trains_exports_and_runs_in_mujoco(tmp_path):
    """``robot=g1`` alone selects the G1's clip and its deployed gains; a two-iteration run under
    ``randomization=sim2real`` exports, per-joint action scales included, and drives plain MuJoCo."""
    from torchrl.envs.utils import check_env_specs

    from humanoid_rl.agents import Trainer
    from humanoid_rl.config import compose_config
    from humanoid_rl.envs import env_from_config
    from humanoid_rl.evaluation.export import export_policy
    from humanoid_rl.sim2sim import main as sim2sim

    overrides = ["+experiment=ppo", "robot=g1", "device=cpu", "env.num_envs=2", "train.max_iterations=2"]
    overrides += ["train.progress=false", "logger.backends=[csv]", "train.walk_test_every=0", "terrain=flat"]
    overrides += ["randomization=sim2real"]  # and what a real robot's policy is trained with
    cfg = compose_config(overrides)
    assert cfg["clip"]["path"] == "clips/g1_walk.txt"
    check_env_specs(env_from_config(cfg, num_envs=2, device="cpu"))
    Trainer(cfg, tmp_path / "run").train()
    exported = export_policy(tmp_path / "run", tmp_path / "exported")
    meta = json.loads(exported["metadata"].read_text())
    assert meta["robot"] == "g1" and len(meta["joint_names"]) == 29 and meta["description"].endswith("g1.xml")
    # the deployed gains and mjlab's per-joint action scales travel with the policy
    knee = meta["joint_names"].index("left_knee_joint")
    assert meta["stiffness"][knee] == 150.0 and meta["damping"][knee] == 4.0
    expected = 0.25 * np.divide(meta["joint_effort"], meta["stiffness"])
    np.testing.assert_allclose(meta["action_scale"], expected)
    metrics = sim2sim([str(tmp_path / "exported"), "--episodes", "1", "--seconds", "0.5"])
    assert metrics["episodes"] == 1 and 0 < metrics["mean_survival_s"] <= 0.5


def test_a_role_that_matches_no_joint_or_two_is_named(g1):
    import yaml

    data = yaml.safe_load((PROJECT_ROOT / "conf" / "robot" / "g1.yaml").read_text())
    bad = {**data, "roles": {**data["roles"], "left_knee": "left_kne_joint"}}
    with pytest.raises(ValueError, match=r"roles.left_knee 'left_kne_joint' matches 0 joints"):
        RobotSpec.from_dict(bad, source="g1.yaml")
    bad = {**data, "roles": {**data["roles"], "left_knee": "left_*_joint"}}
    with pytest.raises(ValueError, match=r"roles.left_knee 'left_\*_joint' matches \d+ joints"):
        RobotSpec.from_dict(bad, source="g1.yaml")
    bad = {**data, "roles": {**data["roles"], "left_tail": "left_knee_joint"}}
    with pytest.raises(ValueError, match=r"roles \['left_tail'\] are not roles"):
        RobotSpec.from_dict(bad, source="g1.yaml")
    without_effort = {k: v for k, v in data.items() if k != "effort"}
    with pytest.raises(ValueError, match=r"no effort limit in .*g1.xml.*'effort'"):
        RobotSpec.from_dict(without_effort, source="g1.yaml")


def test_a_robot_without_a_waist_or_two_joint_ankles_keeps_those_joints_at_its_pose(g1):
    """The 16-joint humanoid has neither: its roles are its joint names, the rest are absent."""
    h16 = load_robot_spec("humanoid16")
    assert h16.joint("waist_yaw") is None and h16.joint("left_ankle_roll") is None
    assert h16.joint("left_ankle_pitch") == "left_ankle_pitch"


def test_a_foot_with_only_a_mesh_collider_is_refused_by_name(tmp_path, g1):
    """A robot whose sole is a mesh: the clip tools need boxes, capsules or spheres under the feet."""
    import re

    text = G1_XML.read_text()
    text = re.sub(r'<geom name="left_foot\d_collision"[^>]*?/>', "", text, flags=re.S)
    text = text.replace(
        '<geom class="visual" material="black" mesh="left_ankle_roll_link"/>',
        '<geom class="collision" type="mesh" mesh="left_ankle_roll_link"/>',
    )
    xml = tmp_path / "g1_mesh_foot.xml"
    xml.write_text(text.replace('meshdir="assets"', f'meshdir="{G1_XML.parent / "assets"}"'))
    kin = Kinematics(xml, g1.joint_names)
    with pytest.raises(ValueError, match=r"link 'left_ankle_roll_link' has no box, capsule or sphere"):
        kin.sole_points("left_ankle_roll_link")
    assert kin.sole_points("right_ankle_roll_link").shape == (14, 3)


def test_deepmimic_motion_goes_onto_the_g1_by_limb_directions(tmp_path, g1):
    """The G1's hips chain pitch, roll, yaw, so humanoid3d's hip angles cannot be copied onto them: the
    importer places humanoid3d's joints and points the G1's limbs along them. Our walk written as DeepMimic
    frames comes out a plausible G1 walk at its own speed."""
    from test_deepmimic import _to_deepmimic, _write
    from test_motion import WALK

    from humanoid_rl.motion.deepmimic import import_deepmimic

    walk = load_clip(WALK)
    path = _write(tmp_path, _to_deepmimic(walk, 0.56 / 0.831), loop="wrap")
    clip, info = import_deepmimic(path, g1)
    report = clip_report(clip, g1)
    assert plausibility_problems(report) == [], report
    assert clip.header["retarget_method"] == "limb directions"
    assert report["speed_m_s"] == pytest.approx(0.4 * 0.606 / 0.56, rel=0.1)  # scaled by the legs' lengths


def test_the_viewer_draws_the_g1s_meshes_and_without_a_checkpoint_it_stands():
    """The viewer's robot alone (what ``python -m humanoid_rl.view robot=NAME`` shows for a robot with no
    shipped policy): the G1 on its stiff servos holding its default pose, drawn with its visual meshes
    (not its capsules)."""
    from humanoid_rl.config import compose_config
    from humanoid_rl.view import LiveWalk, _shape_meshes

    walk = LiveWalk(None, training_config=compose_config(["robot=g1_stiff", "terrain=flat", "randomization=none"]))
    shapes = _shape_meshes(walk.sim)
    assert [kind for _, kind, _ in shapes].count("mesh") == 35 and {kind for _, kind, _ in shapes} == {"mesh"}
    body, _, mesh = next(s for s in shapes if walk.sim.body_names[s[0]] == "pelvis")
    assert mesh["faces"].max() < len(mesh["vertices"]) and 0.05 < np.ptp(mesh["vertices"], axis=0).max() < 0.5
    for _ in range(60):
        walk.step()
    assert walk.falls == 0 and abs(float(walk.sim.root_pos[0, 2]) - walk.sim.robot.spawn_height) < 0.02


def test_only_the_collision_shapes_the_yaml_names_collide(g1):
    """``collision_shapes``: the G1 with its feet alone colliding; a pattern that names nothing is named."""
    import dataclasses

    import newton
    from sims import make_sim

    sim = make_sim(dataclasses.replace(g1, collision_shapes=("*_foot?_collision",)), 1)
    flags, body = sim.model.shape_flags.numpy(), sim.model.shape_body.numpy()
    colliding = {
        sim.body_names[body[i]]
        for i in range(len(flags))
        if body[i] >= 0 and flags[i] & newton.ShapeFlags.COLLIDE_SHAPES
    }
    assert colliding == {"left_ankle_roll_link", "right_ankle_roll_link"}
    with pytest.raises(ValueError, match=r"robot.collision_shapes \['\*_fot_collision'\] name no collision shape"):
        make_sim(dataclasses.replace(g1, collision_shapes=("*_fot_collision",)), 1)


def _survival(robot: str, actions=None, *, worlds: int = 8, steps: int = 90):
    """Each world's time to its first fall [s] under a zero or scripted action, from the clip's own
    state (reference-state initialization) on flat ground, and the PD torques until then: it steps
    until every world has fallen, at most ``steps`` (or as many as there are scripted actions)."""
    from torchrl.envs.utils import step_mdp

    from humanoid_rl.envs import make_env

    overrides = [f"robot={robot}", "terrain=flat", "randomization=none", "env.autoreset=false", "seed=0"]
    env = make_env(num_envs=worlds, device="cpu", overrides=[*overrides, "env.command.fixed=[1.0,0.0]"])
    sim, td = env.base_env.sim, env.reset()
    steps = steps if actions is None else min(steps, len(actions))
    fell_at, torques = torch.full((worlds,), steps / 60), []
    for i in range(steps):
        td["action"] = torch.zeros(worlds, sim.num_joints) if actions is None else actions[i].clamp(-1, 1)
        td = env.step(td)
        fell = (td["next", "info", "fallen"] | td["next", "info", "invalid"]).reshape(worlds)
        fell_at = torch.where(fell & (fell_at == steps / 60), torch.tensor((i + 1) / 60), fell_at)
        torques.append(sim.joint_torque.clone())
        if (fell_at < steps / 60).all():
            break
        td = step_mdp(td)
    return fell_at, torch.stack(torques), sim.robot


@pytest.mark.duration(60)
def test_the_deployed_gains_action_range_can_do_what_the_stiff_servos_do():
    """On the deployed gains the clip's pose alone (a zero action) falls sooner than on the stiff
    servos; the stiff servos' own torques, scripted open loop as actions of the deployed robot
    (torque / stiffness / action scale, clamped to [-1, 1]), keep it up longer than the zero action:
    the per-joint action range reaches what held the stiff robot up."""
    stiff, torques, _ = _survival("g1_stiff")
    zero, _, deployed = _survival("g1")
    k, scale = torch.tensor(deployed.stiffness), torch.tensor(deployed.action_scale)
    scripted, _, _ = _survival("g1", torques / (k * scale))
    assert zero.mean() < stiff.mean() - 0.1, (zero, stiff)
    assert scripted.mean() > zero.mean() + 0.1, (scripted, zero)
