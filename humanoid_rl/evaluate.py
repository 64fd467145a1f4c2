"""``python -m humanoid_rl.evaluate [checkpoint=<path>]``: the walking test, written to metrics.json
(with trace.npz, world 0's time series, and its figures joints.png and heading.png). Without
``checkpoint`` it tests the robot's shipped policy (``robot=g1``: the G1's; :mod:`humanoid_rl.cli`).

Overrides: ``checkpoint``, ``device``, ``eval.episodes``, ``eval.seconds``, ``eval.output``,
``eval.command=[vx,vy]``, ``eval.reset_mode``, ``eval.criteria.*`` (``conf/eval/default.yaml``);
``eval.course=default`` runs the steering test's course of commands (``conf/course/``) instead.
Overrides of the training config (``terrain=flat``, ``terrain.size=60``,
``randomization.push.enabled=false``) change the checkpoint's config first: the test under other
conditions. Without ``eval.output`` the results go to ``runs/eval/<date_time>/``.
"""

from __future__ import annotations

import json
import logging
import sys
import time
from pathlib import Path

import numpy as np

from humanoid_rl.cli import checkpoint_or_shipped
from humanoid_rl.config import compose_command_line
from humanoid_rl.errors import reported
from humanoid_rl.startup import heavy_imports

log = logging.getLogger("humanoid_rl.evaluate")


def evaluate(checkpoint: str, *, device: str, eval_cfg: dict, output: Path, changes: dict | None = None) -> dict:
    """The walking test of ``checkpoint`` under its training config, with ``changes`` deep-merged into
    that config first (for example ``{"terrain": {"size": 60.0}}``: test it on other ground)."""
    with heavy_imports():
        from humanoid_rl.evaluation import load_policy, run_walking_test, walking_test_env_changes
        from humanoid_rl.evaluation.course import load_course, run_course
        from humanoid_rl.evaluation.figures import plot_walk

    env_changes, criteria = walking_test_env_changes(eval_cfg)
    course = load_course(eval_cfg["course"]) if eval_cfg.get("course") else None
    seconds = course.seconds if course is not None else float(eval_cfg["seconds"])
    env_changes["episode_s"] = seconds + 1.0
    policy = load_policy(
        checkpoint, num_envs=int(eval_cfg["episodes"]), device=device, env_changes=env_changes, config_changes=changes
    )
    seed = int(eval_cfg["seed"])
    if course is not None:
        speed_range = tuple(policy.env.base_env.cfg.command.speed_range)
        metrics, trace = (
            run_course(policy.env, policy.actor, course, speed_range=speed_range, criteria=criteria, seed=seed),
            None,
        )
    else:
        metrics, trace = run_walking_test(policy.env, policy.actor, seconds=seconds, criteria=criteria, seed=seed)
    metrics = {"checkpoint": policy.checkpoint["path"], "iteration": policy.checkpoint["iteration"], **metrics}
    if changes:
        metrics["changes"] = changes  # what differed from the training config
    output.mkdir(parents=True, exist_ok=True)
    (output / "metrics.json").write_text(json.dumps(metrics, indent=1))
    if trace is not None:
        np.savez_compressed(output / "trace.npz", **trace)
        plot_walk(trace, output, joint_names=list(policy.env.base_env.sim.joint_names))  # joints.png, heading.png
    return metrics


@reported
def main(argv: list[str] | None = None) -> None:
    with heavy_imports():
        import warp as wp

    cfg = compose_command_line(
        sys.argv[1:] if argv is None else argv,
        config_name="evaluate",
        doc=__doc__,
        prog="python -m humanoid_rl.evaluate",
    )
    wp.config.log_level = wp.LOG_WARNING
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    out = Path(cfg["eval"]["output"] or Path("runs", "eval", time.strftime("%Y-%m-%d_%H-%M-%S")))
    m = evaluate(
        checkpoint_or_shipped(cfg, "evaluate"),
        device=str(cfg["device"]),
        eval_cfg=cfg["eval"],
        output=out,
        changes=cfg["changes"] or None,
    )
    f = lambda x, spec: "n/a" if x is None else format(x, spec)  # noqa: E731
    if "course" in m:
        log.info(
            "course %s followed: %s | fall rate %.2f, survival %.1f s, velocity error %s m/s, heading error %s deg "
            "(after %.1f s of each segment), mean settle time after a turn %s s -> %s",
            m["course"],
            m["walking"],
            m["fall_rate"],
            m["mean_survival_s"],
            f(m["velocity_error"], ".3f"),
            f(m["heading_error_deg"], ".1f"),
            m["settle_s"],
            f(m["mean_turn_settle_s"], ".2f"),
            out / "metrics.json",
        )
        for seg in m["segments"]:
            log.info(
                "  segment %d: %.2f m/s, turn %+.0f deg | velocity error "
                "%s m/s, heading error %s deg, settled after %.2f s "
                "(%.0f%% never)",
                seg["index"],
                seg["speed"],
                seg["turn_deg"],
                f(seg["velocity_error"], ".3f"),
                f(seg["heading_error_deg"], ".1f"),
                seg["settle_s_mean"],
                100 * seg["unsettled"],
            )
        return
    log.info(
        "walking: %s | fall rate %.2f, survival %.1f s, velocity "
        "error %s m/s (stride-averaged %s), heading error %s deg, "
        "joint RMSE %s rad, end-effector error %s m, cost of transport %s -> %s",
        m["walking"],
        m["fall_rate"],
        m["mean_survival_s"],
        f(m["velocity_error"], ".3f"),
        f(m["cycle_velocity_error"], ".3f"),
        f(m["heading_error_deg"], ".1f"),
        f(m["joint_rmse_rad"], ".3f"),
        f(m["end_effector_error_m"], ".3f"),
        f(m["cost_of_transport"], ".2f"),
        out / "metrics.json",
    )


if __name__ == "__main__":
    main()
