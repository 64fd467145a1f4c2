"""Training on the CPU Warp device: experiments, tiny PPO/VPG runs, checkpoints, resume, sweeps,
and data-parallel training with two gloo processes."""

from __future__ import annotations

import logging
import math
import os
import socket
from pathlib import Path

import pytest
import torch
import torch.multiprocessing as mp
import yaml
from conftest import run_entry_point

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.agents import CheckpointError, Trainer, load_checkpoint
from humanoid_rl.agents.checkpoint import check_compatible, save_checkpoint
from humanoid_rl.config import compose_config
from humanoid_rl.envs import make_env
from humanoid_rl.envs.training import TRAIN_INFO_KEYS
from humanoid_rl.train import main as train_main

EXPERIMENTS = {
    "ppo": ("ppo", "paper"),
    "vpg": ("vpg", "paper"),
    "ppo_alive": ("ppo", "alive"),
    "vpg_alive": ("vpg", "alive"),
}

# a few worlds, short iterations, small networks (conf/size/tiny.yaml), on rough ground with two epochs:
# seconds per iteration on two cores. The heightfield is sampled at its bump grid (the same bumps; a
# sixteenth of the default's samples), which builds in half the time: these tests check the pipeline.
TINY = ["device=cpu", "+size=tiny", "terrain=rough", "terrain.resolution=0.4", "algo.epochs=2"]


class RunsCode:
    """Unpickling this calls a function: what weights_only loading must refuse."""

    def __reduce__(self):
        return (print, ("this ran while loading a checkpoint",))


def tiny_cfg(*overrides: str) -> dict:
    return compose_config([*TINY, *overrides])


@pytest.fixture(scope="module")
def compiled_kernels() -> None:
    """Steps the tiny training env in this process, so that Warp's kernel cache holds its kernels
    before a test starts processes of its own that train it: on an empty cache each new process
    would compile the same kernels at the same time."""
    env = make_env(num_envs=4, device="cpu", overrides=TINY)  # TINY trains on the CPU
    env.rollout(2)
    env.close()


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
def test_every_experiment_composes(name):
    algo, reward = EXPERIMENTS[name]
    cfg = compose_config([f"+experiment={name}"] + (["reward.w_imitation=0.3"] if reward == "paper" else []))
    assert (cfg["algo"]["name"], cfg["reward"]["kind"], cfg["experiment_name"]) == (algo, reward, name)
    if reward == "paper":  # w_C follows w_I; the alive reward r' has no weights
        assert cfg["reward"]["w_command"] == pytest.approx(0.7)
    for key in ("device", "seed"):
        assert key in cfg
    assert {"num_envs"} <= set(cfg["env"]) and {"max_iterations", "resume"} <= set(cfg["train"])


def test_line_search_experiment_is_a_multirun_over_w_imitation():
    cfg = compose_config(["+experiment=ppo_line_search"], return_hydra_config=True)
    assert str(cfg["hydra"]["mode"]).endswith("MULTIRUN")
    assert cfg["hydra"]["sweeper"]["params"]["reward.w_imitation"] == "0.1,0.3,0.5,0.7,0.9"
    assert "joblib" in cfg["hydra"]["launcher"]["_target_"].lower()


def test_unknown_train_key_is_named():
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['epochz'\] in config section 'train'"):
        Trainer(tiny_cfg("+train.epochz=3"), "/tmp/unused")


@pytest.fixture(scope="module")
def ppo_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("ppo")
    trainer = Trainer(tiny_cfg("+experiment=ppo", "train.max_iterations=2", "train.checkpoint_every=1"), run)
    metrics = trainer.train()
    return run, trainer, metrics


def test_ppo_run_completes_with_finite_losses_and_writes_logs_and_checkpoints(ppo_run):
    run, trainer, m = ppo_run
    assert trainer.progress.iteration == 2 and trainer.progress.frames == 2 * 4 * 8
    for k in (
        "loss/actor",
        "loss/critic",
        "policy/kl",
        "policy/entropy",
        "policy/clip_fraction",
        "critic/explained_variance",
    ):
        assert torch.isfinite(torch.tensor(m[k])), k
    assert m["perf/env_steps_per_s"] > 0 and m["perf/collect_s"] > 0 and m["perf/update_s"] > 0
    assert {"reward/mean", "reward/joint_pos", "reward/command", "episode/length_s", "episode/fall_rate"} <= set(m)
    for name in ("last.pt", "best.pt", "iter_000001.pt", "iter_000002.pt"):
        assert (run / "checkpoints" / name).is_file(), name
    assert list((run / "tensorboard").glob("events.out.tfevents.*"))
    rows = (run / "csv" / "scalars" / "loss" / "critic.csv").read_text().split()
    assert [r.split(",")[0] for r in rows] == ["1", "2"]
    assert yaml.safe_load((run / "config.yaml").read_text())["algo"]["name"] == "ppo"
    assert not list((run / "checkpoints").glob("*.tmp"))  # atomic writes leave no temporaries


