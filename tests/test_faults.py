"""Faults under load: a NaN in one world mid-training, and a run killed and resumed (bench/faults.py)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
import torch
from test_train import tiny_cfg

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents import Trainer

CLEAN, BROKEN_STATE, BROKEN_ACTION = [0, 3], 1, 2


def _recording(trainer: Trainer) -> list:
    """Wrap the trainer's update so that each iteration's collected batch is kept."""
    batches, update = [], trainer._update

    def keep(batch):
        batches.append(batch.detach().clone())
        return update(batch)

    trainer._update = keep
    return batches


def _break_at(trainer: Trainer, step: int) -> None:
    """At env step ``step``: a NaN velocity in world 1's state, and a NaN action for world 2."""
    env, calls = trainer.base_env, {"n": 0}
    sim_step, env_step = env.sim.step, env._step

    def step_sim():
        calls["n"] += 1
        if calls["n"] == step:
            env.sim._qd[BROKEN_STATE, 8] = float("nan")
        sim_step()

    def step_env(td):
        if calls["n"] == step:
            td["action"][BROKEN_ACTION] = float("nan")
        return env_step(td)

    env.sim.step, env._step = step_sim, step_env


@pytest.mark.duration(40)
def test_a_nan_in_one_world_mid_training_resets_that_world_and_leaves_the_others_alone(tmp_path):
    cfg = ("+experiment=ppo", "terrain=flat", "train.max_iterations=3", "train.obs_norm.enabled=false", "seed=3")
    clean = Trainer(tiny_cfg(*cfg), tmp_path / "clean")  # each Trainer seeds the global streams it draws from
    seen_clean = _recording(clean)
    clean.train()
    broken = Trainer(tiny_cfg(*cfg), tmp_path / "broken")
    seen_broken = _recording(broken)
    _break_at(broken, step=12)  # iteration 2 of 8 steps per iteration
    m = broken.train()
    assert broken.iteration == 3 and all(math.isfinite(v) for v in m.values() if isinstance(v, float)), m
    assert int(broken.base_env.invalid_resets) == 1  # the world with a NaN in its state: reset, and counted
    assert int(broken.base_env.invalid_actions) == 1  # the NaN action: held at the offset pose, and counted
    assert m["health/invalid_resets"] == 1 and m["health/invalid_actions"] == 1
    assert broken.skipped_updates == 0  # no gradient step lost: the update learns from the action applied
    assert not torch.isfinite(seen_broken[1]["action"][BROKEN_ACTION]).all()  # the fault was there
    for batch in seen_broken:  # what the policy saw and the rewards stayed finite throughout
        for key in ("observation", ("next", "reward")):
            assert torch.isfinite(batch[key]).all(), key
    # the other worlds' steps in the iteration of the fault are those of the run without it
    a, b = seen_clean[1], seen_broken[1]
    torch.testing.assert_close(b["next", "reward"][CLEAN], a["next", "reward"][CLEAN], rtol=0, atol=0)
    torch.testing.assert_close(b["observation"][CLEAN], a["observation"][CLEAN], rtol=0, atol=0)
    assert not torch.equal(b["next", "reward"][BROKEN_STATE], a["next", "reward"][BROKEN_STATE])


@pytest.mark.duration(120)
def test_a_run_killed_inside_a_checkpoint_write_and_stopped_by_sigterm_goes_on_to_the_end(tmp_path):
    """Two faults (bench/faults.py): SIGKILL inside a checkpoint write, then SIGTERM; each start resumes."""
    out = tmp_path / "faults.json"
    subprocess.run(
        [
            sys.executable,
            str(PROJECT_ROOT / "bench" / "faults.py"),
            "--kinds",
            "checkpoint_write",
            "sigterm",
            "--iterations",
            "6",
            "--no-reference",
            "--dir",
            str(tmp_path / "runs"),
            "--out",
            str(out),
        ],
        check=True,
        timeout=600,
    )
    r = json.loads(out.read_text())
    kills = {k["kind"]: k for k in r["kill_log"]}
    assert r["finished"] and r["survived"] == r["kills"] == 2
    assert kills["checkpoint_write"]["exit_status"] == -9 and kills["checkpoint_write"]["half_written_files"]
    assert kills["sigterm"]["exit_status"] in (143, 0)  # 0: the run had finished before the signal came
    assert r["unreadable_checkpoints"] == 0 and r["temporary_files_at_the_end"] == 0
    assert r["iterations_lost_max"] <= r["checkpoint_every"]
    assert r["csv_rows"] == {"duplicated": 0, "missing": 0} and r["tensorboard_rows"] == {"duplicated": 0, "missing": 0}
