"""The ``key=value`` settings of the small entry points that play a checkpoint (play, view)."""

from __future__ import annotations

import argparse

import yaml

from humanoid_rl import PROJECT_ROOT

__all__ = ["SHIPPED_POLICY", "parse_settings"]

SHIPPED_POLICY = PROJECT_ROOT / "pretrained" / "ppo_walk.pt"


def parse_settings(p: argparse.ArgumentParser, items: list[str], defaults: dict, *, strings: tuple[str, ...]) -> dict:
    """``defaults`` updated by ``key=value`` items (values parsed as YAML, except the keys in
    ``strings``); an unknown key is named. A missing ``checkpoint`` means the shipped policy."""
    cfg = dict(defaults)
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or key not in defaults:
            p.error(f"unknown setting {item!r}: expected key=value with key one of {list(defaults)}")
        cfg[key] = value if key in strings else yaml.safe_load(value)
    if not cfg.get("checkpoint"):
        if not SHIPPED_POLICY.is_file():
            p.error(f"checkpoint=<run dir or .pt> is required (the default, {SHIPPED_POLICY}, is not in this checkout)")
        cfg["checkpoint"] = str(SHIPPED_POLICY)
    return cfg