def test_the_training_batch_keeps_only_the_info_the_trainer_reads(ppo_run):
    # the reward is computed from the whole info first; the rest is dropped before the collector copies it
    _, trainer, m = ppo_run
    td = trainer.env.rollout(3)
    assert set(td["next", "info"].keys()) == set(TRAIN_INFO_KEYS)
    assert (td["next", "reward_terms", "joint_pos"] > 0).all() and (td["next", "reward"] > 0).all()
    assert math.isfinite(m["info/velocity_error"]) and math.isfinite(m["info/heading_error_abs"])


def test_a_new_run_refuses_a_directory_with_checkpoints(ppo_run):
    run, _, _ = ppo_run
    before = (run / "checkpoints" / "best.pt").read_bytes()
    with pytest.raises(FileExistsError, match=r"already holds checkpoints: pass train.resume="):
        Trainer(tiny_cfg("+experiment=ppo"), run)
    assert (run / "checkpoints" / "best.pt").read_bytes() == before


@pytest.mark.parametrize("experiment", ["ppo", "vpg"])
def test_adaptive_learning_rate_follows_the_kl_and_resumes(experiment, tmp_path):
    def run(desired_kl, where, *extra):
        over = [f"+experiment={experiment}", "train.lr_schedule=adaptive", f"train.desired_kl={desired_kl}", *extra]
        trainer = Trainer(tiny_cfg(*over), where)
        return trainer, trainer.train()

    # a KL target no step can miss by less than 2x: 8 actor steps (2 iterations x 2 epochs x 2
    # minibatches) multiply the rate by 1.5 (the first step of an iteration, where the policy is
    # still the collecting one: KL 0) or divide it by 1.5 (every later step)
    trainer, m = run(1e-7, tmp_path / "low", "train.max_iterations=2")
    assert m["train/lr"] == pytest.approx(1e-3 * 1.5**2 / 1.5**6)
    assert all(
        g["lr"] == m["train/lr"]
        for o in (trainer.policy_update.actor_optim, trainer.policy_update.critic_optim)
        for g in o.param_groups
    )
    _, high = run(100.0, tmp_path / "high", "train.max_iterations=2")
    assert high["train/lr"] == pytest.approx(1e-2)  # 1e-3 x 1.5^8, capped at 1e-2
    resumed = Trainer(
        tiny_cfg(
            f"+experiment={experiment}",
            "train.max_iterations=3",
            "train.lr_schedule=adaptive",
            f"train.resume={tmp_path / 'low'}",
        ),
        tmp_path / "unused",
    )
    assert resumed.policy_update.actor_optim.param_groups[0]["lr"] == pytest.approx(m["train/lr"])
    # the rate lives in one device tensor both optimizers read; the checkpoint holds it as a float
    groups = resumed.policy_update.actor_optim.param_groups + resumed.policy_update.critic_optim.param_groups
    assert (
        all(g["lr"] is resumed.policy_update.lr for g in groups) and resumed.policy_update.lr.device == resumed.device
    )
    saved = load_checkpoint(tmp_path / "low")
    assert isinstance(saved["actor_optim"]["param_groups"][0]["lr"], float) and saved["schedulers"] == []


def test_the_collector_can_run_a_compiled_policy(tmp_path):
    import torch._dynamo

    torch._dynamo.reset()
    torch._dynamo.utils.counters.clear()
    trainer = Trainer(tiny_cfg("+experiment=ppo", "train.max_iterations=1", "train.compile_policy=true"), tmp_path)
    m = trainer.train()
    assert torch._dynamo.utils.counters["stats"]["unique_graphs"] > 0  # the actor went through torch.compile
    assert math.isfinite(m["loss/actor"]) and math.isfinite(m["loss/critic"])
    with pytest.raises(ValueError, match=r"train.cudagraph_policy=true needs a CUDA device; this run is on cpu"):
        Trainer(tiny_cfg("+experiment=ppo", "train.cudagraph_policy=true"), tmp_path / "cg")


