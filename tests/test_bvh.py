"""The BVH importer: a hand-written T-pose skeleton, the round trip of our own walk, and bad files."""

from __future__ import annotations

import numpy as np
import pytest
from test_motion import WALK

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.clips import main
from humanoid_rl.motion import ClipError, clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.bvh import export_bvh, import_bvh, load_skeleton_map, parse_bvh

CMU = load_skeleton_map(PROJECT_ROOT / "conf" / "bvh" / "cmu.yaml")

# Y-up, facing +Z (so the character's left is +X), centimetres, a T-pose at rest: CMU's conventions.
HIERARCHY = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT LeftUpLeg
  {
    OFFSET 9 -6 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    JOINT LeftLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT LeftFoot
      {
        OFFSET 0 -41 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET 0 -4 14
        }
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -9 -6 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    JOINT RightLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT RightFoot
      {
        OFFSET 0 -41 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET 0 -4 14
        }
      }
    }
  }
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Yrotation Xrotation
    JOINT LeftArm
    {
      OFFSET 17 35 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT LeftForeArm
      {
        OFFSET 28 0 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET 25 0 0
        }
      }
    }
    JOINT RightArm
    {
      OFFSET -17 35 0
      CHANNELS 3 Zrotation Yrotation Xrotation
      JOINT RightForeArm
      {
        OFFSET -28 0 0
        CHANNELS 3 Zrotation Yrotation Xrotation
        End Site
        {
          OFFSET -25 0 0
        }
      }
    }
  }
}
MOTION
"""
# channel order: Hips (6), LeftUpLeg LeftLeg LeftFoot RightUpLeg RightLeg RightFoot Spine LeftArm LeftForeArm
# RightArm RightForeArm (3 each: Z Y X rotations, degrees)


def _bvh(tmp_path, rows):
    text = HIERARCHY + f"Frames: {len(rows)}\nFrame Time: 0.0333333\n" + "\n".join(" ".join(map(str, r)) for r in rows)
    path = tmp_path / "pose.bvh"
    path.write_text(text)
    return path


def _row(**rot):
    """One frame: the hips 90 cm up, every joint at rest unless given as (z, y, x) degrees."""
    names = [
        "LeftUpLeg",
        "LeftLeg",
        "LeftFoot",
        "RightUpLeg",
        "RightLeg",
        "RightFoot",
        "Spine",
        "LeftArm",
        "LeftForeArm",
        "RightArm",
        "RightForeArm",
    ]
    row = [0, 90, 0, 0, 0, 0]
    for n in names:
        row += list(rot.get(n, (0, 0, 0)))
    return row


def test_a_t_pose_skeleton_maps_joint_by_joint(tmp_path, spec):
    # the arms brought down from the T-pose (about the forward axis), the left knee bent 30 degrees
    # (about the file's X, the character's left), the right hip flexed 20 degrees forward
    pose = _row(LeftArm=(-90, 0, 0), RightArm=(90, 0, 0), LeftLeg=(0, 0, 30), RightUpLeg=(0, 0, -20))
    clip, info = import_bvh(_bvh(tmp_path, [pose, pose]), spec, CMU, contact=False)
    j = {n: clip.joint_pos[0, i] for i, n in enumerate(clip.joint_names)}
    assert j["left_knee"] == pytest.approx(np.radians(30), abs=1e-6)
    assert j["right_hip_pitch"] == pytest.approx(-np.radians(20), abs=1e-6)  # our hip pitch is negative forward
    for name in ("left_shoulder_roll", "right_shoulder_roll", "left_shoulder_pitch", "left_hip_yaw", "left_hip_roll"):
        assert abs(j[name]) < 1e-6, name  # arms hanging down are our zero pose
    assert info["clamped"] == 0
    # the T-pose itself is arms out sideways: the shoulder rolls to its limit, and the count says so
    rest = _row()
    clip, info = import_bvh(_bvh(tmp_path, [rest, rest]), spec, CMU, contact=False)
    roll = clip.joint_pos[0, clip.joint_names.index("left_shoulder_roll")]
    assert roll == pytest.approx(min(np.pi / 2, spec.joint_upper[spec.joint_names.index("left_shoulder_roll")]))


def test_our_walk_survives_the_round_trip_through_bvh(tmp_path, spec):
    walk = load_clip(WALK)
    path = tmp_path / "walk.bvh"
    skeleton = export_bvh(walk, spec, path, up="y", arms_out=True)  # Y-up, T-pose rest, as mocap files are
    bvh = parse_bvh(path.read_text())
    assert len(bvh.motion) == walk.num_frames and bvh.frame_time == pytest.approx(1 / 60, rel=1e-6)
    clip, info = import_bvh(path, spec, skeleton, fps=60.0, loop="wrap", contact=False)
    assert info["clamped"] == 0 and clip.num_frames == walk.num_frames
    np.testing.assert_allclose(clip.joint_pos, walk.joint_pos, atol=1e-5)  # 6 decimals of degrees in the file
    np.testing.assert_allclose(clip.root_pos[:, :2], walk.root_pos[:, :2], atol=1e-5)
    # and through the command line, with the foot lock on: still plausible
    out = tmp_path / "imported.txt"
    assert main(["export-bvh", str(WALK), "--out", str(tmp_path / "cli.bvh")]) == 0  # writes cli.yaml beside it
    assert (
        main(
            [
                "import-bvh",
                str(tmp_path / "cli.bvh"),
                "--skeleton",
                str(tmp_path / "cli.yaml"),
                "--loop",
                "wrap",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    r = clip_report(load_clip(out), spec)
    assert plausibility_problems(r) == [] and r["max_stance_slide_mm"] < 20


def test_bad_bvh_files_are_named(tmp_path, spec):
    path = tmp_path / "typo.bvh"
    path.write_text(HIERARCHY.replace("OFFSET 9 -6 0", "OFSET 9 -6 0") + "Frames: 2\n")
    with pytest.raises(ClipError, match=r"typo.bvh:8: expected 'OFFSET', found 'OFSET'"):
        import_bvh(path, spec, CMU)
    with pytest.raises(ClipError, match="2 frames of 39 channels need 78 numbers, found 77"):
        import_bvh(_bvh(tmp_path, [_row(), _row()[:-1]]), spec, CMU)
    with pytest.raises(ClipError, match="no joint 'Pelvis'"):
        import_bvh(_bvh(tmp_path, [_row(), _row()]), spec, {**CMU, "joints": {**CMU["joints"], "root": "Pelvis"}})
    bad_map = tmp_path / "map.yaml"
    bad_map.write_text("up: y\njoints: {root: Hips}\n")
    with pytest.raises(ClipError, match="'joints' lacks"):
        load_skeleton_map(bad_map)
