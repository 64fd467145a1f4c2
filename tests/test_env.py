"""HumanoidWalkEnv and the reward transform on the CPU Warp device."""

from __future__ import annotations

import logging
import math

import pytest
import torch
from sims import COARSE_OVERRIDES as COARSE  # the rough ground at its bump grid: half the CPU cost
from torchrl.envs.utils import check_env_specs

from humanoid_rl.config import compose_config
from humanoid_rl.envs import env_from_config, make_env
from humanoid_rl.motion.reference import heading_yaw, yaw_quat
from humanoid_rl.rewards import RewardConfig

FLAT = ["terrain=flat", "randomization=none"]


@pytest.fixture(scope="module")
def env4():
    return make_env(num_envs=4, device="cpu", overrides=FLAT)


@pytest.mark.parametrize("n", [1, 4])
def test_check_env_specs(n, env4):
    env = env4 if n == 4 else make_env(num_envs=1, device="cpu", overrides=FLAT)
    check_env_specs(env, seed=0)
    layout = env.base_env.observation_layout
    assert layout["phase"].stop == env.observation_spec["observation"].shape[-1]


@pytest.mark.parametrize("autoreset", [True, False])
def test_random_rollout_stays_finite_and_resets_fallen_worlds(autoreset):
    autoreset_override = f"env.autoreset={str(autoreset).lower()}"
    env = make_env(num_envs=4, device="cpu", overrides=[*COARSE, autoreset_override])  # rough, randomized
    env.set_seed(0)
    td = env.rollout(200, break_when_any_done=False)
    obs, done = td["next", "observation"], td["next", "done"].squeeze(-1)
    # under auto-reset a done step's "next" observation is invalid (NaN) by TorchRL's contract
    assert torch.isfinite(obs[~done]).all() and torch.isfinite(td["next", "reward"]).all()
    assert torch.isfinite(td["observation"]).all()  # what the policy saw: always a valid state
    assert td["next", "done"].any()  # random actions fall: those worlds were reset and went on
    assert ((td["next", "reward"] >= 0) & (td["next", "reward"] <= 1)).all()
    terms = td["next", "reward_terms"]
    for name in ("joint_pos", "joint_vel", "end_effector", "root_pos", "root_vel", "imitation", "command"):
        assert name in terms.keys()


def test_a_heightfield_too_small_for_an_episodes_walk_is_warned_about(caplog):
    # 5 m spawn + 1.2 m/s x 20 s = 29 m from the centre: the default 60 m field holds it, 40 m does not
    with caplog.at_level(logging.WARNING, logger="humanoid_rl.envs.walk_env"):
        make_env(num_envs=1, device="cpu", overrides=COARSE)
        assert not [r for r in caplog.records if "terrain.size" in r.message]
        make_env(num_envs=1, device="cpu", overrides=[*COARSE, "terrain.size=40"])
    (msg,) = [r.message for r in caplog.records if "terrain.size" in r.message]
    assert "terrain.size=40 m" in msg and "29.0 m from the centre" in msg and "terrain.size >= 58" in msg


def test_state_set_to_the_reference_gives_imitation_reward_one(env4):
    td = env4.reset()  # reference-state initialization: the robot is put exactly on the clip
    out = env4.transform._step(td, td.clone())
    assert torch.allclose(out["reward_terms", "imitation"], torch.ones(4, 1), atol=2e-3)
    for name in ("joint_pos", "joint_vel", "end_effector", "root_pos", "root_vel"):
        assert (out["reward_terms", name] > 0.995).all(), name


def test_partial_reset_leaves_other_worlds_untouched(env4):
    env4.reset()
    td = env4.rollout(10, break_when_any_done=False)
    base = env4.base_env
    before = base._observe()
    current = td[:, -1]["next"].clone()
    current["_reset"] = torch.tensor([[False], [True], [False], [True]])
    after = env4.reset(current)
    now = base._observe()  # the simulated worlds themselves, not what TorchRL carried over
    keep, reset = [0, 2], [1, 3]
    assert torch.equal(now["observation"][keep], before["observation"][keep])
    assert torch.equal(now["info", "root_pos"][keep], before["info", "root_pos"][keep])
    assert not torch.equal(now["observation"][reset], before["observation"][reset])
    assert torch.equal(after["observation"][reset], now["observation"][reset])
    assert (base.t[reset] == 0).all() and (base.t[keep] > 0).all()