@pytest.mark.duration(40)
def test_the_compiled_update_computes_the_eager_losses_gradients_and_kl(tmp_path):
    """train.compile_update: the losses and the KL go through torch.compile; same values and
    gradients as eager on one minibatch (policy moved off the collecting one, so the KL is not 0),
    and a training iteration runs with them."""
    import torch._dynamo

    from humanoid_rl.agents.losses import compute_advantage, critic_loss
    from humanoid_rl.agents.runner import make_collector
    from humanoid_rl.agents.update import UPDATE_KEYS

    torch._dynamo.reset()
    trainer = Trainer(tiny_cfg("+experiment=ppo", "train.max_iterations=1", "train.compile_update=true"), tmp_path)
    # a batch from the training collector, made before anything is compiled, as in training: making
    # it registers the parameters' type with tensordict, a state the compiled graphs guard on
    collector = make_collector(
        trainer.env, trainer.actor, trainer.frames_per_batch, device=trainer.device, train=trainer.tcfg
    )
    batch = next(iter(collector))
    collector.shutdown()
    with torch.no_grad():
        batch.set(("next", "observation"), torch.nan_to_num(batch.get(("next", "observation"))))
        compute_advantage(trainer.algo, trainer.policy_update.estimator, batch)
        for p in trainer.policy_update.actor_params:
            p.add_(0.01 * torch.randn_like(p))
    update = trainer.policy_update  # a minibatch as the update draws it: training then reuses the compiled graphs
    update.buffer.extend(batch.reshape(-1).select(*UPDATE_KEYS))
    mb = update.buffer.sample()
    pairs = {
        "actor": (
            trainer.policy_update.actor_loss,
            trainer.policy_update.loss_module,
            "loss_objective",
            trainer.policy_update.actor_params,
        ),
        "critic": (
            trainer.policy_update.critic_loss,
            lambda b: critic_loss(trainer.policy_update.loss_module, b),
            "loss_critic",
            trainer.policy_update.critic_params,
        ),
    }
    for name, (compiled, eager, key, params) in pairs.items():
        got = []
        for fn in (eager, compiled):
            for p in params:
                p.grad = None
            loss = fn(mb.clone())[key]
            loss.backward()
            got.append((loss.detach(), [p.grad.clone() for p in params]))
        torch.testing.assert_close(got[1][0], got[0][0], rtol=1e-4, atol=1e-6, msg=lambda m, name=name: f"{name}: {m}")
        for ge, gc in zip(got[0][1], got[1][1], strict=True):  # fused kernels sum in another order: relative norms
            assert (gc - ge).norm() <= 1e-4 * ge.norm() + 1e-8, (name, (gc - ge).norm().item(), ge.norm().item())
    with torch.no_grad():
        kl_c, kl_e = trainer.policy_update.kl(mb.clone()), trainer.policy_update.policy_kl(mb.clone())
    assert kl_e > 0
    torch.testing.assert_close(kl_c, kl_e, rtol=1e-4, atol=1e-7)
    graphs = torch._dynamo.utils.counters["stats"]["unique_graphs"]
    assert graphs > 0
    m = trainer.train()
    assert (
        math.isfinite(m["loss/actor"])
        and math.isfinite(m["loss/critic"])
        and trainer.policy_update.skipped_updates == 0
    )
    assert torch._dynamo.utils.counters["stats"]["unique_graphs"] == graphs  # training compiled nothing more


def test_max_minutes_stops_after_the_iteration_that_passes_it(tmp_path, caplog):
    with caplog.at_level(logging.INFO, logger="humanoid_rl.train"):
        trainer = Trainer(tiny_cfg("+experiment=ppo", "train.max_iterations=50", "train.max_minutes=0.0001"), tmp_path)
        m = trainer.train()
    assert trainer.progress.iteration == 1 and m["train/minutes"] > 0
    assert any("train.max_minutes=0.0001 reached" in r.message for r in caplog.records)
    assert load_checkpoint(tmp_path)["progress"]["train_seconds"] == pytest.approx(60 * m["train/minutes"])
    with pytest.raises(ValueError, match="train.max_minutes must be > 0"):
        Trainer(tiny_cfg("+experiment=ppo", "train.max_minutes=0"), tmp_path / "r")


def test_vpg_run_completes_with_finite_losses(tmp_path):
    trainer = Trainer(tiny_cfg("+experiment=vpg_alive", "train.max_iterations=2"), tmp_path)
    m = trainer.train()
    assert trainer.policy_update.loss_module.__class__.__name__ == "ReinforceLoss"
    assert torch.isfinite(torch.tensor([m["loss/actor"], m["loss/critic"]])).all()
    assert m["reward/mean"] <= 1.0 and set(k for k in m if k.startswith("reward/")) == {"reward/mean", "reward/alive"}
    ckpt = load_checkpoint(tmp_path)
    assert ckpt["algo"] == "vpg" and ckpt["iteration"] == 2


