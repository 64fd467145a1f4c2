"""``python -m humanoid_rl.sim2sim EXPORT_DIR``: the exported policy walking in plain MuJoCo.

    python -m humanoid_rl.sim2sim exported/ [--terrain flat|rough] [--seconds 20] [--command 0.866 0.5]
        [--pushes] [--episodes 16] [--video walk_mujoco.mp4] [--effort-limits] [--seed 0] [--out metrics.json]

A second simulator for the policy, built apart from the training one: MuJoCo's own compiler reads
the robot's URDF (``mujoco.MjSpec``), this module adds the free base, the sole studs, the joint
armature, one position actuator per joint with the PD gains of ``policy.json``, and a flat floor or a
fresh random heightfield of the training terrain's statistics; plain ``mujoco`` (C, CPU) steps it at
the training's physics rate, and :class:`humanoid_rl.deploy.WalkController`, which knows only
``policy.onnx`` and ``policy.json``, drives it at 60 Hz. Every robot shape collides with the
ground here, as a real robot's would; a fall is any link but a foot pressing on the ground with
more than 1 N (paper eq. 15). The report is the walking test's (``humanoid_rl.evaluate``) metrics
and criteria (``conf/eval/default.yaml``).

This path imports nothing from ``humanoid_rl.sim``, ``humanoid_rl.envs`` or ``humanoid_rl.agents``.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import yaml

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.deploy.controller import PolicyFileError, RobotState, WalkController
from humanoid_rl.errors import InputError, reported

__all__ = ["MujocoWalk", "build_model", "check_model_metadata", "main", "run_episodes"]

ROBOT_GROUP, GROUND_GROUP = 1, 0  # geom groups: rays for the ground height see group 0 only
FALL_FORCE = 1.0  # N, as training's sim.contact_force_threshold


def check_model_metadata(meta: dict, path: Path | str = "policy.json") -> None:
    """The fields of ``policy.json`` that only this module reads (the controller checks its own), each
    of the type and size it needs; else a :class:`PolicyFileError` naming the field."""

    def fail(key: str, want: str, got=None) -> None:
        raise PolicyFileError(f"{path}: '{key}' must be {want} (got {str(got)[:60]!r})")

    def number(v, lo: float = -math.inf) -> bool:
        return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) and v >= lo

    def count(v, most: int = 1000) -> bool:
        return isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= most

    key = "description" if "description" in meta else "urdf"
    if not isinstance(meta.get(key), str) or not meta[key]:
        fail("description", "the robot's URDF or MJCF file", meta.get(key))
    feet = meta.get("feet")
    if not isinstance(feet, list) or not feet or any(f not in meta["link_names"] for f in feet):
        fail("feet", "a list of names in link_names", feet)
    n = len(meta["joint_names"])
    arm = meta.get("armature")
    inertia = lambda a: number(a, 0.0) and a <= 100.0  # noqa: E731  [kg m^2]
    if not (inertia(arm) or (isinstance(arm, list) and len(arm) == n and all(inertia(a) for a in arm))):
        fail("armature", f"a number 0-100 [kg m^2] or a list of {n}, one per joint", arm)
    studs = meta.get("sole_spheres")
    if studs is not None and not (
        isinstance(studs, list)
        and len(studs) == 4
        and count(studs[0], 100)
        and count(studs[1], 100)
        and number(studs[2])
        and studs[2] > 0
        and number(studs[3])
    ):
        fail("sole_spheres", "null or [nx, ny, radius > 0, depth below the sole] (counts 1-100, metres)", studs)
    phys = meta.get("physics")
    if not isinstance(phys, dict):
        fail("physics", "a mapping of substeps, iterations, ls_iterations, friction, terrain", phys)
    for k in ("substeps", "iterations", "ls_iterations"):
        if not count(phys.get(k)):
            fail(f"physics.{k}", "an integer 1-1000", phys.get(k))
    if not (number(phys.get("friction"), 0.0) and phys["friction"] <= 10.0):
        fail("physics.friction", "a friction coefficient 0-10", phys.get("friction"))
    terrain = phys.get("terrain") or {}
    if not isinstance(terrain, dict):
        fail("physics.terrain", "a mapping (the training terrain's config)", terrain)
    for k, lo, hi in (("size", 1.0, 1000.0), ("height_range", 0.0, 1.0), ("bump_size", 0.01, 100.0)):
        if k in terrain and not (number(terrain[k], lo) and terrain[k] <= hi):
            fail(f"physics.terrain.{k}", f"a number {lo:g}-{hi:g} [m]", terrain[k])
    cells = terrain.get("size", 60.0) / terrain.get("bump_size", 0.4)
    if cells > 2000:
        fail("physics.terrain", "at most 2,000 bumps a side (size / bump_size)", terrain)


def _description_path(meta: dict) -> Path:
    """The robot's URDF or MJCF (``description``; ``urdf`` in exports made before MJCF support)."""
    key = "description" if "description" in meta else "urdf"
    path = Path(meta[key])
    if path.is_file():
        return path
    local = PROJECT_ROOT / "assets" / path.name  # an export made on another machine
    if local.is_file():
        return local
    raise InputError(f"policy.json: {key} '{meta[key]}' not found (nor {local})")


