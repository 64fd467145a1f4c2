# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # humanoid_rl results
#
# Loads a training run directory and a sweep directory and shows the curves (paper Fig. 4 and 5),
# the ablation table (Table 2) and the w_I line search. Point it at your own runs with the
# environment variables `HRL_RUN_DIR` and `HRL_SWEEP_DIR` (default: the newest under `runs/`).
# This file is paired with `results.ipynb` by jupytext: edit either, `jupytext --sync` the other.

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
from IPython.display import Markdown, display

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.evaluation.figures import read_scalars, smooth
from humanoid_rl.results import collect_runs, write_results


def newest(pattern: str) -> Path | None:
    found = sorted((PROJECT_ROOT / "runs").glob(pattern), key=lambda p: p.stat().st_mtime)
    return found[-1].parent if found else None


run_dir = Path(os.environ["HRL_RUN_DIR"]) if "HRL_RUN_DIR" in os.environ else newest("*/*/csv")
sweep_dir = Path(os.environ["HRL_SWEEP_DIR"]) if "HRL_SWEEP_DIR" in os.environ else newest("sweeps/*/*/multirun.yaml")
print("run:", run_dir)
print("sweep:", sweep_dir)

# %% [markdown]
# ## Training curves of one run

# %%
if run_dir is not None:
    s = read_scalars(run_dir)
    panels = [
        ("episode/return_mean", "mean episode return"),
        ("reward/mean", "mean step reward"),
        ("loss/critic", "critic loss"),
        ("loss/actor", "actor loss"),
    ]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.5))
    for ax, (key, label) in zip(axes, panels):
        if key in s:
            x, y = s[key]
            ax.plot(x, y, alpha=0.35)
            ax.plot(x, smooth(y), lw=2)
        ax.set(title=label, xlabel="iteration")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    display(fig)  # works whatever the matplotlib backend (figures.py selects Agg)
    plt.close(fig)
    last = {k: float(v[1][-1]) for k, v in s.items() if len(v[1])}
    print(
        {k: round(last[k], 4) for k in ("episode/return_mean", "episode/length_s", "perf/env_steps_per_s") if k in last}
    )

# %% [markdown]
# ## The ablation and the line search

# %%
if sweep_dir is not None:
    rows = collect_runs(sweep_dir)
    print(f"{len(rows)} runs in {sweep_dir}")
    display(Markdown(write_results(sweep_dir).read_text()))
