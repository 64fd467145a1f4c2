"""Config helpers every layer may use: typed dataclasses from plain mappings (with errors that name
the key), the device choice, and composing the Hydra config outside a Hydra app (tests, notebooks,
evaluation) with the resolvers the config files use. Inner code never sees a DictConfig: this
returns plain dicts. Hydra is imported only by :func:`compose_config`, so the simulation core can
use the rest without it."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any, TypeVar

from humanoid_rl import PROJECT_ROOT

__all__ = [
    "CONFIG_DIR",
    "compose_config",
    "dataclass_from_dict",
    "register_dataclass",
    "register_resolvers",
    "resolve_device",
]

CONFIG_DIR = PROJECT_ROOT / "conf"

T = TypeVar("T")

_DATACLASSES: dict[str, type] = {}


def register_dataclass(cls: type) -> type:
    """Let :func:`dataclass_from_dict` build ``cls`` when it appears as a nested field type."""
    _DATACLASSES[cls.__name__] = cls
    return cls


def dataclass_from_dict(cls: type[T], data: Mapping[str, Any] | None, *, where: str) -> T:
    """Build dataclass ``cls`` from ``data``; nested (registered) dataclass fields are built recursively.

    Unknown keys are rejected by name, so a typo in a config or an override fails loudly instead of
    being ignored. ``where`` names the config section in error messages (for example ``"sim"``).
    """
    data = dict(data or {})
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in config section '{where}'; known keys: {sorted(fields)}")
    kwargs = {}
    for name, value in data.items():
        ftype = fields[name].type
        sub = _DATACLASSES.get(ftype if isinstance(ftype, str) else getattr(ftype, "__name__", ""))
        if sub is not None and isinstance(value, Mapping):
            value = dataclass_from_dict(sub, value, where=f"{where}.{name}")
        elif isinstance(value, list):
            value = tuple(value)
        kwargs[name] = value
    return cls(**kwargs)


def resolve_device(device: str) -> str:
    """``auto`` picks ``cuda:0`` when Warp sees a GPU, else ``cpu``."""
    if device != "auto":
        return device
    import warp as wp

    wp.init()
    return "cuda:0" if wp.is_cuda_available() else "cpu"


def register_resolvers() -> None:
    """``${hrl.one_minus:x}`` = 1 - x, so ``reward.w_command`` follows ``reward.w_imitation``."""
    from omegaconf import OmegaConf

    if not OmegaConf.has_resolver("hrl.one_minus"):
        OmegaConf.register_new_resolver("hrl.one_minus", lambda x: 1.0 - float(x))


def compose_config(overrides: Sequence[str] = (), *, config_name: str = "config", return_hydra_config: bool = False) -> dict:
    """The resolved config as plain containers, as ``python -m humanoid_rl.train`` would see it
    (with ``return_hydra_config``, Hydra's own section too, unresolved)."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    register_resolvers()
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(config_name, overrides=list(overrides), return_hydra_config=return_hydra_config)
        if return_hydra_config:
            hydra_cfg = OmegaConf.to_container(cfg.hydra, resolve=False)
            rest = {k: cfg[k] for k in cfg if k != "hydra"}
            return {**OmegaConf.to_container(OmegaConf.create(rest), resolve=True), "hydra": hydra_cfg}
        return OmegaConf.to_container(cfg, resolve=True)
