"""``python -m humanoid_rl.export [checkpoint=<run dir or .pt>] [out=exported/]``: the trained actor for
deployment, ``policy.onnx``, ``policy.pt`` (TorchScript) and ``policy.json``
(:mod:`humanoid_rl.evaluation.export` says what they hold).

    python -m humanoid_rl.export checkpoint=runs/ppo/<date_time> out=exported/
    python -m humanoid_rl.export checkpoint=runs/ppo/<date_time> policy_checkpoint=pretrained/ppo_walk.pt

``policy_checkpoint`` writes the policy alone as a small checkpoint (actor, normalization, config)
that ``humanoid_rl.play``, ``humanoid_rl.view`` and ``humanoid_rl.evaluate`` read; with it, ``out``
is optional. The arguments are Hydra overrides of ``conf/export.yaml``. The export carries the
physics the policy was trained in, so it takes no overrides of the training config; ``robot=NAME``
without ``checkpoint`` exports that robot's shipped policy (:mod:`humanoid_rl.cli`).
"""

from __future__ import annotations

import sys
from pathlib import Path

from humanoid_rl.cli import checkpoint_or_shipped
from humanoid_rl.config import compose_command_line
from humanoid_rl.errors import reported
from humanoid_rl.startup import heavy_imports


@reported
def main(argv: list[str] | None = None) -> None:
    cfg = compose_command_line(
        sys.argv[1:] if argv is None else argv, config_name="export", doc=__doc__, prog="python -m humanoid_rl.export"
    )
    checkpoint = checkpoint_or_shipped(cfg, "export")  # robot=NAME without checkpoint: that robot's shipped policy
    if cfg["changes"]:
        raise SystemExit(
            f"python -m humanoid_rl.export: {sorted(cfg['changes'])} would change the training config, and an export "
            "carries the checkpoint's own; train or fine-tune with the change instead"
        )
    with heavy_imports():
        import warp as wp

        from humanoid_rl.agents.checkpoint import save_policy_checkpoint
        from humanoid_rl.evaluation.export import export_policy

    wp.config.log_level = wp.LOG_WARNING
    if cfg["policy_checkpoint"]:
        src = Path(checkpoint)
        src = src / "checkpoints" / "best.pt" if (src / "checkpoints" / "best.pt").is_file() else src
        print(f"policy checkpoint: {save_policy_checkpoint(src, cfg['policy_checkpoint'])}")
    if cfg["out"] or not cfg["policy_checkpoint"]:
        for kind, path in export_policy(checkpoint, cfg["out"] or "exported").items():
            print(f"{kind}: {path}")


if __name__ == "__main__":
    main()