def build_model(
    meta: dict,
    *,
    terrain: str = "flat",
    seed: int = 0,
    effort_limits: bool = False,
    robot_model: str | Path | None = None,
) -> mujoco.MjModel:
    """The robot of ``policy.json`` on a floor (``flat``) or a heightfield (``rough``), compiled by MuJoCo.

    ``robot_model``: another MJCF of the same robot (its joints matched to ``policy.json``'s by name)
    instead of the description the policy was trained on. That model keeps its own armature, joint
    damping and friction loss; its actuators on the policy's joints give way to the policy's PD
    servos, which keep their torque ranges as force limits."""
    path = Path(robot_model) if robot_model is not None else _description_path(meta)
    if not path.is_file():
        raise InputError(f"--model {path}: no such file")
    if terrain not in ("flat", "rough"):
        raise InputError(f"--terrain must be flat or rough, got {terrain!r}")
    spec = mujoco.MjSpec.from_file(str(path))
    spec.compiler.fusestatic = False  # keep torso and hands as bodies: the observation has their poses
    _set_options(spec, meta)
    for kind, names in (("body", [meta["base_link"], *meta["feet"]]), ("joint", meta["joint_names"])):
        missing = [n for n in names if getattr(spec, kind)(n) is None]
        if missing:
            raise InputError(f"{path}: no {kind} named {missing} (policy.json names it)")
    base = spec.body(meta["base_link"])
    if not any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in base.joints):  # an MJCF may bring its own
        base.add_freejoint()
    mu = float(meta["physics"]["friction"])
    _robot_contacts(spec, mu)
    if meta.get("sole_spheres"):
        _sole_spheres(spec, meta, mu)
    _servos(spec, meta, effort_limits=effort_limits, own=robot_model is not None)
    _ground(spec, meta, terrain, seed, mu)
    return spec.compile()


def _set_options(spec: mujoco.MjSpec, meta: dict) -> None:
    """The solver as training's SolverMuJoCo: timestep, implicit-fast integrator, pyramidal cone, Newton."""
    phys = meta["physics"]
    spec.option.timestep = 1.0 / (meta["policy_hz"] * phys["substeps"])
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.iterations, spec.option.ls_iterations = phys["iterations"], phys["ls_iterations"]


def _robot_contacts(spec: mujoco.MjSpec, mu: float) -> None:
    """Every colliding robot geom touches the ground (not the robot itself) with the robot's friction."""
    for body in spec.bodies:
        for geom in body.geoms:
            if geom.contype == 0 and geom.conaffinity == 0:
                continue  # a visual mesh of an MJCF (MuJoCo drops a URDF's visuals)
            geom.group, geom.priority = ROBOT_GROUP, 1  # a contact takes the robot's friction
            geom.friction = [mu, 0.005, 0.0001]
            geom.contype, geom.conaffinity = 0, 1  # the ground, not the robot itself


