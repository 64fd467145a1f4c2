"""Exporting the actor: ONNX and TorchScript give the torch policy's actions."""

from __future__ import annotations

import json

import numpy as np
import onnx
import onnxruntime as ort
import pytest
import torch
from sims import TINY_TRAINING as TINY
from tensordict import TensorDict
from torchrl.envs import VecNorm
from torchrl.envs.utils import ExplorationType, set_exploration_type

from humanoid_rl.agents import Trainer
from humanoid_rl.config import compose_config
from humanoid_rl.evaluation.export import export_policy
from humanoid_rl.evaluation.policy import load_policy


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    Trainer(compose_config(["+experiment=ppo", "train.max_iterations=3", *TINY]), run).train()
    return run, export_policy(run, run / "exported")


def test_onnx_and_torchscript_match_the_torch_policy(exported):
    run, paths = exported
    policy = load_policy(run, num_envs=4, device="cpu")
    norm = next(t for t in policy.env.transform if isinstance(t, VecNorm))
    raw = policy.env.base_env.reset()["observation"]  # real observations, before normalization
    raw = torch.cat([raw, raw + 0.1 * torch.randn_like(raw)])
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        td = norm(TensorDict({"observation": raw.clone()}, batch_size=[raw.shape[0]]))
        expected = policy.actor(td)["action"].clamp(-1, 1)
    base = policy.env.base_env
    sim = base.sim
    assert base.cfg.action_offset == "reference"  # the default: the action adds to the clip's pose now
    ref_now = raw[:, base.observation_layout["ref_joint_pos"]][:, :16]  # frame 0: the clip's pose now
    torch.testing.assert_close(ref_now[:4], base._action_offset)  # what the env's step adds the action to
    offset = ref_now
    targets = (offset + torch.tensor(sim.robot.action_scale) * expected).clamp(sim.joint_lower, sim.joint_upper)

    session = ort.InferenceSession(str(paths["onnx"]))
    action, joint_targets = session.run(None, {"observation": raw.numpy()})
    np.testing.assert_allclose(action, expected.numpy(), atol=1e-5)
    np.testing.assert_allclose(joint_targets, targets.numpy(), atol=1e-5)
    scripted = torch.jit.load(str(paths["torchscript"]))
    a2, t2 = scripted(raw)
    torch.testing.assert_close(a2, expected, atol=1e-5, rtol=0)
    torch.testing.assert_close(t2, targets, atol=1e-5, rtol=0)
    assert expected.abs().max() > 0  # a real policy output, not zeros


def test_metadata_says_what_a_controller_needs(exported):
    run, paths = exported
    meta = json.loads(paths["metadata"].read_text())
    embedded = json.loads({p.key: p.value for p in onnx.load(str(paths["onnx"])).metadata_props}["humanoid_rl"])
    assert meta == embedded
    assert len(meta["joint_names"]) == len(meta["stiffness"]) == len(meta["default_joint_pos"]) == 16
    assert meta["policy_hz"] == pytest.approx(60.0) and meta["action_scale"] == [0.5] * 16
    layout = meta["observation_layout"]
    assert layout["body_pos"][0] == 0 and layout["phase"][1] == len(meta["obs_loc"]) == 377
    assert min(meta["obs_scale"]) > 0
    start, stop = meta["action_offset_observation"]
    assert meta["action_offset"] == "reference" and (start, stop) == (
        layout["ref_joint_pos"][0],
        layout["ref_joint_pos"][0] + 16,
    )


def test_policy_checkpoint_is_small_acts_the_same_and_cannot_resume(exported, tmp_path):
    from humanoid_rl.agents.checkpoint import CheckpointError, load_checkpoint, save_policy_checkpoint

    run, _ = exported
    full = run / "checkpoints" / "best.pt"
    slim = save_policy_checkpoint(full, tmp_path / "policy.pt")
    ckpt = load_checkpoint(slim)
    assert ckpt["kind"] == "policy" and "critic" not in ckpt and "actor_optim" not in ckpt and "rng" not in ckpt
    assert slim.stat().st_size < full.stat().st_size / 2
    a, b = load_policy(full, num_envs=2, device="cpu"), load_policy(slim, num_envs=2, device="cpu")
    td_a, td_b = a.env.reset(), b.env.reset()  # same seed, same normalization: the same observations
    torch.testing.assert_close(td_a["observation"], td_b["observation"])
    with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
        torch.testing.assert_close(a.actor(td_a)["action"], b.actor(td_b)["action"])
    with pytest.raises(CheckpointError, match="holds a policy alone"):
        Trainer(compose_config(["+experiment=ppo", *TINY, f"train.resume={slim}"]), tmp_path / "r")


def test_default_pose_offset_exports_its_own_targets(tmp_path):
    run = tmp_path / "run"
    Trainer(
        compose_config(["+experiment=ppo", "train.max_iterations=1", "env.action_offset=default", *TINY]), run
    ).train()
    paths = export_policy(run, run / "exported")
    meta = json.loads(paths["metadata"].read_text())
    assert meta["action_offset"] == "default" and meta["action_offset_observation"] is None
    raw = load_policy(run, num_envs=3, device="cpu").env.base_env.reset()["observation"]
    action, joint_targets = ort.InferenceSession(str(paths["onnx"])).run(None, {"observation": raw.numpy()})
    expected = np.clip(
        np.asarray(meta["default_joint_pos"]) + np.asarray(meta["action_scale"]) * action,
        meta["joint_lower"],
        meta["joint_upper"],
    )
    np.testing.assert_allclose(joint_targets, expected, atol=1e-5)
