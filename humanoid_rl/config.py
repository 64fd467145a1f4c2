"""Config helpers every layer may use: typed dataclasses from plain mappings (with errors that name
the key), the device choice, and composing the Hydra config outside a Hydra app (tests, notebooks,
evaluation) with the resolvers the config files use. Inner code never sees a DictConfig: this
returns plain dicts. Hydra is imported only by :func:`compose_config`, so the simulation core can
use the rest without it."""

from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.errors import ConfigError
from humanoid_rl.files import write_text_atomic

__all__ = [
    "CONFIG_DIR",
    "compose_command_line",
    "compose_config",
    "config_cache_dir",
    "dataclass_from_dict",
    "split_overrides",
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
        raise ConfigError(f"unknown key(s) {unknown} in config section '{where}'; known keys: {sorted(fields)}")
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


def compose_config(
    overrides: Sequence[str] = (), *, config_name: str = "config", return_hydra_config: bool = False
) -> dict:
    """The resolved config as plain containers, as ``python -m humanoid_rl.train`` would see it
    (with ``return_hydra_config``, Hydra's own section too, unresolved). Each call gets a copy of
    its own.

    A composition costs Hydra about 0.45 s, so it is kept, keyed by the overrides and the config
    files' contents (:func:`_composition_key`): in the process, and in :func:`config_cache_dir` as
    JSON, which a later process reads back in a few milliseconds. A changed, added or removed
    config file, another Hydra or OmegaConf version or another ``config.py`` composes anew."""
    overrides = tuple(overrides)
    key = _composition_key(overrides, config_name, return_hydra_config)
    return copy.deepcopy(_composed(key, overrides, config_name, return_hydra_config))


def config_cache_dir() -> Path | None:
    """Where compositions are kept: ``$HUMANOID_RL_CONFIG_CACHE``, by default
    ``~/.cache/humanoid_rl/configs``; set to an empty string, none are kept on disk."""
    folder = os.environ.get("HUMANOID_RL_CONFIG_CACHE", str(Path.home() / ".cache" / "humanoid_rl" / "configs"))
    return Path(folder) if folder else None


@functools.cache
def _composer_versions() -> str:
    """Hydra's, OmegaConf's and each Hydra plugin's version (a plugin can add config groups)."""
    import importlib
    import pkgutil

    import hydra
    import hydra_plugins
    import omegaconf

    plugins = sorted(m.name for m in pkgutil.iter_modules(hydra_plugins.__path__))
    versions = [getattr(importlib.import_module(f"hydra_plugins.{m}"), "__version__", "?") for m in plugins]
    return repr((hydra.__version__, omegaconf.__version__, list(zip(plugins, versions)), _COMPOSITION_FORMAT))


_COMPOSITION_FORMAT = 1  # of the files in config_cache_dir()


def _composition_key(overrides: tuple[str, ...], config_name: str, return_hydra_config: bool) -> str:
    """A digest of all that a composition depends on: the overrides, the primary config's name, the
    bytes of every file under ``conf/``, this module's source (its resolvers), the composer's
    versions, and for Hydra's own section the working directory it records."""
    h = hashlib.sha256(repr((overrides, config_name, return_hydra_config, _composer_versions())).encode())
    if return_hydra_config:
        h.update(os.getcwd().encode())
    h.update(Path(__file__).read_bytes())
    for path in sorted(CONFIG_DIR.rglob("*")):
        if path.is_file():
            h.update(str(path.relative_to(CONFIG_DIR)).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=64)
def _composed(key: str, overrides: tuple[str, ...], config_name: str, return_hydra_config: bool) -> dict:
    """:func:`compose_config`'s work, read back from :func:`config_cache_dir` when it holds ``key``."""
    folder = config_cache_dir()
    path = folder / f"{key}.json" if folder else None
    if path is not None and path.is_file():
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):  # unreadable or half-written by hand: composed again below
            pass
    cfg = _compose_with_hydra(overrides, config_name, return_hydra_config)
    if path is not None:
        try:
            text = json.dumps(cfg)
        except TypeError:  # Hydra's own section holds enums (its run mode): kept in the process only
            return cfg
        if json.loads(text) == cfg:  # and only what JSON gives back as it is
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                write_text_atomic(path, text)
                _prune(path.parent)
            except OSError:  # a read-only home: no cache, the composition stands
                pass
    return cfg