def _sole_spheres(spec: mujoco.MjSpec, meta: dict, mu: float) -> None:
    """The sole studs of training (``sole_spheres``: nx, ny, radius, how far below the box) on each foot's box."""
    nx, ny, radius, below = meta["sole_spheres"]
    for foot in meta["feet"]:
        body = spec.body(foot)
        boxes = [g for g in body.geoms if g.type == mujoco.mjtGeom.mjGEOM_BOX]
        if len(boxes) != 1:
            raise InputError(f"sole_spheres: link '{foot}' has {len(boxes)} box geoms, expected one sole")
        box = boxes[0]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, np.asarray(box.quat, float))
        hx, hy, hz = box.size
        for x in np.linspace(-hx, hx, nx) if nx > 1 else [0.0]:
            for y in np.linspace(-hy, hy, ny) if ny > 1 else [0.0]:
                centre = np.asarray(box.pos) + rot.reshape(3, 3) @ np.array([x, y, radius - hz - below])
                body.add_geom(
                    type=mujoco.mjtGeom.mjGEOM_SPHERE,
                    size=[radius, 0, 0],
                    pos=centre,
                    mass=0.0,
                    group=ROBOT_GROUP,
                    priority=1,
                    friction=[mu, 0.005, 0.0001],
                    contype=0,
                    conaffinity=1,
                )


def _servos(spec: mujoco.MjSpec, meta: dict, *, effort_limits: bool, own: bool) -> None:
    """The policy's PD position servos on its joints, with training's armature (``own``: another model,
    which keeps its own armature and whose actuators' torque ranges become the servos' limits)."""
    armature = meta["armature"]  # one value for every joint in exports made before per-joint armature
    armature = [float(armature)] * len(meta["joint_names"]) if np.isscalar(armature) else armature
    own_limits = _take_actuators(spec, meta["joint_names"]) if own else {}
    for name, kp, kd, effort, arm in zip(
        meta["joint_names"], meta["stiffness"], meta["damping"], meta["joint_effort"], armature, strict=True
    ):
        if not own or spec.joint(name).armature == 0:  # another model keeps its own
            spec.joint(name).armature = float(arm)
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.gaintype, act.biastype = mujoco.mjtGain.mjGAIN_FIXED, mujoco.mjtBias.mjBIAS_AFFINE
        act.gainprm[0] = kp
        act.biasprm[:3] = [0.0, -kp, -kd]  # position servo: kp (target - q) - kd qd, damping implicit
        limit = own_limits.get(name, effort if effort_limits else None)
        if limit is not None:
            act.forcelimited, act.forcerange = True, [-limit, limit]


def _ground(spec: mujoco.MjSpec, meta: dict, terrain: str, seed: int, mu: float) -> None:
    """A plane (``flat``), or a heightfield of training's bumps that training never saw, on a catch plane."""
    ground = {"friction": [mu, 0.005, 0.0001], "group": GROUND_GROUP, "contype": 1, "conaffinity": 0}
    world = spec.worldbody
    if terrain == "flat":
        world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], **ground)
        return
    t = meta["physics"].get("terrain") or {}  # the training defaults when the export names none
    size, h, bump = float(t.get("size", 60.0)), float(t.get("height_range", 0.05)), float(t.get("bump_size", 0.4))
    n = int(round(size / bump)) + 1
    heights = np.random.default_rng(1000 + seed).uniform(-h, h, size=(n, n))  # a field training never saw
    spec.add_hfield(
        name="rough",
        size=[size / 2, size / 2, 2 * h, 0.1],
        nrow=n,
        ncol=n,
        userdata=((heights + h) / (2 * h)).ravel().tolist(),
    )
    world.add_geom(type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname="rough", pos=[0, 0, -h], **ground)
    world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], pos=[0, 0, -h - 1e-3], **ground)  # beyond its edge


def _take_actuators(spec: mujoco.MjSpec, joints: list[str]) -> dict[str, float]:
    """Remove ``spec``'s actuators on ``joints`` (the policy's servos replace them) and return each
    one's largest torque [N m]: its control range times its gear (a motor), or its force range."""
    limits = {}
    for act in list(spec.actuators):
        if act.trntype != mujoco.mjtTrn.mjTRN_JOINT or act.target not in joints:
            continue
        gear = abs(float(act.gear[0])) or 1.0
        ranges = [abs(float(v)) for v in act.forcerange] if act.forcelimited == mujoco.mjtLimited.mjLIMITED_TRUE else []
        if not ranges and any(act.ctrlrange) and act.gaintype == mujoco.mjtGain.mjGAIN_FIXED:
            ranges = [abs(float(v)) * gear * abs(float(act.gainprm[0])) for v in act.ctrlrange]
        if ranges and max(ranges) > 0:
            limits[act.target] = max(ranges)
        spec.delete(act)
    return limits