def test_resume_continues_from_the_saved_iteration(ppo_run, caplog):
    run, first, _ = ppo_run
    saved = load_checkpoint(run / "checkpoints" / "last.pt")
    with caplog.at_level(logging.INFO, logger="humanoid_rl.train"):
        trainer = Trainer(
            tiny_cfg("+experiment=ppo", "train.max_iterations=3", f"train.resume={run}"), "/tmp/unused-run-dir"
        )
        assert trainer.progress.iteration == 2 and trainer.run_dir == run
        for k, v in saved["actor"].items():  # weights, optimizer, normalizer and RNG came back
            torch.testing.assert_close(trainer.actor.state_dict()[k], v)
        assert (
            trainer.policy_update.actor_optim.state_dict()["state"][0]["step"]
            == saved["actor_optim"]["state"][0]["step"]
        )
        assert torch.equal(trainer.base_env.generator.get_state(), saved["rng"]["env"])
        trainer.train()
    assert trainer.progress.iteration == 3
    assert any("resumed from" in r.message and "at iteration 2" in r.message for r in caplog.records)
    rows = (run / "csv" / "scalars" / "loss" / "critic.csv").read_text().split()
    assert [r.split(",")[0] for r in rows] == ["1", "2", "3"]
    assert load_checkpoint(run)["iteration"] == 3
    assert yaml.safe_load((run / "config.yaml").read_text())["train"]["max_iterations"] == 2  # kept
    assert yaml.safe_load((run / "config_resumed_at_2.yaml").read_text())["train"]["max_iterations"] == 3
    assert "resumed from" in (run / "train.log").read_text()


def test_resume_auto_takes_last_pt_over_a_best_pt_of_the_same_iteration(ppo_run, tmp_path):
    """best.pt is written before the iteration's walking test and last.pt after it: at the same
    iteration, last.pt holds the whole record of the run."""
    import shutil

    from humanoid_rl.agents.checkpoint import newest_checkpoint

    run, _, _ = ppo_run
    for name in ("best.pt", "last.pt"):
        shutil.copy(run / "checkpoints" / "last.pt", tmp_path / name)
    assert newest_checkpoint(tmp_path) == str(tmp_path / "last.pt")
    (tmp_path / "last.pt").unlink()
    assert newest_checkpoint(tmp_path) == str(tmp_path / "best.pt")  # a run killed before its last.pt


def test_a_run_continued_in_its_own_directory_logs_each_line_once(ppo_run, tmp_path):
    """Under Hydra the job log is already <run>/train.log: resuming there must not add a second writer."""
    import shutil

    run = tmp_path / "run"
    shutil.copytree(ppo_run[0], run)
    it = load_checkpoint(run / "checkpoints" / "last.pt")["iteration"]
    hydra_like = logging.FileHandler(run / "train.log")  # what Hydra's job logging installs
    root, level = logging.getLogger(), logging.getLogger().level
    root.addHandler(hydra_like)
    root.setLevel(logging.INFO)  # as Hydra's job logging sets it
    try:
        before = (run / "train.log").read_text()
        Trainer(tiny_cfg("+experiment=ppo", f"train.max_iterations={it + 1}", "train.resume=auto"), run).train()
    finally:
        root.removeHandler(hydra_like)
        root.setLevel(level)
        hydra_like.close()
    added = (run / "train.log").read_text()[len(before) :].splitlines()
    resumed = [line for line in added if "resumed from" in line]
    assert len(resumed) == 1, added


def test_a_run_started_from_a_policy_checkpoint_keeps_its_actor_while_the_critic_warms_up(ppo_run, tmp_path, caplog):
    """train.init_policy: the actor and the normalization come from the (policy-only) checkpoint,
    the critic and progress start fresh; during train.critic_warmup only the critic changes."""
    from humanoid_rl.agents.checkpoint import save_policy_checkpoint

    run, _, _ = ppo_run
    policy = save_policy_checkpoint(run / "checkpoints" / "last.pt", tmp_path / "policy.pt")
    src = load_checkpoint(policy)
    with caplog.at_level(logging.INFO, logger="humanoid_rl.train"):
        trainer = Trainer(
            tiny_cfg(
                "+experiment=ppo", "train.max_iterations=2", f"train.init_policy={policy}", "train.critic_warmup=1"
            ),
            tmp_path / "r",
        )
    assert trainer.progress.iteration == 0 and trainer.progress.frames == 0
    assert any("critic and optimizers start fresh" in r.message for r in caplog.records)
    for k, v in src["actor"].items():
        torch.testing.assert_close(trainer.actor.state_dict()[k], v)
    for k, v in src["obs_norm"].items():
        torch.testing.assert_close(trainer.obs_norm().state_dict()[k], v)
    critic0 = {k: v.clone() for k, v in trainer.critic.state_dict().items()}
    trainer.max_iterations = 1
    trainer.train()  # iteration 1: the warm-up, critic only
    for k, v in src["actor"].items():
        torch.testing.assert_close(trainer.actor.state_dict()[k], v)
    assert any(not torch.equal(critic0[k], v) for k, v in trainer.critic.state_dict().items())
    trainer.max_iterations = 2
    trainer.train()  # iteration 2: both learn
    assert any(not torch.equal(src["actor"][k], v) for k, v in trainer.actor.state_dict().items())
    # a run that continues resumes its own checkpoint, not the initial policy
    again = Trainer(
        tiny_cfg("+experiment=ppo", "train.max_iterations=3", f"train.init_policy={policy}", "train.resume=auto"),
        tmp_path / "r",
    )
    assert again.progress.iteration == 2
    with pytest.raises(
        CheckpointError, match=r"train.init_policy: checkpoint .*policy.pt does not fit this run's actor"
    ):
        Trainer(tiny_cfg("+experiment=ppo", "agent.actor_hidden=[16]", f"train.init_policy={policy}"), tmp_path / "r2")
    with pytest.raises(CheckpointError, match=r"no such file"):
        Trainer(tiny_cfg("+experiment=ppo", f"train.init_policy={tmp_path / 'missing.pt'}"), tmp_path / "r3")


