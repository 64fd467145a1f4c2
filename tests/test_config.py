"""The Hydra configs compose and build a simulation; bad keys fail by name."""

from __future__ import annotations

import pytest
import torch

from humanoid_rl.config import compose_config as compose_plain
from humanoid_rl.sim import sim_from_config


def test_default_config_builds_the_rough_randomized_sim():
    cfg = compose_plain(["device=cpu"])
    assert cfg["terrain"]["kind"] == "rough" and cfg["randomization"]["push"]["interval_s"] == 5.0
    sim = sim_from_config(cfg, world_count=3)
    assert sim.world_count == 3 and sim.terrain_cfg.kind == "rough"
    assert sim.cfg.physics_dt == pytest.approx(1 / 240)
    f = sim.friction
    assert ((f >= 0.25) & (f <= 1.75)).all() and f.unique().numel() == 3
    scale = sim.mass_scale
    legs = [sim.body_names.index(n) for n in ("pelvis", "left_thigh", "right_foot")]
    arms = [sim.body_names.index(n) for n in ("left_forearm", "right_hand")]
    assert (scale[:, arms] == 1).all() and ((scale[:, legs] - 1).abs() <= 0.05 + 1e-6).all()
    assert (scale[:, legs] != 1).all()
    sim.reset(torch.ones(3, dtype=torch.bool))
    sim.step()
    assert not sim.invalid.any()


def test_groups_switch_and_overrides_apply():
    cfg = compose_plain(["terrain=flat", "randomization=none", "sim.substeps=8", "robot.action_scale=0.25"])
    assert cfg["terrain"]["kind"] == "flat" and cfg["terrain"]["friction"] == 1.0
    assert not cfg["randomization"]["friction"]["enabled"] and not cfg["randomization"]["push"]["enabled"]
    assert cfg["sim"]["substeps"] == 8 and cfg["robot"]["action_scale"] == 0.25


def test_unknown_keys_fail_with_their_section():
    cfg = compose_plain(["+sim.dtt=0.01"])
    with pytest.raises(ValueError, match=r"'dtt'.*section 'sim'"):
        sim_from_config(cfg, world_count=1, device="cpu")
    from humanoid_rl.envs import env_from_config

    with pytest.raises(ValueError, match=r"'pth'.*section 'clip'"):
        env_from_config(compose_plain(["+clip.pth=clips/walk.txt"]), num_envs=1, device="cpu")
    cfg = compose_plain(["+robot.stifness=3"])
    with pytest.raises(ValueError, match="stifness"):
        sim_from_config(cfg, world_count=1, device="cpu")


def test_a_wrong_key_of_the_env_clip_or_reward_is_named_before_any_world_is_built(monkeypatch):
    """The sections the env reads after its simulator are checked first: the error comes without the
    seconds of building the worlds."""
    import humanoid_rl.envs as envs

    def no_build(*args, **kwargs):
        raise AssertionError("the simulator was built before the config was checked")

    monkeypatch.setattr(envs, "sim_from_config", no_build)
    for overrides, where in (
        (["+env.horizn=3"], r"'horizn'.*section 'env'"),
        (["+clip.pth=clips/walk.txt"], r"'pth'.*section 'clip'"),
        (["clip=family", "clip.family=[]"], "clip.family must be a list"),
        (["+reward.w_imitaton=0.5"], "w_imitaton"),
    ):
        with pytest.raises(ValueError, match=where):
            envs.env_from_config(compose_plain(overrides), num_envs=1, device="cpu")


