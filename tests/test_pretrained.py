"""The shipped policy, pretrained/ppo_walk.pt, loads on the CPU Warp device and walks in short episodes.

This is a regression check of the shipped file (it loads policy-only, its normalization and
observation layout still match the env, it still walks towards the command), not the walking
verdict: the full test (``python -m humanoid_rl.evaluate``, 32 episodes of 20 s by default) and its
numbers are in docs/training-notes.md. The short tests run on the policy's rough ground sampled at
its bump grid (the same bumps as the 0.1 m ground it trained on), at half the CPU cost. The bounds
leave room for the policy's measured spread: over seeds 0-3 of this very test on a 2-core CPU
machine (the policy trained from scratch on an H100 on 2026-12-15, with sole studs), 0-2 of 16
robots fell within 5 s, velocity error 0.112-0.122 m/s, heading error 6.9-8.4 degrees, 4.4-4.8 m
walked (2026-12-23; on the 0.1 m ground on 2026-12-22: 0-2 falls, 0.099-0.131 m/s, 6.3-8.4 degrees,
4.4-4.9 m). A broken policy (wrong normalization or layout) falls within about a second and walks
nowhere.
"""

from __future__ import annotations

import pytest
import torch
from sims import COARSE_GROUND

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents import load_checkpoint
from humanoid_rl.agents.checkpoint import save_checkpoint
from humanoid_rl.evaluate import evaluate

PRETRAINED = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"


def _short_walking_test(checkpoint, *, episodes: int, seconds: float, output) -> dict:
    """The walking test's command and criteria (conf/eval/default.yaml) in fewer, shorter episodes, on
    the checkpoint's ground sampled at its bump grid (``sims.COARSE_GROUND``)."""
    eval_cfg = {
        "episodes": episodes,
        "seconds": seconds,
        "command": [0.8660254, 0.5],
        "reset_mode": None,
        "seed": 0,
        "output": None,
        "criteria": {"max_fall_rate": 0.05, "max_velocity_error": 0.15, "max_heading_error_deg": 15.0, "settle_s": 3.0},
    }
    return evaluate(str(checkpoint), device="cpu", eval_cfg=eval_cfg, output=output, changes=COARSE_GROUND)


def test_the_shipped_policy_is_small_and_policy_only():
    assert PRETRAINED.is_file(), f"{PRETRAINED} is missing: the repository ships a trained policy"
    assert PRETRAINED.stat().st_size < 4_000_000
    ckpt = load_checkpoint(PRETRAINED)
    assert ckpt["kind"] == "policy" and ckpt["algo"] == "ppo"
    assert ckpt["config"]["env"]["action_offset"] == "reference" and ckpt["config"]["terrain"]["kind"] == "rough"
    assert ckpt["config"]["robot"]["sole_spheres"] is not None  # trained with the studs, tested with them


def test_a_config_key_added_since_a_checkpoint_loads_at_the_value_it_was_trained_with(tmp_path):
    raw = torch.load(PRETRAINED, weights_only=True)
    assert "ground_contact" not in raw["config"]["sim"]  # written before sim.ground_contact existed ...
    assert (
        load_checkpoint(PRETRAINED)["config"]["sim"]["ground_contact"] == "all"
    )  # ... when every shape touched the ground
    raw["config"]["sim"]["ground_contact"] = "feet"
    save_checkpoint(tmp_path / "feet.pt", {k: v for k, v in raw.items() if k != "format"})
    assert load_checkpoint(tmp_path / "feet.pt")["config"]["sim"]["ground_contact"] == "feet"  # a key it has is kept


@pytest.mark.duration(25)
def test_the_shipped_policy_walks_towards_the_command_in_short_episodes(tmp_path):
    m = _short_walking_test(PRETRAINED, episodes=16, seconds=5.0, output=tmp_path)
    assert m["fall_rate"] <= 3 / 16, m  # rough ground, friction and mass randomization, pushes
    assert m["velocity_error"] <= 0.20 and m["heading_error_deg"] <= 15.0, m
    assert m["mean_distance_m"] > 4.0, m  # ~1 m/s for 5 s, falls included
    assert (tmp_path / "metrics.json").is_file() and (tmp_path / "heading.png").is_file()


def test_each_robot_has_a_shipped_policy_that_the_commands_pick_without_a_checkpoint():
    from humanoid_rl.cli import SHIPPED_POLICIES, checkpoint_or_shipped
    from humanoid_rl.config import compose_command_line

    cfg = compose_command_line(["robot=g1"], config_name="evaluate")
    assert checkpoint_or_shipped(cfg, "evaluate") == str(SHIPPED_POLICIES["g1"])
    assert "robot" not in cfg["changes"]  # the shipped checkpoint carries its own robot
    assert checkpoint_or_shipped(compose_command_line([], config_name="play"), "play") == str(
        SHIPPED_POLICIES["humanoid16"]
    )
    t1 = compose_command_line(["robot=t1"], config_name="view")
    assert checkpoint_or_shipped(t1, "view", required=False) is None  # the viewer shows the robot alone
    with pytest.raises(SystemExit, match=r"robot=t1 has no shipped policy \(there are: g1, g1_stiff, humanoid16\)"):
        checkpoint_or_shipped(t1, "evaluate")
    for robot, path in SHIPPED_POLICIES.items():
        ckpt = load_checkpoint(path)
        assert ckpt["kind"] == "policy" and path.stat().st_size < 4_000_000, robot
        assert ckpt["config"]["robot"]["name"] == robot.removesuffix("_stiff"), robot