def test_a_checkpoint_saved_with_unfused_adam_resumes_with_the_fused_one(ppo_run, tmp_path):
    run, _, _ = ppo_run
    old = load_checkpoint(run / "checkpoints" / "last.pt")
    old = {k: v for k, v in old.items() if k not in ("format", "path")}
    for key in ("actor_optim", "critic_optim"):  # as written before the optimizers were fused
        for group in old[key]["param_groups"]:
            group.update(fused=None, foreach=None)
    save_checkpoint(tmp_path / "old.pt", old)
    it = old["iteration"]  # the module's run may have been continued by an earlier test
    trainer = Trainer(
        tiny_cfg("+experiment=ppo", f"train.max_iterations={it + 1}", f"train.resume={tmp_path / 'old.pt'}"),
        tmp_path / "r",
    )
    groups = trainer.policy_update.actor_optim.param_groups + trainer.policy_update.critic_optim.param_groups
    assert all(g["fused"] is True and g["foreach"] is None for g in groups)
    assert trainer.policy_update.actor_optim.state_dict()["state"][0]["step"] == old["actor_optim"]["state"][0]["step"]
    trainer.train()  # and it steps
    assert trainer.progress.iteration == it + 1


def test_a_checkpoint_from_another_kind_of_device_resumes_with_new_env_streams(ppo_run, tmp_path, caplog):
    run, _, _ = ppo_run
    ckpt = load_checkpoint(run / "checkpoints" / "last.pt")
    ckpt = {k: v for k, v in ckpt.items() if k not in ("format", "path")}
    # a CUDA generator's state is 16 bytes (seed and offset), a CPU one's 5,056
    ckpt["rng"] = {**ckpt["rng"], "env": torch.zeros(16, dtype=torch.uint8), "sim": torch.zeros(16, dtype=torch.uint8)}
    save_checkpoint(tmp_path / "gpu.pt", ckpt)
    it = ckpt["iteration"]
    with caplog.at_level(logging.WARNING, logger="humanoid_rl.train"):
        trainer = Trainer(
            tiny_cfg("+experiment=ppo", f"train.max_iterations={it + 1}", f"train.resume={tmp_path / 'gpu.pt'}"),
            tmp_path / "r",
        )
    assert trainer.progress.iteration == it
    assert any("another kind of device" in r.message for r in caplog.records)
    trainer.train()
    assert trainer.progress.iteration == it + 1


def test_a_run_continued_from_its_last_checkpoint_alone_is_tested_on_it(ppo_run, tmp_path):
    """Only last.pt was carried to the new machine: the entry point's walking test takes it."""
    run, _, _ = ppo_run
    (tmp_path / "checkpoints").mkdir()
    (tmp_path / "checkpoints" / "last.pt").write_bytes((run / "checkpoints" / "last.pt").read_bytes())
    it = load_checkpoint(tmp_path)["iteration"]
    run_entry_point(
        train_main,
        "+experiment=ppo",
        *TINY,
        f"train.max_iterations={it}",
        "train.evaluate=true",
        "eval.episodes=2",
        "eval.seconds=1.0",
        f"hydra.run.dir={tmp_path}",
        "train.resume=auto",
    )
    assert "the walking test takes last.pt" in (tmp_path / "train.log").read_text()
    metrics = yaml.safe_load((tmp_path / "eval" / "metrics.json").read_text())
    assert metrics["checkpoint"].endswith("last.pt") and metrics["iteration"] == it