@dataclass
class EpisodeResult:
    fell: bool
    survival_s: float
    velocity_error: list[float]  # per policy step after settling
    heading_error: list[float]  # rad
    distance: float


class MujocoWalk:
    """One robot in MuJoCo driven by a :class:`WalkController`."""

    def __init__(
        self,
        export_dir: str | Path,
        *,
        terrain: str = "flat",
        seed: int = 0,
        effort_limits: bool = False,
        robot_model: str | Path | None = None,
    ) -> None:
        self.ctrl = WalkController(export_dir)
        self.meta = self.ctrl.meta
        check_model_metadata(self.meta, Path(export_dir) / "policy.json")
        self.model = build_model(
            self.meta, terrain=terrain, seed=seed, effort_limits=effort_limits, robot_model=robot_model
        )
        self.data = mujoco.MjData(self.model)
        m = self.model
        name = lambda kind, i: mujoco.mj_id2name(m, kind, i)  # noqa: E731
        self.body_ids = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in self.ctrl.link_names])
        if (self.body_ids < 0).any():  # the observation reads every link the policy was trained with
            missing = [n for n, b in zip(self.ctrl.link_names, self.body_ids) if b < 0]
            raise InputError(f"{robot_model or 'the robot model'}: no body named {missing} (policy.json's link_names)")
        joints = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in self.ctrl.joint_names]
        self.qpos_adr, self.dof_adr = m.jnt_qposadr[joints], m.jnt_dofadr[joints]
        self.act_ids = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in self.ctrl.joint_names])
        feet = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f) for f in self.meta["feet"]}
        self.ground_geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] == 0}
        self.non_foot_geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] != 0 and m.geom_bodyid[g] not in feet}
        self.base_body = self.body_ids[self.ctrl.base_index]
        self.substeps = int(self.meta["physics"]["substeps"])
        self.names = name
        self._vel = np.zeros(6)

    # ------------------------------------------------------------------ state
    def ground_height(self, xy: np.ndarray) -> float:
        groups = np.zeros(6, np.uint8)
        groups[GROUND_GROUP] = 1
        dist = mujoco.mj_ray(
            self.model,
            self.data,
            np.array([xy[0], xy[1], 5.0]),
            np.array([0.0, 0.0, -1.0]),
            groups,
            1,
            -1,
            np.zeros(1, np.int32),
        )
        return 0.0 if dist < 0 else 5.0 - dist

    def state(self) -> RobotState:
        d, ids = self.data, self.body_ids
        lin, ang = np.zeros((len(ids), 3)), np.zeros((len(ids), 3))
        for k, b in enumerate(ids):  # velocity of each link's centre of mass, world frame (as Newton's body_qd)
            mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_BODY, int(b), self._vel, 0)
            ang[k], lin[k] = self._vel[:3], self._vel[3:]
        quat = d.xquat[ids][:, [1, 2, 3, 0]]  # MuJoCo w, x, y, z -> x, y, z, w
        return RobotState(
            joint_pos=d.qpos[self.qpos_adr].copy(),
            joint_vel=d.qvel[self.dof_adr].copy(),
            link_pos=d.xpos[ids].copy(),
            link_quat=quat,
            link_lin_vel=lin,
            link_ang_vel=ang,
            ground_height=self.ground_height(d.xpos[self.base_body]),
        )

    def fallen(self) -> bool:
        d, force = self.data, np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            pair = {int(c.geom1), int(c.geom2)}
            if pair & self.ground_geoms and pair & self.non_foot_geoms:
                mujoco.mj_contactForce(self.model, d, i, force)
                if force[0] > FALL_FORCE:
                    return True
        return False

    # ------------------------------------------------------------------ episodes
    def reset(self, *, command: tuple[float, float], phase: float, xy: tuple[float, float] = (0.0, 0.0)) -> None:
        """The robot on the clip's pose at ``phase`` (reference-state initialisation, as in training);
        of a family of clips, the one ``command`` starts on."""
        m, d, ref = self.model, self.data, self.ctrl.reference_for(command)
        mujoco.mj_resetData(m, d)
        t0 = phase * ref.period
        now = ref.evaluate(t0)
        ground = max(
            self.ground_height(np.array(xy) + np.array([dx, dy])) for dx in (-0.2, 0.0, 0.2) for dy in (-0.2, 0.0, 0.2)
        )
        d.qpos[:3] = [xy[0], xy[1], now["root_pos"][2] + ground]
        d.qpos[3:7] = np.asarray(now["root_quat"])[[3, 0, 1, 2]]
        d.qpos[self.qpos_adr] = now["joint_pos"]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, d.qpos[3:7])
        d.qvel[:3] = now["root_lin_vel"]  # world frame
        d.qvel[3:6] = rot.reshape(3, 3).T @ now["root_ang_vel"]  # a free joint's angular velocity is in its body frame
        d.qvel[self.dof_adr] = now["joint_vel"]
        d.ctrl[self.act_ids] = now["joint_pos"]
        mujoco.mj_forward(m, d)
        self.ctrl.reset(d.xpos[self.base_body], command=command, ref_time=t0)

    def step(self) -> None:
        """One policy step: the controller's targets held for ``substeps`` physics steps."""
        self.data.ctrl[self.act_ids] = self.ctrl.step(self.state())
        mujoco.mj_step(self.model, self.data, nstep=self.substeps)


