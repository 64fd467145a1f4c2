"""Which robot shapes touch the ground (``sim.ground_contact``), the geometric fall flag that goes
with feet-only contact, and the ground-height lookup it relies on."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import torch
from sims import DEVICE, NO_RANDOMIZATION, zero_gains

from humanoid_rl.sim import HumanoidSim, SimConfig, TerrainConfig

COARSE = TerrainConfig(kind="rough", resolution=0.4)  # the heightfield at its bump grid


def feet_sim(spec, n: int = 2, *, terrain: TerrainConfig = COARSE, mode: str = "feet") -> HumanoidSim:
    return HumanoidSim(
        spec,
        world_count=n,
        device=DEVICE,
        sim=SimConfig(ground_contact=mode),
        terrain=terrain,
        randomization=NO_RANDOMIZATION,
    )


def yaw_pitch_quat(pitch: float) -> torch.Tensor:
    """(x, y, z, w) of a rotation by ``pitch`` about the world y axis."""
    return torch.tensor([0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2)])


def flattest_spot(sim: HumanoidSim, spec) -> torch.Tensor:
    """(3,) a base position over the 2 x 2 cells of the heightfield, within 10 m of the origin,
    whose heights span the least."""
    h = sim.ground_height.heights
    windows = h.unfold(0, 3, 1).unfold(1, 3, 1)  # (n-2, n-2, 3, 3)
    span = windows.amax((-1, -2)) - windows.amin((-1, -2))
    n, cell = h.shape[0], sim.ground_height.cell
    centre = (torch.arange(n - 2, device=h.device) + 1) * cell - sim.ground_height.half
    near = centre.abs() < 10.0
    span[~near] = float("inf")
    span[:, ~near] = float("inf")
    row, col = divmod(int(span.argmin()), n - 2)
    return torch.tensor([float(centre[col]), float(centre[row]), spec.spawn_height], device=h.device)


@pytest.fixture(scope="module")
def coarse_feet(spec) -> HumanoidSim:
    return feet_sim(spec)


@pytest.mark.parametrize("resolution", [0.4, 0.1])
def test_ground_height_is_the_heightfield_mujoco_collides_with(spec, resolution):
    """A ray cast down onto MuJoCo's own model of the heightfield lands where GroundHeight says,
    also inside cells, where MuJoCo's triangles and a bilinear patch differ by centimetres."""
    sim = feet_sim(spec, 1, terrain=TerrainConfig(kind="rough", resolution=resolution))
    m = sim.solver.mj_model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    rng = np.random.default_rng(0)
    xy = rng.uniform(3.0, 25.0, size=(100, 2)) * rng.choice([-1.0, 1.0], size=(100, 2))  # away from the robot
    hit = np.array(
        [
            1.0
            - mujoco.mj_ray(m, d, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, np.zeros(1, np.int32))
            for x, y in xy
        ]
    )
    ours = sim.ground_height(torch.tensor(xy, dtype=torch.float32, device=sim.device)).cpu().numpy()
    assert np.abs(hit - ours).max() < 1e-4
    # and a bilinear patch would not be: the check above can tell the two apart
    h, cell = sim.ground_height.heights.cpu().numpy(), resolution
    u = (xy + COARSE.size / 2) / cell
    i, w = np.floor(u).astype(int), u - np.floor(u)
    bilinear = (h[i[:, 1], i[:, 0]] * (1 - w[:, 0]) + h[i[:, 1], i[:, 0] + 1] * w[:, 0]) * (1 - w[:, 1]) + (
        h[i[:, 1] + 1, i[:, 0]] * (1 - w[:, 0]) + h[i[:, 1] + 1, i[:, 0] + 1] * w[:, 0]
    ) * w[:, 1]
    if resolution == 0.4:
        assert np.abs(hit - bilinear).max() > 5e-3


def test_only_the_feet_collide_with_the_ground(spec, coarse_feet):
    m = coarse_feet.solver.mj_model
    feet = {i + 1 for i in coarse_feet.foot_ids}  # MuJoCo body 0 is the world
    robot = [g for g in range(m.ngeom) if m.geom_bodyid[g] != 0]
    colliding = {g for g in robot if m.geom_contype[g] | m.geom_conaffinity[g]}
    assert colliding and {m.geom_bodyid[g] for g in colliding} == feet
    assert len(robot) > 2 * len(colliding)  # the other shapes are still in the model (renders draw them)
    studs = feet_sim(spec, 1, mode="studs").solver.mj_model
    kinds = {
        int(studs.geom_type[g])
        for g in range(studs.ngeom)
        if studs.geom_bodyid[g] != 0 and studs.geom_contype[g] | studs.geom_conaffinity[g]
    }
    assert kinds == {int(mujoco.mjtGeom.mjGEOM_SPHERE)}
    with pytest.raises(ValueError, match="ground_contact=studs needs robot.sole_spheres"):
        feet_sim(dataclass_replace(spec, sole_spheres=None), 1, mode="studs")
    with pytest.raises(ValueError, match=r"sim.ground_contact must be one of \['all', 'feet', 'studs'\]"):
        SimConfig(ground_contact="hands")


