"""N humanoid worlds stepped together by Newton's SolverMuJoCo on a Warp device (CPU or CUDA).

The simulator speaks Newton's words and hands out zero-copy torch views of Newton's state
(``wp.to_torch``). Inputs are full-batch tensors plus boolean masks: no shape depends on data, so
nothing forces a host sync and the substep loop runs as one captured Warp graph.
"""

from __future__ import annotations

import contextlib
import copy
import fnmatch
import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco_warp as mjw
import newton
import numpy as np
import torch
import warp as wp
from newton.sensors import SensorContact
from newton.solvers import SolverMuJoCo

from humanoid_rl.errors import ConfigError
from humanoid_rl.robot import RobotSpec
from humanoid_rl.rotations import quat_to_matrix

from .config import RandomizationConfig, SimConfig, TerrainConfig
from .terrain import GroundHeight, add_terrain

__all__ = ["HumanoidSim"]

_ROOT_COORDS = 7  # free joint: position (3) + quaternion x, y, z, w (4)
_ROOT_DOFS = 6  # free joint: linear (3) + angular (3) velocity, world frame
# Hitting the solver's iteration limits leaves a valid (slightly less converged) state; every other
# overflow bit means a buffer dropped constraints or contacts, so that world is flagged invalid.
_ITERATION_LIMITS = int(mjw.OverflowType.ITERATIONS | mjw.OverflowType.LS_ITERATIONS)


@functools.lru_cache(maxsize=8)
def _parsed_description(path: str, is_mjcf: bool, spawn_height: float, stamp: tuple[int, int]) -> newton.ModelBuilder:
    """The robot's description file as Newton parses it, once per process while the file stays as
    it is (``stamp``: its modification time and size); each build changes a copy. The G1's MJCF with
    its meshes takes 1.1 s to parse and 0.05 s to copy, humanoid16's URDF 0.13 and 0.02 s (2-core
    CPU, 2026-12-24)."""
    b = newton.ModelBuilder()
    SolverMuJoCo.register_custom_attributes(b)
    spawn = wp.transform((0.0, 0.0, spawn_height), wp.quat_identity())
    if is_mjcf:
        b.add_mjcf(
            path,
            xform=spawn,
            floating=True,
            override_root_xform=True,  # the base at spawn_height, whatever pose the file gives it
            enable_self_collisions=False,
            parse_mujoco_options=False,  # the physics settings are sim.*'s
        )
    else:
        b.add_urdf(
            path,
            xform=spawn,
            floating=True,
            enable_self_collisions=False,
            collapse_fixed_joints=False,  # keep torso and hands as bodies: their poses are observed
        )
    return b


