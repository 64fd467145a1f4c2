"""The DeepMimic importer: conventions checked joint by joint, and a whole walk through the format."""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_motion import WALK

from humanoid_rl.motion import ClipError, Kinematics, clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.deepmimic import FRAME_SIZE, C, import_deepmimic
from humanoid_rl.motion.kinematics import axis_angle_matrix, quat_from_matrix, quat_to_matrix

X, Y, Z = np.eye(3)
IDENTITY = [1.0, 0.0, 0.0, 0.0]


def _wxyz(r: np.ndarray) -> list[float]:
    q = quat_from_matrix(r)
    return [q[3], q[0], q[1], q[2]]


def _dm(r_ours: np.ndarray) -> list[float]:
    """A rotation in our frame, as a DeepMimic (y-up) quaternion w x y z."""
    return _wxyz(C.T @ r_ours @ C)


def _frame(dt=1 / 30, root=(0.0, 0.9, 0.0), **joints) -> list[float]:
    f = [dt, *root, *IDENTITY, *IDENTITY, *IDENTITY]
    for side in ("right", "left"):
        f += joints.get(f"{side}_hip", IDENTITY) + [joints.get(f"{side}_knee", 0.0)]
        f += joints.get(f"{side}_ankle", IDENTITY) + joints.get(f"{side}_shoulder", IDENTITY)
        f += [joints.get(f"{side}_elbow", 0.0)]
    assert len(f) == FRAME_SIZE
    return f


def _write(tmp_path, frames, loop="none"):
    path = tmp_path / "motion.txt"
    path.write_text(json.dumps({"Loop": loop, "Frames": frames}))
    return path


def test_deepmimic_conventions_map_onto_our_joints(tmp_path, spec):
    # DeepMimic: knee flexion is negative about its z (the character's right); a hip rotation of
    # +0.5 about z swings the leg forward; an elbow flexion is positive about z.
    rot_z = lambda a: axis_angle_matrix(Z, np.asarray(a))  # noqa: E731  (DeepMimic's own frame)
    frame = _frame(left_knee=-1.0, right_hip=_wxyz(rot_z(0.5)), left_elbow=0.8)
    clip, info = import_deepmimic(_write(tmp_path, [frame, frame]), spec, contact=False)
    j = {n: clip.joint_pos[0, i] for i, n in enumerate(clip.joint_names)}
    assert j["left_knee"] == pytest.approx(1.0, abs=1e-6) and j["left_elbow"] == pytest.approx(0.8, abs=1e-6)
    assert j["right_hip_pitch"] == pytest.approx(-0.5, abs=1e-6) and abs(j["right_hip_yaw"]) < 1e-6
    kin = Kinematics(clip.urdf_path, clip.joint_names)
    pos = {
        n: p
        for n, p in zip(kin.link_names, kin.link_transforms(clip.root_pos, clip.root_quat, clip.joint_pos)[0, :, :3, 3])
    }
    assert pos["right_foot"][0] > pos["pelvis"][0] + 0.1  # the right leg points forward
    assert pos["left_foot"][0] < pos["left_shin"][0] - 0.1  # the left shin folds backwards
    assert pos["left_hand"][0] > pos["left_forearm"][0] + 0.1  # the forearm comes forward
    assert info["clamped"] == 0
    assert clip_report(clip, spec)["lowest_sole_point_m"] == pytest.approx(0.0, abs=1e-9)


def _to_deepmimic(clip, scale: float) -> list[list[float]]:
    """Our walk written as humanoid3d frames at 30 fps (the inverse of the importer's mapping)."""
    j = {n: clip.joint_pos[:, i] for i, n in enumerate(clip.joint_names)}
    ry = lambda a: axis_angle_matrix(Y, a)  # noqa: E731
    rx = lambda a: axis_angle_matrix(X, a)  # noqa: E731
    rz = lambda a: axis_angle_matrix(Z, a)  # noqa: E731
    frames = []
    for f in range(0, clip.num_frames, 2):
        root = C.T @ (clip.root_pos[f] / scale)
        joints = {}
        for side in ("left", "right"):
            joints[f"{side}_hip"] = _dm(
                rz(j[f"{side}_hip_yaw"][f]) @ rx(j[f"{side}_hip_roll"][f]) @ ry(j[f"{side}_hip_pitch"][f])
            )
            joints[f"{side}_knee"] = -float(j[f"{side}_knee"][f])
            joints[f"{side}_ankle"] = _dm(ry(j[f"{side}_ankle_pitch"][f]))
            joints[f"{side}_shoulder"] = _dm(ry(j[f"{side}_shoulder_pitch"][f]) @ rx(j[f"{side}_shoulder_roll"][f]))
            joints[f"{side}_elbow"] = float(j[f"{side}_elbow"][f])
        fr = _frame(root=tuple(root), **joints)
        fr[4:8] = _dm(quat_to_matrix(clip.root_quat[f]))
        frames.append(fr)
    return frames


def test_a_walk_survives_the_round_trip_through_deepmimic_and_stays_plausible(tmp_path, spec):
    walk = load_clip(WALK)
    scale = 0.56 / 0.831
    path = _write(tmp_path, _to_deepmimic(walk, scale), loop="wrap")
    clip, info = import_deepmimic(path, spec, fps=60.0, contact=False)  # the angles as copied
    assert info["clamped"] == 0 and clip.loop == "wrap" and clip.num_frames == walk.num_frames
    # 30 fps in, 60 fps out: the even rows are DeepMimic's frames, exactly; odd rows interpolate
    assert np.abs(clip.joint_pos[::2] - walk.joint_pos[::2]).max() < 1e-5
    assert np.abs(clip.joint_pos - walk.joint_pos).max() < 0.02
    assert np.abs(clip.root_pos[:, :2] - walk.root_pos[:, :2]).max() < 1e-4
    r = clip_report(clip, spec)
    assert r["lowest_sole_point_m"] >= -1e-6 and r["max_stance_slide_mm"] < 30 and r["min_joint_margin_rad"] >= 0.0
    assert plausibility_problems(r) == []
    out = tmp_path / "imported.txt"
    from humanoid_rl.clips import main

    assert main(["import-deepmimic", str(path), "--out", str(out)]) == 0
    assert load_clip(out).num_frames == walk.num_frames  # the written clip passes the loader's checks


def test_bad_deepmimic_files_are_named(tmp_path, spec):
    with pytest.raises(ClipError, match="expected at least 2 frames of 44"):
        import_deepmimic(_write(tmp_path, [[0.1] * 43, [0.1] * 43]), spec)
    p = tmp_path / "x.txt"
    p.write_text("{not json")
    with pytest.raises(ClipError, match="not a DeepMimic motion file"):
        import_deepmimic(p, spec)


def test_deepmimics_own_walk_goes_onto_both_robots(tmp_path, spec):
    """humanoid3d_walk.txt from DeepMimic's repository (data/motions), when it is in the mocap cache."""
    import os
    from pathlib import Path

    from humanoid_rl.robot import load_robot_spec

    path = (
        Path(os.environ.get("HUMANOID_RL_MOCAP", Path.home() / ".cache" / "humanoid_rl" / "mocap"))
        / "humanoid3d_walk.txt"
    )
    if not path.is_file():
        pytest.skip(f"{path} is not there (xbpeng/DeepMimic, data/motions/humanoid3d_walk.txt)")
    for robot in (spec, load_robot_spec("g1")):
        clip, _ = import_deepmimic(path, robot)
        assert plausibility_problems(clip_report(clip, robot)) == [], robot.name
