"""Training checkpoints: written atomically, read without running code.

A checkpoint is a plain dict of tensors, numbers, strings, lists and dicts saved with
``torch.save`` and read with ``torch.load(weights_only=True)``, which refuses anything that would
need unpickling arbitrary objects. It is written to a temporary file in the same folder, flushed
to disk, then renamed over the target: a crash mid-write never leaves a half-written checkpoint
behind.

A *training* checkpoint holds what a run continues from (:func:`newest_checkpoint` finds a run's
newest; :func:`rng_state` and :func:`restore_rng` carry its random streams). A *policy* checkpoint
(``kind: policy``, written by :func:`save_policy_checkpoint`) keeps only what acting needs: the
actor, the observation normalization and the config, without the critic, optimizers and random
states; it is what ``pretrained/`` ships and cannot resume training.
"""

from __future__ import annotations

import logging
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import torch

from humanoid_rl.errors import InputError
from humanoid_rl.faults import kill_point

__all__ = [
    "FORMAT",
    "CheckpointError",
    "check_compatible",
    "checkpoint_to_resume",
    "load_checkpoint",
    "newest_checkpoint",
    "restore_rng",
    "rng_state",
    "save_checkpoint",
    "save_policy_checkpoint",
]

log = logging.getLogger("humanoid_rl.train")

FORMAT = "humanoid_rl.checkpoint/1"
REQUIRED = {
    "training": ("format", "iteration", "frames", "robot", "obs_dim", "action_dim", "algo", "actor", "critic"),
    "policy": ("format", "iteration", "frames", "robot", "obs_dim", "action_dim", "algo", "actor", "config"),
}
POLICY_FIELDS = (
    "iteration",
    "frames",
    "robot",
    "obs_dim",
    "action_dim",
    "algo",
    "actor",
    "obs_norm",
    "config",
    "progress",
)
# Config keys added after checkpoints were first written, each with the value that rebuilds what a
# checkpoint without it was trained on (today's default may differ): load_checkpoint fills them in.
ADDED_KEYS = {
    ("sim", "ground_contact"): "all",  # 2026-12-16: before it, every robot shape collided with the ground
}


class CheckpointError(InputError):
    """A checkpoint that cannot be used: unreadable, not ours, or made for another setup."""


def save_checkpoint(path: str | os.PathLike, payload: Mapping[str, Any]) -> Path:
    """Write ``payload`` (plus the format tag) to ``path`` atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save({"format": FORMAT, **payload}, f)
            f.flush()
            os.fsync(f.fileno())
        kill_point("checkpoint_write")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_checkpoint(path: str | os.PathLike, *, map_location: str | torch.device = "cpu") -> dict[str, Any]:
    """Read a checkpoint, refusing code; errors name the file and what is wrong with it. An older
    checkpoint's config gets the keys added since (``ADDED_KEYS``) at the values it was trained with."""
    path = Path(path)
    if path.is_dir():
        path = path / "checkpoints" / "last.pt" if (path / "checkpoints").is_dir() else path / "last.pt"
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path}: no such file")
    try:
        ckpt = torch.load(path, map_location=map_location, weights_only=True)
    except Exception as e:  # truncated zip, random bytes, a pickle of objects, ...
        raise CheckpointError(
            f"checkpoint {path} cannot be read as a humanoid_rl checkpoint (corrupt, truncated, or not made by "
            f"humanoid_rl): {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
        ) from None
    if not isinstance(ckpt, dict) or ckpt.get("format") != FORMAT:
        found = ckpt.get("format") if isinstance(ckpt, dict) else type(ckpt).__name__
        raise CheckpointError(f"checkpoint {path}: expected format {FORMAT!r}, found {found!r}")
    kind = ckpt.get("kind", "training")
    if kind not in REQUIRED:
        raise CheckpointError(f"checkpoint {path}: unknown kind {kind!r}; expected one of {sorted(REQUIRED)}")
    missing = [k for k in REQUIRED[kind] if k not in ckpt]
    if missing:
        raise CheckpointError(f"checkpoint {path}: missing fields {missing}")
    for (section, key), value in ADDED_KEYS.items():
        if isinstance((ckpt.get("config") or {}).get(section), dict):
            ckpt["config"][section].setdefault(key, value)
    ckpt["path"] = str(path)
    return ckpt


