"""Retargeting with contact: stance detection, the foot lock, and the seam of a looping clip."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_motion import WALK

from humanoid_rl.motion import Kinematics, clip_report, load_clip, plausibility_problems
from humanoid_rl.motion.gait import sole_corners_world
from humanoid_rl.motion.retarget import ContactParams, detect_stance, plant_feet, stance_segments


def test_stance_needs_a_low_slow_level_sole_and_ignores_blips():
    f, fps = 60, 60.0
    low = np.zeros((f, 2))
    low[:, 0] = 0.05  # the left foot swings 5 cm up ...
    low[10:40, 0] = 0.0  # ... except for a stance from frame 10 to 39
    low[50:53, 0] = 0.0  # and a 3-frame touch (shorter than min_stance): noise
    centre = np.zeros((f, 2, 2))
    centre[:, 0, 0] = np.where(low[:, 0] > 0, np.arange(f) * 0.05, 0.0)  # moving at 3 m/s when up
    centre[20, 0, 0] = 0.05  # a one-frame glitch inside the stance (3 m/s out and back)
    pitch = np.zeros((f, 2))
    pitch[36:40, 0] = 0.3  # the heel lifts for the last 4 frames: toe-off belongs to the swing
    mask = detect_stance(low, centre, pitch, fps)
    assert stance_segments(mask[:, 0]) == [(10, 36)]
    assert mask[:, 1].all()  # the right foot stands throughout
    strict = detect_stance(low, centre, pitch, fps, ContactParams(min_stance=0.0))
    assert not strict[20:22, 0].all() and strict[50:53, 0].all()  # without the filter the glitch and the touch show


def _sliding_walk():
    """The generated walk with its root path stretched 1.5 times: the copied legs now skate."""
    walk = load_clip(WALK)
    root = walk.root_pos.copy()
    root[:, 0] *= 1.5
    return dataclasses.replace(walk, root_pos=root)


def _sole_centres(clip):
    kin = Kinematics(clip.urdf_path, clip.joint_names)
    return sole_corners_world(kin, clip.feet, clip.root_pos, clip.root_quat, clip.joint_pos).mean(2)  # (F, 2, 3)


@pytest.fixture(scope="module")
def planted(spec):
    return plant_feet(_sliding_walk(), spec)


def test_planted_feet_stop_sliding_and_the_clip_stays_plausible(spec, planted):
    skating = clip_report(_sliding_walk(), spec)
    assert skating["max_stance_slide_mm"] > 100  # what the fix is for
    clip, info = planted
    r = clip_report(clip, spec)
    assert r["max_stance_slide_mm"] < 20 and r["lowest_sole_point_m"] >= -0.005, r
    assert r["min_joint_margin_rad"] >= 0 and r["swing_clearance_m"] >= 0.03
    assert r["speed_m_s"] == pytest.approx(0.6, abs=1e-3)  # the root's horizontal path is the source's
    assert plausibility_problems(r) == []
    assert info["max_stance_error_m"] < 2e-3 and info["left_stance_frames"] > 20
    # the arms are not touched
    arms = [i for i, n in enumerate(clip.joint_names) if "shoulder" in n or "elbow" in n]
    assert np.array_equal(clip.joint_pos[:, arms], load_clip(WALK).joint_pos[:, arms])


def test_the_root_is_lowered_only_where_a_stance_foot_needs_it(spec, planted):
    """The stretched walk's stance feet cannot reach at toe-off: the root dips there, not all along."""
    clip, info = planted
    uniform, everywhere = plant_feet(_sliding_walk(), spec, ContactParams(dip=100.0))  # a dip as wide as the clip
    assert everywhere["root_lowered_mean_m"] == pytest.approx(everywhere["root_lowered_m"], abs=1e-4)
    assert info["root_lowered_mean_m"] < info["root_lowered_m"] - 0.005
    assert clip.root_pos[:, 2].mean() > uniform.root_pos[:, 2].mean() + 0.005
    knees = [i for i, n in enumerate(clip.joint_names) if "knee" in n]
    assert clip.joint_pos[:, knees].mean() < uniform.joint_pos[:, knees].mean() - 0.05  # straighter legs
    assert info["max_stance_error_m"] < 2e-3
    assert clip.root_pos[-1, 2] == pytest.approx(clip.root_pos[0, 2])  # the dip wraps around the seam


def test_a_stance_across_the_seam_is_one_planted_stance(spec, planted):
    clip, _ = planted
    kin = Kinematics(clip.urdf_path, clip.joint_names)
    corners = sole_corners_world(kin, clip.feet, clip.root_pos, clip.root_quat, clip.joint_pos)
    centres = corners.mean(2)
    on_ground = corners[..., 2].max(-1) < 2e-3  # every sole corner within 2 mm: planted flat
    right = 1  # the generator lifts the right foot at mid-cycle, so its stance spans the loop point
    assert on_ground[0, right] and on_ground[-1, right]
    stride = clip.root_pos[-1] - clip.root_pos[0]
    # one cycle on, the planted foot is where it was, one stride further: the seam does not move it
    np.testing.assert_allclose(centres[-1, right, :2], centres[0, right, :2] + stride[:2], atol=2e-3)
    seam = [f for f in range(clip.num_frames) if on_ground[f, right] and (f < 5 or f > clip.num_frames - 6)]
    head = [f for f in seam if f < 5]
    assert np.ptp(centres[head, right, :2], axis=0).max() < 2e-3
    np.testing.assert_allclose(clip.joint_pos[-1], clip.joint_pos[0])


def test_the_shipped_mocap_clip_is_a_planted_plausible_walk(spec):
    from humanoid_rl import PROJECT_ROOT

    clip = load_clip(PROJECT_ROOT / "clips" / "deepmimic_walk.txt")
    r = clip_report(clip, spec)
    assert plausibility_problems(r) == [] and clip.loop == "wrap"
    assert r["max_stance_slide_mm"] < 20 and r["lowest_sole_point_m"] >= -0.005 and r["min_joint_margin_rad"] >= 0
    assert clip.header["retarget"].startswith("contact")