def run_episodes(
    walk: MujocoWalk,
    *,
    episodes: int,
    seconds: float,
    command: tuple[float, float],
    pushes: bool,
    settle_s: float,
    seed: int = 0,
    frames: list | None = None,
    renderer=None,
) -> list[EpisodeResult]:
    """``episodes`` episodes of ``seconds`` each; a robot that falls ends its episode."""
    rng = np.random.default_rng(seed)
    steps, dt = int(round(seconds * walk.ctrl.policy_hz)), walk.ctrl.dt
    cmd_heading = math.atan2(command[1], command[0])
    push_every = int(round(5.0 * walk.ctrl.policy_hz))
    results = []
    for ep in range(episodes):
        walk.reset(command=command, phase=float(rng.uniform()))
        start = walk.data.xpos[walk.base_body][:2].copy()
        push_phase = int(rng.integers(push_every))
        vel_err, head_err, survival, fell = [], [], seconds, False
        for k in range(steps):
            if pushes and (k + push_phase) % push_every == push_every - 1:
                angle, speed = rng.uniform(0, 2 * math.pi), rng.uniform(0, 0.5)
                walk.data.qvel[:2] += speed * np.array([math.cos(angle), math.sin(angle)])
            walk.step()
            if renderer is not None and frames is not None and ep == 0:
                renderer(walk, frames)
            if walk.fallen():
                fell, survival = True, (k + 1) * dt
                break
            if (k + 1) * dt >= settle_s:
                mujoco.mj_objectVelocity(
                    walk.model, walk.data, mujoco.mjtObj.mjOBJ_BODY, int(walk.base_body), walk._vel, 0
                )
                vel_err.append(float(np.linalg.norm(np.asarray(command) - walk._vel[3:5])))
                q = walk.data.xquat[walk.base_body]
                yaw = math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))
                head_err.append(abs((yaw - cmd_heading + math.pi) % (2 * math.pi) - math.pi))
        distance = float(np.linalg.norm(walk.data.xpos[walk.base_body][:2] - start))
        results.append(EpisodeResult(fell, survival, vel_err, head_err, distance))
    return results


def summarize(results: list[EpisodeResult], criteria: dict, *, seconds: float) -> dict:
    """The walking test's metrics and verdict over the episodes (samples pooled over episodes)."""
    vel = [v for r in results for v in r.velocity_error]
    head = [h for r in results for h in r.heading_error]
    fall_rate = float(np.mean([r.fell for r in results]))
    out = {
        "episodes": len(results),
        "fall_rate": fall_rate,
        "mean_survival_s": float(np.mean([r.survival_s for r in results])),
        "velocity_error": float(np.mean(vel)) if vel else None,
        "heading_error_deg": float(np.degrees(np.mean(head))) if head else None,
        "distance_m": float(np.mean([r.distance for r in results])),
        "speed_m_s": float(np.mean([r.distance / r.survival_s for r in results])),
    }
    out["walking"] = bool(
        fall_rate <= criteria["max_fall_rate"]
        and out["velocity_error"] is not None
        and out["velocity_error"] <= criteria["max_velocity_error"]
        and out["heading_error_deg"] is not None
        and out["heading_error_deg"] <= criteria["max_heading_error_deg"]
    )
    return out


