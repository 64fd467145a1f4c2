"""The robot: URDF, its generator, the robot yaml and their validation."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np
import pytest
import yourdfpy

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.robot import RobotSpec

URDF = PROJECT_ROOT / "assets" / "humanoid16.urdf"
JOINTS = [
    f"{side}_{j}"
    for side in ("left", "right")
    for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "shoulder_pitch", "shoulder_roll", "elbow")
]


@pytest.fixture(scope="module")
def urdf() -> yourdfpy.URDF:
    return yourdfpy.URDF.load(str(URDF), build_scene_graph=True, load_meshes=False)


def test_urdf_has_16_revolute_joints_with_limits(urdf):
    assert sorted(urdf.actuated_joint_names) == sorted(JOINTS)
    for name in JOINTS:
        j = urdf.joint_map[name]
        assert j.type == "revolute"
        assert j.limit.lower < 0.0 <= j.limit.upper or j.limit.lower <= 0.0 < j.limit.upper
        assert j.limit.effort > 0 and j.limit.velocity > 0
    for link in ("pelvis", "torso", "left_foot", "right_foot", "left_hand", "right_hand"):
        assert link in urdf.link_map
    assert urdf.base_link == "pelvis"


def test_inertias_positive_definite_and_mass_in_range(urdf):
    total = 0.0
    for link in urdf.robot.links:
        inertia = np.asarray(link.inertial.inertia)
        assert np.allclose(inertia, inertia.T)
        assert np.linalg.eigvalsh(inertia).min() > 0, link.name
        # triangle inequality of principal moments holds for every physical body
        a, b, c = np.linalg.eigvalsh(inertia)
        assert a + b >= c * (1 - 1e-9), link.name
        total += link.inertial.mass
    assert 20.0 <= total <= 35.0


def _collision_z_extent(urdf: yourdfpy.URDF) -> tuple[float, float]:
    lo, hi = np.inf, -np.inf
    for link in urdf.robot.links:
        pose = urdf.get_transform(link.name, urdf.base_link)
        for col in link.collisions:
            g = col.geometry
            centre = (pose @ (col.origin if col.origin is not None else np.eye(4)))[2, 3]
            half = (
                g.box.size[2] / 2
                if g.box is not None
                else g.cylinder.length / 2
                if g.cylinder is not None
                else g.sphere.radius
            )
            lo, hi = min(lo, centre - half), max(hi, centre + half)
    return lo, hi


def test_height_in_range_and_feet_are_flat_boxes(urdf):
    lo, hi = _collision_z_extent(urdf)
    assert 1.0 <= hi - lo <= 1.3
    for foot in ("left_foot", "right_foot"):
        (col,) = urdf.link_map[foot].collisions
        assert col.geometry.box is not None
        sole = (urdf.get_transform(foot, urdf.base_link) @ col.origin)[2, 3] - col.geometry.box.size[2] / 2
        assert sole == pytest.approx(lo, abs=1e-9)  # the soles are the lowest points


def test_committed_urdf_is_what_the_generator_writes(tmp_path):
    spec = importlib.util.spec_from_file_location("make_humanoid16", PROJECT_ROOT / "assets" / "make_humanoid16.py")
    gen = importlib.util.module_from_spec(spec)
    sys.modules["make_humanoid16"] = gen  # dataclasses look their module up while executing it
    spec.loader.exec_module(gen)
    links, joints = gen.build()
    assert gen.to_urdf(links, joints) == URDF.read_text()


def test_spec_resolves_patterns_per_joint(spec, robot_dict):
    assert set(spec.joint_names) == set(JOINTS)
    i = spec.joint_names.index("right_knee")
    assert spec.stiffness[i] == robot_dict["stiffness"]["*_knee"]
    assert spec.default_joint_pos[i] == pytest.approx(0.4)
    assert spec.default_joint_pos[spec.joint_names.index("left_elbow")] == 0.0
    re = spec.reordered(list(reversed(spec.joint_names)))
    assert re.stiffness[re.joint_names.index("right_knee")] == spec.stiffness[i]


def test_action_scale_is_a_number_patterns_or_mjlabs_rule(robot_dict):
    one = RobotSpec.from_dict({**robot_dict, "action_scale": 0.25}, source="test.yaml")
    assert one.action_scale == (0.25,) * 16
    knees = RobotSpec.from_dict({**robot_dict, "action_scale": {"*_knee": 0.5, "*": 0.25}}, source="test.yaml")
    assert [knees.action_scale[knees.joint_names.index(j)] for j in ("left_knee", "left_elbow")] == [0.5, 0.25]
    rule = {"rule": "effort_over_stiffness", "factor": 0.25}
    ruled = RobotSpec.from_dict({**robot_dict, "action_scale": rule}, source="test.yaml")
    np.testing.assert_allclose(ruled.action_scale, 0.25 * np.divide(ruled.joint_effort, ruled.stiffness))
    re = ruled.reordered(list(reversed(ruled.joint_names)))  # the scales follow their joints
    i = ruled.joint_names.index("right_knee")
    assert re.action_scale[re.joint_names.index("right_knee")] == ruled.action_scale[i]


@pytest.mark.parametrize(
    "change, message",
    [
        ({"stifness": 1}, "unknown key"),
        ({"action_scale": {"rule": "effort", "factor": 0.25}}, r"as a rule must be .*effort_over_stiffness"),
        ({"action_scale": {"rule": "effort_over_stiffness"}}, "action_scale as a rule must be"),
        ({"action_scale": {"rule": "effort_over_stiffness", "factor": -1}}, "action_scale.factor must be"),
        ({"action_scale": {"*_knee": 0.5}}, "'action_scale' has no value for joint"),
        ({"action_scale": {"*": 0.0}}, "action_scale for joint 'left_hip_yaw' must be a finite number > 0"),
        ({"description": "assets/nope.urdf"}, "not found"),
        ({"feet": ["left_foot", "left_toe"]}, "left_toe"),
        ({"stiffness": {"*_hip_*": 100}}, "no value for joint"),
        ({"damping": {"*": 1, "*_wrist": 2}}, "matches no joint"),
        ({"default_pose": {"left_knee": 3.0}}, "outside its limits"),
        (
            {"sole_spheres": {"grid": [3, 2], "radius": 0.01}},
            r"test.yaml: sole_spheres must be .*grid: \[nx, ny\], radius",
        ),
        ({"sole_spheres": {"grid": [0, 2], "radius": 0.01, "below": 0}}, "sole_spheres must be"),
        ({"sole_spheres": {"grid": [3, 2], "radius": 0.01, "below": -0.01}}, "sole_spheres must be"),
    ],
)
def test_spec_errors_name_the_problem(robot_dict, change, message):
    with pytest.raises(ValueError, match=message):
        RobotSpec.from_dict({**robot_dict, **change}, source="test.yaml")


def test_urdf_without_limits_is_rejected(tmp_path, robot_dict):
    bad = tmp_path / "bad.urdf"
    bad.write_text(URDF.read_text().replace('effort="100"', 'effort="0"', 1))
    with pytest.raises(ValueError, match="effort"):
        RobotSpec.from_dict({**robot_dict, "description": str(bad)}, source="test.yaml")