def _rollout(env, seed: int, steps: int = 30) -> torch.Tensor:
    env.set_seed(seed)
    td = env.reset()
    g = torch.Generator().manual_seed(123)
    obs = []
    for _ in range(steps):
        td["action"] = torch.rand(4, 16, generator=g) * 2 - 1
        td = env.step(td)["next"]
        obs.append(td["observation"].clone())
    return torch.stack(obs)


def test_same_seed_same_rollout(env4):
    a, b, c = _rollout(env4, 5), _rollout(env4, 5), _rollout(env4, 6)
    assert torch.equal(a, b)
    assert not torch.equal(a, c)


def test_a_seeded_env_replays_its_pushes(env4):
    """set_seed puts the push timers back as the build left them, so a test run again in one env
    (the walking test during training) meets the pushes a fresh env would: pushes every 0.3 s here,
    each world's first at its own phase, all within the 0.6 s rollout."""
    pushes_only = ["terrain=flat", "randomization.friction.enabled=false", "randomization.mass.enabled=false"]
    env = make_env(num_envs=4, device="cpu", overrides=[*pushes_only, "randomization.push.interval_s=0.3"])
    a, b = _rollout(env, 5), _rollout(env, 5)
    assert torch.equal(a, b)
    assert not torch.equal(a, _rollout(env4, 5))  # without pushes it differs: they were there to replay


def test_command_in_the_local_frame_rotates_with_the_robot(env4):
    env4.reset()
    base, sim = env4.base_env, env4.base_env.sim
    cmd = base.command.clone()
    local = base.observation_layout["command"]
    before = base._observe()["observation"][:, local]
    assert torch.allclose(before, cmd, atol=1e-2)  # facing +x at the start (RSI pose has a tiny yaw)
    turned = yaw_quat(torch.full((4,), math.pi / 2))
    sim.reset(torch.ones(4, dtype=torch.bool), root_quat=turned, random_xy=False)
    after = base._observe()["observation"][:, local]
    # facing +y, a command along world (cx, cy) reads (cy, -cx) in the robot's frame
    assert torch.allclose(after, torch.stack([cmd[:, 1], -cmd[:, 0]], -1), atol=1e-5)
    info = base._observe()["info"]
    expected = torch.remainder(math.pi / 2 - torch.atan2(cmd[:, 1], cmd[:, 0]) + math.pi, 2 * math.pi) - math.pi
    assert torch.allclose(info["heading_error"], expected, atol=1e-5)
    assert torch.allclose(info["velocity_error"], cmd.norm(dim=-1), atol=1e-4)  # standing still


def test_commands_drawn_in_the_heading_frame_start_from_the_robots_facing_direction():
    cfg = compose_config([*FLAT, "env.command.direction_frame=heading", "env.command.direction_range=[-0.5,0.5]"])
    env = env_from_config(cfg, num_envs=4, device="cpu")
    env.reset()
    base, sim = env.base_env, env.base_env.sim
    every = torch.ones(4, dtype=torch.bool)
    sim.reset(every, root_quat=yaw_quat(torch.full((4,), 2.5)), random_xy=False)  # facing 143 degrees left of +x
    base._draw_commands(every, base._reference_now().root_pos)
    angle = torch.atan2(base.command[:, 1], base.command[:, 0])
    off = torch.remainder(angle - 2.5 + math.pi, 2 * math.pi) - math.pi
    assert (off.abs() <= 0.5 + 1e-5).all(), off  # within the range around its heading, not around world +x
    with pytest.raises(ValueError, match="env.command.direction_frame must be 'world' or 'heading', got 'robot'"):
        env_from_config(compose_config([*FLAT, "env.command.direction_frame=robot"]), num_envs=1, device="cpu")


def test_reward_config_interpolates_and_validates():
    cfg = compose_config(["reward.w_imitation=0.3"])
    assert cfg["reward"]["w_command"] == pytest.approx(0.7)
    cfg = compose_config(["reward.w_imitation=0.3", "reward.w_command=0.5"])  # broken on purpose
    assert cfg["reward"]["w_command"] == 0.5
    bad = compose_config(["+reward.imitation.terms.joint_acc={weight: 1, scale: 1}"])["reward"]
    with pytest.raises(ValueError, match=r"unknown term\(s\) \['joint_acc'\]; known terms"):
        RewardConfig.from_dict(bad)
    alive = RewardConfig.from_dict(compose_config(["reward=alive"])["reward"])
    assert alive.kind == "alive"


