"""The ablation command and its table, and the results notebook, on tiny CPU runs (the line search's
table is tested with its sweep in test_train.py)."""

from __future__ import annotations

import os

import nbformat
import pytest
from conftest import heavy_imports_of, run_entry_point
from nbclient import NotebookClient

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.results import _plot_line_search, _stat, collect_runs, line_search_points, not_yet_run, planned_runs
from humanoid_rl.train import main as train_main

TINY = [
    "device=cpu",
    "+size=tiny",
    "env.num_envs=2",
    "train.steps_per_env=4",
    "agent.actor_hidden=[16]",
    "agent.critic_hidden=[16]",
    "algo.minibatches=1",
    "algo.epochs=1",
    "train.max_iterations=2",
    "eval.episodes=2",
    "eval.seconds=1.0",  # the walking test's table plumbing, not its verdict: 0.5 s of tracking errors
    "eval.criteria.settle_s=0.5",
]


@pytest.fixture(scope="module")
def ablation(tmp_path_factory):
    """One seed of the ablation (4 jobs), run a part at a time into one sweep directory, as across
    separate GPU jobs: a cell on the command line narrows the sweep, and each part rewrites the
    table over every job there."""
    sweep = tmp_path_factory.mktemp("ablation")
    run_entry_point(train_main, "+experiment=ablation", "algo=ppo", "seed=0", *TINY, f"hydra.sweep.dir={sweep}")
    first_part = (sweep / "results.md").read_text()
    run_entry_point(train_main, "+experiment=ablation", "algo=vpg", "seed=0", *TINY, f"hydra.sweep.dir={sweep}")
    return sweep, first_part


@pytest.mark.duration(45)
def test_ablation_command_trains_evaluates_and_writes_the_table(ablation):
    sweep, _ = ablation
    rows = collect_runs(sweep)
    assert sorted((r["algo"], r["reward"]) for r in rows) == [
        ("ppo", "alive"),
        ("ppo", "paper"),
        ("vpg", "alive"),
        ("vpg", "paper"),
    ]
    assert all(r["metrics"] is not None and r["iterations"] == 2 for r in rows)  # each job ran the walking test
    table = (sweep / "results.md").read_text()
    assert "## Ablation (paper Table 2)" in table
    assert "| velocity error [m/s] | stride-averaged velocity error [m/s] | heading error [deg] |" in table
    for cell in (
        "| PPO | r (eq. 11) | 1 |",
        "| PPO | r' (eq. 15) | 1 |",
        "| VPG | r (eq. 11) | 1 |",
        "| VPG | r' (eq. 15) | 1 |",
    ):
        assert cell in table, cell
    assert "no (0/1)" in table  # two tiny iterations walk nowhere, and the table says so
    assert sorted(r["run"] for r in rows) == ["ppo_alive_s0", "ppo_paper_s0", "vpg_alive_s0", "vpg_paper_s0"]
    # seeds 1 and 2 of the experiment's plan have no job yet: the table says which, as overrides to run them by
    assert "4 runs of 12 planned." in table
    missing = table.split("## Not yet run", 1)[1]
    expected = [f"- `algo={a} reward={r} seed={s}`" for a in ("ppo", "vpg") for r in ("paper", "alive") for s in (1, 2)]
    assert [line for line in missing.splitlines() if line.startswith("- ")] == expected


@pytest.mark.duration(45)
def test_an_ablation_run_a_part_at_a_time_adds_to_one_table(ablation):
    sweep, first_part = ablation  # the first part's table holds its own cells only; the second's holds both parts
    assert "| PPO | r (eq. 11) | 1 |" in first_part and "| PPO | r' (eq. 15) | 1 |" in first_part
    assert "| VPG | r (eq. 11) | 0 | n/a | not yet run |" in first_part  # the plan's other cells stand, empty
    assert "2 runs of 12 planned." in first_part
    assert "| PPO | r (eq. 11) | 1 |" in (sweep / "results.md").read_text()