@pytest.mark.duration(25)
def test_the_walking_test_during_training_records_when_the_run_first_walks(tmp_path):
    """train.walk_test_every through the entry point: the current actor takes the walking test
    (eval.*) every N iterations. Started from the shipped policy with the actor held during the
    critic warm-up, the first test passes: logged under walk/, kept as the time to walk in the
    log and the checkpoint, saved as walking.pt. Loose criteria on 4 episodes of 2 s (the velocity
    error from 1 s on): this checks the mechanism (a wrong observation normalization would fall
    everywhere), not the policy."""
    run_entry_point(
        train_main,
        "+experiment=ppo",
        "device=cpu",
        "sim.ground_contact=feet",  # the cheaper rough ground (docs/performance.md): half the cost a step
        "terrain.resolution=0.4",
        "env.num_envs=4",
        "train.steps_per_env=8",
        "train.progress=false",
        "algo.minibatches=2",
        "algo.epochs=1",
        "train.max_iterations=2",
        "train.walk_test_every=1",
        f"train.init_policy={PROJECT_ROOT / 'pretrained' / 'ppo_walk.pt'}",
        "train.critic_warmup=2",
        "eval.episodes=4",
        "eval.seconds=2.0",
        "eval.criteria.settle_s=1.0",
        "eval.criteria.max_fall_rate=0.5",
        "eval.criteria.max_velocity_error=0.5",
        "eval.criteria.max_heading_error_deg=30",
        f"hydra.run.dir={tmp_path}",
    )
    log = (tmp_path / "train.log").read_text()
    assert "walking test at iteration 1: WALKING" in log and "walking test at iteration 2: WALKING" in log, log[-3000:]
    assert "time to walk: the walking test was first passed at iteration 1, 32 frames" in log
    rows = (tmp_path / "csv" / "scalars" / "walk" / "passed.csv").read_text().split()
    assert [r.split(",")[:2] for r in rows] == [["1", "1.0"], ["2", "1.0"]]
    fall = [
        float(r.split(",")[1]) for r in (tmp_path / "csv" / "scalars" / "walk" / "fall_rate.csv").read_text().split()
    ]
    assert all(0.0 <= f <= 0.5 for f in fall)
    assert load_checkpoint(tmp_path / "checkpoints" / "walking.pt")["iteration"] == 2
    assert load_checkpoint(tmp_path)["progress"]["first_walking"]["iteration"] == 1
    # the second test, in the env the first one used, is the test `evaluate` runs on that checkpoint
    from humanoid_rl.evaluate import evaluate

    cfg = yaml.safe_load((tmp_path / "config.yaml").read_text())
    walking = str(tmp_path / "checkpoints" / "walking.pt")
    again = evaluate(walking, device="cpu", eval_cfg=cfg["eval"], output=tmp_path / "ev")
    for key in ("fall_rate", "velocity_error", "heading_error_deg"):
        logged = (tmp_path / "csv" / "scalars" / "walk" / f"{key}.csv").read_text().split()[1].split(",")[1]
        assert float(logged) == pytest.approx(again[key], rel=1e-5), (key, logged, again[key])


def test_corrupt_foreign_and_mismatched_checkpoints_give_clear_errors(ppo_run, tmp_path):
    run, trainer, _ = ppo_run
    good = run / "checkpoints" / "best.pt"
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint at all")
    with pytest.raises(CheckpointError, match=r"garbage\.pt cannot be read .*corrupt"):
        load_checkpoint(garbage)
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(good.read_bytes()[:2000])
    with pytest.raises(CheckpointError, match="truncated.pt cannot be read"):
        load_checkpoint(truncated)
    pickled = tmp_path / "code.pt"  # an object whose unpickling would run code is refused
    torch.save({"format": "humanoid_rl.checkpoint/1", "x": RunsCode()}, pickled)
    with pytest.raises(CheckpointError, match="code.pt cannot be read"):
        load_checkpoint(pickled)
    with pytest.raises(CheckpointError, match="no such file"):
        load_checkpoint(tmp_path / "missing.pt")
    ckpt = load_checkpoint(good)
    other = {**ckpt["robot"], "name": "other", "joint_names": list(reversed(ckpt["robot"]["joint_names"]))}
    with pytest.raises(CheckpointError, match=r"made for robot 'humanoid16' .* this run's robot 'other'"):
        check_compatible(ckpt, robot=other, obs_dim=ckpt["obs_dim"], action_dim=ckpt["action_dim"], algo="ppo")
    with pytest.raises(CheckpointError, match="observation/action sizes 377/16"):
        check_compatible(ckpt, robot=ckpt["robot"], obs_dim=400, action_dim=16, algo="ppo")
    with pytest.raises(CheckpointError, match="trained with algo 'ppo'; this run uses 'vpg'"):
        Trainer(tiny_cfg("+experiment=vpg", f"train.resume={good}"), tmp_path / "r")
    foreign = {k: v for k, v in ckpt.items() if k not in ("format", "path")}
    foreign["robot"] = other
    save_checkpoint(tmp_path / "foreign.pt", foreign)
    with pytest.raises(CheckpointError, match="made for robot"):
        Trainer(tiny_cfg("+experiment=ppo", f"train.resume={tmp_path / 'foreign.pt'}"), tmp_path / "r2")


