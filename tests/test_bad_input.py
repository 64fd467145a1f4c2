"""Bad input, generated: every loader of a file from elsewhere, fed malformed versions of a good file.

Each loader must either accept the input or raise the project's own error (an ``InputError``, or
the standalone deploy controller's ``PolicyFileError``) naming the file, within a time bound; no
other exception, no hang, no code run, and no output file left behind. Hypothesis makes the inputs
(truncations, wrong tokens, NaN and inf, huge values, wrong column counts, unknown keys, binary
garbage, empty files) from a valid file of each kind; ``HYPOTHESIS_PROFILE=long`` tries ten times as many.
"""

from __future__ import annotations

import dataclasses
import io
import json
import os
import pickle
import re
import time
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents.checkpoint import load_checkpoint
from humanoid_rl.deploy.controller import PolicyFileError, WalkController
from humanoid_rl.errors import InputError
from humanoid_rl.motion import load_clip
from humanoid_rl.motion.bvh import export_bvh, import_bvh
from humanoid_rl.motion.deepmimic import import_deepmimic
from humanoid_rl.robot import RobotSpec, load_robot_spec

settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
settings.register_profile("long", parent=settings.get_profile("ci"), max_examples=400)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

SECONDS = 10.0  # the longest any one bad input may take to be refused

NASTY = st.sampled_from(
    ["nan", "inf", "-inf", "1e308", "-1e308", "", "x", "[", "{", "null", "0x1f", "1,2", "\x00", "é"]
)


def _mutate(text: str, data) -> str:
    """One malformed version of ``text``: cut short, a token replaced, a line dropped or doubled, or
    a few bytes of garbage put in."""
    kind = data.draw(st.sampled_from(["truncate", "token", "drop_line", "dup_line", "garbage", "empty", "column"]))
    lines = text.splitlines()
    if kind == "truncate":
        return text[: data.draw(st.integers(0, len(text)))]
    if kind == "empty":
        return ""
    if kind == "garbage":
        at = data.draw(st.integers(0, len(text)))
        junk = data.draw(st.binary(min_size=1, max_size=40)).decode("latin-1")
        return text[:at] + junk + text[at:]
    i = data.draw(st.integers(0, len(lines) - 1))
    if kind == "drop_line":
        return "\n".join(lines[:i] + lines[i + 1 :])
    if kind == "dup_line":
        return "\n".join(lines[: i + 1] + lines[i:])
    tokens = lines[i].split()
    if not tokens:
        return text
    j = data.draw(st.integers(0, len(tokens) - 1))
    if kind == "column":  # one more or one fewer number on the line
        tokens = tokens[:j] + tokens[j + 1 :] if data.draw(st.booleans()) else tokens + ["0.0"]
    else:
        tokens[j] = data.draw(NASTY)
    lines[i] = " ".join(tokens)
    return "\n".join(lines)


def _refused_or_read(what: str, path: Path, load, errors=(InputError,)) -> None:
    """``load(path)`` reads the file or raises one of ``errors`` naming it, in time."""
    t0 = time.perf_counter()
    try:
        out = load(path)
        clip = out[0] if isinstance(out, tuple) else out
        for name in ("root_pos", "root_quat", "joint_pos"):  # what an importer returns is a usable clip
            if hasattr(clip, name):
                assert np.isfinite(getattr(clip, name)).all(), f"{what}: accepted, and its clip's {name} is not finite"
    except errors as e:
        assert path.name in str(e) or str(path) in str(e), f"{what}: the error does not name the file: {e}"
    assert time.perf_counter() - t0 < SECONDS, f"{what}: {time.perf_counter() - t0:.1f} s on one input"


@pytest.fixture(scope="module")
def spec() -> RobotSpec:
    return load_robot_spec("humanoid16")


@given(data=st.data())
def test_the_clip_loader(tmp_path_factory, data):
    good = (PROJECT_ROOT / "clips" / "walk.txt").read_text()
    path = tmp_path_factory.mktemp("clip") / "bad.txt"
    path.write_text(_mutate(good, data), encoding="latin-1")
    _refused_or_read("clip", path, load_clip)


@pytest.fixture(scope="module")
def small_bvh(tmp_path_factory, spec) -> str:
    clip = load_clip(PROJECT_ROOT / "clips" / "walk.txt")
    path = tmp_path_factory.mktemp("bvh") / "walk.bvh"
    short = dataclasses.replace(
        clip, root_pos=clip.root_pos[:6], root_quat=clip.root_quat[:6], joint_pos=clip.joint_pos[:6], loop="none"
    )
    export_bvh(short, spec, path, size=1.5)
    return path.read_text()


