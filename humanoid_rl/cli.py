"""What the commands that play a checkpoint (evaluate, play, view, export) share: the shipped policy
as the default checkpoint. Their arguments are Hydra overrides (:func:`humanoid_rl.config.compose_command_line`)."""

from __future__ import annotations

from humanoid_rl import PROJECT_ROOT

__all__ = ["SHIPPED_POLICY", "checkpoint_or_shipped", "required_checkpoint"]

SHIPPED_POLICY = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"


def required_checkpoint(cfg: dict, command: str) -> str:
    """``cfg["checkpoint"]``, which the command cannot do without."""
    checkpoint = cfg.get("checkpoint")
    if checkpoint in (None, "", "???"):
        raise SystemExit(f"python -m humanoid_rl.{command}: checkpoint=<run dir or .pt> is required")
    return str(checkpoint)


def checkpoint_or_shipped(cfg: dict, command: str) -> str:
    """``cfg["checkpoint"]``, or the shipped policy when it is not given."""
    if cfg.get("checkpoint"):
        return str(cfg["checkpoint"])
    if not SHIPPED_POLICY.is_file():
        raise SystemExit(
            f"python -m humanoid_rl.{command}: checkpoint=<run dir or .pt> is required "
            f"(the default, {SHIPPED_POLICY}, is not in this checkout)"
        )
    return str(SHIPPED_POLICY)