def test_alive_reward_replaces_the_whole_reward():
    cfg = compose_config([*FLAT, "reward=alive", "env.command.fixed=[0.8660254,0.5]"])
    env = env_from_config(cfg, num_envs=2, device="cpu")
    td = env.rollout(5, break_when_any_done=False)
    assert torch.equal(td["next", "reward"], (~td["next", "info", "fallen"]).float().unsqueeze(-1))
    assert set(td["next", "reward_terms"].keys()) == {"alive"}
    assert torch.allclose(td["next", "info", "command"], torch.tensor([0.8660254, 0.5]).expand(2, 5, 2))


def test_reference_path_follows_the_command_direction():
    cfg = compose_config([*FLAT, "env.command.fixed=[0.8660254,0.5]"])
    env = env_from_config(cfg, num_envs=2, device="cpu")
    td = env.reset()
    base = env.base_env
    start = td["info", "ref_root_pos"][:, :2].clone()
    base.t += 1.0  # the reference one second on (the robot stays where it is)
    moved = base._observe()["info", "ref_root_pos"][:, :2] - start
    clip_speed = float(base.ref.refs[0].stride[0] / base.ref.period)  # m/s, the default clip's
    assert clip_speed > 0.3
    assert torch.allclose(moved, clip_speed * torch.tensor([0.8660254, 0.5]).expand(2, 2), atol=0.01)


def test_a_family_of_clips_follows_the_commanded_speed_and_switches_at_the_same_phase():
    """clip=family: each world follows the clip nearest its command's speed; a new speed nearer
    another clip's goes over to it at the same phase, with the reference root where it was."""
    cfg = compose_config([*FLAT, "clip=family", "env.command.resample_s=0"])
    env = env_from_config(cfg, num_envs=4, device="cpu")
    base = env.base_env
    env.reset()
    assert base.ref.size == 4 and base.ref.speeds.tolist() == pytest.approx([0.0, 0.4, 0.7, 1.0])
    assert torch.equal(
        base.clip_index, base.ref.select(base.command.norm(dim=-1))
    )  # each episode's command picks its clip
    for _ in range(20):
        env.rand_step()
    before, xy = base._reference_now(), base._observe()["info", "ref_root_pos"][:, :2]
    base.set_command(torch.tensor([[0.0, 0.72], [0.41, 0.0], [1.1, 0.0], [0.0, 0.0]]))
    assert base.clip_index.tolist() == [2, 1, 3, 0]
    after = base._reference_now()
    torch.testing.assert_close(after.phase, before.phase, atol=1e-5, rtol=0)  # the same point of the stride
    torch.testing.assert_close(base._observe()["info", "ref_root_pos"][:, :2], xy, atol=1e-5, rtol=0)  # no jump
    base.t += 1.0  # one second on: the reference walks at the new clip's speed (the stand stays)
    moved = (base._observe()["info", "ref_root_pos"][:, :2] - xy).norm(dim=-1)
    speeds = torch.tensor([float(r.stride[0] / r.period) for r in base.ref.refs])[base.clip_index]
    torch.testing.assert_close(moved, speeds, atol=0.03, rtol=0)
    # standing (speed 0) keeps the robot's heading as the reference's, not world +x
    yaw = heading_yaw(base.sim.root_quat[3:4])
    assert base.anchor_yaw[3].item() == pytest.approx(yaw.item(), abs=1e-6)
    # env.command.stand_fraction: that fraction of the drawn commands stands still, on the stand clip
    env = env_from_config(compose_config([*FLAT, "clip=family", "clip.stand_fraction=1.0"]), num_envs=4, device="cpu")
    env.reset()
    assert env.base_env.command.abs().max() == 0 and env.base_env.clip_index.tolist() == [0, 0, 0, 0]
    assert compose_config([*FLAT, "clip=family"])["env"]["command"]["stand_fraction"] == 0.1
    assert compose_config(FLAT)["env"]["command"]["stand_fraction"] == 0.0
    with pytest.raises(ValueError, match=r"clip.family must be a list of \{path, speed\} entries"):
        env_from_config(
            compose_config([*FLAT, "clip=family", "clip.family=[{path: clips/walk.txt}]"]), num_envs=1, device="cpu"
        )


