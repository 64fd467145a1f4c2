"""The paper's figures from a run directory and a walking-test trace (matplotlib, PNG).

- ``reward.png`` (Fig. 5): mean episode return and mean step reward per iteration.
- ``losses.png`` (Fig. 4): actor and critic loss, raw (light) and smoothed (dark).
- ``joints.png`` (Fig. 7): the 16 joint positions as a percentage of their limit range, and the
  joint torques [N m], over time during a walk.
- ``heading.png``: commanded vs actual heading [deg] over time while the robot turns.

    python -m humanoid_rl.evaluation.figures runs/ppo/<date_time>            # training figures
    python -m humanoid_rl.evaluation.figures runs/eval/<date_time>/trace.npz  # walk figures
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure  # no pyplot: no global backend, works headless

from humanoid_rl.files import save_figure

__all__ = ["plot_training", "plot_walk", "read_scalars", "smooth"]


def read_scalars(run_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """TorchRL CSVLogger's ``csv/scalars/<name>.csv`` files -> name -> (iterations, values).

    A resumed run may log an iteration twice (resumed from an earlier checkpoint): the last wins.
    """
    root = Path(run_dir) / "csv" / "scalars"
    if not root.is_dir():
        raise FileNotFoundError(f"{root}: no CSV scalars (is {run_dir} a humanoid_rl run directory?)")
    out = {}
    for path in sorted(root.rglob("*.csv")):
        rows: dict[int, float] = {}
        with path.open() as f:
            for row in csv.reader(f):
                if len(row) == 2:
                    rows[int(float(row[0]))] = float(row[1])
        steps = np.array(sorted(rows), dtype=np.int64)
        out[path.relative_to(root).with_suffix("").as_posix()] = (steps, np.array([rows[s] for s in steps]))
    return out


def smooth(values: np.ndarray, weight: float = 0.9) -> np.ndarray:
    """TensorBoard's exponential moving average."""
    out, last = np.empty_like(values, dtype=float), None
    for i, v in enumerate(values):
        last = v if last is None else weight * last + (1 - weight) * v
        out[i] = last
    return out


def plot_training(run_dir: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    run_dir = Path(run_dir)
    out_dir = Path(out_dir) if out_dir is not None else run_dir / "figures"
    out_dir.mkdir(parents=True, exist_ok=True)
    s = read_scalars(run_dir)
    written = []

    fig = Figure(figsize=(11, 3.8))
    axes = fig.subplots(1, 2)
    for ax, key, label in (
        (axes[0], "episode/return_mean", "mean episode return"),
        (axes[1], "reward/mean", "mean step reward"),
    ):
        if key in s:
            x, y = s[key]
            ax.plot(x, y, color="tab:blue", alpha=0.35, lw=1)
            ax.plot(x, smooth(y), color="tab:blue", lw=2)
        ax.set(xlabel="iteration", ylabel=label)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Mean reward (cf. paper Fig. 5): {run_dir.name}")
    written.append(save_figure(fig, out_dir / "reward.png", dpi=110))

    fig = Figure(figsize=(11, 3.8))
    axes = fig.subplots(1, 2)
    for ax, key, title, color in (
        (axes[0], "loss/critic", "critic loss", "tab:red"),
        (axes[1], "loss/actor", "actor loss", "tab:green"),
    ):
        if key in s:
            x, y = s[key]
            ax.plot(x, y, color=color, alpha=0.3, lw=1, label="raw")
            ax.plot(x, smooth(y), color=color, lw=2, label="smoothed")
            ax.legend()
        ax.set(xlabel="iteration", title=title)
        ax.grid(alpha=0.3)
    fig.suptitle("Losses (cf. paper Fig. 4)")
    written.append(save_figure(fig, out_dir / "losses.png", dpi=110))
    return written


def plot_walk(trace: str | Path | dict, out_dir: str | Path, *, joint_names: list[str] | None = None) -> list[Path]:
    tr = dict(np.load(trace)) if not isinstance(trace, dict) else trace
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t, q, tau = tr["t"], tr["joint_pos"], tr["joint_torque"]
    lo, hi = tr["joint_lower"], tr["joint_upper"]
    pct = 100 * (q - lo) / np.maximum(hi - lo, 1e-9)
    names = joint_names or [str(x) for x in tr.get("joint_names", [f"joint {i}" for i in range(q.shape[1])])]
    written = []

    fig = Figure(figsize=(11, 7))
    axes = fig.subplots(2, 1, sharex=True)
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    for j in range(q.shape[1]):
        axes[0].plot(t, pct[:, j], color=cmap(j % 20), lw=1, label=names[j])
        axes[1].plot(t, tau[:, j], color=cmap(j % 20), lw=1)
    axes[0].set(ylabel="position [% of limit range]", ylim=(-5, 105))
    axes[1].set(ylabel="torque [N m]", xlabel="time [s]")
    axes[0].legend(ncol=4, fontsize=7, loc="upper right")
    for ax in axes:
        ax.grid(alpha=0.3)
        if float(tr.get("survival_s", t[-1])) < t[-1]:
            ax.axvline(float(tr["survival_s"]), color="k", ls="--", lw=1)
    fig.suptitle("Joint positions and torques during a walk (cf. paper Fig. 7)")
    written.append(save_figure(fig, out_dir / "joints.png", dpi=110))

    fig = Figure(figsize=(8, 3.8))
    ax = fig.subplots()
    ax.plot(t, np.degrees(np.unwrap(tr["heading"])), label="actual heading")
    ax.plot(t, np.degrees(tr["command_heading"]), label="commanded direction", ls="--")
    if float(tr.get("survival_s", t[-1])) < t[-1]:
        ax.axvline(float(tr["survival_s"]), color="k", ls="--", lw=1, label="fell")
    ax.set(xlabel="time [s]", ylabel="heading [deg, world]", title="Turning to follow the command")
    ax.grid(alpha=0.3)
    ax.legend()
    written.append(save_figure(fig, out_dir / "heading.png", dpi=110))
    return written


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("source", help="a run directory (training figures) or a trace.npz (walk figures)")
    p.add_argument("--out", help="folder for the PNGs (default: <run>/figures, or next to the trace)")
    args = p.parse_args()
    src = Path(args.source)
    paths = plot_walk(src, args.out or src.parent) if src.suffix == ".npz" else plot_training(src, args.out)
    for path in paths:
        print(path)


if __name__ == "__main__":
    main()
