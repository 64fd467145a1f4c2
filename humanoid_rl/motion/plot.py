"""A picture of a clip: keyframes of the robot's links seen from the side, and its joint angles."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from humanoid_rl.files import save_figure  # noqa: E402
from humanoid_rl.robot import RobotSpec  # noqa: E402

from .clip import Clip  # noqa: E402
from .kinematics import Kinematics  # noqa: E402

__all__ = ["plot_clip", "plot_dataset"]


def _plot_source(ax, points: dict[str, np.ndarray], keyframes: int, duration: float) -> None:
    n = len(points["left_hip"])
    ground = min(points[k][:, 2].min() for k in points if k.endswith(("ankle", "toe")))
    for k, f in enumerate(np.linspace(0, n - 1, keyframes).round().astype(int)):
        hips = (points["left_hip"][f] + points["right_hip"][f]) / 2
        shift = k * 0.9 - hips[0]
        for a, b in SOURCE_BONES:
            if a in points and b in points:
                colour = "tab:blue" if b.startswith("left") and a.startswith("left") else "tab:red"
                colour = "k" if a.split("_")[0] != b.split("_")[0] else colour
                x = [points[a][f, 0] + shift, points[b][f, 0] + shift]
                ax.plot(x, [points[a][f, 2] - ground, points[b][f, 2] - ground], "-o", color=colour, ms=2, lw=1.5)
        ax.plot(
            [hips[0] + shift] * 2,
            [hips[2] - ground, (points["left_shoulder"][f, 2] + points["right_shoulder"][f, 2]) / 2 - ground],
            "k-",
            lw=1.5,
        )
        ax.text(shift + hips[0], -0.1, f"t={f / max(n - 1, 1) * duration:.2f}s", ha="center", fontsize=8)
    ax.axhline(0.0, color="0.6", lw=1)
    ax.set_aspect("equal")
    ax.set_title("the source: its joints seen from the side (x-z), left blue, right red")
    ax.set_ylabel("z [m]")


SOURCE_BONES = [
    (f"{side}_{a}", f"{side}_{b}")
    for side in ("left", "right")
    for a, b in (("hip", "knee"), ("knee", "ankle"), ("ankle", "toe"), ("shoulder", "elbow"), ("elbow", "wrist"))
] + [("left_hip", "right_hip"), ("left_shoulder", "right_shoulder")]


def plot_clip(
    clip: Clip, spec: RobotSpec, out: str, *, keyframes: int = 8, source: dict[str, np.ndarray] | None = None
) -> None:
    """Write a PNG: top, ``keyframes`` side views (x-z) of the link skeleton across the cycle, each
    shifted to the right so they don't overlap; bottom, every joint angle against the phase. With
    ``source`` (keypoints (F, 3) by name, as :func:`humanoid_rl.motion.bvh.source_keypoints` gives them)
    the source's skeleton at the same moments comes first."""
    kin = Kinematics(clip.urdf_path, clip.joint_names)
    tf = kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)
    pos = tf[..., :3, 3]  # (F, L, 3)
    parent = {j.child: j.parent for j in kin.joints}
    edges = [(kin.link_names.index(p), kin.link_names.index(c)) for c, p in parent.items()]
    if source is not None:
        fig, (axs, ax0, ax1) = plt.subplots(3, 1, figsize=(12, 11), gridspec_kw={"height_ratios": [1, 1, 1.2]})
        _plot_source(axs, source, keyframes, clip.duration)
    else:
        fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(12, 8), gridspec_kw={"height_ratios": [1, 1.2]})
    frames = np.linspace(0, clip.num_frames - 1, keyframes).round().astype(int)
    left = {kin.link_names.index(n) for n in kin.link_names if n.startswith("left")}
    for k, f in enumerate(frames):
        shift = k * 0.6 - pos[f, 0, 0]
        for a, b in edges:
            colour = "tab:blue" if b in left else "tab:red" if kin.link_names[b].startswith("right") else "k"
            ax0.plot(pos[f, [a, b], 0] + shift, pos[f, [a, b], 2], "-o", color=colour, ms=2, lw=1.5)
        for foot in clip.feet:
            i = kin.link_names.index(foot)
            points = kin.sole_points(foot)
            corners = np.c_[points, np.ones(len(points))] @ tf[f, i].T
            ax0.plot(corners[[0, 2], 0] + shift, corners[[0, 2], 2], "-", color="tab:green", lw=3)
        ax0.text(shift, -0.08, f"t={f / clip.fps:.2f}s", ha="center", fontsize=8)
    ax0.axhline(0.0, color="0.6", lw=1)
    ax0.set_aspect("equal")
    ax0.set_title(f"{clip.source}: side view (x-z), left limbs blue, right red, soles green")
    ax0.set_xlabel("x (keyframes spread apart) [m]")
    ax0.set_ylabel("z [m]")
    t = np.arange(clip.num_frames) / clip.fps
    for j, name in enumerate(clip.joint_names):
        ax1.plot(t, clip.joint_pos[:, j], label=name, lw=1.2, ls="-" if name.startswith("left") else "--")
    ax1.set_xlabel("time [s]")
    ax1.set_ylabel("joint angle [rad]")
    ax1.legend(ncol=4, fontsize=7, loc="upper right")
    ax1.grid(alpha=0.3)
    save_figure(fig, out, dpi=110)
    plt.close(fig)


def plot_dataset(rows: list, out: str, title: str) -> None:
    """Write a PNG of a batch import's rows (:class:`humanoid_rl.motion.batch.ImportRow`): histograms of the
    walking speed, the stance-foot slide and the fastest joint of every file that got that far, the
    plausible ones and the refused ones stacked in two colours."""
    from .gait import MAX_JOINT_SPEED, MAX_STANCE_SLIDE_MM

    fields = [
        ("speed_m_s", "speed [m/s]", None),
        ("max_stance_slide_mm", "largest stance-foot slide per cycle [mm]", MAX_STANCE_SLIDE_MM),
        ("max_joint_speed_rad_s", "fastest joint between two frames [rad/s]", MAX_JOINT_SPEED["walk"]),
    ]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, (name, label, bound) in zip(axes, fields):
        groups = [
            [float(getattr(r, name)) for r in rows if r.verdict == v and getattr(r, name) != ""]
            for v in ("plausible", "refused")
        ]
        values = groups[0] + groups[1]
        if values:
            bins = np.linspace(0.0, max(values) * 1.05 + 1e-9, 25)
            ax.hist(groups, bins=bins, stacked=True, color=["tab:green", "tab:red"], label=["plausible", "refused"])
        if bound is not None:
            ax.axvline(bound, color="k", ls="--", lw=1, label=f"bound {bound:g}")
        ax.set_xlabel(label)
        ax.set_ylabel("files")
        ax.legend(fontsize=8)
    counts = {v: sum(r.verdict == v for r in rows) for v in ("plausible", "refused", "failed")}
    fig.suptitle(f"{title}: {len(rows)} files, " + ", ".join(f"{n} {v}" for v, n in counts.items()))
    save_figure(fig, out, dpi=100)
    plt.close(fig)
