"""bench/time_to_walk.py on the CPU: a tiny config trained to its cap with the walking test on, the
table written, and the same command again skipping the finished run."""

from __future__ import annotations

import argparse
import json
import sys
import time

import pytest

from humanoid_rl import PROJECT_ROOT

sys.path.insert(0, str(PROJECT_ROOT / "bench"))
import time_to_walk  # noqa: E402  (bench/time_to_walk.py)


def _tiny_argv(tmp_path, configs: str, seeds: str, *more: str) -> list[str]:
    """The benchmark's command line on the CPU: ``configs`` (yaml) as its configs, tiny runs."""
    path = tmp_path / "configs.yaml"
    path.write_text(configs)
    common = ("--configs", str(path), "--seeds", seeds, "--device", "cpu", "--size", "tiny")
    return [*common, "--runs", str(tmp_path / "runs"), *more]


@pytest.mark.duration(40)
def test_time_to_walk_tabulates_each_run_and_skips_finished_ones(tmp_path, capsys):
    argv = _tiny_argv(
        tmp_path,
        "baseline: []\n",
        "3",
        *("--cap-iterations", "1", "--walk-test-every", "1"),
        *("--extra", "eval.episodes=2", "eval.seconds=0.5", "eval.criteria.settle_s=0.1"),
    )
    assert time_to_walk.main(argv) == 0
    (row,) = json.loads((tmp_path / "runs" / "table.json").read_text())
    # a tiny net does not walk in one iteration: it stops at the cap, having had the device alone
    assert row == {
        "config": "baseline",
        "seed": 3,
        "shared_by": 1,
        "status": "capped",
        "iterations": 1,
        "frames": 32,
        "minutes": pytest.approx(row["minutes"]),
    }
    log = (tmp_path / "runs" / "baseline_s3" / "train.log").read_text()
    assert (
        "walking test at iteration 1: not walking" in log
        and "seed=3" in (tmp_path / "runs").joinpath("baseline_s3", ".hydra", "overrides.yaml").read_text()
    )
    capsys.readouterr()
    assert time_to_walk.main(argv) == 0  # again: nothing left to train
    assert "1 runs, 0 to train" in capsys.readouterr().out
    assert "| baseline | alone | 0 of 1 | not all walked | - |" in (tmp_path / "runs" / "table.md").read_text()


def test_the_median_is_over_runs_alone_or_runs_shared_never_both():
    """Minutes on a shared card are not minutes alone: a config's seeds are summarised apart by how
    they ran, so a seed finished side by side cannot enter the headline made alone."""

    def walked(seed, shared_by, minutes, iterations):
        return {
            "config": "baseline",
            "seed": seed,
            "shared_by": shared_by,
            "status": "walked",
            "minutes": minutes,
            "iterations": iterations,
        }

    rows = [walked(0, 4, 6.92, 150), walked(1, 1, 2.22, 200), walked(2, 1, 1.94, 175), walked(3, 1, 2.5, 225)]
    args = argparse.Namespace(device="cuda", parallel=1, cap_iterations=400, walk_test_every=25)
    table = time_to_walk._table(rows, args)
    assert "| baseline | alone | 3 of 3 | 2.22 | 200 |" in table
    assert "| baseline | shared | 1 of 1 | 6.92 | 150 |" in table


def test_every_lever_of_the_benchmark_composes():
    """bench/time_to_walk.yaml's configs, each a valid set of overrides on +experiment=ppo."""
    import yaml

    from humanoid_rl.agents.losses import AlgoConfig
    from humanoid_rl.config import compose_config, dataclass_from_dict

    configs = yaml.safe_load((PROJECT_ROOT / "bench" / "time_to_walk.yaml").read_text())
    assert {"baseline", "mirror_augment", "mirror_loss", "worlds_32k", "compiled"} <= set(configs)
    for name, overrides in configs.items():
        cfg = compose_config(["+experiment=ppo", *overrides])
        dataclass_from_dict(AlgoConfig, cfg["algo"], where="algo")
        assert cfg["sim"]["ground_contact"] == "feet", name  # every lever is measured on the candidate ground


def test_a_wall_time_too_short_to_train_starts_no_run_and_still_writes_the_table(tmp_path, capsys):
    """--wall-minutes: a batch that would not have time to train is not started; the table says so."""
    argv = _tiny_argv(tmp_path, "baseline: []\nlever: [train.lr=2.0e-3]\n", "0", "--wall-minutes", "1.0")
    assert time_to_walk.main(argv) == 0
    assert "2 run(s) not started" in capsys.readouterr().out
    rows = json.loads((tmp_path / "runs" / "table.json").read_text())
    assert [(r["config"], r["status"]) for r in rows] == [("baseline", "not started"), ("lever", "not started")]


def test_a_wall_time_shortens_each_runs_training_to_what_is_left():
    args = argparse.Namespace(wall_minutes=10.0, call_minutes=8.0)
    assert time_to_walk._minutes_for_batch(args, time.time()) == 8.0  # the call's minutes fit
    four_minutes_ago = time.time() - 240
    left = time_to_walk._minutes_for_batch(args, four_minutes_ago)
    assert left == pytest.approx(10.0 - 4.0 - time_to_walk.RUN_OVERHEAD_MINUTES, abs=0.01)
    assert time_to_walk._minutes_for_batch(args, time.time() - 9.0 * 60) == 0.0  # too little left
    args.wall_minutes = None
    assert time_to_walk._minutes_for_batch(args, four_minutes_ago) == 8.0
