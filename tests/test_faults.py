"""Faults under load: a NaN in one world mid-training, and a run killed and resumed (bench/faults.py)."""

from __future__ import annotations

import argparse
import math
import os
import random
import signal
import sys

import pytest
import torch
from test_train import tiny_cfg

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents import Trainer
from humanoid_rl.agents.checkpoint import load_checkpoint
from humanoid_rl.config import compose_config

CLEAN, BROKEN_STATE, BROKEN_ACTION = [0, 3], 1, 2


def _recording(trainer: Trainer) -> list:
    """Wrap the trainer's update so that each iteration's collected batch is kept."""
    batches, update = [], trainer.policy_update.run

    def keep(batch, **kw):
        batches.append(batch.detach().clone())
        return update(batch, **kw)

    trainer.policy_update.run = keep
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
    assert broken.progress.iteration == 3 and all(math.isfinite(v) for v in m.values() if isinstance(v, float)), m
    assert int(broken.base_env.invalid_resets) == 1  # the world with a NaN in its state: reset, and counted
    assert int(broken.base_env.invalid_actions) == 1  # the NaN action: held at the offset pose, and counted
    assert m["health/invalid_resets"] == 1 and m["health/invalid_actions"] == 1
    assert broken.policy_update.skipped_updates == 0  # no gradient step lost: the update learns from the action applied
    assert not torch.isfinite(seen_broken[1]["action"][BROKEN_ACTION]).all()  # the fault was there
    for batch in seen_broken:  # what the policy saw and the rewards stayed finite throughout
        for key in ("observation", ("next", "reward")):
            assert torch.isfinite(batch[key]).all(), key
    # the other worlds' steps in the iteration of the fault are those of the run without it
    a, b = seen_clean[1], seen_broken[1]
    torch.testing.assert_close(b["next", "reward"][CLEAN], a["next", "reward"][CLEAN], rtol=0, atol=0)
    torch.testing.assert_close(b["observation"][CLEAN], a["observation"][CLEAN], rtol=0, atol=0)
    assert not torch.equal(b["next", "reward"][BROKEN_STATE], a["next", "reward"][BROKEN_STATE])


def _faults():
    """bench/faults.py, the harness, as a module."""
    sys.path.insert(0, str(PROJECT_ROOT / "bench"))
    import faults

    return faults


@pytest.mark.duration(60)
def test_a_run_killed_inside_a_checkpoint_write_resumes_and_its_logs_have_one_row_per_iteration(tmp_path):
    """One fault of bench/faults.py's 20 (``python bench/faults.py --kills 20`` is the long version):
    SIGKILL inside a checkpoint write, in a subprocess; then the same run continued here to its end."""
    faults = _faults()
    run, args = tmp_path / "run", argparse.Namespace(iterations=6, checkpoint_every=2)
    with open(tmp_path / "run.log", "ab") as log:
        k = faults.kill_once(run, "checkpoint_write", random.Random(0), args, log)
    assert k["exit_status"] == -9 and k["half_written_files"] and k["unreadable"] == 0
    assert k["iteration_reached"] - (k["last_checkpoint"] or 0) <= args.checkpoint_every
    more = ["train.max_iterations=6", "train.checkpoint_every=2", "train.resume=auto", "train.walk_test_every=0"]
    cfg = compose_config([*faults.TINY, *more])
    again = Trainer(cfg, run)
    # resumed from the newest whole checkpoint (a best.pt, when the kill came before the first last.pt)
    assert (k["last_checkpoint"] or 0) <= again.progress.iteration <= k["iteration_reached"]
    assert k["iteration_reached"] - again.progress.iteration <= args.checkpoint_every  # the iterations lost
    again.train()
    assert faults.checkpoint_health(run)[1:] == (0, [], 6) and not list((run / "checkpoints").glob(".*.tmp"))
    for steps in (faults.csv_steps(run), faults.tensorboard_steps(run)):
        assert sorted(steps) == list(range(1, 7)), steps  # one row per iteration: none twice, none missing


@pytest.mark.duration(30)
def test_sigterm_stops_at_the_end_of_the_iteration_with_last_pt_and_exit_143(tmp_path):
    trainer = Trainer(tiny_cfg("+experiment=ppo", "terrain=flat", "train.max_iterations=200"), tmp_path)
    update = trainer.policy_update.run

    def update_then_signal(batch, **kw):  # SIGTERM arrives in the middle of the first update
        out = update(batch, **kw)
        if trainer.progress.iteration == 0:
            os.kill(os.getpid(), signal.SIGTERM)
        return out

    trainer.policy_update.run = update_then_signal
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(SystemExit) as e:
        trainer.train()
    assert e.value.code == 143 and trainer.progress.iteration == 1  # the iteration under way was finished, no more
    last = load_checkpoint(tmp_path / "checkpoints" / "last.pt")
    assert last["iteration"] == 1
    assert signal.getsignal(signal.SIGTERM) == before  # the run's handler is gone with the run


def test_a_run_killed_before_its_first_last_pt_resumes_from_its_best_pt_and_drops_a_half_write(tmp_path):
    """What a SIGKILL in the first iterations leaves: a best.pt, no last.pt, and the temporary file of
    an unfinished write. ``train.resume=auto`` continues from the best.pt and removes that file."""
    cfg = ("+experiment=ppo", "terrain=flat", "train.checkpoint_every=100")
    first = Trainer(tiny_cfg(*cfg, "train.max_iterations=2"), tmp_path)
    first.train()
    (tmp_path / "checkpoints" / "last.pt").unlink()  # as if killed before the first last.pt
    stale = tmp_path / "checkpoints" / ".last.pt.abc123.tmp"
    stale.write_bytes(b"half a checkpoint")
    again = Trainer(tiny_cfg(*cfg, "train.max_iterations=3", "train.resume=auto"), tmp_path)
    assert again.resumed_from.endswith("best.pt") and again.progress.iteration >= 1
    assert not stale.exists()
