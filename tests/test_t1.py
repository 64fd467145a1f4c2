"""The Booster T1 on the CPU: a robot whose base link is its chest, with the legs below a waist joint.

The robot is MuJoCo Menagerie's T1 (``assets/t1/``, ``conf/robot/t1.yaml``, 23 joints). Its waist yaw
carries both legs, which the retargeting and the foot planting must leave shared: each leg's solve
moves only that leg's own joints. Each step a user takes with a new robot is checked on it.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.motion import clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.kinematics import Kinematics
from humanoid_rl.motion.limbs import RobotLimbs
from humanoid_rl.robot import RobotSpec, load_robot_spec


@pytest.fixture(scope="module")
def t1() -> RobotSpec:
    return load_robot_spec("t1")


def test_the_t1_loads_with_its_roles_and_its_waist_carries_the_legs(t1):
    assert t1.is_mjcf and t1.num_joints == 23 and t1.base_link == "Trunk"
    assert t1.joint("left_elbow") == "Left_Elbow_Yaw" and t1.joint("waist_yaw") == "Waist"
    assert t1.joint("waist_pitch") is None and t1.joint("left_wrist_roll") is None
    knee = t1.joint_names.index("Left_Knee_Pitch")
    assert t1.joint_effort[knee] == 60 and t1.armature[knee] == pytest.approx(0.005)  # the file's own
    limbs = RobotLimbs(t1)
    assert limbs.waist_carries_legs
    kin = Kinematics(t1.description, t1.joint_names)
    left, right = kin.leg_joints(t1.feet)
    assert "Waist" in kin.chain_joints("left_foot_link") and "Waist" not in left + right
    own = ("Hip_Pitch", "Hip_Roll", "Hip_Yaw", "Knee_Pitch", "Ankle_Pitch", "Ankle_Roll")
    assert left == [f"Left_{j}" for j in own] and right == [f"Right_{j}" for j in own]


def test_t1_kinematics_match_mujocos_own(t1):
    from sims import assert_kinematics_match_mujoco

    assert_kinematics_match_mujoco(t1, seed=1)
    assert Kinematics(t1.description, t1.joint_names).sole_points("left_foot_link").shape == (4, 3)  # a box sole


def _hold_default_pose(spec: RobotSpec, seconds: float = 2.0):
    from sims import make_sim

    sim = make_sim(spec, 1)
    sim.reset(torch.ones(1, dtype=torch.bool))
    for _ in range(int(seconds * 60)):
        sim.set_joint_targets(sim.default_joint_pos.expand(1, -1))
        sim.step()
    tilt = 2 * np.degrees(np.arcsin(np.linalg.norm(sim.root_quat[0, :2].numpy())))
    return sim, tilt


def test_the_t1_stands_under_its_yaml_gains_and_tips_over_under_the_files_own(t1):
    import dataclasses

    sim, tilt = _hold_default_pose(t1)
    assert tilt < 3 and abs(float(sim.root_pos[0, 2]) - 0.665) < 0.01  # the keyframe's base height
    n = t1.num_joints
    _, tilt = _hold_default_pose(dataclasses.replace(t1, stiffness=(75.0,) * n, damping=(5.0,) * n))
    assert tilt > 20  # conf/robot/t1.yaml says why its gains are not the file's


def test_the_t1s_clip_is_a_plausible_walk_from_motion_capture(t1):
    clip = load_clip(PROJECT_ROOT / "clips" / "t1_walk.txt")
    report = clip_report(clip, t1)
    assert plausibility_problems(report) == [], report
    assert clip.header["source"] == "DeepMimic humanoid3d_walk.txt" and report["max_stance_slide_mm"] < 1
    assert report["arm_leg_correlation"] < -0.5
    waist = clip.joint_pos[:, t1.joint_names.index("Waist")]
    assert np.ptp(waist) > 0.05  # the pelvis turns under the chest, as the source's does


def test_a_bvh_walk_goes_onto_the_t1_with_both_feet_planted(tmp_path, t1):
    """Our walk written as a Bandai-like BVH file onto the T1: both stance feet stay put, though both
    legs hang from the one waist joint (each leg's solve leaves it alone)."""
    from test_bvh import CONVENTIONS, long_walk

    from humanoid_rl.motion.bvh import export_bvh, import_bvh

    h16 = load_robot_spec("humanoid16")
    path = tmp_path / "walk.bvh"
    export_bvh(long_walk(h16, fps=30.0), h16, path, size=1.5, **CONVENTIONS["bandai"])
    clip, info = import_bvh(path, t1, cycle="auto")
    report = clip_report(clip, t1)
    assert plausibility_problems(report) == [], report
    slides = [report[f"{foot}_stance_slide_mm"] for foot in t1.feet]
    assert max(slides) < 5, slides
    assert info["waist_direction_error_deg"] < 3  # the hip line below the chest follows the source's


@pytest.mark.duration(40)
def test_the_t1_env_passes_its_spec_check_and_trains(tmp_path):
    """``robot=t1`` alone selects the T1's clip; a one-iteration run of the tiny size on the CPU."""
    from torchrl.envs.utils import check_env_specs

    from humanoid_rl.agents import Trainer
    from humanoid_rl.config import compose_config
    from humanoid_rl.envs import env_from_config

    cfg = compose_config(
        ["+experiment=ppo", "+size=tiny", "robot=t1", "device=cpu", "env.num_envs=2", "train.max_iterations=1"]
        + ["logger.backends=[csv]", "train.walk_test_every=0", "train.evaluate=false"]
    )
    assert cfg["clip"]["path"] == "clips/t1_walk.txt"
    check_env_specs(env_from_config(cfg, num_envs=2, device="cpu"))
    Trainer(cfg, tmp_path / "run").train()
    assert (tmp_path / "run" / "checkpoints" / "last.pt").is_file()
