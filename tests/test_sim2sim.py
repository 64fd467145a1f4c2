"""The deploy path: the standalone controller against the training env, and the shipped policy
walking in plain MuJoCo (``python -m humanoid_rl.sim2sim``)."""

from __future__ import annotations

import ast
import json
import subprocess
import sys

import numpy as np
import pytest
import torch
from sims import COARSE_GROUND
from torchrl.envs.utils import ExplorationType, set_exploration_type

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents.checkpoint import load_checkpoint, save_checkpoint
from humanoid_rl.deploy import RobotState, WalkController
from humanoid_rl.evaluation.export import export_policy
from humanoid_rl.evaluation.policy import load_policy
from humanoid_rl.motion.reference import heading_yaw

SHIPPED = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"
PAPER_COMMAND = (0.8660254, 0.5)


def _state(sim) -> RobotState:
    f = lambda t: t[0].detach().cpu().numpy().astype(float)  # noqa: E731
    return RobotState(
        joint_pos=f(sim.joint_pos),
        joint_vel=f(sim.joint_vel),
        link_pos=f(sim.body_pos),
        link_quat=f(sim.body_quat),
        link_lin_vel=f(sim.body_lin_vel),
        link_ang_vel=f(sim.body_ang_vel),
        ground_height=float(sim.ground_height(sim.root_pos[:, :2])[0]),
    )


def test_the_controller_sees_and_acts_as_the_training_env(shipped_export):
    """Over a walk of our env with the shipped policy: the controller builds the env's observation
    from the robot's state, and its ONNX policy gives the env actor's actions for it."""
    changes = {"command": {"fixed": list(PAPER_COMMAND), "resample_s": 0.0}, "autoreset": False}
    policy = load_policy(SHIPPED, num_envs=1, device="cpu", env_changes=changes, config_changes=COARSE_GROUND)
    env, base = policy.env, policy.env.base_env
    ctrl = WalkController(shipped_export)
    td = env.reset()
    ctrl.reset(base.sim.root_pos[0].numpy(), command=PAPER_COMMAND, ref_time=float(base.ref_t0[0]))
    worst_obs, worst_action = 0.0, 0.0
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(90):  # 1.5 s: a stride and more
            raw = base._observe(info=False)["observation"][0].numpy()  # before the normalization
            obs = ctrl.observation(_state(base.sim))
            worst_obs = max(worst_obs, float(np.abs(obs - raw).max()))
            td = policy.actor(td)
            action, _ = ctrl.act(raw)
            worst_action = max(worst_action, float(np.abs(action - td["action"][0].clamp(-1, 1).numpy()).max()))
            ctrl.step(_state(base.sim))  # advances its clock as the env's step does
            td = env.step(td)["next"]
    assert worst_obs < 1e-4, worst_obs
    assert worst_action < 1e-5, worst_action
    assert not td["info", "fallen"].any()


FAMILY = [
    {"path": "clips/stand.txt", "speed": 0.0},
    {"path": "clips/walk.txt", "speed": 0.4},
    {"path": "clips/walk_mid.txt", "speed": 0.7},
    {"path": "clips/walk_fast.txt", "speed": 1.0},
]


def test_the_controller_follows_a_family_of_clips_as_the_env_does(tmp_path):
    """A policy whose reference is a family of clips (``clip=family``): its export carries every
    clip with its speed, and along a course that walks, stands, and walks at two other speeds, the
    controller follows the same clip as the env and builds the env's observation."""
    ckpt = load_checkpoint(SHIPPED)
    for key in ("path", "format"):
        ckpt.pop(key)
    ckpt["config"]["clip"] = {"family": FAMILY}  # the shipped actor, on a family's reference
    save_checkpoint(tmp_path / "family.pt", ckpt)
    export_policy(tmp_path / "family.pt", tmp_path / "exported")
    meta = json.loads((tmp_path / "exported" / "policy.json").read_text())
    assert meta["format"] == "humanoid_rl.policy/2"
    assert [c["speed"] for c in meta["reference"]["family"]] == [0.0, 0.4, 0.7, 1.0]
    assert meta["clip"] == [m["path"] for m in FAMILY]

    course = [(0.4, 0.0), (0.0, 0.0), (0.6, 0.35), (1.0, 0.0)]  # clips 1, 0 (stand), 2, 3
    changes = {"command": {"fixed": list(course[0]), "resample_s": 0.0}, "autoreset": False}
    policy = load_policy(
        tmp_path / "family.pt", num_envs=1, device="cpu", env_changes=changes, config_changes=COARSE_GROUND
    )
    env, base = policy.env, policy.env.base_env
    ctrl = WalkController(tmp_path / "exported")
    td = env.reset()
    ctrl.reset(base.sim.root_pos[0].numpy(), command=course[0], ref_time=float(base.ref_t0[0]))
    clips, worst = [], 0.0
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        for command in course:
            base.set_command(torch.tensor(command))
            ctrl.set_command(command, base_yaw=float(heading_yaw(base.sim.root_quat)[0]))
            clips.append((ctrl.clip, int(base.clip_index[0])))
            for _ in range(20):
                raw = base._observe(info=False)["observation"][0].numpy()
                worst = max(worst, float(np.abs(ctrl.observation(_state(base.sim)) - raw).max()))
                td = policy.actor(td)
                ctrl.step(_state(base.sim))
                td = env.step(td)["next"]
    assert clips == [(1, 1), (0, 0), (2, 2), (3, 3)]
    assert worst < 1e-4, worst