class HumanoidSim:
    """``world_count`` copies of one robot on shared ground, with domain randomization.

    State views, all in the world frame and refreshed in place by :meth:`step` and :meth:`reset`:
    ``root_pos`` (N, 3) [m], ``root_quat`` (N, 4) [x, y, z, w], ``root_lin_vel`` / ``root_ang_vel``
    (N, 3) [m/s, rad/s], ``joint_pos`` / ``joint_vel`` (N, J) [rad, rad/s] in ``joint_names`` order,
    ``body_pos`` (N, B, 3), ``body_quat`` (N, B, 4), ``body_lin_vel`` / ``body_ang_vel`` (N, B, 3) in
    ``body_names`` order, ``joint_torque`` (N, J) [N m] applied by the PD actuators in the last
    physics step. Flags after each step: ``body_contact`` (N, B), ``foot_contact`` (N, F),
    ``fallen`` (N,) (a body other than a foot touches the ground, paper eq. 15) and ``invalid`` (N,)
    (non-finite state or a solver buffer overflow: reset that world).

    ``sim.ground_contact`` chooses which robot shapes collide with the ground. With ``all``,
    ``fallen`` comes from the contact forces. With ``feet`` or ``studs`` the other shapes pass
    through the ground (MuJoCo then collides a handful of small shapes with the heightfield instead
    of every link), and ``fallen`` is geometric: one of them reaches down to the ground under it
    (:meth:`shape_clearance`), computed on the device after each step, with no host sync.
    """

    def __init__(
        self,
        robot: RobotSpec,
        *,
        world_count: int,
        device: str = "cpu",
        sim: SimConfig | None = None,
        terrain: TerrainConfig | None = None,
        randomization: RandomizationConfig | None = None,
        seed: int = 0,
    ) -> None:
        if world_count < 1:
            raise ConfigError(f"world_count must be >= 1, got {world_count}")
        self.cfg = sim or SimConfig()
        self.terrain_cfg = terrain or TerrainConfig()
        self.rand_cfg = randomization or RandomizationConfig()
        self.world_count = world_count
        self._init_device(device, seed)
        self.robot, robot_builder = self._build_robot(robot)
        builder = newton.ModelBuilder()
        SolverMuJoCo.register_custom_attributes(builder)
        builder.replicate(robot_builder, world_count)
        self.ground_shapes = add_terrain(builder, self.terrain_cfg)
        self.ground_height = GroundHeight(self.terrain_cfg, self.device)
        self.model = builder.finalize(device=self.wp_device)
        self._name_bodies()
        self._setup_materials()
        self._randomize_dynamics()
        self._init_solver()
        self._make_views()
        self._init_pushes_and_targets()
        self.graph, self._record_at_first_step = None, False
        self._sync()
        if self.cfg.graph_capture:
            self._capture()

    def _init_device(self, device: str, seed: int) -> None:
        """Warp's device and stream beside torch's, and the random streams."""
        wp.init()
        self.wp_device = wp.get_device(device)
        self.device = torch.device("cuda", self.wp_device.ordinal) if self.wp_device.is_cuda else torch.device("cpu")
        self._torch_stream = self._warp_stream = None
        if self.wp_device.is_cuda:
            # Warp keeps its own stream (graphs cannot be captured on torch's legacy default stream);
            # _warp_after_torch orders the two with events, without a host sync.
            self._torch_stream = wp.stream_from_torch(torch.cuda.current_stream(self.device))
            self._warp_stream = wp.get_stream(self.wp_device)
        self.generator = torch.Generator(device=self.device).manual_seed(seed)
        self._np_rng = np.random.default_rng(seed)

    def _name_bodies(self) -> None:
        """Each world's body names, and where the feet, end effectors and base are among them."""
        self.bodies_per_world = self.model.body_count // self.world_count
        self.body_names = tuple(label.split("/")[-1] for label in self.model.body_label[: self.bodies_per_world])
        self.joint_names = self.robot.joint_names
        self.num_joints = self.robot.num_joints
        self.foot_ids = tuple(self.body_names.index(f) for f in self.robot.feet)
        self.end_effector_ids = tuple(self.body_names.index(e) for e in self.robot.end_effectors)
        self.base_id = self.body_names.index(self.robot.base_link)

    def _init_solver(self) -> None:
        """MuJoCo's solver, the two states and the control, and the contacts its sensor sums."""
        self.solver = SolverMuJoCo(
            self.model,
            iterations=self.cfg.iterations,
            ls_iterations=self.cfg.ls_iterations,
            njmax=self.cfg.njmax,
            nconmax=self.cfg.nconmax,
        )
        # The iteration limits are a deliberate speed/accuracy choice: don't print them every step.
        self.solver.mjw_model.opt.warn_overflow &= ~_ITERATION_LIMITS
        self.state_0 = self.model.state()
        self.state_1 = self.model.state()
        self.control = self.model.control()
        newton.eval_fk(self.model, self.state_0.joint_q, self.state_0.joint_qd, self.state_0)
        # MuJoCo finds the contacts; this buffer only receives them with their forces, which the
        # sensor sums per (robot body, ground shape).
        self.contacts = newton.Contacts(self.solver.get_max_contact_count(), 0, device=self.wp_device)
        self.contact_sensor = SensorContact(
            self.model,
            sensing_bodies=list(range(self.model.body_count)),
            counterpart_shapes=self.ground_shapes,
            measure_total=False,
            request_contact_attributes=False,
        )
        kinds = set(self.contact_sensor.solver_observable_kinds)
        kinds |= {SolverMuJoCo.ObservableKind.QFRC_ACTUATOR, SolverMuJoCo.ObservableKind.OVERFLOW}
        self.observables = self.solver.observables(kinds=kinds, contacts=self.contacts)

    def _init_pushes_and_targets(self) -> None:
        """The push timers (each world's first push at a random phase), the reset mask, and the PD
        targets at the default pose."""
        n = self.world_count
        self._time_since_push = torch.zeros(n, device=self.device)
        self._push_phase = torch.rand(n, generator=self.generator, device=self.device) * self.rand_cfg.push.interval_s
        self._first_push_phase = self._push_phase.clone()  # what restart_push_schedule goes back to
        self._world_mask = torch.zeros(n + 1, dtype=torch.bool, device=self.device)  # + global world -1
        self._world_mask_wp = wp.from_torch(self._world_mask, dtype=wp.bool)
        self.joint_targets.copy_(self.default_joint_pos.expand(n, -1))
        if self.rand_cfg.latency.enabled:
            self._held_targets.copy_(self.joint_targets)
            self._applied_targets.copy_(self.joint_targets)

    @contextlib.contextmanager
    def _warp_after_torch(self):
        """Warp work inside runs after the torch work queued before it, and torch work queued
        after it waits for it (CUDA stream events; nothing to do on CPU)."""
        if self._warp_stream is None:
            yield
            return
        self._warp_stream.wait_stream(self._torch_stream)
        yield
        self._torch_stream.wait_stream(self._warp_stream)

    # ------------------------------------------------------------------ building
    def _build_robot(self, spec: RobotSpec) -> tuple[RobotSpec, newton.ModelBuilder]:
        path = Path(spec.description)
        stat = path.stat()
        stamp = (stat.st_mtime_ns, stat.st_size)
        b = copy.deepcopy(_parsed_description(str(path), spec.is_mjcf, float(spec.spawn_height), stamp))
        # Newton orders joints depth-first; the spec follows whatever order it chose.
        dof_joints = [
            (label.split("/")[-1], b.joint_qd_start[j])
            for j, label in enumerate(b.joint_label)
            if b.joint_type[j] in (newton.JointType.REVOLUTE, newton.JointType.PRISMATIC)
        ]
        names = [name for name, _ in sorted(dof_joints, key=lambda t: t[1])]
        spec = spec.reordered(names)
        if spec.collision_shapes is not None:
            _keep_collision_shapes(b, spec)
        if spec.sole_spheres is not None:
            _spheres_for_soles(b, spec)
        self._fall_shapes = _limit_ground_contact(b, spec, self.cfg.ground_contact)
        if b.joint_dof_count != _ROOT_DOFS + spec.num_joints:
            raise ConfigError(f"{spec.description}: expected a floating base and {spec.num_joints} 1-DOF joints")
        for i in range(spec.num_joints):
            dof = _ROOT_DOFS + i
            b.joint_target_ke[dof] = spec.stiffness[i]
            b.joint_target_kd[dof] = spec.damping[i]
            b.joint_effort_limit[dof] = spec.joint_effort[i]  # the motor's torque limit (an MJCF gives none)
            b.joint_target_mode[dof] = int(newton.JointTargetMode.POSITION)
            b.joint_armature[dof] = spec.armature[i]
            b.joint_q[_ROOT_COORDS + i] = spec.default_joint_pos[i]
            b.joint_target_q[_ROOT_COORDS + i] = spec.default_joint_pos[i]
        return spec, b

    def _robot_shapes(self) -> np.ndarray:
        return np.flatnonzero(self.model.shape_body.numpy() >= 0)

    def _setup_materials(self) -> None:
        # MuJoCo takes the larger friction of a contact pair unless one geom has higher priority.
        # Robot geoms get priority 1, so a contact uses the robot shape's (per-world) friction;
        # it defaults to the terrain's friction and is what friction randomization draws.
        shapes = self._robot_shapes()
        priority = self.model.mujoco.geom_priority.numpy()
        priority[shapes] = 1
        self.model.mujoco.geom_priority.assign(priority)
        mu = self.model.shape_material_mu.numpy()
        mu[shapes] = self.terrain_cfg.friction
        self.model.shape_material_mu.assign(mu)

    def _randomize_dynamics(self) -> None:
        """Start-up randomization: per-world friction, link masses, gains, motor strength and payload,
        written into the model before MuJoCo's solver is made from it (the solver takes each world's
        values as it converts the model: no second pass over MuJoCo's constants, 0.04-0.1 s of a
        build of 4 worlds on a CPU; rollouts the same bit for bit, 2026-12-24)."""
        n, rc = self.world_count, self.rand_cfg
        self.friction = torch.full((n,), self.terrain_cfg.friction, device=self.device)
        self.mass_scale = torch.ones(n, self.bodies_per_world, device=self.device)
        if rc.friction.enabled:
            lo, hi = rc.friction.range
            per_world = self._np_rng.uniform(lo, hi, size=n)
            shapes = self._robot_shapes()
            mu = self.model.shape_material_mu.numpy()
            mu[shapes] = per_world[self.model.shape_world.numpy()[shapes]]
            self.model.shape_material_mu.assign(mu)
            self.friction.copy_(torch.as_tensor(per_world, dtype=torch.float32))
        if rc.mass.enabled:
            lo, hi = rc.mass.range
            patterns = [p for p in rc.mass.links if p != "legs"]
            unmatched = [p for p in patterns if not fnmatch.filter(self.body_names, p)]
            if unmatched:
                raise ConfigError(
                    f"randomization.mass.links {unmatched} match no link; links are {list(self.body_names)}"
                )
            legs = self.leg_links() if "legs" in rc.mass.links else set()
            chosen = [
                i
                for i, name in enumerate(self.body_names)
                if i in legs or any(fnmatch.fnmatchcase(name, p) for p in patterns)
            ]
            scale = np.ones((n, self.bodies_per_world), dtype=np.float32)
            scale[:, chosen] = self._np_rng.uniform(lo, hi, size=(n, len(chosen)))
            self._scale_masses(torch.as_tensor(scale, device=self.device))  # the solver hears of it below
        self._randomize_gains()
        self._randomize_motor_strength()
        self._randomize_payload()

    def _randomize_gains(self) -> None:
        """Start-up: each world's PD stiffness and damping scaled (``randomization.gains``);
        ``gain_scale`` (N, 2) keeps each world's (stiffness, damping) factors."""
        n, rc = self.world_count, self.rand_cfg.gains
        self.gain_scale = torch.ones(n, 2, device=self.device)
        if not rc.enabled:
            return
        scale = np.stack([self._np_rng.uniform(*rc.stiffness, size=n), self._np_rng.uniform(*rc.damping, size=n)], -1)
        dofs = self.model.joint_dof_count // n
        for name, column in (("joint_target_ke", 0), ("joint_target_kd", 1)):
            gains = getattr(self.model, name).numpy().reshape(n, dofs)
            gains[:, _ROOT_DOFS:] *= scale[:, column : column + 1]
            getattr(self.model, name).assign(gains.reshape(-1))
        self.gain_scale.copy_(torch.as_tensor(scale, dtype=torch.float32))

    def _randomize_motor_strength(self) -> None:
        """Start-up: each world's joint torque limits scaled (``randomization.motor_strength``);
        ``effort_scale`` (N,) keeps each world's factor."""
        n, rc = self.world_count, self.rand_cfg.motor_strength
        self.effort_scale = torch.ones(n, device=self.device)
        if not rc.enabled:
            return
        scale = self._np_rng.uniform(*rc.range, size=n)
        dofs = self.model.joint_dof_count // n
        limit = self.model.joint_effort_limit.numpy().reshape(n, dofs)
        limit[:, _ROOT_DOFS:] *= scale[:, None]
        self.model.joint_effort_limit.assign(limit.reshape(-1))
        self.effort_scale.copy_(torch.as_tensor(scale, dtype=torch.float32))

    def _randomize_payload(self) -> None:
        """Start-up: a mass added to each world's base and a shift of its centre of mass
        (``randomization.payload``); ``payload`` (N, 4) keeps each world's (kg, dx, dy, dz in m)."""
        n, rc = self.world_count, self.rand_cfg.payload
        self.payload = torch.zeros(n, 4, device=self.device)
        if not rc.enabled:
            return
        b = self.bodies_per_world
        mass = self.model.body_mass.numpy().reshape(n, b)
        added = self._np_rng.uniform(*rc.mass, size=n)
        if (mass[:, self.base_id] + added <= 0).any():
            raise ConfigError(
                f"randomization.payload.mass {list(rc.mass)} would leave the base ({mass[0, self.base_id]:.2f} kg) "
                "without mass; give a low end above minus the base's mass"
            )
        ratio = (mass[:, self.base_id] + added) / mass[:, self.base_id]
        shift = self._np_rng.uniform(-rc.com, rc.com, size=(n, 3))
        ids = np.arange(n) * b + self.base_id
        mass = mass.reshape(-1)
        mass[ids] *= ratio
        inertia = self.model.body_inertia.numpy()
        inertia[ids] *= ratio[:, None, None]  # the added mass spread as the base's own: its inertia scales too
        com = self.model.body_com.numpy()
        com[ids] += shift
        inv_mass, inv_inertia = self.model.body_inv_mass.numpy(), self.model.body_inv_inertia.numpy()
        inv_mass[ids] = 1.0 / mass[ids]
        inv_inertia[ids] = np.linalg.inv(inertia[ids])
        for name, value in (
            ("body_mass", mass),
            ("body_inv_mass", inv_mass),
            ("body_inertia", inertia),
            ("body_inv_inertia", inv_inertia),
            ("body_com", com),
        ):
            getattr(self.model, name).assign(value)
        self.payload.copy_(torch.as_tensor(np.concatenate([added[:, None], shift], -1), dtype=torch.float32))

    def leg_links(self) -> set[int]:
        """Body indices of the base, the links welded to it, and every link below a hip joint (the
        joints whose roles are ``{left,right}_hip_{yaw,roll,pitch}``): "the base and the legs"."""
        parent = self.model.joint_parent.numpy()[: self.model.joint_count // self.world_count]
        child = self.model.joint_child.numpy()[: len(parent)]
        kind = self.model.joint_type.numpy()[: len(parent)]
        labels = [label.split("/")[-1] for label in self.model.joint_label[: len(parent)]]
        hips = {self.robot.joint(f"{s}_hip_{a}") for s in ("left", "right") for a in ("yaw", "roll", "pitch")} - {None}
        out = {self.base_id}
        out |= {int(c) for p, c, k in zip(parent, child, kind) if p == self.base_id and k == newton.JointType.FIXED}
        below = {int(c) for c, name in zip(child, labels) if name in hips}
        while below:
            out |= below
            below = {int(c) for p, c in zip(parent, child) if p in below} - out
        return out

    def set_mass_scale(self, scale: torch.Tensor) -> None:
        """Scale each world's link masses and inertias by ``scale`` (N, B) relative to the URDF."""
        self._scale_masses(scale)
        with self._warp_after_torch():
            self.solver.notify_model_changed(newton.ModelFlags.BODY_INERTIAL_PROPERTIES)

    def _scale_masses(self, scale: torch.Tensor) -> None:
        """The model's part of :meth:`set_mass_scale`, without telling the solver (at start-up the
        solver is made after it; each notice recomputes MuJoCo's constants, 0.1 s on a CPU)."""
        self._sync()  # rare (start-up, tests): let Warp's pending writes to the model land first
        flat = (scale / self.mass_scale).reshape(-1)
        mass, inv_mass = wp.to_torch(self.model.body_mass), wp.to_torch(self.model.body_inv_mass)
        inertia, inv_inertia = wp.to_torch(self.model.body_inertia), wp.to_torch(self.model.body_inv_inertia)
        mass.mul_(flat)
        inv_mass.div_(flat)
        inertia.mul_(flat[:, None, None])
        inv_inertia.div_(flat[:, None, None])
        self.mass_scale.copy_(scale)
        self._sync()  # and torch's writes land before Warp reads the model (the solver, the payload)

    @property
    def world_mass(self) -> torch.Tensor:
        """(N,) total robot mass of each world [kg], randomization included."""
        self._sync()
        return wp.to_torch(self.model.body_mass).view(self.world_count, self.bodies_per_world).sum(-1)

    def _make_views(self) -> None:
        n, b, j = self.world_count, self.bodies_per_world, self.num_joints
        self._q = wp.to_torch(self.state_0.joint_q).view(n, _ROOT_COORDS + j)
        self._qd = wp.to_torch(self.state_0.joint_qd).view(n, _ROOT_DOFS + j)
        body_q = wp.to_torch(self.state_0.body_q).view(n, b, 7)
        body_qd = wp.to_torch(self.state_0.body_qd).view(n, b, 6)
        self.root_pos, self.root_quat = self._q[:, 0:3], self._q[:, 3:7]
        self.joint_pos, self.joint_vel = self._q[:, _ROOT_COORDS:], self._qd[:, _ROOT_DOFS:]
        self.body_pos, self.body_quat = body_q[..., 0:3], body_q[..., 3:7]
        self.body_lin_vel, self.body_ang_vel = body_qd[..., 0:3], body_qd[..., 3:6]
        self.root_lin_vel, self.root_ang_vel = self.body_lin_vel[:, self.base_id], self.body_ang_vel[:, self.base_id]
        self._applied_targets = wp.to_torch(self.control.joint_target_q).view(n, _ROOT_COORDS + j)[:, _ROOT_COORDS:]
        self.joint_targets = self._applied_targets  # what the policy set; with latency, applied some substeps later
        self.latency_substeps = torch.zeros(n, dtype=torch.int32, device=self.device)
        if self.rand_cfg.latency.enabled:
            top = min(self.rand_cfg.latency.max_substeps, self.cfg.substeps)
            self.latency_substeps = torch.randint(
                0, top + 1, (n,), generator=self.generator, device=self.device, dtype=torch.int32
            )
            self.joint_targets = torch.zeros(n, j, device=self.device)
            self._held_targets = torch.zeros(n, j, device=self.device)  # the previous step's, until the lag is over
            self._latency_wp = (
                wp.from_torch(self.joint_targets),
                wp.from_torch(self._held_targets),
                wp.from_torch(self.latency_substeps),
            )
        self.joint_torque = wp.to_torch(self.observables.qfrc_actuator).view(n, _ROOT_DOFS + j)[:, _ROOT_DOFS:]
        self._overflow = wp.to_torch(self.observables.overflow)
        self._contact_force = wp.to_torch(self.contact_sensor.force_matrix).view(n, b, -1, 3)
        self.default_joint_pos = torch.tensor(self.robot.default_joint_pos, device=self.device)
        self._spawn_pos = torch.tensor([0.0, 0.0, self.robot.spawn_height], device=self.device).expand(n, 3)
        self._identity_quat = torch.tensor([0.0, 0.0, 0.0, 1.0], device=self.device).expand(n, 4)
        r = torch.linspace(-0.2, 0.2, 5, device=self.device)  # m: covers both soles around the base
        self._foot_patch = torch.stack(torch.meshgrid(r, r, indexing="ij"), dim=-1).reshape(1, -1, 2)
        self.joint_lower = torch.tensor(self.robot.joint_lower, device=self.device)
        self.joint_upper = torch.tensor(self.robot.joint_upper, device=self.device)
        self.body_contact = torch.zeros(n, b, dtype=torch.bool, device=self.device)
        self.foot_contact = torch.zeros(n, len(self.foot_ids), dtype=torch.bool, device=self.device)
        self.fallen = torch.zeros(n, dtype=torch.bool, device=self.device)
        self.invalid = torch.zeros(n, dtype=torch.bool, device=self.device)
        self._foot_index = torch.tensor(self.foot_ids, device=self.device)
        self._non_foot = torch.ones(b, dtype=torch.bool, device=self.device)
        self._non_foot[list(self.foot_ids)] = False
        self._fall_geometry = _FallGeometry.of(self._fall_shapes, device=self.device)

    # ------------------------------------------------------------------ stepping
    def _simulate(self) -> None:
        """One policy step: ``substeps`` physics steps, then the contact sensor."""
        dt, k = self.cfg.physics_dt, self.cfg.substeps
        for i in range(k):
            last = i == k - 1
            if self.rand_cfg.latency.enabled:
                self._apply_lagged_targets(i)
            self.state_0.clear_forces()
            self.solver.step(
                self.state_0,
                self.state_1,
                self.control,
                self.contacts,
                dt,
                observables=self.observables if last else None,
            )
            if last and k % 2 == 1:
                self.state_0.assign(self.state_1)  # keep the views on state_0 valid
            else:
                self.state_0, self.state_1 = self.state_1, self.state_0
        self.contact_sensor.update(self.state_0, self.contacts, observables=self.observables)
        if self.rand_cfg.latency.enabled:  # the next step's lag holds these
            commanded, held, _ = self._latency_wp
            wp.copy(held, commanded)

    def _apply_lagged_targets(self, substep: int) -> None:
        """Substep ``substep``'s PD targets: the previous step's in a world whose lag is not over yet."""
        commanded, held, lag = self._latency_wp
        wp.launch(
            _lagged_targets,
            dim=commanded.shape,
            inputs=[commanded, held, lag, substep, _ROOT_COORDS + self.num_joints, _ROOT_COORDS],
            outputs=[self.control.joint_target_q],
            device=self.wp_device,
        )

    def _capture(self) -> None:
        # On a GPU, one uncaptured step first (the solver allocates lazily, and a CUDA graph cannot
        # allocate), then restore the state. Build time only, so plain device syncs keep torch and
        # Warp in order here. A CPU graph is recorded without that step: the rollouts are the same
        # bit for bit (humanoid16 and the G1, 30 random actions), and the capture of four worlds
        # takes 15-25% less time (bench/sim_build.py, 2026-12-24). On the CPU the recording itself
        # waits for the first step (recording runs no kernel there: it leaves the state as it is),
        # so that a simulator built and never stepped (an export, a spec or config check) skips it.
        if self.wp_device.is_cuda:
            saved_q, saved_qd = self._q.clone(), self._qd.clone()
            self._sync()
            self._simulate()
            self._sync()
            self._q.copy_(saved_q)
            self._qd.copy_(saved_qd)
            self._sync()
        newton.eval_fk(self.model, self.state_0.joint_q, self.state_0.joint_qd, self.state_0)
        self.solver.reset(self.state_0, flags=0)
        self._record_at_first_step = not self.wp_device.is_cuda
        if not self._record_at_first_step:
            self._record()

    def _record(self) -> None:
        """Record :meth:`_simulate` as the graph that :meth:`step` launches."""
        with wp.ScopedCapture(device=self.wp_device) as capture:
            self._simulate()
        self.graph = capture.graph
        self._sync()
        self._record_at_first_step = False

    def _sync(self) -> None:
        wp.synchronize_device(self.wp_device)
        if self.device.type == "cuda":
            torch.cuda.synchronize(self.device)

    def step(self) -> None:
        """Advance one policy step (1 / policy_hz s) holding ``joint_targets``, then refresh the flags."""
        self._apply_scheduled_pushes()
        with self._warp_after_torch():
            if self._record_at_first_step:
                self._record()
            if self.graph is not None:
                wp.capture_launch(self.graph)
            else:
                self._simulate()
        self._update_flags()

    def _update_flags(self) -> None:
        force = self._contact_force.norm(dim=-1).amax(dim=-1)  # (N, B) [N]
        torch.gt(force, self.cfg.contact_force_threshold, out=self.body_contact)
        self.foot_contact.copy_(self.body_contact[:, self._foot_index])
        if self.cfg.ground_contact == "all":
            torch.any(self.body_contact & self._non_foot, dim=-1, out=self.fallen)
        else:
            torch.any(self.shape_clearance() <= 0.0, dim=-1, out=self.fallen)
        finite = torch.isfinite(self._q).all(-1) & torch.isfinite(self._qd).all(-1)
        self.invalid.copy_(~finite | ((self._overflow & ~_ITERATION_LIMITS) != 0))

    def shape_clearance(self) -> torch.Tensor:
        """(N, S) height [m] of the lowest point of each shape that may not touch the ground (every
        collision shape off the feet) above the ground under that point; <= 0: it reaches the ground.

        A shape's lowest point is its support point along -z: for a box of half extents h in a frame
        R it lies at R (-h * sign(R^T z)), for a sphere one radius down, for a cylinder at the rim of
        its lower end. The ground height is taken under that point (:class:`GroundHeight`).
        """
        g = self._fall_geometry
        body_rot = quat_to_matrix(self.body_quat[:, g.body])  # (N, S, 3, 3)
        centre = self.body_pos[:, g.body] + (body_rot @ g.pos[..., None]).squeeze(-1)  # (N, S, 3)
        rot = body_rot @ g.rot  # shape frame -> world
        down = -rot[..., 2, :]  # (N, S, 3): world -z in the shape's frame
        radial = down * g.radial_mask  # the cylinder's radial direction (its local x, y)
        support = (
            g.half_extents * torch.sign(down)
            + g.sphere_radius[..., None] * down
            + g.disc_radius[..., None] * radial / radial.norm(dim=-1, keepdim=True).clamp_min(1e-6)
        )  # (N, S, 3) in the shape's frame
        lowest = centre + (rot @ support[..., None]).squeeze(-1)
        return lowest[..., 2] - self.ground_height(lowest[..., :2])

    def set_joint_targets(self, targets: torch.Tensor) -> None:
        """PD position targets (N, J) [rad], held until the next call."""
        self.joint_targets.copy_(targets)

    # ------------------------------------------------------------------ resets and pushes
    def reset(
        self,
        mask: torch.Tensor,
        *,
        joint_pos: torch.Tensor | None = None,
        joint_vel: torch.Tensor | None = None,
        root_pos: torch.Tensor | None = None,
        root_quat: torch.Tensor | None = None,
        root_lin_vel: torch.Tensor | None = None,
        root_ang_vel: torch.Tensor | None = None,
        random_xy: bool = True,
    ) -> None:
        """Reset the worlds where ``mask`` (N,) is true; all other worlds are left bit-identical.

        Every argument is a full batch (N, ...); None means the default (default pose, zero
        velocity, base at ``spawn_height`` above the origin, upright, facing +x). ``root_pos`` z is
        the height above the highest ground within 0.2 m; with ``random_xy`` a uniform x, y offset of
        +-``terrain.spawn_xy_range`` is added (paper §4.1.2).
        """
        n, dev = self.world_count, self.device
        m = mask.to(device=dev, dtype=torch.bool).view(n, 1)
        if dev.type == "cpu" and not m.any():
            return  # nothing to reset; on a GPU this test would cost a host sync, so it runs anyway
        if joint_pos is None:
            joint_pos = self.default_joint_pos.expand(n, -1)
        root_pos = (self._spawn_pos if root_pos is None else root_pos).to(dev, copy=True)
        if random_xy and self.terrain_cfg.spawn_xy_range > 0:
            r = self.terrain_cfg.spawn_xy_range
            root_pos[:, :2] += (torch.rand(n, 2, generator=self.generator, device=dev) * 2 - 1) * r
        if self.terrain_cfg.kind == "rough":
            # stand on the highest ground within reach of the feet, so no sole starts below it
            patch = root_pos[:, None, :2] + self._foot_patch
            root_pos[:, 2] += self.ground_height(patch).amax(dim=1)
        if root_quat is None:
            root_quat = self._identity_quat
        zeros3 = torch.zeros(n, 3, device=dev)
        q = torch.cat([root_pos.to(dev), root_quat.to(dev), joint_pos.to(dev)], dim=-1)
        qd = torch.cat(
            [
                root_lin_vel.to(dev) if root_lin_vel is not None else zeros3,
                root_ang_vel.to(dev) if root_ang_vel is not None else zeros3,
                joint_vel.to(dev) if joint_vel is not None else torch.zeros(n, self.num_joints, device=dev),
            ],
            dim=-1,
        )
        self._q.copy_(torch.where(m, q, self._q))
        self._qd.copy_(torch.where(m, qd, self._qd))
        self.joint_targets.copy_(torch.where(m, joint_pos.to(dev), self.joint_targets))
        if self.rand_cfg.latency.enabled:  # a fresh episode starts with no earlier targets to lag behind
            self._held_targets.copy_(torch.where(m, joint_pos.to(dev), self._held_targets))
        self._world_mask[:n].copy_(m.view(n))
        with self._warp_after_torch():
            newton.eval_fk(
                self.model, self.state_0.joint_q, self.state_0.joint_qd, self.state_0, mask=self._world_mask_wp[:n]
            )
            self.solver.reset(self.state_0, world_mask=self._world_mask_wp, flags=0)  # clears MuJoCo's warm start
        keep = ~m.view(n)
        self._time_since_push.mul_(keep)
        for flag in (self.fallen, self.invalid):
            flag.logical_and_(keep)
        self.body_contact.logical_and_(keep[:, None])
        self.foot_contact.logical_and_(keep[:, None])

    def restart_push_schedule(self) -> None:
        """Put the push timers back as the build left them (each world's first push at its random
        phase), so that a test run again in this sim meets the pushes of a freshly built one."""
        self._time_since_push.zero_()
        self._push_phase.copy_(self._first_push_phase)

    def push(self, mask: torch.Tensor, delta_v: torch.Tensor) -> None:
        """Add ``delta_v`` (N, 3) [m/s] to the base velocity of the worlds where ``mask`` is true."""
        self._qd[:, 0:3].add_(delta_v.to(self.device) * mask.to(self.device).view(-1, 1))

    def _apply_scheduled_pushes(self) -> None:
        cfg = self.rand_cfg.push
        if not cfg.enabled:
            return
        self._time_since_push.add_(self.cfg.policy_dt)
        due = (self._time_since_push + self._push_phase) >= cfg.interval_s
        n = self.world_count
        angle = torch.rand(n, generator=self.generator, device=self.device) * (2 * torch.pi)
        speed = torch.rand(n, generator=self.generator, device=self.device) * cfg.max_velocity
        dv = torch.stack([speed * torch.cos(angle), speed * torch.sin(angle), torch.zeros_like(speed)], dim=-1)
        self.push(due, dv)
        self._time_since_push.masked_fill_(due, 0.0)
        self._push_phase.masked_fill_(due, 0.0)


@wp.kernel
def _lagged_targets(
    commanded: wp.array2d(dtype=wp.float32),
    held: wp.array2d(dtype=wp.float32),
    lag: wp.array(dtype=wp.int32),
    substep: int,
    coords: int,
    root: int,
    out: wp.array(dtype=wp.float32),
):
    w, j = wp.tid()
    value = commanded[w, j]
    if substep < lag[w]:
        value = held[w, j]
    out[w * coords + root + j] = value


def _spheres_for_soles(b: newton.ModelBuilder, spec: RobotSpec) -> None:
    """Studs under each foot's box sole: an nx x ny grid of massless spheres over its bottom face
    (corners included) whose lowest points lie ``below`` metres under it. The spheres carry the
    robot; the box still collides where a stud doesn't reach (a toe stubbed on a bump).

    Why: MuJoCo collides a convex geom with a heightfield prism by prism, one contact point per
    prism, and for a flat box sole on a nearly flat prism that point is ill-defined (any point of
    the face is as deep as any other), so the sole's support wanders; a sphere's deepest point is
    always well defined. Measured in docs/training-notes.md (2026-12-15, box soles on a heightfield).
    """
    nx, ny, radius, below = spec.sole_spheres
    labels = [label.split("/")[-1] for label in b.body_label]
    # the robot's own shapes don't collide (add_urdf's enable_self_collisions=False made the
    # filter pairs of the URDF's shapes; the studs need theirs too, or a stud hits the other foot)
    robot_colliders = [i for i, flags in enumerate(b.shape_flags) if flags & newton.ShapeFlags.COLLIDE_SHAPES]
    cfg = b.default_shape_cfg.copy()
    cfg.density = 0.0  # the URDF's inertials stay the feet's mass
    for foot in spec.feet:
        body = labels.index(foot)
        boxes = [
            i
            for i, (sb, st, sf) in enumerate(zip(b.shape_body, b.shape_type, b.shape_flags, strict=True))
            if sb == body and st == newton.GeoType.BOX and sf & newton.ShapeFlags.COLLIDE_SHAPES
        ]
        if len(boxes) != 1:
            raise ConfigError(
                f"{spec.description}: robot.sole_spheres needs link '{foot}' to have exactly one box collision "
                f"geometry (its sole), found {len(boxes)}; set sole_spheres: null in the robot config for other feet"
            )
        hx, hy, hz = (float(v) for v in b.shape_scale[boxes[0]])  # half extents
        xform = b.shape_transform[boxes[0]]  # box frame -> body frame
        for x in np.linspace(-hx, hx, nx) if nx > 1 else [0.0]:
            for y in np.linspace(-hy, hy, ny) if ny > 1 else [0.0]:
                centre = wp.transform_point(xform, wp.vec3(float(x), float(y), radius - hz - below))
                stud = b.add_shape_sphere(body, xform=wp.transform(centre, wp.quat_identity()), radius=radius, cfg=cfg)
                for other in robot_colliders:
                    b.add_shape_collision_filter_pair(other, stud)
                robot_colliders.append(stud)


@dataclass(frozen=True)
class _FallShape:
    """A robot collision shape that may not touch the ground, in its body's frame."""

    body: int  # body index within a world
    pos: tuple[float, float, float]  # shape origin in the body frame [m]
    quat: tuple[float, float, float, float]  # shape rotation in the body frame (x, y, z, w)
    half_extents: tuple[float, float, float]  # box half extents; a cylinder's or capsule's (0, 0, half height)
    sphere_radius: float  # sphere or capsule radius
    disc_radius: float  # cylinder radius


def _fall_shape(body: int, xform, geo_type: int, scale) -> _FallShape:
    sx, sy, sz = (float(v) for v in scale)
    pos = tuple(float(v) for v in wp.transform_get_translation(xform))
    quat = tuple(float(v) for v in wp.transform_get_rotation(xform))
    if geo_type == newton.GeoType.BOX:
        return _FallShape(body, pos, quat, (sx, sy, sz), 0.0, 0.0)
    if geo_type == newton.GeoType.SPHERE:
        return _FallShape(body, pos, quat, (0.0, 0.0, 0.0), sx, 0.0)
    if geo_type == newton.GeoType.CAPSULE:  # scale: radius, half height (along local z)
        return _FallShape(body, pos, quat, (0.0, 0.0, sy), sx, 0.0)
    if geo_type == newton.GeoType.CYLINDER:
        return _FallShape(body, pos, quat, (0.0, 0.0, sy), 0.0, sx)
    raise ConfigError(
        f"robot shape of type {newton.GeoType(geo_type).name} on body {body}: the geometric fall check handles "
        "box, sphere, capsule and cylinder collision geometry; use sim.ground_contact=all for other shapes"
    )


def _keep_collision_shapes(b: newton.ModelBuilder, spec: RobotSpec) -> None:
    """Only the collision shapes that ``robot.collision_shapes`` names (by their own name, an MJCF
    geom's, or by their link's) keep colliding; the others stay as visuals. A pattern that names no
    collision shape is an error that lists them."""
    links = [label.split("/")[-1] for label in b.body_label]
    colliders = [i for i, flags in enumerate(b.shape_flags) if flags & newton.ShapeFlags.COLLIDE_SHAPES]
    names = {i: (b.shape_label[i].split("/")[-1], links[b.shape_body[i]]) for i in colliders}
    unmatched = [
        p for p in spec.collision_shapes if not any(fnmatch.fnmatchcase(n, p) for ns in names.values() for n in ns)
    ]
    if unmatched:
        known = sorted({n for n, _ in names.values()})
        raise ConfigError(
            f"{spec.description}: robot.collision_shapes {unmatched} name no collision shape; shapes are {known} "
            f"(or their links' names)"
        )
    for i, ns in names.items():
        if not any(fnmatch.fnmatchcase(n, p) for n in ns for p in spec.collision_shapes):
            b.shape_flags[i] = int(b.shape_flags[i]) & ~int(newton.ShapeFlags.COLLIDE_SHAPES)


def _limit_ground_contact(b: newton.ModelBuilder, spec: RobotSpec, mode: str) -> list[_FallShape]:
    """Apply ``sim.ground_contact`` to the robot's builder; return the shapes whose reaching the
    ground is a fall (every collision shape not on a foot).

    With ``feet`` the shapes off the feet get collision group 0 (Newton: collides with nothing), with
    ``studs`` the sole boxes too. They stay in the MuJoCo model (with contype = conaffinity = 0), so
    renders still draw them; only the broadphase forgets them.
    """
    labels = [label.split("/")[-1] for label in b.body_label]
    feet = {labels.index(f) for f in spec.feet}
    colliders = [i for i, flags in enumerate(b.shape_flags) if flags & newton.ShapeFlags.COLLIDE_SHAPES]
    off_feet = [i for i in colliders if b.shape_body[i] not in feet]
    fall = [_fall_shape(b.shape_body[i], b.shape_transform[i], b.shape_type[i], b.shape_scale[i]) for i in off_feet]
    if mode == "all":
        return fall
    silent = off_feet
    if mode == "studs":
        if spec.sole_spheres is None:
            raise ConfigError(f"sim.ground_contact=studs needs robot.sole_spheres (robot '{spec.name}' has none)")
        silent = off_feet + [i for i in colliders if b.shape_body[i] in feet and b.shape_type[i] == newton.GeoType.BOX]
    for i in silent:
        b.shape_collision_group[i] = 0
    return fall


@dataclass(frozen=True)
class _FallGeometry:
    """:class:`_FallShape` s as tensors, for :meth:`HumanoidSim.shape_clearance`."""

    body: torch.Tensor  # (S,) long
    pos: torch.Tensor  # (S, 3)
    rot: torch.Tensor  # (S, 3, 3) shape frame -> body frame
    half_extents: torch.Tensor  # (S, 3)
    sphere_radius: torch.Tensor  # (S,)
    disc_radius: torch.Tensor  # (S,)
    radial_mask: torch.Tensor  # (S, 3): 1, 1, 0 (a cylinder's rim lies in its local x, y)

    @classmethod
    def of(cls, shapes: list[_FallShape], *, device: torch.device) -> _FallGeometry:
        f = functools.partial(torch.tensor, dtype=torch.float32, device=device)
        quat = f([s.quat for s in shapes]).reshape(-1, 4)
        return cls(
            body=torch.tensor([s.body for s in shapes], dtype=torch.long, device=device),
            pos=f([s.pos for s in shapes]).reshape(-1, 3),
            rot=quat_to_matrix(quat),
            half_extents=f([s.half_extents for s in shapes]).reshape(-1, 3),
            sphere_radius=f([s.sphere_radius for s in shapes]),
            disc_radius=f([s.disc_radius for s in shapes]),
            radial_mask=f([1.0, 1.0, 0.0]),
        )
