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
import json
import math
import os
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

__all__ = ["WriteResults", "ablation_table", "collect_runs", "line_search_table", "write_results"]

COLUMNS = (
    ("walking", "walking"), ("fall_rate", "fall rate"), ("mean_survival_s", "survival [s]"),
    ("velocity_error", "velocity error [m/s]"), ("cycle_velocity_error", "stride-averaged velocity error [m/s]"),
    ("heading_error_deg", "heading error [deg]"),
)  # fmt: skip


def collect_runs(sweep_dir: str | Path) -> list[dict[str, Any]]:
    """One row per job directory that has a ``config.yaml``."""
    from humanoid_rl.evaluation.figures import read_scalars

    def job_order(path: Path) -> tuple:  # job numbers in numeric order (0, 1, 2, ..., 10, 11), then named jobs (ppo_paper_s0)
        name = path.parent.name
        return (0, int(name)) if name.isdigit() else (1, name)

    rows = []
    for cfg_path in sorted(Path(sweep_dir).glob("*/config.yaml"), key=job_order):
        run = cfg_path.parent
        cfg = yaml.safe_load(cfg_path.read_text())
        row: dict[str, Any] = {
            "run": run.name, "algo": cfg["algo"]["name"], "reward": cfg["reward"]["kind"],
            "w_imitation": cfg["reward"].get("w_imitation"), "seed": cfg.get("seed"),
        }  # fmt: skip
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
    if not evaluated:
        return out + ["not evaluated"] * len(COLUMNS)
    walking = sum(bool(m["walking"]) for m in evaluated)
    out.append(f"{'yes' if walking == len(evaluated) else 'no'} ({walking}/{len(evaluated)})")
    out += [_stat([m.get(key) for m in evaluated]) for key, _ in COLUMNS[1:]]
    return out


def _table(header: list[str], body: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in body])


def ablation_table(rows: list[dict]) -> str:
    """{algorithm} x {reward} cells, mean ± std over seeds (paper Table 2, measured)."""
    groups: dict[tuple, list] = defaultdict(list)
    for r in rows:
        groups[(r["algo"], r["reward"])].append(r)
    names = {"paper": "r (eq. 11)", "alive": "r' (eq. 15)"}
    order = {"ppo": 0, "vpg": 1, "paper": 0, "alive": 1}  # the paper's order: PPO before VPG, r before r'
    header = ["algorithm", "reward", "seeds", "best mean episode return"] + [label for _, label in COLUMNS]
    cells = sorted(groups.items(), key=lambda kv: tuple((order.get(k, 2), k) for k in kv[0]))
    body = [[algo.upper(), names.get(reward, reward), *_cells(g)] for (algo, reward), g in cells]
    return _table(header, body)


def line_search_table(rows: list[dict]) -> str:
    """Return and walking test against w_I (w_C = 1 - w_I), for the runs on the paper's reward."""
    groups: dict[float, list] = defaultdict(list)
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
    parts = [f"# Results of {sweep_dir}", "", f"{len(rows)} runs. Walking test: `humanoid_rl/evaluation/walking.py`."]
    cells = {(r["algo"], r["reward"]) for r in rows}
    if len(cells) > 1:
        parts += ["", "## Ablation (paper Table 2)", "", ablation_table(rows)]
    weights = {r["w_imitation"] for r in rows if r["reward"] == "paper"}
    if len(weights) > 1:
        parts += ["", "## Line search over w_I", "", line_search_table(rows), "", "![w_I](w_imitation.png)"]
        _plot_line_search(rows, sweep_dir / "w_imitation.png")

    def test(r: dict, key: str) -> str:
        return "n/a" if r["metrics"] is None else _stat([r["metrics"].get(key)])

    parts += ["", "## Runs", "", _table(
        ["run", "algorithm", "reward", "w_I", "seed", "iterations", "best return", "walking", "fall rate", "survival [s]"],
        [[r["run"], r["algo"], r["reward"], str(r["w_imitation"]), str(r["seed"]), str(r["iterations"]),
          _stat([r["return_best"]]), "n/a" if r["metrics"] is None else str(r["metrics"]["walking"]),
          test(r, "fall_rate"), test(r, "mean_survival_s")] for r in rows],
    )]  # fmt: skip
    out = sweep_dir / "results.md"
    tmp = out.with_name(f"results.md.{os.getpid()}.tmp")  # sweeps run side by side may finish together:
    tmp.write_text("\n".join(parts) + "\n")             # each replaces the table whole, none sees a torn one
    os.replace(tmp, out)
    return out


def _plot_line_search(rows: list[dict], path: Path) -> None:
    from matplotlib.figure import Figure

    pts = sorted((float(r["w_imitation"]), r["return_best"]) for r in rows if r["reward"] == "paper" and r["return_best"] is not None)
    fig = Figure(figsize=(6, 3.5))
    ax = fig.subplots()
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-")
    ax.set(xlabel="w_I (w_C = 1 - w_I)", ylabel="best mean episode return", title="Line search over w_I")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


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