@pytest.mark.parametrize("offset", ["reference", "default"])
def test_the_action_adds_to_the_clips_pose_or_the_default_pose(offset):
    env = make_env(num_envs=3, device="cpu", overrides=[*FLAT, f"env.action_offset={offset}"])
    sim = env.base_env.sim
    sent = []
    real = sim.set_joint_targets
    sim.set_joint_targets = lambda q: (sent.append(q.clone()), real(q))  # records, then the real call
    td = env.reset()
    action = torch.rand(3, 16) * 2 - 1
    ref_now = td["info", "ref_joint_pos"].clone()  # the clip's pose the policy sees with this observation
    td["action"] = action
    env.step(td)
    offset_pose = ref_now if offset == "reference" else sim.default_joint_pos.expand(3, -1)
    expected = (offset_pose + torch.tensor(sim.robot.action_scale) * action).clamp(sim.joint_lower, sim.joint_upper)
    torch.testing.assert_close(sent[0], expected)
    with pytest.raises(ValueError, match="frame 0 in env.target_frames"):
        make_env(num_envs=1, device="cpu", overrides=[*FLAT, "env.target_frames=[6]"])


def test_the_papers_zero_start():
    cfg = compose_config([*FLAT, "env.reset_mode=zero", "env.action_offset=default"])
    env = env_from_config(cfg, num_envs=2, device="cpu")
    td = env.reset()
    assert torch.equal(td["info", "joint_pos"], torch.zeros(2, 16))
    assert (td["info", "root_pos"][:, :2].abs() <= 5.0).all() and not torch.allclose(
        td["info", "root_pos"][0], td["info", "root_pos"][1]
    )
    for _ in range(12):  # zero actions with the default-pose offset: PD towards the default pose
        td["action"] = torch.zeros(2, 16)
        td = env.step(td)["next"]
    sim = env.base_env.sim
    assert sim.foot_contact.all() and not sim.fallen.any()  # dropped from 5 mm, standing on its soles


def test_autoreset_resets_done_worlds_inside_the_step_without_torchrl_resets():
    env = make_env(num_envs=4, device="cpu", overrides=[*COARSE, "env.autoreset=true", "env.episode_s=0.5"])
    check_env_specs(env, seed=0)
    base = env.base_env
    calls = []
    original = base._reset
    base._reset = lambda td=None, **kw: calls.append(td) or original(td, **kw)
    env.set_seed(0)
    td = env.reset()
    calls.clear()
    out = env.rollout(70, break_when_any_done=False, tensordict=td, auto_reset=False)
    assert calls == []  # no reset went through TorchRL: the env reset its done worlds itself
    done = out["next", "done"].squeeze(-1)
    assert done[:, 29].all() and done[:, 59].all() and done.sum() == 8  # every world truncates every 0.5 s (30 steps)
    # the done step's "next" observation is marked invalid; the next root observation is a fresh start
    assert torch.isnan(out["next", "observation"][:, 29]).all()
    assert torch.isfinite(out["observation"][:, 30]).all()
    assert (out["next", "reward"][:, 29] > 0).all()  # the transition's reward is the pre-reset one
    assert torch.allclose(base.t, torch.full_like(base.t, 10 / 60), atol=1e-4)  # clocks restarted at each reset


def test_staggered_episodes_time_out_at_spread_times_then_run_full_length():
    env = make_env(num_envs=8, device="cpu", overrides=[*COARSE, "env.episode_s=0.5"])
    base = env.base_env
    env.set_seed(0)
    td = env.reset()
    base.stagger_episodes()
    limits = base.episode_limit.clone()
    assert ((limits > 0) & (limits <= 0.5)).all() and len(set(limits.tolist())) == 8
    out = env.rollout(30, break_when_any_done=False, tensordict=td, auto_reset=False)
    trunc = out["next", "truncated"].squeeze(-1)  # (8, 30)
    first = trunc.float().argmax(-1)  # the step of each world's first time-out
    assert trunc.any(-1).all() and len(set(first.tolist())) > 4  # not all together
    torch.testing.assert_close((first + 1).float() / 60, limits, atol=1 / 60 + 1e-6, rtol=0)
    assert (base.episode_limit == 0.5).all()  # every world was reset since: full episodes again