def test_the_deployed_g1_policy_was_trained_on_the_robot_as_it_is_deployed():
    """pretrained/g1_deployed_walk.pt carries conf/robot/g1.yaml as it is: Unitree's deployment
    gains and mjlab's per-joint action scales, so an export of it sets the real robot's servos."""
    from humanoid_rl.cli import DEPLOYED_G1_POLICY
    from humanoid_rl.config import compose_config

    ckpt = load_checkpoint(DEPLOYED_G1_POLICY)
    assert ckpt["kind"] == "policy" and DEPLOYED_G1_POLICY.stat().st_size < 4_000_000
    robot, yaml_robot = ckpt["config"]["robot"], compose_config(["robot=g1"])["robot"]
    for key in ("name", "description", "stiffness", "damping", "armature", "effort", "action_scale"):
        assert robot[key] == yaml_robot[key], key
    assert robot["stiffness"]["*_ankle_*_joint"] == 40.0 and robot["action_scale"]["rule"] == "effort_over_stiffness"


@pytest.mark.duration(30)
def test_the_shipped_g1_policy_walks_towards_the_command_in_short_episodes(tmp_path):
    """pretrained/g1_walk.pt (2026-12-21, H200): on a 2-core CPU machine its full walking test
    (16 episodes of 20 s, eval.seed=11) had 0 falls, 0.098 m/s and 6.0 degrees (docs/results.md).
    This short one, over seeds 0-3 (2026-12-23, the ground at its bump grid): 0-1 falls of 8 (one,
    with seed 2), 0.097-0.123 m/s, 6.2-7.6 degrees, 4.3-4.5 m walked (on the 0.1 m ground it trained
    on, 2026-12-22: no falls, 0.090-0.106 m/s, 5.5-6.2 degrees, 4.4-4.5 m)."""
    from humanoid_rl.cli import SHIPPED_POLICIES

    m = _short_walking_test(SHIPPED_POLICIES["g1"], episodes=8, seconds=4.5, output=tmp_path)
    assert m["fall_rate"] <= 1 / 8 and m["velocity_error"] <= 0.20 and m["heading_error_deg"] <= 15.0, m
    assert m["mean_distance_m"] > 3.5, m  # ~1 m/s for 4.5 s


def test_the_viewer_keeps_the_command_to_what_the_policy_was_trained_on():
    """W/S and the slider stay within the trained speeds; X stops a policy trained to stand (the
    steering policy's clip family has a stand) and slows one that was not to its slowest speed."""
    from humanoid_rl.cli import PAPER_POLICY, SHIPPED_POLICIES
    from humanoid_rl.view import LiveWalk

    steer = LiveWalk(SHIPPED_POLICIES["humanoid16"], config_changes=COARSE_GROUND)  # the ground is not the subject
    assert steer.can_stand and steer.speed_range == (0.3, 1.2)
    assert [steer.trained_speed(v) for v in (0.0, 0.2, 0.28, 0.5, 1.5)] == [0.0, 0.0, 0.3, 0.5, 1.2]
    paper = LiveWalk(PAPER_POLICY, config_changes=COARSE_GROUND)
    assert not paper.can_stand and paper.speed_range == (0.8, 1.2)
    assert [paper.trained_speed(v) for v in (0.0, 0.7, 1.0, 1.3)] == [0.8, 0.8, 1.0, 1.2]
    paper.set_command(speed=0.0)
    assert paper.speed == 0.8 and float(paper.base.command[0].norm()) == pytest.approx(0.8)


def test_the_viewer_walks_on_when_viser_refuses_a_frame():
    """viser's message buffer sets an asyncio event from the caller's thread as well as from its
    event loop's, and the two can meet: "RuntimeError: deque mutated during iteration" from a camera
    update once stopped the viewer's walk for good. A refused frame is skipped and counted now; any
    other error still ends the loop."""
    from humanoid_rl.cli import SHIPPED_POLICIES
    from humanoid_rl.view import LiveWalk, Viewer

    viewer = Viewer(LiveWalk(SHIPPED_POLICIES["humanoid16"]), port=0)
    real_update, calls = viewer.update, []

    def update_refused_once():
        calls.append(viewer.walk.steps)
        if len(calls) == 1:
            raise RuntimeError("deque mutated during iteration")  # what viser raised, from asyncio.Event.set
        real_update()

    viewer.update = update_refused_once
    try:
        # the first step records the CPU graph (0.3-0.7 s, more on a loaded machine): made before the
        # 0.6 s of walking, which must hold at least 9 steps and 3 redraws
        viewer.walk.step()
        viewer.run(seconds=0.6)
        assert viewer.dropped_frames == 1 and len(calls) >= 3 and viewer.walk.steps >= 9, (calls, viewer.walk.steps)
        viewer.update = lambda: (_ for _ in ()).throw(RuntimeError("another error"))
        with pytest.raises(RuntimeError, match="another error"):
            viewer.run(seconds=0.3)
    finally:
        viewer.close()
