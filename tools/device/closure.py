"""The distributions an offline machine needs for a package: its runtime requirements, recursively,
at the versions installed here, minus what the target already has.

    python tools/device/closure.py humanoid_rl --python 3.12 --have torch numpy --skip viser

prints one ``name==version`` per line. Requirement markers are evaluated for the target's Python
version on Linux; extras are followed where a requirement names them (``newton[sim]``).
"""

from __future__ import annotations

import argparse
import importlib.metadata as md
import sys

from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name


def closure(root: str, env: dict[str, str], have: set[str], skip: set[str]) -> dict[str, str]:
    """{canonical name: installed version} of ``root``'s runtime closure, less ``have`` and ``skip``."""
    out: dict[str, str] = {}
    todo: list[tuple[str, frozenset[str]]] = [(root, frozenset())]
    seen: set[tuple[str, frozenset[str]]] = set()
    while todo:
        name, extras = todo.pop()
        key = canonicalize_name(name)
        if (key, extras) in seen or key in have or key in skip:
            continue
        seen.add((key, extras))
        try:
            dist = md.distribution(name)
        except md.PackageNotFoundError:
            sys.exit(f"closure.py: '{name}' is required but not installed here; install the project first")
        if key != canonicalize_name(root):
            out[key] = dist.version
        for line in dist.requires or []:
            req = Requirement(line)
            marker_ok = any(req.marker is None or req.marker.evaluate({**env, "extra": e}) for e in (extras or {""}))
            if marker_ok:
                todo.append((req.name, frozenset(req.extras)))
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("package")
    p.add_argument("--python", default="3.12", help="the target's Python version (markers)")
    p.add_argument("--have", nargs="*", default=[], help="distributions the target already has")
    p.add_argument("--skip", nargs="*", default=[], help="distributions not needed on the target")
    a = p.parse_args()
    env = {
        **default_environment(),
        "python_version": a.python,
        "python_full_version": a.python + ".0",
        "sys_platform": "linux",
        "platform_system": "Linux",
        "os_name": "posix",
    }
    found = closure(a.package, env, {canonicalize_name(n) for n in a.have}, {canonicalize_name(n) for n in a.skip})
    for name, version in sorted(found.items()):
        print(f"{name}=={version}")


if __name__ == "__main__":
    main()