def _follow_camera(width: int, height: int):
    renderer_box = {}

    def draw(walk: MujocoWalk, frames: list) -> None:
        if "r" not in renderer_box:
            m = walk.model
            for g in range(m.ngeom):  # the colours and light of humanoid_rl.play's videos
                m.geom_rgba[g] = (0.85, 0.55, 0.25, 1.0) if m.geom_bodyid[g] != 0 else (0.45, 0.5, 0.55, 1.0)
            m.vis.headlight.ambient[:] = (0.45, 0.45, 0.45)
            m.vis.headlight.diffuse[:] = (0.6, 0.6, 0.6)
            renderer_box["r"] = mujoco.Renderer(m, height=height, width=width)
            cam = mujoco.MjvCamera()
            cam.distance, cam.azimuth, cam.elevation = 3.0, 135.0, -18.0
            renderer_box["cam"] = cam
        r, cam = renderer_box["r"], renderer_box["cam"]
        cam.lookat[:] = walk.data.xpos[walk.base_body] * [1, 1, 0.8]
        r.update_scene(walk.data, camera=cam)
        frames.append(r.render().copy())

    return draw


@reported(also=(PolicyFileError,))
def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(
        prog="python -m humanoid_rl.sim2sim", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("export_dir", help="a folder with policy.onnx and policy.json (python -m humanoid_rl.export)")
    p.add_argument("--terrain", choices=["flat", "rough"], default="flat")
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--command", type=float, nargs=2, default=[0.8660254, 0.5], metavar=("VX", "VY"))
    p.add_argument("--pushes", action="store_true", help="a push of up to 0.5 m/s every 5 s, as in training")
    p.add_argument("--episodes", type=int, default=16)
    p.add_argument(
        "--effort-limits",
        action="store_true",
        help="clip each actuator to the robot's effort, as the training simulator does",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--model",
        help="another MJCF of the same robot, e.g. assets/g1_unitree/g1_29dof.xml: joints and links matched by "
        "name, its own armature, damping and friction loss, its actuators' torque ranges as the servos' limits",
    )
    p.add_argument("--video", help="write the first episode as an mp4 here")
    p.add_argument("--out", help="write the metrics as JSON here")
    args = p.parse_args(argv)
    criteria = yaml.safe_load((PROJECT_ROOT / "conf" / "eval" / "default.yaml").read_text())["criteria"]
    walk = MujocoWalk(
        args.export_dir, terrain=args.terrain, seed=args.seed, effort_limits=args.effort_limits, robot_model=args.model
    )
    frames: list = []
    fps_every = max(1, int(round(walk.ctrl.policy_hz / 30)))
    draw = None
    if args.video:
        cam = _follow_camera(640, 480)
        counter = {"k": 0}

        def draw(w, f):  # every other policy step: 30 fps
            counter["k"] += 1
            if counter["k"] % fps_every == 0:
                cam(w, f)

    results = run_episodes(
        walk,
        episodes=args.episodes,
        seconds=args.seconds,
        command=tuple(args.command),
        pushes=args.pushes,
        settle_s=criteria["settle_s"],
        seed=args.seed,
        frames=frames,
        renderer=draw,
    )
    metrics = summarize(results, criteria, seconds=args.seconds)
    metrics.update(
        {
            "terrain": args.terrain,
            "command": list(args.command),
            "pushes": args.pushes,
            "seconds": args.seconds,
            "effort_limits": args.effort_limits or args.model is not None,
            "robot_model": args.model or str(_description_path(walk.meta)),
            "simulator": f"mujoco {mujoco.__version__}",
        }
    )
    print(json.dumps(metrics, indent=1))
    if args.out:
        Path(args.out).write_text(json.dumps(metrics, indent=1))
    if args.video and frames:
        import imageio.v2 as imageio

        imageio.mimsave(args.video, frames, fps=int(round(walk.ctrl.policy_hz / fps_every)), codec="libx264")
    return metrics


if __name__ == "__main__":
    main()