def test_every_checkpoint_command_takes_the_training_configs_overrides_as_changes():
    """``terrain=flat`` or ``env.command.fixed=...`` means the same in evaluate, play, view and export:
    what training would compose, kept as changes to the checkpoint's config; the command's own keys
    stay its own, and an unknown key is named with where it was looked for."""
    from humanoid_rl.config import compose_command_line

    cfg = compose_command_line(
        [
            "checkpoint=run",
            "seconds=3",
            "terrain=flat",
            "env.command.fixed=[1.0,0.0]",
            "randomization.push.enabled=false",
        ],
        config_name="play",
    )
    assert cfg["checkpoint"] == "run" and cfg["seconds"] == 3 and cfg["width"] == 640
    assert cfg["changes"]["terrain"] == compose_plain(["terrain=flat"])["terrain"]
    assert cfg["changes"]["env"] == {"command": {"fixed": [1.0, 0.0]}}
    assert cfg["changes"]["randomization"] == {"push": {"enabled": False}}
    ev = compose_command_line(["checkpoint=run", "eval.episodes=3", "device=cpu"], config_name="evaluate")
    assert ev["eval"]["episodes"] == 3 and ev["device"] == "cpu" and ev["changes"] == {}
    for name in ("evaluate", "play", "view", "export"):
        with pytest.raises(ValueError, match=r"unknown key 'terrian'.*training config's sections"):
            compose_command_line(["terrian=flat"], config_name=name)


def test_a_composition_is_made_once_and_made_anew_when_a_config_file_changes(tmp_path, monkeypatch):
    import shutil

    import humanoid_rl.config as config

    conf = tmp_path / "conf"
    shutil.copytree(config.CONFIG_DIR, conf)
    monkeypatch.setattr(config, "CONFIG_DIR", conf)
    monkeypatch.setenv("HUMANOID_RL_CONFIG_CACHE", str(tmp_path / "kept"))
    first = compose_plain(["train.lr=0.002"])
    first["train"]["lr"] = -1.0  # a caller's changes stay its own
    again = compose_plain(["train.lr=0.002"])
    assert again["train"]["lr"] == 0.002 and again == {**first, "train": {**first["train"], "lr": 0.002}}
    assert config._composed.cache_info().hits >= 1
    yaml = conf / "train" / "default.yaml"
    yaml.write_text(yaml.read_text().replace("steps_per_env: 24", "steps_per_env: 12"))
    assert compose_plain(["train.lr=0.002"])["train"]["steps_per_env"] == 12


def test_a_composition_is_read_back_from_disk_by_the_next_process(tmp_path, monkeypatch):
    """A process that composes what an earlier one composed reads it back from the cache folder
    (here the in-process cache is emptied, as in a new process), without Hydra; a changed config
    file composes anew; a damaged cache file is composed again and replaced; an empty
    ``HUMANOID_RL_CONFIG_CACHE`` keeps nothing on disk."""
    import json
    import shutil

    import humanoid_rl.config as config

    conf, kept = tmp_path / "conf", tmp_path / "kept"
    shutil.copytree(config.CONFIG_DIR, conf)
    monkeypatch.setattr(config, "CONFIG_DIR", conf)
    monkeypatch.setenv("HUMANOID_RL_CONFIG_CACHE", str(kept))
    hydra_runs, real = [], config._compose_with_hydra
    monkeypatch.setattr(config, "_compose_with_hydra", lambda *a: hydra_runs.append(a) or real(*a))
    first = compose_plain(["train.lr=0.002", "robot=g1"])
    (stored,) = kept.glob("*.json")
    assert json.loads(stored.read_text()) == first and first["train"]["lr"] == 0.002
    config._composed.cache_clear()
    assert compose_plain(["train.lr=0.002", "robot=g1"]) == first and len(hydra_runs) == 1
    yaml = conf / "train" / "default.yaml"
    original = yaml.read_text()
    yaml.write_text(original.replace("steps_per_env: 24", "steps_per_env: 12"))
    assert compose_plain(["train.lr=0.002", "robot=g1"])["train"]["steps_per_env"] == 12 and len(hydra_runs) == 2
    yaml.write_text(original)  # the first files again: the first composition's key
    stored.write_text('{"train": ')  # half a file
    config._composed.cache_clear()
    assert compose_plain(["train.lr=0.002", "robot=g1"]) == first and len(hydra_runs) == 3
    assert json.loads(stored.read_text()) == first  # written whole again
    monkeypatch.setenv("HUMANOID_RL_CONFIG_CACHE", "")
    shutil.rmtree(kept)
    compose_plain(["seed=7"])
    assert not kept.exists() and len(hydra_runs) == 4