def test_a_non_finite_gradient_skips_the_step_and_is_counted(ppo_run):
    _, trainer, _ = ppo_run
    before = [p.detach().clone() for p in trainer.policy_update.actor_params]
    skipped = trainer.policy_update.skipped_updates
    from tensordict import TensorDict

    state = {
        k: v.clone() for k, v in trainer.policy_update.actor_optim.state[trainer.policy_update.actor_params[0]].items()
    }
    bad = trainer.policy_update.actor_params[0].sum() * float("nan")
    trainer.policy_update.step(TensorDict({"loss_objective": bad}, []), "actor")
    assert trainer.policy_update.skipped_updates == skipped + 1
    assert all(torch.equal(a, b) for a, b in zip(before, trainer.policy_update.actor_params, strict=True))
    after = trainer.policy_update.actor_optim.state[
        trainer.policy_update.actor_params[0]
    ]  # Adam's moments and step count too
    assert all(torch.equal(v, after[k]) for k, v in state.items()), (state["step"], after["step"])
    good = trainer.policy_update.actor_params[0].sum()  # and the next finite step is taken
    trainer.policy_update.step(TensorDict({"loss_objective": good}, []), "actor")
    assert trainer.policy_update.skipped_updates == skipped + 1 and not torch.equal(
        before[0], trainer.policy_update.actor_params[0]
    )


@pytest.mark.parametrize("coeff", [0.0, 0.01])
def test_the_ppo_loss_has_an_entropy_term_only_with_a_coefficient(ppo_run, coeff):
    """At coefficient 0 the term adds nothing but a host sync per actor step (TorchRL's finiteness check)."""
    from dataclasses import replace

    from humanoid_rl.agents.losses import make_loss

    _, trainer, _ = ppo_run
    loss, _ = make_loss(replace(trainer.algo, entropy_coeff=coeff), trainer.actor, trainer.critic)
    with torch.no_grad():
        batch = trainer.env.rollout(4, trainer.actor, break_when_any_done=False)
        trainer.policy_update.estimator(batch)
    out = loss(batch.reshape(-1))
    assert ("loss_entropy" in out.keys()) == (coeff > 0) and torch.isfinite(out["loss_objective"])


@pytest.mark.parametrize("experiment", ["ppo", "vpg"])
def test_the_critic_phase_loss_equals_the_loss_modules_critic_entry(experiment, tmp_path):
    """The critic-first update's critic phase skips the actor pass; value and gradient must not change."""
    from humanoid_rl.agents.losses import CRITIC_LOSS_KEYS, compute_advantage, critic_loss

    trainer = Trainer(tiny_cfg(f"+experiment={experiment}", "env.episode_s=0.2"), tmp_path / "run")
    with torch.no_grad():
        batch = trainer.env.rollout(30, trainer.actor, break_when_any_done=False)
    assert batch["next", "done"].any()  # a batch with resets, as in training
    # as the trainer's update does: under auto-reset a done step's next observation is NaN
    batch.set(("next", "observation"), torch.nan_to_num(batch.get(("next", "observation"))))
    compute_advantage(trainer.algo, trainer.policy_update.estimator, batch)
    flat = batch.reshape(-1)
    assert torch.isfinite(flat["value_target"]).all()
    full = trainer.policy_update.loss_module(flat.clone())
    (key,) = [k for k in full.keys() if k in CRITIC_LOSS_KEYS]
    alone = critic_loss(trainer.policy_update.loss_module, flat.clone())
    assert list(alone.keys()) == [key]
    torch.testing.assert_close(alone[key], full[key], rtol=1e-6, atol=0)
    grads = []
    for losses in (full, alone):
        trainer.policy_update.critic_optim.zero_grad(set_to_none=True)
        losses[key].backward()
        grads.append([p.grad.clone() for p in trainer.policy_update.critic_params])
    for a, b in zip(*grads, strict=True):
        torch.testing.assert_close(a, b, rtol=1e-6, atol=1e-9)
    assert any(g.abs().sum() > 0 for g in grads[0])