def test_the_shipped_policy_walks_in_mujoco_on_flat_ground(shipped_export, tmp_path):
    from humanoid_rl.sim2sim import main

    out = tmp_path / "metrics.json"
    metrics = main([str(shipped_export), "--terrain", "flat", "--seconds", "10", "--episodes", "1", "--out", str(out)])
    assert json.loads(out.read_text()) == metrics
    assert metrics["fall_rate"] == 0.0 and metrics["mean_survival_s"] == 10.0
    assert metrics["velocity_error"] < 0.15, metrics
    assert metrics["distance_m"] > 7.0  # about 1 m/s for 10 s


def test_the_deploy_path_imports_nothing_of_the_training_sim():
    code = (
        "import sys, humanoid_rl.sim2sim, humanoid_rl.deploy; "
        "print([m for m in sys.modules if m.split('.')[:2] in (['humanoid_rl', 'sim'], ['humanoid_rl', 'envs'], "
        "['humanoid_rl', 'agents']) or m.split('.')[0] in ('newton', 'warp', 'torchrl')])"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=PROJECT_ROOT
    ).stdout
    assert loaded.strip() == "[]", loaded
    # the controller itself needs numpy and onnxruntime only (and the standard library)
    tree = ast.parse((PROJECT_ROOT / "humanoid_rl" / "deploy" / "controller.py").read_text())
    names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level == 0}
    assert names <= {"numpy", "onnxruntime", "json", "math", "dataclasses", "pathlib", "__future__"}, names


def test_the_controller_names_a_bad_export(tmp_path):
    (tmp_path / "policy.json").write_text(json.dumps({"format": "something/else"}))
    with pytest.raises(
        ValueError,
        match=r"policy.json: format is 'something/else', expected one of "
        r"\['humanoid_rl.policy/1', 'humanoid_rl.policy/2'\]",
    ):
        WalkController(tmp_path)
    with pytest.raises(ValueError, match="cannot read the policy's metadata"):
        WalkController(tmp_path / "missing")


UNITREE_G1 = PROJECT_ROOT / "assets" / "g1_unitree" / "g1_29dof.xml"


@pytest.mark.duration(40)
def test_the_deployed_g1_policy_walks_in_unitrees_own_g1_model(tmp_path):
    """``sim2sim --model``: the G1 policy on the deployed gains, trained on mjlab's MJCF, drives
    Unitree's own MJCF of the G1 (``assets/g1_unitree``, another mass, armature, joint friction and
    collision meshes) from ``policy.json`` and ``policy.onnx`` alone; that model's motors' torque
    ranges limit the servos. (16 episodes of 20 s, 2026-12-23: 0 falls on flat and rough ground,
    0.116 and 0.138 m/s; docs/results.md.)"""
    import mujoco

    from humanoid_rl.cli import DEPLOYED_G1_POLICY
    from humanoid_rl.sim2sim import MujocoWalk
    from humanoid_rl.sim2sim import main as sim2sim

    export_policy(DEPLOYED_G1_POLICY, tmp_path)
    walk = MujocoWalk(tmp_path, robot_model=UNITREE_G1)
    m = walk.model
    knee = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "left_knee_joint")
    assert m.nu == 29 and m.actuator_forcerange[knee].tolist() == [-139.0, 139.0]  # Unitree's ctrlrange
    assert m.dof_armature[walk.dof_adr].max() == pytest.approx(0.01)  # Unitree's armature, not mjlab's
    metrics = sim2sim([str(tmp_path), "--model", str(UNITREE_G1), "--episodes", "2", "--seconds", "4"])
    assert metrics["fall_rate"] == 0 and metrics["velocity_error"] < 0.15, metrics
    assert metrics["robot_model"] == str(UNITREE_G1) and metrics["effort_limits"]
    armless = tmp_path / "armless.xml"  # a model that lacks a link the policy observes: named
    spec = mujoco.MjSpec.from_file(str(UNITREE_G1))
    spec.delete(spec.body("left_wrist_yaw_link"))
    armless.write_text(spec.to_xml().replace('meshdir="meshes"', f'meshdir="{UNITREE_G1.parent / "meshes"}"'))
    with pytest.raises(ValueError, match=r"no joint named \['left_wrist_yaw_joint'\]"):
        MujocoWalk(tmp_path, robot_model=armless)
