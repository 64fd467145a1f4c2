"""A picture of a clip: keyframes of the robot's links seen from the side, and its joint angles."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from humanoid_rl.robot import RobotSpec  # noqa: E402

from .clip import Clip  # noqa: E402
from .kinematics import Kinematics  # noqa: E402

__all__ = ["plot_clip"]


def plot_clip(clip: Clip, spec: RobotSpec, out: str, *, keyframes: int = 8) -> None:
    """Write a PNG: top, ``keyframes`` side views (x-z) of the link skeleton across the cycle, each
    shifted to the right so they don't overlap; bottom, every joint angle against the phase."""
    kin = Kinematics(clip.urdf_path, clip.joint_names)
    tf = kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)
    pos = tf[..., :3, 3]  # (F, L, 3)
    parent = {j.child: j.parent for j in kin.joints}
    edges = [(kin.link_names.index(p), kin.link_names.index(c)) for c, p in parent.items()]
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
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
