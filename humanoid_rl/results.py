"""Tables from a sweep directory: the ablation (paper Table 2) and the w_I line search.

Every job of a sweep keeps its resolved ``config.yaml``, its logs, and (with ``train.evaluate``)
the walking test of its best checkpoint in ``eval/metrics.json``. This reads them all and writes
``results.md`` (and ``w_imitation.png`` when the sweep varies w_I) into the sweep directory.

    python -m humanoid_rl.results runs/sweeps/ablation/<date_time>

Sweeps configured with the :class:`WriteResults` Hydra callback (``+experiment=ablation``,
``+experiment=ppo_line_search``) do this by themselves when their last job ends.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from humanoid_rl.files import save_figure, write_text_atomic

__all__ = [
    "WriteResults",
    "ablation_table",
    "collect_runs",
    "line_search_table",
    "not_yet_run",
    "planned_runs",
    "write_results",
]

COLUMNS = (
    ("walking", "walking"),
    ("fall_rate", "fall rate"),
    ("mean_survival_s", "survival [s]"),
    ("velocity_error", "velocity error [m/s]"),
    ("cycle_velocity_error", "stride-averaged velocity error [m/s]"),
    ("heading_error_deg", "heading error [deg]"),
)


def collect_runs(sweep_dir: str | Path) -> list[dict[str, Any]]:
    """One row per job directory that has a ``config.yaml``."""
    from humanoid_rl.evaluation.figures import read_scalars

    def job_order(
        path: Path,
    ) -> tuple:  # job numbers in numeric order (0, 1, 2, ..., 10, 11), then named jobs (ppo_paper_s0)
        name = path.parent.name
        return (0, int(name)) if name.isdigit() else (1, name)

    rows = []
    for cfg_path in sorted(Path(sweep_dir).glob("*/config.yaml"), key=job_order):
        run = cfg_path.parent
        cfg = yaml.safe_load(cfg_path.read_text())
        row: dict[str, Any] = {
            "run": run.name,
            "algo": cfg["algo"]["name"],
            "reward": cfg["reward"]["kind"],
            "w_imitation": cfg["reward"].get("w_imitation"),
            "seed": cfg.get("seed"),
            "experiment": cfg.get("experiment_name"),
        }
        try:
            scalars = read_scalars(run)
            steps, best = scalars.get("episode/return_best", (np.array([]), np.array([])))
            row["return_best"] = float(best[-1]) if len(best) else None
            row["iterations"] = int(steps[-1]) if len(steps) else 0
        except FileNotFoundError:
            row["return_best"], row["iterations"] = None, 0
        metrics = run / "eval" / "metrics.json"
        row["metrics"] = json.loads(metrics.read_text()) if metrics.is_file() else None
        rows.append(row)
    return rows


# A swept config key and the row field that records it.
SWEPT_FIELDS = {"algo": "algo", "reward": "reward", "seed": "seed", "reward.w_imitation": "w_imitation"}


def planned_runs(experiment: str | None) -> list[dict[str, Any]]:
    """The runs ``conf/experiment/<experiment>.yaml`` sweeps over, each as the row fields it sets
    (``{"algo": "ppo", "reward": "alive", "seed": 2}``); [] for an experiment that is not a sweep."""
    from humanoid_rl.config import CONFIG_DIR

    path = CONFIG_DIR / "experiment" / f"{experiment}.yaml"
    if experiment is None or not path.is_file():
        return []
    params = ((yaml.safe_load(path.read_text()) or {}).get("hydra") or {}).get("sweeper", {}).get("params") or {}
    axes = {
        SWEPT_FIELDS[k]: [yaml.safe_load(v) for v in str(vals).split(",")]
        for k, vals in params.items()
        if k in SWEPT_FIELDS
    }
    return [dict(zip(axes, combo, strict=True)) for combo in itertools.product(*axes.values())] if axes else []


def not_yet_run(rows: list[dict]) -> list[dict[str, Any]]:
    """The planned runs of the rows' experiment that no job directory holds (a sweep run a part at a
    time). [] where the rows are not all of one planned sweep (a sweep over values of one's own)."""
    experiments = {r.get("experiment") for r in rows}
    plan = planned_runs(experiments.pop()) if len(experiments) == 1 else []

    def same(a: Any, b: Any) -> bool:
        return (
            a is not None
            and b is not None
            and (math.isclose(a, b) if isinstance(a, float) or isinstance(b, float) else a == b)
        )

    def runs(p: dict, r: dict) -> bool:
        return all(same(r[k], v) for k, v in p.items())

    if not plan or not all(any(runs(p, r) for p in plan) for r in rows):
        return []
    return [p for p in plan if not any(runs(p, r) for r in rows)]


def _overrides(run: dict[str, Any]) -> str:
    keys = {field: key for key, field in SWEPT_FIELDS.items()}
    return " ".join(f"{keys[k]}={v}" for k, v in run.items())


def _stat(values: list) -> str:
    """Mean ± std of the values that exist; "(n of m)" where some runs have none (e.g. every episode fell too soon)."""
    vals = [float(v) for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not vals:
        return "n/a"
    text = f"{vals[0]:.3g}" if len(vals) == 1 else f"{np.mean(vals):.3g} ± {np.std(vals):.2g}"
    return text if len(vals) == len(values) else f"{text} ({len(vals)} of {len(values)})"


def _cells(rows: list[dict]) -> list[str]:
    evaluated = [r["metrics"] for r in rows if r["metrics"] is not None]
    out = [str(len(rows)), _stat([r["return_best"] for r in rows])]
    if not rows:
        return out + ["not yet run"] * len(COLUMNS)
    if not evaluated:
        return out + ["not evaluated"] * len(COLUMNS)
    walking = sum(bool(m["walking"]) for m in evaluated)
    out.append(f"{'yes' if walking == len(evaluated) else 'no'} ({walking}/{len(evaluated)})")
    out += [_stat([m.get(key) for m in evaluated]) for key, _ in COLUMNS[1:]]
    return out


def _table(header: list[str], body: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in body])


def ablation_table(rows: list[dict], planned: list[dict] = ()) -> str:
    """{algorithm} x {reward} cells, mean ± std over seeds (paper Table 2, measured); a planned cell
    with no run yet stands as one with 0 seeds."""
    groups: dict[tuple, list] = defaultdict(list)
    for p in planned:
        groups.setdefault((p["algo"], p["reward"]), [])
    for r in rows:
        groups[(r["algo"], r["reward"])].append(r)
    names = {"paper": "r (eq. 11)", "alive": "r' (eq. 15)"}
    order = {"ppo": 0, "vpg": 1, "paper": 0, "alive": 1}  # the paper's order: PPO before VPG, r before r'
    header = ["algorithm", "reward", "seeds", "best mean episode return"] + [label for _, label in COLUMNS]
    cells = sorted(groups.items(), key=lambda kv: tuple((order.get(k, 2), k) for k in kv[0]))
    body = [[algo.upper(), names.get(reward, reward), *_cells(g)] for (algo, reward), g in cells]
    return _table(header, body)


def line_search_table(rows: list[dict], planned: list[dict] = ()) -> str:
    """Return and walking test against w_I (w_C = 1 - w_I), for the runs on the paper's reward; a
    planned w_I with no run yet stands as one with 0 seeds."""
    groups: dict[float, list] = defaultdict(list)
    for p in planned:
        groups.setdefault(float(p["w_imitation"]), [])
    for r in rows:
        if r["reward"] == "paper" and r["w_imitation"] is not None:
            groups[float(r["w_imitation"])].append(r)
    header = ["w_I", "w_C", "seeds", "best mean episode return"] + [label for _, label in COLUMNS]
    body = [[f"{w:g}", f"{1 - w:g}", *_cells(g)] for w, g in sorted(groups.items())]
    return _table(header, body)


def write_results(sweep_dir: str | Path) -> Path:
    sweep_dir = Path(sweep_dir)
    rows = collect_runs(sweep_dir)
    if not rows:
        raise FileNotFoundError(f"{sweep_dir}: no job directories with a config.yaml")
    missing = not_yet_run(rows)
    planned = f" of {len(rows) + len(missing)} planned" if missing else ""
    parts = [
        f"# Results of {sweep_dir}",
        "",
        f"{len(rows)} runs{planned}. Walking test: `humanoid_rl/evaluation/walking.py`.",
    ]
    cells = {(r["algo"], r["reward"]) for r in [*rows, *missing] if "algo" in r and "reward" in r}
    if len(cells) > 1:
        parts += [
            "",
            "## Ablation (paper Table 2)",
            "",
            ablation_table(rows, [m for m in missing if "algo" in m and "reward" in m]),
        ]
    planned_w = [m for m in missing if "w_imitation" in m and m.get("reward", "paper") == "paper"]
    weights = {r["w_imitation"] for r in [*rows, *planned_w] if r.get("reward", "paper") == "paper"}
    if len(weights) > 1:
        parts += ["", "## Line search over w_I", "", line_search_table(rows, planned_w), "", "![w_I](w_imitation.png)"]
        _plot_line_search(rows, sweep_dir / "w_imitation.png")

    def test(r: dict, key: str) -> str:
        return "n/a" if r["metrics"] is None else _stat([r["metrics"].get(key)])

    parts += [
        "",
        "## Runs",
        "",
        _table(
            [
                "run",
                "algorithm",
                "reward",
                "w_I",
                "seed",
                "iterations",
                "best return",
                "walking",
                "fall rate",
                "survival [s]",
            ],
            [
                [
                    r["run"],
                    r["algo"],
                    r["reward"],
                    str(r["w_imitation"]),
                    str(r["seed"]),
                    str(r["iterations"]),
                    _stat([r["return_best"]]),
                    "n/a" if r["metrics"] is None else str(r["metrics"]["walking"]),
                    test(r, "fall_rate"),
                    test(r, "mean_survival_s"),
                ]
                for r in rows
            ],
        ),
    ]
    if missing:
        parts += [
            "",
            "## Not yet run",
            "",
            "The experiment's sweep plans these runs too; none of them has a job directory here:",
            "",
        ]
        parts += [f"- `{_overrides(m)}`" for m in missing]
    # sweeps run side by side may finish together: each replaces the table whole, none sees a torn one
    return write_text_atomic(sweep_dir / "results.md", "\n".join(parts) + "\n")


# the line search plot's panels: title, the row's value, the walking test's bound on it (a dashed line)
LINE_SEARCH_PANELS = (
    ("best mean episode return", lambda r: r["return_best"], None),
    ("walking test: fall rate", lambda r: (r["metrics"] or {}).get("fall_rate"), "max_fall_rate"),
    ("walking test: velocity error [m/s]", lambda r: (r["metrics"] or {}).get("velocity_error"), "max_velocity_error"),
)


def line_search_points(rows: list[dict]) -> dict[str, dict[float, list[float]]]:
    """For each panel of the plot, w_I -> the finite values of the runs on the paper's reward (one per seed)."""
    points: dict[str, dict[float, list[float]]] = {}
    for label, value, _ in LINE_SEARCH_PANELS:
        by_w: dict[float, list[float]] = defaultdict(list)
        for r in rows:
            v = value(r) if r["reward"] == "paper" and r["w_imitation"] is not None else None
            if v is not None and math.isfinite(float(v)):
                by_w[float(r["w_imitation"])].append(float(v))
        points[label] = dict(sorted(by_w.items()))
    return points


def _plot_line_search(rows: list[dict], path: Path) -> None:
    """Best return, walking-test fall rate and velocity error against w_I: each seed a dot, the line
    through the seeds' mean (the return alone does not rank the weights: each w_I pays its own reward)."""
    from matplotlib.figure import Figure

    points = line_search_points(rows)
    bounds = next((r["metrics"].get("criteria", {}) for r in rows if r["metrics"]), {})
    fig = Figure(figsize=(10, 3.2))
    for ax, (label, _, bound) in zip(fig.subplots(1, len(LINE_SEARCH_PANELS)), LINE_SEARCH_PANELS):
        by_w = points[label]
        ax.plot([w for w, vs in by_w.items() for _ in vs], [v for vs in by_w.values() for v in vs], "o", alpha=0.4)
        ax.plot(list(by_w), [float(np.mean(vs)) for vs in by_w.values()], "-", color="C0")
        if bound in bounds:
            ax.axhline(bounds[bound], ls="--", color="C3", lw=1, label="walking test's bound")
            ax.legend(fontsize=8)
        ax.set(xlabel="w_I (w_C = 1 - w_I)", title=label)
        ax.grid(alpha=0.3)
    fig.suptitle("Line search over w_I (dots: seeds; line: their mean)", fontsize=10)
    save_figure(fig, path, dpi=110)


class WriteResults(Callback):
    """Hydra callback: ``results.md`` into the sweep directory once every job has returned."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        path = write_results(config.hydra.sweep.dir)
        print(f"results: {path}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sweep_dir")
    print(write_results(p.parse_args().sweep_dir))


if __name__ == "__main__":
    main()