@pytest.mark.duration(80)
def test_line_search_sweep_runs_one_job_per_value_resumes_each_and_writes_the_table_and_plot(
    tmp_path, compiled_kernels
):
    """The w_I line search as users run it: a Hydra multirun over reward.w_imitation, two jobs at a
    time through the joblib launcher (here training only). Run again with train.resume=auto, each job
    goes on where it stopped (here one job after the other, in this process) and runs its walking
    test; after each run results.md and the plot sum up the jobs."""

    def sweep(*extra):
        run_entry_point(
            train_main,
            "+experiment=ppo_line_search",
            "reward.w_imitation=0.2,0.8",
            *TINY,
            "eval.episodes=2",
            "eval.seconds=1.0",
            "eval.criteria.settle_s=0.5",
            f"hydra.sweep.dir={tmp_path}",
            "train.resume=auto",
            *extra,
        )

    sweep(
        "train.max_iterations=1", "hydra.launcher.n_jobs=2", "train.evaluate=false"
    )  # no checkpoints yet: auto starts each job, two processes
    runs = sorted(p for p in tmp_path.iterdir() if p.is_dir() and (p / "config.yaml").exists())
    assert len(runs) == 2
    weights = sorted(
        (c["reward"]["w_imitation"], c["reward"]["w_command"])
        for c in (yaml.safe_load((r / "config.yaml").read_text()) for r in runs)
    )
    assert weights == [(0.2, pytest.approx(0.8)), (0.8, pytest.approx(0.2))]
    assert all(load_checkpoint(r)["iteration"] == 1 for r in runs)
    assert not any((r / "eval").exists() for r in runs)
    (tmp_path / "w_imitation.png").unlink()
    sweep("train.max_iterations=2", "hydra.launcher.n_jobs=1")  # the same sweep again goes on where each job stopped
    assert all(load_checkpoint(r)["iteration"] == 2 for r in runs)
    assert all((r / "config_resumed_at_1.yaml").is_file() for r in runs)
    assert all((r / "eval" / "metrics.json").is_file() for r in runs)
    table = (tmp_path / "results.md").read_text()
    assert "## Line search over w_I" in table and "| 0.2 | 0.8 | 1 |" in table and "| 0.8 | 0.2 | 1 |" in table
    assert "## Not yet run" not in table  # values of one's own: the experiment's planned 0.1 ... 0.9 are not asked for
    assert (tmp_path / "w_imitation.png").stat().st_size > 5_000  # written anew by the second run


def _ddp_worker(rank: int, world_size: int, port: int, out: str) -> None:
    os.environ.update({"RANK": str(rank), "WORLD_SIZE": str(world_size), "LOCAL_RANK": str(rank)})
    os.environ.update({"MASTER_ADDR": "127.0.0.1", "MASTER_PORT": str(port)})
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING
    trainer = Trainer(tiny_cfg("+experiment=ppo", "train.max_iterations=2"), Path(out) / "run")
    torch.save({k: v.clone() for k, v in trainer.actor.state_dict().items()}, Path(out) / f"init_rank{rank}.pt")
    trainer.train()
    torch.save({k: v.cpu() for k, v in trainer.actor.state_dict().items()}, Path(out) / f"actor_rank{rank}.pt")
    torch.distributed.destroy_process_group()


@pytest.mark.duration(50)
def test_two_gloo_ranks_end_with_identical_parameters(tmp_path, compiled_kernels):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    # forked, the ranks start with this process's imports (a spawned rank imports the stack anew: 39 s
    # against 4 s for this test on a 2-core machine); what is tested is what the ranks do once they run
    mp.start_processes(_ddp_worker, args=(2, port, str(tmp_path)), nprocs=2, join=True, start_method="fork")
    a = torch.load(tmp_path / "actor_rank0.pt", weights_only=True)
    b = torch.load(tmp_path / "actor_rank1.pt", weights_only=True)
    for k in a:
        torch.testing.assert_close(a[k], b[k], rtol=0, atol=0)
    ckpt = load_checkpoint(tmp_path / "run")  # rank 0 wrote it; it saw both ranks' frames
    assert ckpt["frames"] == 2 * 2 * 4 * 8
    init0 = torch.load(tmp_path / "init_rank0.pt", weights_only=True)
    init1 = torch.load(tmp_path / "init_rank1.pt", weights_only=True)
    assert all(torch.equal(init0[k], init1[k]) for k in a)  # both started from rank 0's weights
    assert any(not torch.equal(init0[k], a[k]) for k in a)  # and trained


def test_a_walking_test_that_ended_early_says_so_in_the_log(caplog):
    import torch

    from humanoid_rl.agents.logs import log_walking_test
    from humanoid_rl.agents.progress import Progress

    p = Progress(2, device=torch.device("cpu"))
    r = {"walking": False, "fall_rate": 0.25, "velocity_error": 0.4, "heading_error_deg": 20.0, "stopped_at_s": 2.0}
    out = p.walking_test(r, seconds=0.5)
    assert out["walk/stopped_at_s"] == 2.0 and p.first_walking is None
    with caplog.at_level(logging.INFO, logger="humanoid_rl.train"):
        log_walking_test(out, iteration=25, first=None)
    assert (
        "walking test at iteration 25: not walking (it could no longer pass by 2 s of the test: ended there)"
        in caplog.text
    )
