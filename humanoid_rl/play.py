"""``python -m humanoid_rl.play [checkpoint=<path>]``: a headless video of the policy, ``walk.mp4``.

Without ``checkpoint`` it plays the robot's shipped policy (``robot=g1``: the G1's;
:mod:`humanoid_rl.cli`). The arguments are Hydra overrides of ``conf/play.yaml``:

    python -m humanoid_rl.play checkpoint=runs/ppo/<date_time> [seconds=10 width=640 height=480
        fps=30 output=walk.mp4 'command=[0.866,0.5]' device=cpu frames_dir=frames/]

and of the training config, which change the checkpoint's stored config first (``terrain=flat``,
``randomization.push.enabled=false``). The robot walks under the checkpoint's training
randomization with a fixed command (the paper's c = [sqrt(3)/2, 1/2] by default); MuJoCo's offscreen
renderer draws it (see :mod:`humanoid_rl.evaluation.render`), so no display and no GPU are needed.
"""

from __future__ import annotations

import logging
import sys

from humanoid_rl.cli import checkpoint_or_shipped
from humanoid_rl.config import compose_command_line
from humanoid_rl.deploy.controller import PolicyFileError
from humanoid_rl.errors import reported
from humanoid_rl.startup import heavy_imports

log = logging.getLogger("humanoid_rl.play")


@reported(also=(PolicyFileError,))
def main(argv: list[str] | None = None) -> None:
    cfg = compose_command_line(
        sys.argv[1:] if argv is None else argv, config_name="play", doc=__doc__, prog="python -m humanoid_rl.play"
    )
    checkpoint = checkpoint_or_shipped(cfg, "play")
    with heavy_imports():
        import warp as wp

        from humanoid_rl.evaluation import load_policy
        from humanoid_rl.evaluation.render import render_walk

    wp.config.log_level = wp.LOG_WARNING
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    changes = {
        "command": {"fixed": list(cfg["command"]), "resample_s": 0.0},
        "episode_s": float(cfg["seconds"]) + 1.0,
        "autoreset": False,
    }
    policy = load_policy(
        checkpoint, num_envs=1, device=cfg["device"], env_changes=changes, config_changes=cfg["changes"]
    )
    frames = render_walk(
        policy.env,
        policy.actor,
        seconds=float(cfg["seconds"]),
        fps=int(cfg["fps"]),
        width=int(cfg["width"]),
        height=int(cfg["height"]),
        output=cfg["output"],
        frames_dir=cfg["frames_dir"],
        seed=int(cfg["seed"]),
    )
    log.info(
        "wrote %s (%d frames, %dx%d, %d fps)%s",
        cfg["output"],
        len(frames),
        cfg["width"],
        cfg["height"],
        cfg["fps"],
        f" and PNG frames in {cfg['frames_dir']}" if cfg["frames_dir"] else "",
    )


if __name__ == "__main__":
    main()