def test_runs_come_in_job_order_and_partial_statistics_say_so(tmp_path):
    for job in (0, 1, 2, 10, 11):
        (tmp_path / str(job)).mkdir()
        (tmp_path / str(job) / "config.yaml").write_text(
            "algo: {name: ppo}\nreward: {kind: paper, w_imitation: 0.7}\nseed: 0\n"
        )
    assert [r["run"] for r in collect_runs(tmp_path)] == ["0", "1", "2", "10", "11"]  # not 0, 1, 10, 11, 2
    assert _stat([1.0, None, 3.0]) == "2 ± 1 (2 of 3)"  # a mean over the runs that have a value, and how many
    assert _stat([2.0, 2.0]) == "2 ± 0" and _stat([None, float("nan")]) == "n/a"


def test_the_line_search_plot_has_a_point_per_seed_and_skips_what_was_not_measured(tmp_path):
    def row(w, seed, ret, falls, verr, reward="paper"):
        metrics = None if falls is None else {"fall_rate": falls, "velocity_error": verr, "criteria": {}}
        return {"reward": reward, "w_imitation": w, "seed": seed, "return_best": ret, "metrics": metrics}

    rows = [
        row(0.7, 0, 696.0, 0.0, 0.136),
        row(0.3, 0, 664.0, 0.03125, 0.073),
        row(0.3, 1, 677.0, 0.09375, float("nan")),  # every episode fell before the errors were measured
        row(0.5, 0, 672.0, None, None),  # no walking test yet
        row(0.9, 0, 1170.0, 0.0, 1.2, reward="alive"),  # r' has no w_I trade-off to plot
    ]
    points = line_search_points(rows)
    assert points["best mean episode return"] == {0.3: [664.0, 677.0], 0.5: [672.0], 0.7: [696.0]}
    assert points["walking test: fall rate"] == {0.3: [0.03125, 0.09375], 0.7: [0.0]}
    assert points["walking test: velocity error [m/s]"] == {0.3: [0.073], 0.7: [0.136]}
    _plot_line_search(rows, tmp_path / "w.png")
    assert (tmp_path / "w.png").stat().st_size > 5_000


def test_a_line_search_run_in_part_lists_the_planned_values_not_yet_run():
    def row(w: float, experiment: str = "ppo_line_search") -> dict:
        return {"algo": "ppo", "reward": "paper", "seed": 0, "w_imitation": w, "experiment": experiment}

    assert [p["w_imitation"] for p in planned_runs("ppo_line_search")] == [0.1, 0.3, 0.5, 0.7, 0.9]
    assert not_yet_run([row(0.3), row(0.7)]) == [{"w_imitation": 0.1}, {"w_imitation": 0.5}, {"w_imitation": 0.9}]
    assert (
        not_yet_run([row(0.3), row(0.25)]) == []
    )  # a value outside the plan: a sweep of one's own, no plan to hold it to
    assert not_yet_run([row(0.3, "ppo")]) == [] and planned_runs("ppo") == []  # not a sweep
    assert not_yet_run([row(0.3), row(0.5, "ablation")]) == []  # two experiments in one directory: no single plan


@pytest.mark.duration(45)
def test_results_notebook_executes_and_pairs_with_its_py(ablation, monkeypatch):
    import jupytext

    paired = jupytext.read(PROJECT_ROOT / "notebooks" / "results.py")
    nb = nbformat.read(PROJECT_ROOT / "notebooks" / "results.ipynb", as_version=4)
    assert [c.source for c in paired.cells] == [c.source for c in nb.cells]  # the pair is in sync
    sweep, _ = ablation
    monkeypatch.setenv("HRL_RUN_DIR", str(next(sweep.glob("*/csv")).parent))
    monkeypatch.setenv("HRL_SWEEP_DIR", str(sweep))
    NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(PROJECT_ROOT)}}
    ).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "4 runs in" in text
    assert any(
        o.get("output_type") == "display_data" and "image/png" in o.get("data", {})
        for c in nb.cells
        for o in c.get("outputs", [])
    )
    assert os.environ["HRL_SWEEP_DIR"] in text


def test_the_table_and_the_training_curves_are_made_without_torch(ablation):
    """``python -m humanoid_rl.results`` and the notebook's curves read files only: they start without
    torch and the simulator, as the notebook's kernel does."""
    sweep, _ = ablation
    run = next(sweep.glob("*/csv")).parent
    code = (
        "from humanoid_rl.results import write_results; from humanoid_rl.evaluation.figures import read_scalars; "
        f"write_results({str(sweep)!r}); assert read_scalars({str(run)!r})"
    )
    assert heavy_imports_of(code) == []
