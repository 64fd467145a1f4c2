"""Evaluation on the CPU Warp device: the walking test on a tiny checkpoint, figures, video."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from sims import COARSE_GROUND, offscreen_gl_problem
from sims import TINY_TRAINING as TINY

from humanoid_rl.agents import Trainer
from humanoid_rl.config import compose_config
from humanoid_rl.evaluate import evaluate
from humanoid_rl.evaluate import main as evaluate_main

EVAL = {"episodes": 3, "seconds": 4.0, "command": [0.8660254, 0.5], "reset_mode": None, "seed": 0, "output": None}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    Trainer(compose_config(["+experiment=ppo", "train.max_iterations=2", *TINY]), run).train()
    return run


def test_evaluate_writes_a_valid_metrics_json(tiny_run, tmp_path):
    m = evaluate(str(tiny_run), device="cpu", eval_cfg=dict(EVAL), output=tmp_path)
    on_disk = json.loads((tmp_path / "metrics.json").read_text())
    assert on_disk == json.loads(json.dumps(m))
    for key in (
        "walking",
        "fall_rate",
        "mean_survival_s",
        "velocity_error",
        "cycle_velocity_error",
        "heading_error_deg",
        "joint_rmse_rad",
        "end_effector_error_m",
        "cost_of_transport",
    ):
        assert key in on_disk, key
    assert isinstance(on_disk["walking"], bool) and on_disk["episodes"] == 3
    assert on_disk["checkpoint"].endswith("best.pt")  # a run directory means its best checkpoint
    assert 0.0 <= on_disk["fall_rate"] <= 1.0 and 0.0 < on_disk["mean_survival_s"] <= 4.0
    assert on_disk["command"] == pytest.approx([0.8660254, 0.5])
    assert on_disk["joint_rmse_rad"] > 0 and math.isfinite(on_disk["end_effector_error_m"])
    trace = np.load(tmp_path / "trace.npz")
    steps = int(round(4.0 * 60))
    assert trace["joint_pos"].shape == (steps, 16) and trace["joint_torque"].shape == (steps, 16)
    assert trace["t"][-1] == pytest.approx(4.0)
    for name in ("joints.png", "heading.png"):  # the walk figures (Fig. 7, turning)
        assert (tmp_path / name).stat().st_size > 10_000, name


def test_the_cycle_velocity_error_is_the_stride_averaged_tracking_error(tiny_run):
    """Recomputed from the one world's trace: |c - displacement over one clip period / period|."""
    import torch

    from humanoid_rl.evaluation import WalkingCriteria, load_policy, run_walking_test

    changes = {"command": {"fixed": [0.8660254, 0.5], "resample_s": 0.0}, "episode_s": 5.0, "autoreset": False}
    policy = load_policy(str(tiny_run), num_envs=1, device="cpu", env_changes=changes)
    criteria = WalkingCriteria(settle_s=0.72)  # just past one 0.7 s cycle of clips/walk_fast.txt
    m, trace = run_walking_test(policy.env, policy.actor, seconds=4.0, criteria=criteria)
    base = policy.env.base_env
    dt, k = base.dt, int(round(base.ref.period / base.dt))
    settle, up = int(round(0.72 / dt)), int(round(float(trace["survival_s"]) / dt))
    assert settle >= k and up > settle + 2, (settle, k, up)  # the tiny policy stays up ~0.77 s: 3 samples
    xy, c = torch.as_tensor(trace["root_pos"][:, :2]), torch.as_tensor(trace["command"][0])
    steps = torch.arange(settle, min(up, len(xy)))
    expected = (c - (xy[steps] - xy[steps - k]) / (k * dt)).norm(dim=-1).mean().item()
    assert m["cycle_velocity_error"] == pytest.approx(expected, rel=1e-4)
    assert m["cycle_velocity_error"] != pytest.approx(m["velocity_error"], rel=1e-3)  # not the instantaneous one


