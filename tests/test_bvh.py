"""The BVH importer: a hand-written T-pose skeleton, our walk written in each convention real files use, real
files from public datasets (when present in the mocap cache folder), and bad files."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.clips import main
from humanoid_rl.motion import ClipError, GaitParams, clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.bvh import export_bvh, find_limbs, import_bvh, joint_side, load_skeleton_map, parse_bvh
from humanoid_rl.robot import load_robot_spec

sys.path.insert(0, str(PROJECT_ROOT / "bench"))
from bvh_import import CONVENTIONS, long_walk  # noqa: E402  (bench/bvh_import.py: the takes it times)

CMU = load_skeleton_map(PROJECT_ROOT / "conf" / "bvh" / "cmu.yaml")
MOCAP = Path(os.environ.get("HUMANOID_RL_MOCAP", Path.home() / ".cache" / "humanoid_rl" / "mocap"))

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


def test_a_t_pose_skeleton_gives_the_angles_of_its_limbs(tmp_path, spec):
    # left thigh 20 degrees forward and knee bent 50, right thigh 20 back: the angles come back to within
    # 3 degrees (the thigh's top is the hip roll joint, 4 cm above the pitch axis, so its direction is not
    # quite the thigh's)
    pose = _row(LeftUpLeg=(0, 0, -20), LeftLeg=(0, 0, 50), RightUpLeg=(0, 0, 20), RightLeg=(0, 0, 0))
    clip, info = import_bvh(_bvh(tmp_path, [pose, pose]), spec, contact=False)
    j = dict(zip(clip.joint_names, clip.joint_pos[0]))
    assert j["left_knee"] == pytest.approx(np.radians(50), abs=0.05)
    assert j["left_hip_pitch"] == pytest.approx(-np.radians(20), abs=0.05)  # a thigh forward: our hip pitch < 0
    assert j["right_hip_pitch"] == pytest.approx(np.radians(20), abs=0.05)  # back: > 0
    assert j["right_knee"] == pytest.approx(0.0, abs=0.05)
    # a T-pose's arms are out sideways: our shoulder roll goes as far out as its limit lets it
    roll = j["left_shoulder_roll"]
    assert roll == pytest.approx(
        min(np.pi / 2, spec.joint_upper[spec.joint_names.index("left_shoulder_roll")]), abs=2e-3
    )
    assert (info["up"], info["forward"], info["units"], info["mirrored"]) == ("+y", "+z", "cm", False)


@pytest.mark.parametrize(
    "name, side, part",
    [
        ("LeftLeg", "left", "leg"),
        ("LowerLeg_L", "left", "lowerleg"),
        ("l_knee", "left", "knee"),
        ("LHipJoint", "left", "hipjoint"),
        ("mixamorig:RightForeArm", "right", "forearm"),
        ("Bip01 R Calf", "right", "calf"),
        ("Hand_R", "right", "hand"),
        ("lowerback", None, None),
    ],
)
def test_joint_names_tell_their_side(name, side, part):
    assert joint_side(name) == (None if side is None else (side, part))


@pytest.mark.parametrize("convention", list(CONVENTIONS))
def test_each_convention_imports_without_a_map_into_a_plausible_cycle(tmp_path, spec, convention):
    kw = CONVENTIONS[convention]
    path = tmp_path / f"{convention}.bvh"
    # a human-sized subject (legs of 0.84 m): the units are told by the legs' length
    export_bvh(long_walk(spec, fps=30.0 if convention == "bandai" else 60.0), spec, path, size=1.5, **kw)
    clip, info = import_bvh(path, spec, cycle="auto")
    assert info["units"] == kw["units"] and info["up"] == ("+y" if kw["up"] == "y" else "+z")
    assert info["mirrored"] == kw.get("mirror", False)
    assert info["scale"] == pytest.approx(1 / 1.5, rel=0.02)  # the subject's size, undone
    assert clip.loop == "wrap"
    report = clip_report(clip, spec)
    assert plausibility_problems(report) == [], report
    assert report["max_stance_slide_mm"] < 20 and abs(report["lowest_sole_point_m"]) <= 5e-3
    assert 0.03 <= report["swing_clearance_m"] <= 0.15
    assert report["speed_m_s"] == pytest.approx(GaitParams().speed, rel=0.15)  # the source's own speed


def test_the_g1_takes_the_same_file(tmp_path):
    g1 = load_robot_spec("g1")
    path = tmp_path / "walk.bvh"
    export_bvh(long_walk(load_robot_spec("humanoid16"), fps=60.0), load_robot_spec("humanoid16"), path)
    clip, _ = import_bvh(path, g1, cycle="auto")
    assert plausibility_problems(clip_report(clip, g1)) == []
    assert _largest_spike(clip) < 0.5  # no leg solve took another branch for a frame (the G1's hips turn 158 deg)


def _largest_spike(clip) -> float:
    """rad: the largest distance of an angle from the mean of its two neighbours' (a frame that flipped)."""
    q = clip.joint_pos
    return float(np.abs(q[1:-1] - (q[:-2] + q[2:]) / 2).max())