@given(data=st.data())
def test_the_bvh_importer(tmp_path_factory, spec, small_bvh, data):
    path = tmp_path_factory.mktemp("bvh") / "bad.bvh"
    path.write_text(_mutate(small_bvh, data), encoding="latin-1")
    _refused_or_read("BVH", path, lambda p: import_bvh(p, spec, contact=False))


def _deepmimic_text() -> str:
    identity = [1.0, 0.0, 0.0, 0.0]
    side = [*identity, 0.0, *identity, *identity, 0.0]
    frame = [1.0 / 30, 0.0, 0.85, 0.0, *identity, *identity, *identity, *side, *side]
    return json.dumps({"Loop": "none", "Frames": [frame, frame, frame]}, indent=1)


@given(data=st.data())
def test_the_deepmimic_importer(tmp_path_factory, spec, data):
    path = tmp_path_factory.mktemp("dm") / "bad.txt"
    path.write_text(_mutate(_deepmimic_text(), data), encoding="latin-1")
    _refused_or_read("DeepMimic", path, lambda p: import_deepmimic(p, spec, contact=False))


ROBOT_YAML = (PROJECT_ROOT / "conf" / "robot" / "humanoid16.yaml").read_text()


@given(data=st.data())
def test_the_robot_yaml(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("robot") / "bad.yaml"
    if data.draw(st.booleans()):
        path.write_text(_mutate(ROBOT_YAML, data), encoding="latin-1")
    else:  # a well-formed yaml with one value of the wrong type or size, or an unknown key
        table = yaml.safe_load(ROBOT_YAML)
        key = data.draw(st.sampled_from(sorted(table) + ["unknown_key"]))
        table[key] = data.draw(
            st.one_of(st.none(), st.floats(allow_nan=True), st.text(max_size=5), st.lists(st.integers(), max_size=3))
        )
        path.write_text(yaml.safe_dump(table))
    _refused_or_read("robot yaml", path, load_robot_spec)


@pytest.fixture(scope="module")
def checkpoint_bytes(tmp_path_factory) -> bytes:
    from humanoid_rl.agents.checkpoint import save_checkpoint

    path = tmp_path_factory.mktemp("ckpt") / "good.pt"
    save_checkpoint(
        path,
        {
            "kind": "policy",
            "actor": {"w": torch.zeros(3)},
            "config": {},
            "robot": "humanoid16",
            "obs_dim": 3,
            "action_dim": 1,
            "iteration": 1,
            "frames": 1,
        },
    )
    return path.read_bytes()


class _Boom:
    def __reduce__(self):  # unpickling this would run code: the loader must refuse it, not run it
        return (os.system, ("touch /tmp/humanoid_rl_pwned",))


@given(data=st.data())
def test_the_checkpoint_loader(tmp_path_factory, checkpoint_bytes, data):
    path = tmp_path_factory.mktemp("ckpt") / "bad.pt"
    kind = data.draw(st.sampled_from(["truncate", "flip", "garbage", "empty", "pickle", "other_tensor"]))
    if kind == "truncate":
        blob = checkpoint_bytes[: data.draw(st.integers(0, len(checkpoint_bytes) - 1))]
    elif kind == "flip":
        at = data.draw(st.integers(0, len(checkpoint_bytes) - 1))
        blob = checkpoint_bytes[:at] + bytes([checkpoint_bytes[at] ^ 0xFF]) + checkpoint_bytes[at + 1 :]
    elif kind == "garbage":
        blob = data.draw(st.binary(max_size=200))
    elif kind == "empty":
        blob = b""
    elif kind == "pickle":
        buf = io.BytesIO()
        torch.save(
            {"format": "humanoid_rl.checkpoint/1", "actor": _Boom()}, buf, pickle_protocol=pickle.HIGHEST_PROTOCOL
        )
        blob = buf.getvalue()
    else:
        buf = io.BytesIO()
        torch.save(torch.zeros(data.draw(st.integers(0, 4))), buf)
        blob = buf.getvalue()
    path.write_bytes(blob)
    _refused_or_read("checkpoint", path, load_checkpoint)
    assert not Path("/tmp/humanoid_rl_pwned").exists()


@pytest.mark.xdist_group("shipped_export")  # one export of the shipped policy for the three
@given(data=st.data())
def test_the_exported_policy(tmp_path_factory, shipped_export, data):
    folder = tmp_path_factory.mktemp("policy")
    (folder / "policy.onnx").write_bytes((shipped_export / "policy.onnx").read_bytes())
    good = (shipped_export / "policy.json").read_text()
    if data.draw(st.booleans()):
        text = _mutate(good, data)
    else:  # valid JSON with one field of the wrong type, or missing
        meta = json.loads(good)
        key = data.draw(st.sampled_from(sorted(meta)))
        if data.draw(st.booleans()):
            del meta[key]
        else:
            meta[key] = data.draw(st.one_of(st.none(), st.floats(allow_nan=True), st.text(max_size=4), st.integers()))
        text = json.dumps(meta)
    (folder / "policy.json").write_text(text, encoding="latin-1")
    _refused_or_read("policy.json", folder / "policy.json", lambda p: WalkController(p.parent), (PolicyFileError,))


@pytest.mark.parametrize(
    "module, argv",
    [
        ("clips", ["check", "{bad}/clip.txt"]),
        ("evaluate", ["checkpoint={bad}/garbage.pt"]),
        ("export", ["checkpoint={bad}/garbage.pt", "out={bad}/out"]),
        ("play", ["checkpoint={bad}/garbage.pt"]),
        ("view", ["checkpoint={bad}/garbage.pt"]),
        ("sim2sim", ["{bad}"]),
    ],
)
def test_each_command_prints_a_bad_file_as_one_line_and_exits_2(tmp_path, capsys, monkeypatch, module, argv):
    import importlib

    (tmp_path / "clip.txt").write_text("# robot: nowhere.urdf\n1 2 3\n")
    (tmp_path / "garbage.pt").write_bytes(b"not a checkpoint")
    (tmp_path / "policy.json").write_text("{")
    main = importlib.import_module(f"humanoid_rl.{module}").main
    args = [a.format(bad=tmp_path) for a in argv]
    monkeypatch.delenv("HUMANOID_RL_TRACEBACK", raising=False)
    with pytest.raises(SystemExit) as e:
        main(args)
    err = capsys.readouterr().err.strip().splitlines()
    assert e.value.code == 2 and len(err) == 1 and err[0].startswith("error: ") and str(tmp_path) in err[0], err
    monkeypatch.setenv("HUMANOID_RL_TRACEBACK", "1")  # for debugging: the error itself, with its traceback
    with pytest.raises(InputError if module != "sim2sim" else PolicyFileError):
        main(args)


def _robot_yaml(tmp_path, **changes) -> Path:
    table = {**yaml.safe_load(ROBOT_YAML), **changes}
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(table))
    return path