def test_training_figures_are_written(tiny_run, tmp_path):
    from humanoid_rl.evaluation.figures import plot_training, read_scalars

    s = read_scalars(tiny_run)
    assert list(s["loss/critic"][0]) == [1, 2] and np.isfinite(s["loss/critic"][1]).all()
    paths = plot_training(tiny_run, tmp_path)
    assert sorted(p.name for p in paths) == ["losses.png", "reward.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_a_figure_is_laid_out_once_and_saved_with_the_same_pixels(tmp_path):
    """save_figure draws the figure once (no layout engine left for savefig to draw it again for)
    and writes what tight_layout and savefig write, pixel for pixel, with no temporary file left."""
    from matplotlib.figure import Figure
    from PIL import Image

    from humanoid_rl.files import save_figure

    def figure() -> Figure:
        fig = Figure(figsize=(6, 3))
        for ax, label in zip(fig.subplots(1, 2), ("a long label on the left", "right")):
            ax.plot(np.sin(np.linspace(0, 6, 50)), label=label)
            ax.set(xlabel=label, ylabel="a label that needs room")
            ax.legend()
        fig.suptitle("two panels")
        return fig

    plain = figure()
    plain.tight_layout()
    plain.savefig(tmp_path / "plain.png", dpi=80)
    fig = figure()
    assert save_figure(fig, tmp_path / "once.png", dpi=80) == tmp_path / "once.png"
    assert fig.get_layout_engine() is None
    a, b = (np.asarray(Image.open(tmp_path / f"{n}.png")) for n in ("plain", "once"))
    assert a.shape == b.shape and (a == b).all()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["once.png", "plain.png"]


def test_an_untrained_policy_is_not_walking(tiny_run, tmp_path):
    m = evaluate(str(tiny_run), device="cpu", eval_cfg={**EVAL, "seconds": 5.0}, output=tmp_path)
    assert m["walking"] is False  # two tiny iterations do not make a walker: the test must say so


def test_unknown_eval_key_is_named(tiny_run, tmp_path):
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['episdoes'\] in config section 'eval'"):
        evaluate(str(tiny_run), device="cpu", eval_cfg={**EVAL, "episdoes": 3}, output=tmp_path)


def test_evaluate_applies_config_changes_and_names_a_wrong_key(tiny_run, tmp_path, caplog):
    """``changes`` rebuild the test env on other conditions: here the flat-trained run on a rough
    field too small for its walk, which the env warns about; the metrics record the changes."""
    import logging

    changes = {"terrain": {"kind": "rough", "size": 14.0}}
    with caplog.at_level(logging.WARNING, logger="humanoid_rl.envs.walk_env"):
        m = evaluate(str(tiny_run), device="cpu", eval_cfg={**EVAL, "seconds": 2.0}, output=tmp_path, changes=changes)
    assert any("terrain.size=14 m" in r.message for r in caplog.records)
    assert json.loads((tmp_path / "metrics.json").read_text())["changes"] == changes == m["changes"]
    with pytest.raises(ValueError, match=r"sizee"):
        evaluate(
            str(tiny_run), device="cpu", eval_cfg=dict(EVAL), output=tmp_path, changes={"terrain": {"sizee": 60.0}}
        )


def test_evaluate_cli_takes_the_documented_overrides(tiny_run, tmp_path):
    """The test's own keys, and an override of the training config, which changes the checkpoint's."""
    evaluate_main(
        [
            f"checkpoint={tiny_run}",
            "device=cpu",
            "eval.episodes=2",
            "eval.seconds=1.0",
            f"eval.output={tmp_path}",
            "randomization.push.enabled=false",
        ]
    )
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["episodes"] == 2 and m["seconds"] == 1.0
    assert m["changes"] == {"randomization": {"push": {"enabled": False}}}


def test_play_renders_the_requested_frames(tiny_run, tmp_path):
    reason = offscreen_gl_problem()
    if reason:
        pytest.skip(reason)
    import imageio.v2 as imageio

    from humanoid_rl.play import main

    out, frames = tmp_path / "walk.mp4", tmp_path / "frames"
    main(
        [
            f"checkpoint={tiny_run}",
            "seconds=0.5",
            "width=160",
            "height=120",
            "fps=10",
            f"output={out}",
            f"frames_dir={frames}",
        ]
    )
    pngs = sorted(frames.glob("frame_*.png"))
    assert len(pngs) == 5
    img = imageio.imread(pngs[0])
    assert img.shape == (120, 160, 3) and img.std() > 5  # a picture, not a blank frame
    video = imageio.mimread(out)
    assert len(video) == 5 and video[0].shape == (120, 160, 3)


def test_a_walking_test_that_has_failed_can_end_early_with_the_same_verdict(tiny_run):
    """stop_when_failed (the walking test during training): the untrained policy's robots fall, so the
    test ends at the first whole second with more falls than 5% of the worlds, not after 4 s, and
    says not walking as the whole test does; the shipped policy, which passes, runs to the end with
    the same metrics as without it."""
    from humanoid_rl import PROJECT_ROOT
    from humanoid_rl.evaluation import load_policy, run_walking_test, walking_test_env_changes

    changes, criteria = walking_test_env_changes({**EVAL, "seconds": 4.0})
    for checkpoint, walks in ((tiny_run, False), (PROJECT_ROOT / "pretrained" / "ppo_walk.pt", True)):
        ground = COARSE_GROUND if walks else None  # the shipped policy's ground at its bump grid
        loaded = load_policy(checkpoint, num_envs=4, device="cpu", env_changes=changes, config_changes=ground)
        runs = [  # one env, as during training: each test seeds it, and so meets the same pushes
            run_walking_test(loaded.env, loaded.actor, seconds=4.0, criteria=criteria, stop_when_failed=stop)
            for stop in (False, True)
        ]
        (whole, _), (early, trace) = runs
        assert whole["walking"] is early["walking"] is walks and whole["stopped_at_s"] is None
        if walks:
            assert early == whole
        else:
            assert early["stopped_at_s"] is not None and early["stopped_at_s"] < 4.0, early["stopped_at_s"]
            assert early["stopped_at_s"] == pytest.approx(round(early["stopped_at_s"]))  # looked at every second
            assert early["fall_rate"] > criteria.max_fall_rate
            assert trace["t"][-1] == pytest.approx(early["stopped_at_s"])


def test_a_walking_test_ends_early_when_its_velocity_error_can_no_longer_pass():
    """The shipped policy under a velocity limit it cannot meet (0.01 m/s): the error summed so far is
    over the limit even if the rest were perfect, so the test ends before its 6 s, not walking, with
    no robot down (it was the velocity bound, not the falls)."""
    import dataclasses

    from humanoid_rl import PROJECT_ROOT
    from humanoid_rl.evaluation import load_policy, run_walking_test, walking_test_env_changes

    changes, criteria = walking_test_env_changes({**EVAL, "seconds": 6.0})
    criteria = dataclasses.replace(criteria, max_velocity_error=0.01, settle_s=1.0)
    shipped = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"
    loaded = load_policy(shipped, num_envs=2, device="cpu", env_changes=changes, config_changes=COARSE_GROUND)
    m, _ = run_walking_test(loaded.env, loaded.actor, seconds=6.0, criteria=criteria, stop_when_failed=True)
    assert m["walking"] is False and m["fall_rate"] == 0.0 and m["stopped_at_s"] is not None
    assert m["stopped_at_s"] < 6.0 and m["velocity_error"] > 0.01, m