REAL = {
    # file in the mocap cache folder: where it comes from (docs/results.md gives each licence; none is committed)
    "bandai_walk_normal_001.bvh": "Bandai-Namco-Research-Motiondataset, dataset-1_walk_normal_001.bvh",
    "cmu_131_02.bvh": "CMU Graphics Lab mocap, subject 131 trial 02 (cgspeed BVH, via yuki-koyama/bvh11)",
    "pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh": "omimo/PyMO demos/data",
}


@pytest.mark.parametrize("name", list(REAL))
def test_real_walks_import_without_a_map(tmp_path, name):
    path = MOCAP / name
    if not path.is_file():
        pytest.skip(f"{path} is not there ({REAL[name]}; docs/results.md says where to get it)")
    for robot in ("humanoid16", "g1", "t1"):  # through the command line, as a user would
        out = tmp_path / f"{robot}.txt"
        assert main(["import-bvh", str(path), "--cycle", "auto", "--robot", robot, "--out", str(out)]) == 0
        spec = load_robot_spec(robot)
        assert plausibility_problems(clip_report(load_clip(out), spec)) == [], robot
        assert _largest_spike(load_clip(out)) < 0.5, robot


def test_an_implausible_import_is_refused_and_not_written(tmp_path, spec, capsys):
    path = tmp_path / "walk.bvh"
    export_bvh(long_walk(spec, fps=60.0), spec, path, names="lafan", up="y")
    out = tmp_path / "never.txt"
    # told the wrong up axis, the importer makes nonsense of it: it says so and writes nothing
    with pytest.raises(SystemExit) as e:  # the one-line error of a bad input, exit status 2
        main(["import-bvh", str(path), "--cycle", "auto", "--up", "z", "--out", str(out)])
    assert e.value.code == 2 and not out.exists()
    err = capsys.readouterr().err
    assert "detected up +z" in err and "--up" in err


def test_bad_bvh_files_are_named(tmp_path, spec):
    path = tmp_path / "typo.bvh"
    path.write_text(HIERARCHY.replace("OFFSET 9 -6 0", "OFSET 9 -6 0") + "Frames: 2\n")
    with pytest.raises(ClipError, match=r"typo.bvh:8: expected 'OFFSET', found 'OFSET'"):
        import_bvh(path, spec)
    with pytest.raises(ClipError, match="2 frames of 39 channels need 78 numbers, found 77"):
        import_bvh(_bvh(tmp_path, [_row(), _row()[:-1]]), spec)
    with pytest.raises(ClipError, match="no joint 'Pelvis'"):
        import_bvh(_bvh(tmp_path, [_row(), _row()]), spec, {"joints": {"left_knee": "Pelvis"}})
    renamed = tmp_path / "renamed.bvh"
    renamed.write_text(_bvh(tmp_path, [_row(), _row()]).read_text().replace("LeftLeg", "Shank1"))
    with pytest.raises(ClipError, match=r"no left knee .* name it in a skeleton map"):
        import_bvh(renamed, spec)
    bad_map = tmp_path / "map.yaml"
    bad_map.write_text("up: y\njoints: {left_thigh: Hips}\n")
    with pytest.raises(ClipError, match="'joints' keys \\['left_thigh'\\] are not keypoints"):
        load_skeleton_map(bad_map)


def test_the_source_is_drawn_above_the_clip(tmp_path, spec):
    path = tmp_path / "walk.bvh"
    export_bvh(long_walk(spec, fps=60.0), spec, path, size=1.5)
    out = tmp_path / "walk.txt"
    assert main(["import-bvh", str(path), "--cycle", "auto", "--out", str(out)]) == 0
    assert main(["show", str(out), "--source", str(path), "--out", str(tmp_path / "walk.png")]) == 0
    assert (tmp_path / "walk.png").stat().st_size > 10_000


def test_the_shipped_skeleton_map_names_the_same_joints_as_the_names_do(tmp_path):
    bvh = parse_bvh(_bvh(tmp_path, [_row(), _row()]).read_text())
    by_name = find_limbs(bvh)
    by_map = find_limbs(bvh, CMU["joints"])
    assert by_map == by_name


def test_a_given_forward_decides_the_handedness(tmp_path, spec):
    path = tmp_path / "walk.bvh"
    export_bvh(long_walk(spec, fps=60.0), spec, path, size=1.5, up="y")  # faces +z
    _, straight = import_bvh(path, spec, cycle="auto", contact=False, forward="z")
    _, flipped = import_bvh(path, spec, cycle="auto", contact=False, forward="-z")
    assert straight["mirrored"] is False and flipped["mirrored"] is True