@pytest.mark.xdist_group("shipped_export")  # one export of the shipped policy for the three
def test_each_failure_the_property_tests_found_is_refused_by_name(tmp_path, spec, small_bvh, shipped_export):
    """The inputs that once crashed a loader (docs/reliability.md), each refused now with the project's error."""
    bad = tmp_path / "latin1.txt"
    bad.write_bytes("é".encode("latin-1") + (PROJECT_ROOT / "clips" / "walk.txt").read_bytes())
    with pytest.raises(InputError, match=r"latin1.txt: not a clip \(a text file\)"):
        load_clip(bad)  # was UnicodeDecodeError
    yaml_bytes = tmp_path / "latin1.yaml"
    yaml_bytes.write_bytes(b"\x80" + ROBOT_YAML.encode())
    with pytest.raises(InputError, match="latin1.yaml"):
        load_robot_spec(yaml_bytes)  # was UnicodeDecodeError
    with pytest.raises(InputError, match=r"spawn_height must be a finite number > 0, got None"):
        load_robot_spec(_robot_yaml(tmp_path, spawn_height=None))  # was TypeError
    with pytest.raises(InputError, match=r"feet must be a list of link names, got 3"):
        load_robot_spec(_robot_yaml(tmp_path, feet=3))  # was TypeError
    with pytest.raises(InputError, match=r"'stiffness' for joint 'left_hip_yaw' must be a finite number, got nan"):
        load_robot_spec(_robot_yaml(tmp_path, stiffness=float("nan")))  # was accepted
    ragged = tmp_path / "ragged.txt"
    frames = json.loads(_deepmimic_text())["Frames"]
    ragged.write_text(json.dumps({"Loop": "none", "Frames": [frames[0], frames[1][:-3]]}))
    with pytest.raises(InputError, match=r"ragged.txt: 'Frames' must be a list of rows of 44 numbers"):
        import_deepmimic(ragged, spec)  # was numpy's ValueError
    lines = small_bvh.splitlines()
    infinite = tmp_path / "inf.bvh"
    infinite.write_text("\n".join("Frame Time: inf" if ln.startswith("Frame Time") else ln for ln in lines))
    with pytest.raises(InputError, match=r"inf.bvh: 'Frame Time:' must be 0.0001-10 s per frame, found inf"):
        import_bvh(infinite, spec)  # was OverflowError
    hips = tmp_path / "hips.bvh"  # both thighs at the hips' centre: no left from right
    hips.write_text(re.sub(r"(JOINT (?:Left|Right)UpLeg\s*\{\s*OFFSET) [^\n]*", r"\1 0 0 0", small_bvh))
    with pytest.raises(InputError, match=r"hips.bvh: the hips coincide at frame 0"):
        import_bvh(hips, spec, contact=False)  # was a clip of NaN
    meta = json.loads((shipped_export / "policy.json").read_text())
    folder = tmp_path / "policy"
    folder.mkdir()
    (folder / "policy.onnx").write_bytes((shipped_export / "policy.onnx").read_bytes())
    for key, value, message in (
        ("policy_hz", None, r"'policy_hz' must be a number > 0 \[Hz\] \(got 'None'\)"),  # was TypeError
        ("base_link", "nowhere", r"'base_link' must be one of link_names"),  # was ValueError
    ):
        (folder / "policy.json").write_text(json.dumps({**meta, key: value}))
        with pytest.raises(PolicyFileError, match=message):
            WalkController(folder)
    (folder / "policy.json").write_text(json.dumps({k: v for k, v in meta.items() if k != "policy_hz"}))
    with pytest.raises(PolicyFileError, match=r"'policy_hz' must be a number > 0 \[Hz\] \(missing\)"):
        WalkController(folder)  # was KeyError
    from humanoid_rl.sim2sim import MujocoWalk

    (folder / "policy.json").write_text(json.dumps({**meta, "physics": {**meta["physics"], "friction": 1.34e154}}))
    with pytest.raises(PolicyFileError, match=r"'physics.friction' must be a friction coefficient 0-10"):
        MujocoWalk(folder)  # was a robot of NaN after one step
    physics = {k: v for k, v in meta["physics"].items() if k != "terrain"}
    (folder / "policy.json").write_text(json.dumps({**meta, "physics": physics}))
    MujocoWalk(folder, terrain="rough")  # was KeyError; the training terrain's defaults now


