"""What the commands that play a checkpoint (evaluate, play, view, export) share: each robot's shipped
policy as the default checkpoint. Their arguments are Hydra overrides
(:func:`humanoid_rl.config.compose_command_line`).

The shipped policies (the README's table and ``docs/results.md`` say where each comes from):

- ``humanoid16``: ``pretrained/steer_walk.pt``, trained on a clip family with a stand, so it slows
  down and stops when asked (the viewer's W/S and X);
- ``g1`` and ``g1_stiff``: ``pretrained/g1_walk.pt``, the Unitree G1 on the stiff servos of
  ``robot=g1_stiff`` (its checkpoint carries them), which passes the walking test.

``pretrained/ppo_walk.pt`` is the paper's policy (one clip, one speed: Table 2's PPO row); pass it
as ``checkpoint=pretrained/ppo_walk.pt``. ``pretrained/g1_deployed_walk.pt`` is the G1 on the gains
a real G1 is deployed with (``robot=g1``): it walks in Unitree's own model of the G1 in plain MuJoCo
and falls in 5 of 64 episodes of the walking test on the CPU, over its 5% bound; pass it as
``checkpoint=pretrained/g1_deployed_walk.pt``.
"""

from __future__ import annotations

from humanoid_rl import PROJECT_ROOT

__all__ = ["DEPLOYED_G1_POLICY", "PAPER_POLICY", "SHIPPED_POLICIES", "checkpoint_or_shipped", "required_checkpoint"]

PRETRAINED = PROJECT_ROOT / "pretrained"
PAPER_POLICY = PRETRAINED / "ppo_walk.pt"
DEPLOYED_G1_POLICY = PRETRAINED / "g1_deployed_walk.pt"
SHIPPED_POLICIES = {
    "humanoid16": PRETRAINED / "steer_walk.pt",
    "g1": PRETRAINED / "g1_walk.pt",
    "g1_stiff": PRETRAINED / "g1_walk.pt",
}


def required_checkpoint(cfg: dict, command: str) -> str:
    """``cfg["checkpoint"]``, which the command cannot do without."""
    checkpoint = cfg.get("checkpoint")
    if checkpoint in (None, "", "???"):
        raise SystemExit(f"python -m humanoid_rl.{command}: checkpoint=<run dir or .pt> is required")
    return str(checkpoint)


def requested_robot(cfg: dict) -> str:
    """The robot that a ``robot=NAME`` override names (``humanoid16`` without one)."""
    return str((cfg.get("changes") or {}).get("robot", {}).get("name", "humanoid16"))


def checkpoint_or_shipped(cfg: dict, command: str, *, required: bool = True) -> str | None:
    """``cfg["checkpoint"]``, or else the shipped policy of the robot that ``robot=NAME`` names.

    A shipped policy carries its own robot (gains, scales, description), so the ``robot`` override
    that picked it is taken out of ``cfg["changes"]``. A robot without a shipped policy is an error
    that names the ones there are, or ``None`` when ``required`` is false (the viewer then shows
    that robot without a policy)."""
    if cfg.get("checkpoint") not in (None, "", "???"):
        return str(cfg["checkpoint"])
    robot = requested_robot(cfg)
    path = SHIPPED_POLICIES.get(robot)
    if path is None:
        if not required:
            return None
        raise SystemExit(
            f"python -m humanoid_rl.{command}: robot={robot} has no shipped policy (there are: "
            f"{', '.join(sorted(SHIPPED_POLICIES))}); give checkpoint=<run dir or .pt>"
        )
    if not path.is_file():
        raise SystemExit(
            f"python -m humanoid_rl.{command}: checkpoint=<run dir or .pt> is required "
            f"(the default for robot={robot}, {path}, is not in this checkout)"
        )
    (cfg.get("changes") or {}).pop("robot", None)
    return str(path)