def _prune(folder: Path, keep: int = 1000) -> None:
    """The newest ``keep`` compositions stay (each config change adds its own; about 8 kB each)."""
    kept = sorted(folder.glob("*.json"), key=lambda p: p.stat().st_mtime_ns, reverse=True)
    for old in kept[keep:]:
        old.unlink(missing_ok=True)


def _compose_with_hydra(overrides: tuple[str, ...], config_name: str, return_hydra_config: bool) -> dict:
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


def split_overrides(argv: Sequence[str], *, own: Mapping[str, Any], prog: str) -> tuple[list[str], list[tuple]]:
    """``argv``'s Hydra overrides of a command's own keys (``own``), and those of the training config
    as (text, key path); an override of neither is an error that names it."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        parsed = OverridesParser.create().parse_overrides(list(argv))
    except HydraException as e:
        raise ConfigError(f"{prog}: cannot parse the overrides {list(argv)}: {e}") from None
    training_keys = set(compose_config([]))
    mine, training = [], []
    for text, override in zip(argv, parsed):
        head = override.key_or_group.split(".")[0]
        if head in own:
            mine.append(text)
        elif head in training_keys:
            training.append((text, override.key_or_group.split(".")))
        else:
            raise ConfigError(
                f"{prog}: unknown key '{override.key_or_group}' in '{text}'; its own keys are "
                f"{sorted(own)}, and the training config's sections are {sorted(training_keys - set(own))}"
            )
    return mine, training


def compose_command_line(argv: Sequence[str], *, config_name: str, doc: str = "", prog: str = "") -> dict:
    """The config of a command that plays a checkpoint (``evaluate``, ``play``, ``view``, ``export``):
    ``conf/<config_name>.yaml`` composed with the Hydra overrides in ``argv``.

    Overrides of the command's own keys (``checkpoint=...``, ``seconds=20``) set them. Overrides of
    the training config (``terrain=flat``, ``robot=g1``, ``env.command.fixed=[1,0]``) are composed
    against ``conf/config.yaml`` as ``python -m humanoid_rl.train`` would, and what they set lands under
    ``changes``: the sections and keys to replace in the checkpoint's stored training config. So one
    override means the same thing in every command. ``-h``/``--help`` prints ``doc`` and the keys,
    then exits; an override of a key neither config has is an error that names it.
    """
    import sys

    argv = list(argv)
    own = compose_config([], config_name=config_name)
    if "-h" in argv or "--help" in argv:
        import yaml

        print(doc.strip() + "\n" if doc else "", file=sys.stdout)
        print(
            f"usage: {prog or 'python -m ...'} [key=value ...]\n\nits own keys, with their defaults:\n", file=sys.stdout
        )
        print(yaml.safe_dump(own, sort_keys=False), file=sys.stdout)
        print(
            "and any override of the training config (conf/config.yaml), e.g. terrain=flat or "
            "env.command.fixed=[1.0,0.0], which changes the checkpoint's config",
            file=sys.stdout,
        )
        raise SystemExit(0)
    mine, training = split_overrides(argv, own=own, prog=prog or config_name)
    cfg = compose_config(mine, config_name=config_name)
    changes: dict = {}
    if training:
        composed = compose_config([text for text, _ in training])
        for _, path in training:
            value, node = composed, changes
            for key in path:
                value = value[key]
            for key in path[:-1]:
                node = node.setdefault(key, {})
            node[path[-1]] = value
    cfg["changes"] = changes
    return cfg
