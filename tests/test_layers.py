"""The layers of docs/architecture.md import only downwards: every import of every module of the
package (top-level and inside functions) is checked against the rules written there."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from humanoid_rl import PROJECT_ROOT

PACKAGE = PROJECT_ROOT / "humanoid_rl"
# "": the package itself (PROJECT_ROOT)
FOUNDATION = {"errors", "config", "rotations", "faults", "files", "startup", ""}
ENTRY_POINTS = {"train", "evaluate", "play", "view", "export", "sim2sim", "clips", "results", "cli"}
# each layer and what it may import from this package (besides itself and the foundation)
ALLOWED = {
    "foundation": set(),
    "robot": set(),
    "sim": {"robot"},
    "motion": {"robot"},
    "rewards": set(),
    "deploy": set(),
    "envs": {"sim", "motion", "rewards", "robot"},
    "agents": {"envs", "sim", "motion", "rewards", "robot"},
    "evaluation": {"agents", "envs", "sim", "motion", "rewards", "robot"},
}
# third-party packages a layer must never import
FORBIDDEN = {
    "sim": {"torchrl"},
    "rewards": {"newton", "warp", "mujoco"},
    "deploy": {"torch", "warp", "newton", "torchrl", "tensordict", "mujoco"},
    "robot": {"newton", "torchrl"},
}


def layer_of(module: str) -> str:
    """``humanoid_rl.sim.simulator`` -> ``sim``; ``humanoid_rl.errors`` -> ``foundation``."""
    parts = module.split(".")[1:]
    head = parts[0] if parts else ""
    if head in FOUNDATION:
        return "foundation"
    return "entry points" if head in ENTRY_POINTS else head


def module_name(path: Path) -> str:
    """``humanoid_rl/sim/simulator.py`` -> ``humanoid_rl.sim.simulator``; a package's ``__init__`` is the package."""
    return ".".join(path.relative_to(PROJECT_ROOT).with_suffix("").parts).removesuffix(".__init__")


def imports_of(path: Path, module: str) -> set[str]:
    """Every module that ``path`` (the module ``module``) imports, relative imports made absolute."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                out.add(".".join(base + ([node.module] if node.module else [])))
            else:
                out.add(node.module)
    return out


def violations(path: Path, module: str) -> list[str]:
    """The imports of ``path`` (as ``module``) that break the rules of its layer."""
    own, found = layer_of(module), []
    for imported in sorted(imports_of(path, module)):
        top = imported.split(".")[0]
        if top == "humanoid_rl":
            target = layer_of(imported)
            if own != "entry points" and target not in (own, "foundation") and target not in ALLOWED[own]:
                found.append(f"{module} ({own}) imports {imported} ({target})")
        elif top in FORBIDDEN.get(own, set()):
            found.append(f"{module} ({own}) imports {top}")
    return found


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_has_a_layer():
    layers = {layer_of(module_name(p)) for p in MODULES}
    assert layers <= set(ALLOWED) | {"entry points"}, sorted(layers - set(ALLOWED) - {"entry points"})
    assert {"sim", "envs", "agents", "evaluation", "entry points"} <= layers


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_module_imports_only_the_layers_below_it(path):
    assert violations(path, module_name(path)) == []


def test_the_check_finds_an_import_that_runs_upwards(tmp_path):
    """A sim module that imports the env layer, TorchRL and (relatively) the agents is caught on
    each; the same imports in an entry point are allowed."""
    bad = tmp_path / "bad.py"
    bad.write_text(
        "from humanoid_rl.envs import make_env\nimport torchrl.envs\n"
        "def f():\n    from ..agents import Trainer\n    from .config import SimConfig\n"
    )
    assert violations(bad, "humanoid_rl.sim.bad") == [
        "humanoid_rl.sim.bad (sim) imports humanoid_rl.agents (agents)",
        "humanoid_rl.sim.bad (sim) imports humanoid_rl.envs (envs)",
        "humanoid_rl.sim.bad (sim) imports torchrl",
    ]
    assert violations(bad, "humanoid_rl.train") == []
