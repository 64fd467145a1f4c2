"""Composing the Hydra config outside a Hydra app (tests, notebooks, evaluation) and the resolvers
the config files use. Inner code never sees a DictConfig: this returns plain dicts."""

from __future__ import annotations

from collections.abc import Sequence

from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from humanoid_rl import PROJECT_ROOT

__all__ = ["CONFIG_DIR", "compose_config", "register_resolvers"]

CONFIG_DIR = PROJECT_ROOT / "conf"


def register_resolvers() -> None:
    """``${hrl.one_minus:x}`` = 1 - x, so ``reward.w_command`` follows ``reward.w_imitation``."""
    if not OmegaConf.has_resolver("hrl.one_minus"):
        OmegaConf.register_new_resolver("hrl.one_minus", lambda x: 1.0 - float(x))


def compose_config(overrides: Sequence[str] = (), *, config_name: str = "config", return_hydra_config: bool = False) -> dict:
    """The resolved config as plain containers, as ``python -m humanoid_rl.train`` would see it
    (with ``return_hydra_config``, Hydra's own section too, unresolved)."""
    register_resolvers()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(config_name, overrides=list(overrides), return_hydra_config=return_hydra_config)
        if return_hydra_config:
            hydra_cfg = OmegaConf.to_container(cfg.hydra, resolve=False)
            rest = {k: cfg[k] for k in cfg if k != "hydra"}
            return {**OmegaConf.to_container(OmegaConf.create(rest), resolve=True), "hydra": hydra_cfg}
        return OmegaConf.to_container(cfg, resolve=True)