def dataclass_replace(spec, **kw):
    import dataclasses

    return dataclasses.replace(spec, **kw)


def test_geometric_fall_flag_standing_lying_kneeling(spec, coarse_feet):
    sim, n = coarse_feet, 2
    every = torch.ones(n, dtype=torch.bool)
    # standing on the flattest patch of rough ground (on some slopes a robot that only holds its pose
    # tips over): not fallen, for two seconds
    sim.reset(every, root_pos=flattest_spot(sim, spec).expand(n, 3), random_xy=False)
    for _ in range(120):
        sim.step()
        assert not sim.fallen.any()
    assert (sim.shape_clearance() > 0.02).all()
    # lying on its back, the base 3 cm above the ground: fallen at once
    sim.reset(
        every, root_pos=torch.tensor([0.0, 0.0, 0.03]).expand(n, 3), root_quat=yaw_pitch_quat(-math.pi / 2).expand(n, 4)
    )
    assert (sim.shape_clearance().amin(-1) < 0).all()
    sim.step()
    assert sim.fallen.all()
    # kneeling: thighs upright, shins back along the ground, the knees 1 cm into it (the arms raised
    # forward, so that the shins are the only parts that reach the ground)
    pose = sim.default_joint_pos.clone()
    for joint, angle in {"hip_pitch": 0.0, "knee": 1.5, "ankle_pitch": 0.0, "shoulder_pitch": -1.5}.items():
        for side in ("left", "right"):
            pose[sim.joint_names.index(f"{side}_{joint}")] = angle
    sim.reset(every, joint_pos=pose.expand(n, -1), random_xy=False)
    shins = [i for i, b in enumerate(sim._fall_geometry.body.tolist()) if sim.body_names[b].endswith("_shin")]
    others = [i for i in range(sim._fall_geometry.body.numel()) if i not in shins]
    drop = sim.shape_clearance()[:, shins].amin(-1) + 0.01
    root = torch.tensor([0.0, 0.0, spec.spawn_height]) - drop[:, None] * torch.tensor([0.0, 0.0, 1.0])
    sim.reset(every, joint_pos=pose.expand(n, -1), root_pos=root, random_xy=False)
    clearance = sim.shape_clearance()
    assert (clearance[:, shins].amin(-1) < 0).all() and (clearance[:, others] > 0).all()  # the knees alone
    sim.step()
    assert sim.fallen.all()


def test_geometric_fall_flag_agrees_with_contact_forces_on_recorded_falls(spec):
    """On the contact path (every shape collides) robots without PD gains collapse; the first step
    each world's geometric flag fires is within two steps (33 ms) of the contact-force flag's."""
    n = 6
    sim = HumanoidSim(
        zero_gains(spec),
        world_count=n,
        device=DEVICE,
        sim=SimConfig(ground_contact="all"),
        terrain=COARSE,
        randomization=NO_RANDOMIZATION,
    )
    sim.reset(torch.ones(n, dtype=torch.bool))
    sim.push(
        torch.ones(n, dtype=torch.bool),
        torch.tensor(
            [[0.6, 0.0, 0.0], [-0.6, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, -0.6, 0.0], [0.4, 0.4, 0.0], [0.0, 0.0, 0.0]]
        ),
    )
    first_contact = torch.full((n,), -1)
    first_geometric = torch.full((n,), -1)
    for step in range(150):
        sim.step()
        geometric = (sim.shape_clearance() <= 0).any(-1).cpu()
        first_contact = torch.where((first_contact < 0) & sim.fallen.cpu(), step, first_contact)
        first_geometric = torch.where((first_geometric < 0) & geometric, step, first_geometric)
    assert (first_contact >= 0).all() and (first_geometric >= 0).all(), (first_contact, first_geometric)
    assert (first_contact - first_geometric).abs().max() <= 2, (first_contact, first_geometric)