def save_policy_checkpoint(src: str | os.PathLike, dst: str | os.PathLike) -> Path:
    """Write the policy of checkpoint ``src`` alone (see the module's doc) to ``dst``, atomically."""
    ckpt = load_checkpoint(src)
    payload = {k: ckpt[k] for k in POLICY_FIELDS if k in ckpt}
    return save_checkpoint(dst, {"kind": "policy", "source": Path(ckpt["path"]).name, **payload})


def check_compatible(
    ckpt: Mapping[str, Any], *, robot: Mapping[str, Any], obs_dim: int, action_dim: int, algo: str
) -> None:
    """Raise :class:`CheckpointError` unless ``ckpt`` was made for this robot, observation and algorithm."""
    where = f"checkpoint {ckpt.get('path', '?')}"
    if list(ckpt["robot"]["joint_names"]) != list(robot["joint_names"]):
        raise CheckpointError(
            f"{where} was made for robot {ckpt['robot']['name']!r} with joints {list(ckpt['robot']['joint_names'])}; "
            f"this run's robot {robot['name']!r} has joints {list(robot['joint_names'])}"
        )
    if (ckpt["obs_dim"], ckpt["action_dim"]) != (obs_dim, action_dim):
        raise CheckpointError(
            f"{where} has observation/action sizes {ckpt['obs_dim']}/{ckpt['action_dim']}; this run's env has "
            f"{obs_dim}/{action_dim} (a different env.target_frames or robot?)"
        )
    if ckpt["algo"] != algo:
        raise CheckpointError(f"{where} was trained with algo {ckpt['algo']!r}; this run uses {algo!r}")


def newest_checkpoint(folder: Path) -> str | None:
    """The training checkpoint of the highest iteration in ``folder`` (``last.pt``, ``iter_*.pt``, or the
    ``best.pt`` a run killed before its first ``last.pt`` leaves), or None if it holds none. Of two at
    the same iteration ``last.pt`` wins: it is written after that iteration's walking test, so its
    record of the run (the first pass included) is the whole one."""
    newest, best = None, -1
    for path in sorted(folder.glob("*.pt"), key=lambda f: (f.name != "last.pt", f.name)):
        try:
            ckpt = load_checkpoint(path)
        except CheckpointError as e:
            log.warning("train.resume=auto passes over %s: %s", path, e)
            continue
        if ckpt.get("kind", "training") == "training" and int(ckpt["iteration"]) > best:
            newest, best = str(path), int(ckpt["iteration"])
    return newest


def checkpoint_to_resume(folder: Path, resume: str | None) -> str | None:
    """What a run whose checkpoints go to ``folder`` continues from: ``resume`` (``train.resume``; "auto":
    the newest in ``folder``, if any), or None to start afresh, which is refused over checkpoints
    already there. A checkpoint write a killed run never finished (a temporary file) is removed."""
    for stale in folder.glob(".*.tmp"):
        log.info("removing %s, a checkpoint write that never finished", stale)
        stale.unlink(missing_ok=True)
    if resume == "auto":
        resume = newest_checkpoint(folder)
    if not resume and list(folder.glob("*.pt")):
        raise FileExistsError(  # never overwrite a user's checkpoints by starting afresh over them
            f"run directory {folder.parent} already holds checkpoints: pass train.resume={folder.parent} to "
            "continue that run, or choose another hydra.run.dir"
        )
    return resume


def rng_state(generators: Mapping[str, torch.Generator], device: torch.device) -> dict[str, torch.Tensor]:
    """The global torch stream's state, the named generators' (the env's, the simulator's), and on a GPU
    that device's stream: a checkpoint's ``rng``."""
    rng = {"torch": torch.get_rng_state(), **{k: g.get_state() for k, g in generators.items()}}
    if device.type == "cuda":
        rng["cuda"] = torch.cuda.get_rng_state(device)
    return rng


def restore_rng(
    rng: Mapping[str, torch.Tensor], generators: Mapping[str, torch.Generator], device: torch.device, *, where: str
) -> None:
    """Put the streams :func:`rng_state` saved back. The named generators live on the training device:
    a CPU and a CUDA generator's states differ in size, so a run continued on another kind of device
    starts new streams there (and says so)."""
    torch.set_rng_state(rng["torch"].cpu())
    if all(rng[k].numel() == g.get_state().numel() for k, g in generators.items()):
        for k, g in generators.items():
            g.set_state(rng[k].cpu())  # generator states are CPU byte tensors
    else:
        log.warning("%s was saved on another kind of device: the env's random streams start afresh", where)
    if "cuda" in rng and device.type == "cuda":
        torch.cuda.set_rng_state(rng["cuda"].cpu(), device)