def test_the_trainer_staggers_the_first_episodes_unless_told_not_to(tmp_path):
    from humanoid_rl.agents import Trainer

    for flag, expected in (("true", 1), ("false", 0)):
        cfg = compose_config(
            [
                "+experiment=ppo",
                "device=cpu",
                "env.num_envs=4",
                "train.steps_per_env=4",
                "train.max_iterations=1",
                "train.progress=false",
                "agent.actor_hidden=[32]",
                "agent.critic_hidden=[32]",
                "algo.minibatches=1",
                "algo.epochs=1",
                f"train.stagger_episodes={flag}",
                *COARSE,
            ]
        )
        trainer = Trainer(cfg, tmp_path / flag)
        calls = []
        original = trainer.base_env.stagger_episodes
        trainer.base_env.stagger_episodes = lambda calls=calls, trainer=trainer, original=original: (
            calls.append(trainer.base_env.t.clone()) or original()
        )
        trainer.train()
        assert len(calls) == expected
        if expected:
            assert (calls[0] == 0).all()  # right after the collector's reset, before any step


def test_training_with_autoreset_has_finite_losses_and_episode_stats(tmp_path):
    from humanoid_rl.agents import Trainer

    cfg = compose_config(
        [
            "+experiment=ppo",
            "device=cpu",
            "env.num_envs=4",
            "env.autoreset=true",
            "env.episode_s=0.25",
            "train.steps_per_env=20",
            "train.max_iterations=2",
            "train.progress=false",
            "agent.actor_hidden=[32]",
            "agent.critic_hidden=[32]",
            "algo.minibatches=2",
            "algo.epochs=1",
            *COARSE,
        ]
    )
    m = Trainer(cfg, tmp_path).train()
    assert all(
        math.isfinite(m[k]) for k in ("loss/actor", "loss/critic", "critic/explained_variance", "info/velocity_error")
    )
    terms = [k for k in m if k.startswith("reward/")]
    assert "reward/joint_pos" in terms and all(math.isfinite(m[k]) for k in terms), {k: m[k] for k in terms}
    assert m["episode/count"] >= 4 and 0 < m["episode/length_s"] <= 0.25 + 1e-6 and m["episode/return"] > 0


def test_observation_noise_reaches_the_sensed_parts_of_the_observation_only():
    noisy = ["randomization.observation_noise.enabled=true", "randomization.observation_noise.joint_vel=0.5"]
    env = make_env(num_envs=3, device="cpu", overrides=[*FLAT, *noisy])
    base, sim = env.base_env, env.base_env.sim
    env.reset()
    layout = base.observation_layout
    first, second = (base._observe(info=False)["observation"] for _ in range(2))  # one state, sensed twice
    diff = (first - second).abs()
    for name, half_width in (("joint_pos", 0.01), ("joint_vel", 0.5), ("body_ang_vel", 0.2), ("body_rot6d", 0.05)):
        part = diff[:, layout[name]]
        assert 0.2 * half_width < part.max() <= 2 * half_width, (name, float(part.max()))
    for name in ("body_pos", "body_lin_vel", "ref_joint_pos", "command"):  # not sensed: exact
        assert diff[:, layout[name]].max() == 0, name
    exact = first[:, layout["joint_pos"]] - sim.joint_pos
    assert exact.abs().max() <= 0.01 + 1e-6


def test_encoder_offsets_shift_the_observed_angle_and_the_pd_target_alike():
    env = make_env(num_envs=3, device="cpu", overrides=[*FLAT, "randomization.encoder_offset.enabled=true"])
    base, sim = env.base_env, env.base_env.sim
    offset = base.encoder_offset
    assert offset.abs().max() <= 0.02 and offset.abs().min() > 0 and offset.std() > 0.005
    td = env.reset()
    observed = td["observation"][:, base.observation_layout["joint_pos"]]
    torch.testing.assert_close(observed, sim.joint_pos + offset)
    sent = []
    real = sim.set_joint_targets
    sim.set_joint_targets = lambda q: (sent.append(q.clone()), real(q))
    td["action"] = torch.zeros(3, sim.num_joints)
    intended = base._action_offset.clamp(sim.joint_lower, sim.joint_upper)  # a zero action: the clip's pose
    env.step(td)
    torch.testing.assert_close(sent[0], intended - offset)  # the servo closes its loop on the measured angle
