"""Reference clips: the file format, the generator's walk, kinematics and batched evaluation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from sims import make_sim

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.motion import (
    ClipError,
    Kinematics,
    clip_report,
    generate_stand,
    generate_walk,
    load_clip,
    plausibility_problems,
    save_clip,
)
from humanoid_rl.motion.reference import (
    ReferenceFamily,
    ReferenceMotion,
    heading_quat,
    heading_yaw,
    quat_mul,
    quat_rotate,
    quat_rotate_inv,
    quat_to_rot6d,
    rotate,
    rotate_inv,
    to_heading_frame,
    yaw_matrix,
)

WALK = PROJECT_ROOT / "clips" / "walk.txt"
WALK_FAST = PROJECT_ROOT / "clips" / "walk_fast.txt"
FAST_PARAMS = dict(speed=1.0, period=0.7, pelvis_height=0.70, duty=0.55, clearance=0.05)  # its header's
STAND = PROJECT_ROOT / "clips" / "stand.txt"


@pytest.fixture(scope="module")
def walk():
    return load_clip(WALK)


def test_write_read_round_trip(tmp_path, spec):
    clip = generate_walk(spec)
    save_clip(clip, tmp_path / "w.txt")
    back = load_clip(tmp_path / "w.txt")
    assert back.joint_names == clip.joint_names and back.feet == clip.feet and back.fps == clip.fps
    assert np.allclose(back.joint_pos, clip.joint_pos, atol=1e-6)
    assert np.allclose(back.root_pos, clip.root_pos, atol=1e-6)
    assert np.allclose(back.root_quat, clip.root_quat, atol=1e-6)
    # the file is what np.loadtxt reads, with the quaternion w first
    raw = np.loadtxt(tmp_path / "w.txt", comments="#")
    assert raw.shape == (clip.num_frames, 7 + 16)
    assert np.allclose(raw[:, 3], clip.root_quat[:, 3], atol=1e-6)


def test_committed_clips_are_the_generators_output(spec, walk):
    fresh = generate_walk(spec)
    assert np.allclose(walk.joint_pos, fresh.joint_pos, atol=2e-6)
    assert np.allclose(walk.root_pos, fresh.root_pos, atol=2e-6)
    stand = load_clip(STAND)
    assert np.allclose(stand.joint_pos, generate_stand(spec).joint_pos, atol=2e-6)
    from humanoid_rl.motion import GaitParams

    fast, fresh = load_clip(WALK_FAST), generate_walk(spec, GaitParams(**FAST_PARAMS))
    assert np.allclose(fast.joint_pos, fresh.joint_pos, atol=2e-6) and np.allclose(
        fast.root_pos, fresh.root_pos, atol=2e-6
    )
    mid = GaitParams(
        speed=0.7, period=0.85, clearance=0.055, duty=0.575, pelvis_height=0.7125
    )  # conf/clip/family.yaml's
    walk_mid, fresh = load_clip(PROJECT_ROOT / "clips" / "walk_mid.txt"), generate_walk(spec, mid)
    assert np.allclose(walk_mid.joint_pos, fresh.joint_pos, atol=2e-6) and np.allclose(
        walk_mid.root_pos, fresh.root_pos, atol=2e-6
    )
    assert plausibility_problems(clip_report(walk_mid, spec)) == []


def test_fast_walk_is_plausible_at_the_test_speed(spec):
    r = clip_report(load_clip(WALK_FAST), spec)
    assert plausibility_problems(r) == []
    assert r["speed_m_s"] == pytest.approx(1.0, abs=0.01) and r["period_s"] == pytest.approx(0.7)
    assert r["swing_clearance_m"] >= 0.045 and r["min_joint_margin_rad"] > 0


def test_walk_is_plausible_for_this_robot(walk, spec):
    r = clip_report(walk, spec)
    assert plausibility_problems(r) == []
    assert 0.3 <= r["speed_m_s"] <= 0.6 and 0.8 <= r["period_s"] <= 1.2
    assert r["max_stance_slide_mm"] < 30.0
    assert r["lowest_sole_point_m"] >= -1e-4  # no part of a sole below the ground
    assert r["swing_clearance_m"] >= 0.03
    assert r["min_joint_margin_rad"] >= 0.05
    assert r["arm_leg_correlation"] < -0.5  # arms swing opposite to the legs
    assert r["loop_pose_gap_rad"] < 1e-3 and r["loop_turn_rad"] < 1e-6
    assert r["loop_velocity_jump_rad_s"] <= r["max_velocity_step_rad_s"]  # the seam is no rougher than the rest


def test_implausible_clips_are_reported(spec, tmp_path):
    from humanoid_rl.clips import main
    from humanoid_rl.motion import GaitParams

    # a walk without swing-foot lift that sinks its soles 2 cm into the ground
    flat_swing = generate_walk(spec, GaitParams(clearance=0.0))
    flat_swing.root_pos[:, 2] -= 0.02
    problems = plausibility_problems(clip_report(flat_swing, spec))
    assert any("below the ground" in p for p in problems) and any("clearance" in p for p in problems)
    save_clip(flat_swing, tmp_path / "sunk.txt")
    assert main(["check", str(tmp_path / "sunk.txt")]) == 1
    assert main(["check", str(WALK)]) == 0


def test_the_report_measures_the_fastest_joint_across_the_seam(spec):
    """``max_joint_speed_rad_s``: a committed walk's fastest joint, and one hip swung 1.2 rad for three
    frames (what a flipped IK branch does) read as 1.2 rad in one frame."""
    import dataclasses

    walk = load_clip(PROJECT_ROOT / "clips" / "walk_fast.txt")
    assert 5.0 < clip_report(walk, spec)["max_joint_speed_rad_s"] < 15.0
    q = walk.joint_pos.copy()
    q[10:13, walk.joint_names.index("right_hip_pitch")] -= 1.2
    flipped = clip_report(dataclasses.replace(walk, joint_pos=q), spec)["max_joint_speed_rad_s"]
    assert flipped == pytest.approx(1.2 * walk.fps, rel=0.1)


def test_stand_clip_keeps_soles_on_the_ground(spec):
    r = clip_report(load_clip(STAND), spec)
    assert abs(r["lowest_sole_point_m"]) < 1e-6 and r["speed_m_s"] == 0.0 and r["max_stance_slide_mm"] == 0.0


def test_forward_kinematics_match_newton(walk, spec):
    sim = make_sim(spec, 3)
    frames = [0, 17, 41]
    q = torch.as_tensor(walk.joint_pos[frames], dtype=torch.float32)
    order = [walk.joint_names.index(n) for n in sim.joint_names]
    sim.reset(
        torch.ones(3, dtype=torch.bool),
        joint_pos=q[:, order],
        root_pos=torch.as_tensor(walk.root_pos[frames], dtype=torch.float32),
        root_quat=torch.as_tensor(walk.root_quat[frames], dtype=torch.float32),
        random_xy=False,
    )
    kin = Kinematics(walk.urdf_path, walk.joint_names)
    ours = kin.link_positions(walk.root_pos[frames], walk.root_quat[frames], walk.joint_pos[frames], sim.body_names)
    assert np.abs(ours - sim.body_pos.cpu().numpy()).max() < 1e-5


def test_interpolation_is_continuous_across_the_loop(walk):
    ref = ReferenceMotion(walk)
    eps = 1e-4
    t = torch.tensor([walk.duration - eps, walk.duration + eps, 2 * walk.duration - eps, 2 * walk.duration + eps])
    f = ref.evaluate(t)
    assert (f.joint_pos[1] - f.joint_pos[0]).abs().max() < 1e-2
    assert (f.root_pos[1] - f.root_pos[0]).norm() < 1e-3
    assert (f.link_pos[3] - f.link_pos[2]).norm(dim=-1).max() < 1e-3
    assert (f.joint_vel[1] - f.joint_vel[0]).abs().max() < 1.0
    # the root accumulates one stride per cycle
    stride = walk.root_pos[-1] - walk.root_pos[0]
    g = ref.evaluate(torch.tensor([0.3, 0.3 + 2 * walk.duration]))
    assert torch.allclose(g.root_pos[1] - g.root_pos[0], torch.as_tensor(2 * stride, dtype=torch.float32), atol=1e-5)
    assert g.phase[0].item() == pytest.approx(g.phase[1].item(), abs=1e-5)
    h = ref.at_phase(torch.tensor([0.3 / walk.duration]), cycle=2)
    assert torch.allclose(h.root_pos, g.root_pos[1:], atol=1e-5) and torch.allclose(
        h.joint_pos, g.joint_pos[1:], atol=1e-5
    )


def test_velocities_are_derivatives_of_the_positions(walk):
    ref = ReferenceMotion(walk)
    t = torch.linspace(0.0, 3 * walk.duration, 301)
    h = 1e-3
    a, b, mid = ref.evaluate(t - h), ref.evaluate(t + h), ref.evaluate(t)
    jv = (b.joint_pos - a.joint_pos) / (2 * h)
    # piecewise-linear positions vs. central-difference velocities at the frames: same to one frame's change
    assert (jv - mid.joint_vel).abs().mean() < 0.15
    lv = (b.root_pos - a.root_pos) / (2 * h)
    assert torch.allclose(lv[:, 0].mean(), torch.tensor(0.4), atol=1e-3)
    assert (lv - mid.root_lin_vel).abs().mean() < 0.02


def test_evaluation_is_batched_on_the_device_and_in_the_simulators_order(walk, flat_sim):
    ref = ReferenceMotion(
        walk, device=flat_sim.device, joint_names=flat_sim.joint_names, link_names=flat_sim.body_names
    )
    f = ref.evaluate(torch.rand(64, device=flat_sim.device) * 5)
    assert f.joint_pos.shape == (64, 16) and f.link_pos.shape == (64, len(flat_sim.body_names), 3)
    assert f.joint_pos.device.type == flat_sim.device.type
    with pytest.raises(ValueError, match="not in"):
        ReferenceMotion(walk, link_names=["pelvis", "tail"])


def test_a_family_evaluates_each_world_in_its_own_clip(walk):
    fast = load_clip(WALK_FAST)
    slow_ref, fast_ref, stand_ref = ReferenceMotion(walk), ReferenceMotion(fast), ReferenceMotion(load_clip(STAND))
    family = ReferenceFamily([stand_ref, slow_ref, fast_ref], [0.0, 0.4, 1.0])
    command = torch.tensor([[0.05, 0.0], [0.0, 0.45], [0.6, 0.6], [-2.0, 0.0]])
    index = family.select(command.norm(dim=-1))
    assert index.tolist() == [0, 1, 2, 2]  # nearest speed: 0.05 -> stand, 0.45 -> 0.4, 0.85 -> 1.0, 2.0 -> 1.0
    assert family.period_of(index).tolist() == pytest.approx([stand_ref.period, 1.0, 0.7, 0.7])
    t = torch.tensor([0.3, 2.37, 1.91, 0.05])  # several cycles on: the root strides on in each clip
    got = family.evaluate(t, index)
    for w, ref in enumerate((stand_ref, slow_ref, fast_ref, fast_ref)):
        want = ref.evaluate(t[w : w + 1])
        for name in ("phase", "joint_pos", "joint_vel", "root_pos", "root_quat", "root_lin_vel", "link_pos"):
            torch.testing.assert_close(
                getattr(got, name)[w : w + 1],
                getattr(want, name),
                msg=lambda m, w=w, name=name: f"world {w} {name}: {m}",
            )
    one = ReferenceFamily([slow_ref], [0.0])  # a single clip: every world, whatever its command
    assert one.select(command.norm(dim=-1)).tolist() == [0, 0, 0, 0] and one.period == slow_ref.period
    assert torch.equal(one.evaluate(t, one.select(command.norm(dim=-1))).joint_pos, slow_ref.evaluate(t).joint_pos)
    with pytest.raises(ValueError, match="speeds must be distinct, >= 0 and in increasing order"):
        ReferenceFamily([fast_ref, slow_ref], [1.0, 0.4])
    with pytest.raises(ValueError, match="one speed per clip"):
        ReferenceFamily([slow_ref, fast_ref], [0.4])
    rows = family.frames()["family"]  # what an export carries: each clip's rows with its speed
    assert [r["speed"] for r in rows] == [0.0, 0.4, 1.0]
    assert rows[2]["period"] == fast_ref.period and rows[2]["joint_pos"] == fast_ref.frames()["joint_pos"]
    assert one.frames() == slow_ref.frames()  # a family of one exports as its clip


def test_heading_frame():
    yaw = math.pi / 2  # facing +y
    quat = torch.tensor([[0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]])
    tilt = torch.tensor([[math.sin(0.1), 0.0, 0.0, math.cos(0.1)]])  # a roll keeps the heading
    q = torch.tensor([[*_mul(quat[0].tolist(), tilt[0].tolist())]])
    assert torch.allclose(heading_quat(q), quat, atol=1e-6)
    origin = torch.tensor([[1.0, 2.0, 0.7]])
    ahead = torch.tensor([[[1.0, 3.0, 0.7], [0.0, 2.0, 0.0]]])  # 1 m ahead; 1 m to the right, on the ground
    local = to_heading_frame(ahead, origin, q)
    assert torch.allclose(local, torch.tensor([[[1.0, 0.0, 0.0], [0.0, 1.0, -0.7]]]), atol=1e-6)


def test_heading_matrices_agree_with_the_quaternion_helpers():
    # the env rotates into heading frames with one matrix per world; the quaternion forms are the definition
    g = torch.Generator().manual_seed(0)
    q = torch.nn.functional.normalize(torch.randn(32, 4, generator=g), dim=-1)
    v = torch.randn(32, 5, 3, generator=g)
    h = heading_quat(q)
    r = yaw_matrix(heading_yaw(q))
    hv = h[:, None].expand(-1, 5, 4)
    assert torch.allclose(rotate(r, v), quat_rotate(hv, v), atol=1e-5)
    assert torch.allclose(rotate_inv(r, v), quat_rotate_inv(hv, v), atol=1e-5)
    assert torch.allclose(rotate_inv(r, rotate(r, v)), v, atol=1e-5)
    assert torch.allclose(rotate_inv(r, v[:, 0]), quat_rotate_inv(h, v[:, 0]), atol=1e-5)  # (N, 3) too
    # a body's orientation in the heading frame: its rotation's two columns turned by the frame
    b = torch.nn.functional.normalize(torch.randn(32, 5, 4, generator=g), dim=-1)
    conj = torch.cat([-hv[..., :3], hv[..., 3:]], -1)
    expected = quat_to_rot6d(quat_mul(conj, b))
    assert torch.allclose(rotate_inv(r, quat_to_rot6d(b).view(32, 10, 3)).view(32, 5, 6), expected, atol=1e-5)


def _mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _corrupt(tmp_path, transform) -> str:
    lines = WALK.read_text().splitlines()
    path = tmp_path / "bad.txt"
    path.write_text("\n".join(transform(lines)) + "\n")
    return str(path)


def _first_row(lines):
    return next(i for i, line in enumerate(lines) if line and not line.startswith("#"))


@pytest.mark.parametrize(
    "transform, message",
    [
        (lambda ls: [x for x in ls if not x.startswith("# fps")], r"missing header line\(s\) # fps"),
        (
            lambda ls: [x.replace("left_knee", "left_kne") for x in ls],
            r"not in the URDF \['left_kne'\], missing \['left_knee'\]",
        ),
        (
            lambda ls: ls[: _first_row(ls) + 2] + [ls[_first_row(ls) + 2].rsplit(" ", 1)[0]] + ls[_first_row(ls) + 3 :],
            r"bad.txt:\d+: expected 23 columns, found 22",
        ),
        (
            lambda ls: ls[:-1] + [" ".join(ls[-1].split()[:10] + ["nan"] + ls[-1].split()[11:])],
            r"bad.txt:\d+: column 11 \(left_knee\): nan is not finite",
        ),
        (
            lambda ls: ls[:-2] + [" ".join(ls[-2].split()[:10] + ["2.9"] + ls[-2].split()[11:])] + ls[-1:],
            r"column 11 \(left_knee\): 2.9 rad is outside the joint limits \[-0.05, 2.2\]",
        ),
        (
            lambda ls: ls[:-1] + [" ".join(ls[-1].split()[:10] + ["abc"] + ls[-1].split()[11:])],
            r"'abc' is not a number",
        ),
        (lambda ls: ls[:-1], r"last row must repeat the first row"),
    ],
)
def test_bad_clips_fail_with_file_line_and_column(tmp_path, transform, message):
    path = _corrupt(tmp_path, transform)
    with pytest.raises(ClipError, match=message):
        load_clip(path)


def test_show_writes_a_png(tmp_path, spec):
    from humanoid_rl.clips import main

    out = tmp_path / "walk.png"
    assert main(["show", str(WALK), "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000