SIM2SIM_KEYS = (
    *("description", "feet", "armature", "sole_spheres", "physics"),
    *(f"physics.{k}" for k in ("substeps", "iterations", "ls_iterations", "friction", "terrain")),
    *(f"physics.terrain.{k}" for k in ("size", "height_range", "bump_size")),
)


@pytest.mark.xdist_group("shipped_export")  # one export of the shipped policy for the three
@given(data=st.data())
def test_the_exported_policy_in_mujoco(tmp_path_factory, shipped_export, data):
    """The fields only ``sim2sim`` reads: wrong-typed, missing or out of range, each is refused up front
    by name, or the robot is built and steps."""
    from humanoid_rl.sim2sim import MujocoWalk

    folder = tmp_path_factory.mktemp("policy")
    (folder / "policy.onnx").write_bytes((shipped_export / "policy.onnx").read_bytes())
    meta = json.loads((shipped_export / "policy.json").read_text())
    value = st.one_of(
        st.none(),
        st.floats(allow_nan=True),
        st.integers(-3, 10**9),
        st.text(max_size=4),
        st.lists(st.one_of(st.integers(-2, 5), st.floats(-1, 1)), max_size=5),
    )
    *parents, name = data.draw(st.sampled_from(SIM2SIM_KEYS)).split(".")
    table = meta
    for parent in parents:
        table = table[parent]
    if data.draw(st.booleans()):
        table.pop(name, None)
    else:
        table[name] = data.draw(value)
    (folder / "policy.json").write_text(json.dumps(meta))
    terrain = data.draw(st.sampled_from(["flat", "rough"]))

    def build_and_step(path: Path):
        walk = MujocoWalk(path.parent, terrain=terrain)
        walk.reset(command=(0.8, 0.0), phase=0.0)
        walk.step()
        assert np.isfinite(walk.data.qpos).all()

    _refused_or_read("policy.json", folder / "policy.json", build_and_step, (PolicyFileError, InputError))
