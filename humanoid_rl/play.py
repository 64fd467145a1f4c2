"""``python -m humanoid_rl.play [checkpoint=<path>]``: a headless video of the policy, ``walk.mp4``.

Without ``checkpoint`` it plays the shipped policy, ``pretrained/ppo_walk.pt``.

    python -m humanoid_rl.play checkpoint=runs/ppo/<date_time> [seconds=10 width=640 height=480
        fps=30 output=walk.mp4 command=[0.866,0.5] device=cpu] [--frames-dir frames/]

The robot walks under the checkpoint's training randomization with a fixed command (the paper's
c = [sqrt(3)/2, 1/2] by default); MuJoCo's offscreen renderer draws it (see
:mod:`humanoid_rl.evaluation.render`), so no display and no GPU are needed.
"""

from __future__ import annotations

import argparse
import logging
import sys

from humanoid_rl.cli import parse_settings

log = logging.getLogger("humanoid_rl.play")

DEFAULTS = {
    "checkpoint": None, "device": "cpu", "seconds": 10.0, "width": 640, "height": 480, "fps": 30,
    "output": "walk.mp4", "command": [0.8660254, 0.5], "seed": 0,
}  # fmt: skip


def parse(argv: list[str]) -> tuple[dict, argparse.Namespace]:
    p = argparse.ArgumentParser(prog="python -m humanoid_rl.play", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("settings", nargs="*", help="key=value: " + ", ".join(DEFAULTS))
    p.add_argument("--frames-dir", help="also write every frame as a PNG into this folder")
    args = p.parse_args(argv)
    cfg = parse_settings(p, args.settings, DEFAULTS, strings=("checkpoint", "output", "device"))
    return cfg, args


def main(argv: list[str] | None = None) -> None:
    cfg, args = parse(sys.argv[1:] if argv is None else argv)
    import warp as wp

    from humanoid_rl.evaluation import load_policy
    from humanoid_rl.evaluation.render import render_walk

    wp.config.log_level = wp.LOG_WARNING
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    changes = {"command": {"fixed": list(cfg["command"]), "resample_s": 0.0}, "episode_s": float(cfg["seconds"]) + 1.0, "autoreset": False}
    policy = load_policy(cfg["checkpoint"], num_envs=1, device=cfg["device"], env_changes=changes)
    frames = render_walk(
        policy.env, policy.actor, seconds=float(cfg["seconds"]), fps=int(cfg["fps"]), width=int(cfg["width"]),
        height=int(cfg["height"]), output=cfg["output"], frames_dir=args.frames_dir, seed=int(cfg["seed"]),
    )  # fmt: skip
    log.info("wrote %s (%d frames, %dx%d, %d fps)%s", cfg["output"], len(frames), cfg["width"], cfg["height"], cfg["fps"],
             f" and PNG frames in {args.frames_dir}" if args.frames_dir else "")  # fmt: skip


if __name__ == "__main__":
    main()
