"""Retargeting with contact: stance feet stay planted while the rest of the motion follows the source.

An importer first poses the robot like the source (`deepmimic.py` copies angles, `bvh.py` and
`limbs.py` point the limbs along the source's) and scales the root path to the robot's leg length.
That alone makes the feet slide: the robot's legs are not the source's, so a planted source foot
becomes a skating robot foot.
:func:`plant_feet` then, in order:

1. **Detects stance** per foot, on the source motion as the robot's skeleton replays it: a foot is
   in stance where its lowest sole point is within ``height`` of the lower foot's, its sole centre
   moves slower than ``speed`` (horizontally) and its sole is level within ``pitch_limit`` (a box
   sole has no heel or toe to roll over: heel strike and toe-off are left to the swing). Gaps and
   stances shorter than ``min_stance`` are closed and dropped. A ``loop: wrap`` clip is unrolled
   over three cycles first, so a stance across the seam is one stance.
2. **Locks each stance**: the sole lies flat on the ground (height 0) at the stance's mean position,
   facing the stance's mean heading.
3. **Moves the swing foot along the source's path**, shifted by the lift-off lock error blended
   smoothly into the landing lock error; over the first and last ``blend`` of a swing the sole turns
   flat towards the lock it leaves or meets.
4. **Solves each leg by inverse kinematics** (Gauss-Newton on the URDF kinematics, all frames at once,
   joint limits kept) towards those targets, staying close to the copied angles where the targets
   leave freedom. Where a stance foot cannot reach the ground with the knee straight (at toe-off, as a
   rule: a box sole has no toe to stand on), the root path is lowered there by the shortfall, fading
   out over ``dip`` seconds either side, and the legs solved again; then all of it by
   ``reach_margin``. A swing sole lower than a ``clearance`` bump (0 at lift-off and landing) is
   lifted. Where the legs so solved leave a stance foot off the ground or a joint that jumps, they are
   solved again with each attempt started from the last one's legs, and the better of the two is
   kept. The arms keep their copied angles. A sole left a little below the ground (at most ``lift``)
   raises the root by its depth; a deeper one is left for the check to refuse.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from humanoid_rl.robot import RobotSpec

from .clip import Clip
from .gait import MAX_JOINT_SPEED, MAX_STANCE_ERROR_MM, sole_corners_world
from .kinematics import Kinematics, axis_angle_matrix, gauss_newton, quat_from_matrix, quat_to_matrix, smooth_step

__all__ = ["ContactParams", "close_loop", "copies_hip_angles", "detect_stance", "plant_feet", "stance_segments"]


@dataclass(frozen=True)
class ContactParams:
    height: float = 0.02  # m: a stance sole is within this of the lower sole
    speed: float = 0.6  # m/s: and its centre moves slower than this
    pitch_limit: float = 0.15  # rad: and its sole this level (heel strike and toe-off belong to the swing)
    min_stance: float = 0.1  # s: shorter stances, and shorter gaps inside one, are noise
    clearance: float = 0.04  # m: the least sole height at mid-swing (a swing lower than this is lifted)
    blend: float = 0.25  # fraction of a swing over which the sole turns flat at each end
    reach_margin: float = 0.01  # m: the root goes this much lower than the stance feet need (no straight stance leg)
    dip: float = 0.4  # s: a lowering of the root where a stance foot cannot reach fades out over this either side
    iters: int = 40  # Gauss-Newton iterations per leg
    pitch: float = 0.1  # weight [m] of a level sole pitch in stance (per unit of sin(pitch))
    roll: float = 0.05  # weight [m] of a level sole roll and of the lock's heading in stance
    stay: float = 0.003  # weight [m/rad] of staying near the copied angles, against the foot position error [m]
    spike: float = 0.5  # rad: a leg angle this far from its two neighbours' mean is solved again from that mean
    window: float = 1.5  # rad: the legs stay this close to the source's pose (no turning into another branch)
    lift: float = 0.005  # m: a sole at most this far below the ground at the end lifts the root by as much


def close_loop(
    q: np.ndarray,
    root_pos: np.ndarray,
    root_rot: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    *,
    straighten: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A recorded cycle whose last frame repeats the first only up to noise, made to close exactly:
    the joint angles' and the root height's mismatch and the root's turn over the cycle are taken
    out linearly in time, so the loop has no jump. With ``straighten`` the turn is taken out of the
    root's path too (each step turned with the root), so a cycle cut from a curving walk becomes a
    straight one. Returns (q, root_pos, root_quat x y z w)."""
    ramp = np.linspace(0.0, 1.0, len(q))
    q = np.clip(q - ramp[:, None] * (q[-1] - q[0]), lo, hi)
    root_pos = root_pos.copy()
    root_pos[:, 2] -= ramp * (root_pos[-1, 2] - root_pos[0, 2])
    if straighten:  # the turn about the vertical, out of the path's steps
        yaw = np.angle(np.exp(1j * (_yaw(root_rot[-1]) - _yaw(root_rot[0]))))
        steps = np.einsum(
            "fij,fj->fi", axis_angle_matrix(np.array([0.0, 0.0, 1.0]), -yaw * ramp[1:]), np.diff(root_pos, axis=0)
        )
        root_pos = np.concatenate([root_pos[:1], root_pos[0] + np.cumsum(steps, axis=0)])
    drift = quat_from_matrix(root_rot[-1] @ root_rot[0].T)
    angle = 2 * np.arctan2(np.linalg.norm(drift[:3]), drift[3])
    if angle > 1e-9:
        root_rot = axis_angle_matrix(drift[:3] / np.linalg.norm(drift[:3]), -angle * ramp) @ root_rot
    root_quat = quat_from_matrix(root_rot)
    root_quat[-1] = root_quat[0]
    return q, root_pos, root_quat


def stance_segments(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) frame pairs, end exclusive, of the runs of True in a 1-d mask."""
    edges = np.diff(np.r_[0, mask.astype(np.int8), 0])
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


def detect_stance(
    lowest: np.ndarray, centre_xy: np.ndarray, pitch: np.ndarray, fps: float, params: ContactParams = ContactParams()
) -> np.ndarray:
    """(F, 2) stance mask from each sole's lowest point height (F, 2) [m], its centre (F, 2, 2) [m] and
    its pitch (F, 2) [rad]."""
    rel = lowest - lowest.min(axis=1, keepdims=True)
    step = np.linalg.norm(np.diff(centre_xy, axis=0), axis=-1) * fps
    speed = np.concatenate([step[:1], np.minimum(step[1:], step[:-1]), step[-1:]])  # the slower of the two sides
    mask = (rel < params.height) & (speed < params.speed) & (np.abs(pitch) < params.pitch_limit)
    n = max(1, int(round(params.min_stance * fps)))
    for k in range(mask.shape[1]):
        m = mask[:, k]
        for start, end in stance_segments(~m):  # close short gaps inside a stance
            if 0 < start and end < len(m) and end - start < n:
                m[start:end] = True
        for start, end in stance_segments(m):  # drop short stances
            if end - start < n:
                m[start:end] = False
    return mask


def copies_hip_angles(spec: RobotSpec, kin: Kinematics) -> bool:
    """Whether a robot's hip joints chain yaw, then roll, then pitch (humanoid16's order), so that an
    importer can copy a source's hip rotation angle by angle; for another order (the G1's pitch, roll,
    yaw) the importers retarget by limb directions instead (:mod:`humanoid_rl.motion.limbs`)."""
    for side, foot in zip(("left", "right"), spec.feet):
        want = [spec.joint(f"{side}_hip_{axis}") for axis in ("yaw", "roll", "pitch")]
        if None in want or [name for name in kin.chain_joints(foot) if name in want] != want:
            return False
    return True


def _yaw(r: np.ndarray) -> np.ndarray:
    return np.arctan2(r[..., 1, 0], r[..., 0, 0])


def _foot_targets(ankle: np.ndarray, rot: np.ndarray, mask: np.ndarray, offset: np.ndarray, blend: float):
    """Per-frame ankle (foot link origin) targets (F, 3), sole rotations (F, 3, 3) and rotation weights (F,)
    for one foot whose sole centre is ``offset`` in the foot frame."""
    f = len(ankle)
    target, target_rot, weight = ankle.copy(), rot.copy(), np.zeros(f)
    segments = stance_segments(mask)
    if not segments:
        return target, target_rot, weight
    locks = []
    for start, end in segments:
        yaw = _yaw(rot[start:end])
        lock_rot = axis_angle_matrix(np.array([0.0, 0.0, 1.0]), np.arctan2(np.sin(yaw).mean(), np.cos(yaw).mean()))
        centre = (ankle[start:end] + rot[start:end] @ offset).mean(0)
        lock = np.r_[centre[:2], 0.0] - lock_rot @ offset  # the sole flat on the ground under its mean position
        target[start:end], target_rot[start:end], weight[start:end] = lock, lock_rot, 1.0
        locks.append((lock - ankle[start], lock - ankle[end - 1], lock_rot))
    # swings: between two stances, and before the first / after the last (one-sided)
    bounds = [(None, 0)] + [(i, i + 1) for i in range(len(segments) - 1)] + [(len(segments) - 1, None)]
    for a, b in bounds:
        t0 = segments[a][1] if a is not None else 0
        t1 = segments[b][0] if b is not None else f
        if t1 <= t0:
            continue
        t = np.arange(t0, t1)
        d0 = locks[a][1] if a is not None else locks[b][0]
        d1 = locks[b][0] if b is not None else locks[a][1]
        s = smooth_step((t - t0 + 1) / (t1 - t0 + 1))[:, None]
        target[t] = ankle[t] + (1 - s) * d0 + s * d1
        # the sole turns from the lock it leaves to the source's orientation, and back to the lock it meets
        weight[t] = 1.0
        n = max(1.0, blend * (t1 - t0))
        for idx, frames_away in ((a, t - t0 + 1), (b, t1 - t)):
            if idx is not None:
                w = smooth_step(np.clip(1 - frames_away / (n + 1), 0, 1))
                target_rot[t] = _nlerp(target_rot[t], locks[idx][2], w)
    return target, target_rot, weight


def _envelope(x: np.ndarray, width: int) -> np.ndarray:
    """A smooth curve over ``x`` (F,) >= 0: the largest of the bumps ``x[s] cos^2(pi (t - s) / (2 width))``."""
    d = np.arange(-width, width + 1)
    bump = np.cos(np.pi * d / (2 * width)) ** 2
    padded = np.pad(x, width)
    return np.max([padded[width + k : width + k + len(x)] * b for k, b in zip(d, bump)], axis=0)


def _dip(x: np.ndarray, width: int, wrap: bool) -> np.ndarray:
    """:func:`_envelope` of ``x`` (F,); of a ``wrap`` clip (last frame = first) taken around the cycle."""
    if not wrap:
        return _envelope(x, width)
    n = len(x) - 1
    cyc = np.maximum(x[:n], np.r_[x[n], x[1:n]])  # the seam frame is both ends
    out = _envelope(np.tile(cyc, 3), width)[n : 2 * n]
    return np.r_[out, out[0]]


def _overshoot(q: np.ndarray, shortfall: float, fps: float) -> float:
    """How far legs solved by :func:`plant_feet` miss the check's bounds (:mod:`humanoid_rl.motion.gait`): the
    larger of the stance-foot error and the fastest joint between two frames, each over its bound; at most
    1 when within both."""
    speed = float(np.abs(np.diff(q, axis=0)).max() * fps) if len(q) > 1 else 0.0
    return max(shortfall * 1e3 / MAX_STANCE_ERROR_MM, speed / MAX_JOINT_SPEED["walk"])


def _nlerp(r0: np.ndarray, r1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Rotations (F, 3, 3) a fraction ``w`` (F,) of the way from ``r0`` (F, 3, 3) to ``r1`` (3, 3)."""
    q0, q1 = quat_from_matrix(r0), quat_from_matrix(r1)[None]
    q1 = np.where((q0 * q1).sum(-1, keepdims=True) < 0, -q1, q1)
    q = q0 * (1 - w[:, None]) + q1 * w[:, None]
    return quat_to_matrix(q / np.linalg.norm(q, axis=-1, keepdims=True))


def _track_foot(kin, root_pos, root_quat, q, q_stay, dofs, lo, hi, foot_idx, target, target_rot, weight, params):
    """Gauss-Newton on ``q[:, dofs]`` (in place) towards the foot targets; returns the (F,) position error [m]."""
    f, m = q.shape[0], len(dofs) + 1
    roots = np.tile(root_pos, (m, 1)), np.tile(root_quat, (m, 1))
    tgt, tgt_rot = np.tile(target, (m, 1)), np.tile(target_rot, (m, 1, 1))
    w, stay = np.tile(weight, m)[:, None], np.tile(q_stay, (m, 1))

    def residual(qq):  # (m F, J) -> (m F, R): the angles and their finite-difference neighbours in one batch
        tf = kin.link_transforms(*roots, qq, links=(foot_idx,))[:, foot_idx]
        rot = tf[:, :3, :3]
        # the sole's pitch matters most for a flat stance; its roll and heading follow the lock loosely
        pitch = np.einsum("fi,fi->f", rot[:, :, 0], tgt_rot[:, :, 2])[:, None]
        roll = np.einsum("fi,fi->f", rot[:, :, 1], tgt_rot[:, :, 2])[:, None]
        heading = np.einsum("fi,fi->f", rot[:, :, 0], tgt_rot[:, :, 1])[:, None]
        return np.concatenate(
            [
                tf[:, :3, 3] - tgt,
                w * params.pitch * pitch,
                w * params.roll * roll,
                w * params.roll * heading,
                params.stay * (qq[:, dofs] - stay[:, dofs]),
            ],
            1,
        )

    gauss_newton(
        residual, q, dofs, iters=params.iters, eps=1e-6, damping=1e-4, tol=1e-6, lower=lo, upper=hi, max_step=0.2
    )
    return np.linalg.norm(residual(np.tile(q, (m, 1)))[:f, :3], axis=1)


def _unroll(clip: Clip) -> tuple[np.ndarray, np.ndarray, int]:
    """For a wrapping clip: the motion (R, t) taking the first row's root to the last's, about and along
    the ground (a cycle ends at the height it began), and the cycle length."""
    r0, r1 = quat_to_matrix(clip.root_quat[[0, -1]])
    rot = r1 @ r0.T
    shift = clip.root_pos[-1] - rot @ clip.root_pos[0]
    return rot, shift * [1.0, 1.0, 0.0], clip.num_frames - 1


@dataclass
class _Legs:
    """What the leg solve of :func:`plant_feet` works on: the robot, the copied motion, and per foot its
    targets (ankle positions, sole rotations, rotation weights), stance mask and swing clearance."""

    spec: RobotSpec
    kin: Kinematics
    clip: Clip
    q_src: np.ndarray  # (F, J) the copied angles
    root_pos: np.ndarray  # (F, 3) the root path with the lowest sole on the ground
    feet_idx: list[int]
    targets: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
    mask: np.ndarray  # (F, 2) stance
    clearance: np.ndarray  # (F, 2) m: the least sole height, 0 in stance
    chains: list[list[int]]  # each leg's own joints
    wrap: bool


def _legs(clip: Clip, spec: RobotSpec, params: ContactParams) -> _Legs:
    """Steps 1-3 of the module docstring: stance detected (over three cycles of a wrapping clip), each
    stance locked, the swings' targets and clearances."""
    spec = spec.reordered(list(clip.joint_names)) if tuple(spec.joint_names) != clip.joint_names else spec
    kin = Kinematics(spec.description, clip.joint_names)
    q_src = clip.joint_pos.copy()
    root_pos = clip.root_pos.copy()
    if clip.loop == "wrap":
        root_pos[-1, 2] = root_pos[0, 2]
    corners = sole_corners_world(kin, clip.feet, root_pos, clip.root_quat, q_src)  # (F, 2, 4, 3)
    root_pos[:, 2] -= corners[..., 2].min()  # the clip's lowest sole point on the ground
    tf = kin.link_transforms(root_pos, clip.root_quat, q_src)
    feet_idx = [kin.link_names.index(foot) for foot in clip.feet]
    offsets = [kin.sole_points(foot).mean(0) for foot in clip.feet]
    rot = tf[:, feet_idx, :3, :3]  # (F, 2, 3, 3)
    ankle = tf[:, feet_idx, :3, 3:].squeeze(-1)  # (F, 2, 3)
    lowest = corners[..., 2].min(-1) - corners[..., 2].min()

    wrap = clip.loop == "wrap"
    if wrap:  # three cycles, so that stances across the seam are whole
        r_cyc, t_cyc, n = _unroll(clip)
        cycles = [
            (np.einsum("ij,fkj->fki", rk, ankle[:n]) + tk, np.einsum("ij,fkjl->fkil", rk, rot[:n]))
            for rk, tk in ((r_cyc.T, -r_cyc.T @ t_cyc), (np.eye(3), np.zeros(3)), (r_cyc, t_cyc))
        ]
        ankle_e = np.concatenate([c[0] for c in cycles])
        rot_e = np.concatenate([c[1] for c in cycles])
        low_e = np.tile(lowest[:n], (3, 1))
        keep = np.r_[np.arange(n, 2 * n), 2 * n]  # the middle cycle, and the closing row one cycle on
    else:
        ankle_e, rot_e, low_e, keep = ankle, rot, lowest, np.arange(clip.num_frames)
    centre_e = ankle_e + np.einsum("fkij,kj->fki", rot_e, np.stack(offsets))
    pitch_e = np.arcsin(np.clip(-rot_e[..., 2, 0], -1, 1))
    mask_e = detect_stance(low_e, centre_e[..., :2], pitch_e, clip.fps, params)
    mask = mask_e[keep]
    targets = []
    for k in range(2):
        tgt, tgt_rot, w = _foot_targets(ankle_e[:, k], rot_e[:, k], mask_e[:, k], offsets[k], params.blend)
        targets.append((tgt[keep], tgt_rot[keep], w[keep]))

    # the least height of each sole over the ground: 0 in stance, rising to ``clearance`` at mid-swing
    clearance_e = np.zeros(mask_e.shape)
    for k in range(2):
        for start, end in stance_segments(~mask_e[:, k]):
            if 0 < start and end < len(mask_e):  # a whole swing, between two stances
                u = (np.arange(start, end) - start + 1) / (end - start + 1)
                clearance_e[start:end, k] = params.clearance * np.sin(np.pi * u)
    clearance = clearance_e[keep]

    # each leg's own joints: a joint both feet hang from (a waist below a chest base) stays as copied
    chains = [[spec.joint_names.index(n) for n in leg] for leg in kin.leg_joints(clip.feet)]
    return _Legs(spec, kin, clip, q_src, root_pos, feet_idx, targets, mask, clearance, chains, wrap)


def _solve_leg(legs: _Legs, params: ContactParams, q: np.ndarray, root_pos: np.ndarray, k: int, frames) -> np.ndarray:
    """Leg ``k``'s joints of ``q`` (in place) solved towards its targets from where they are, frames that
    took another branch solved again, a swing sole below its clearance lifted; returns the (F,) foot
    position error [m]. ``frames``: (the frames checked for a branch flip, each one's two neighbours)."""
    spec, kin, clip, q_src, wrap = legs.spec, legs.kin, legs.clip, legs.q_src, legs.wrap
    interior, prev_f, next_f = frames
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    feet_idx = legs.feet_idx
    dofs, (tgt, tgt_rot, w) = legs.chains[k], legs.targets[k]
    tgt = tgt.copy()
    low_k = np.maximum(lo[dofs], q_src[:, dofs] - params.window)
    high_k = np.minimum(hi[dofs], q_src[:, dofs] + params.window)
    for _lift in range(4):  # a swing sole below its clearance: lift its target by as much, solve again
        err = _track_foot(
            kin,
            root_pos,
            clip.root_quat,
            q,
            q_src,
            dofs,
            low_k,
            high_k,
            feet_idx[k],
            tgt,
            tgt_rot,
            w,
            params,
        )
        # a frame whose solve took another branch than its neighbours' (a leg flipped for one
        # frame): start it again from their mean
        for _retry in range(3):
            mean = (q[prev_f[interior]][:, dofs] + q[next_f[interior]][:, dofs]) / 2
            bad = interior[np.abs(q[interior][:, dofs] - mean).max(1) > params.spike]
            if not len(bad):
                break
            qb = q[bad].copy()
            qb[:, dofs] = (q[prev_f[bad]][:, dofs] + q[next_f[bad]][:, dofs]) / 2
            err[bad] = _track_foot(
                kin,
                root_pos[bad],
                clip.root_quat[bad],
                qb,
                qb.copy(),
                dofs,
                low_k[bad],
                high_k[bad],
                feet_idx[k],
                tgt[bad],
                tgt_rot[bad],
                w[bad],
                params,
            )
            q[bad] = qb
        low = sole_corners_world(kin, clip.feet[k : k + 1], root_pos, clip.root_quat, q)[:, 0, :, 2].min(-1)
        below = np.maximum(0.0, legs.clearance[:, k] - low)
        if below.max() < 1e-3:
            break
        tgt[:, 2] += _dip(below, max(2, int(round(0.1 * clip.fps))), wrap)
    return err


def _solve_legs(legs: _Legs, params: ContactParams, *, warm: bool):
    """Step 4: the legs for the targets, lowering the root where a stance foot cannot reach; ``warm``:
    each attempt starts from the last one's legs instead of the copied angles. Returns the angles, the
    root path, its lowering and the largest stance-foot error [m]."""
    clip, q_src, mask, wrap = legs.clip, legs.q_src, legs.mask, legs.wrap
    root_pos = legs.root_pos.copy()
    lowered, margin, attempts = np.zeros(len(root_pos)), params.reach_margin, 10
    q = q_src.copy()
    # a frame's two neighbours (around the seam of a wrapping clip, whose last frame is its first)
    prev_f, next_f = np.arange(-1, len(q) - 1), np.arange(1, len(q) + 1)
    if wrap:
        prev_f[0], next_f[-2], interior = len(q) - 2, 0, np.arange(0, len(q) - 1)
    else:
        interior = np.arange(1, len(q) - 1)
    next_f[-1] = len(q) - 1  # (not an interior frame: never used)
    for attempt in range(attempts):
        if not warm:
            q = q_src.copy()
        short = np.zeros(len(root_pos))  # per frame, the farthest a stance foot is from its lock [m]
        for k in range(2):
            err = _solve_leg(legs, params, q, root_pos, k, (interior, prev_f, next_f))
            short = np.maximum(short, np.where(mask[:, k], err, 0.0))
        shortfall = float(short.max())
        if shortfall < 2e-3:
            if margin <= 0:
                break
            step, margin = margin, 0.0  # a stance leg at full stretch would kink: lower a little more
        else:  # a stance foot could not reach: lower the root path there and solve again
            need = np.where(short >= 2e-3, np.minimum(short, 0.01), 0.0)
            step = _dip(need, max(1, round(params.dip * clip.fps)), wrap)
        if attempt == attempts - 1:
            break  # keep the root the legs were solved for; max_stance_error_m says what is left
        root_pos[:, 2] -= step
        lowered += step
    if wrap:
        q[-1] = q[0]
    return q, root_pos, lowered, shortfall


def plant_feet(clip: Clip, spec: RobotSpec, params: ContactParams = ContactParams()) -> tuple[Clip, dict[str, float]]:
    """``clip`` with its legs re-solved so stance feet stay planted (module docstring).

    Returns the new clip and what was done: stance frames per foot, the root lowering [m] and the
    largest remaining stance-foot error [m]."""
    # Each attempt from the copied angles, and where that leaves a stance foot off its lock or a leg that
    # jumps, again from each attempt's own legs (the root moves a centimetre at most between attempts):
    # far from the copied angles once the root is lowered, a fresh solve can stall at a limit or take
    # another branch; but a warm one can carry a bad frame from attempt to attempt. The one that misses
    # the bounds by less is kept.
    legs = _legs(clip, spec, params)
    q, root_pos, lowered, shortfall = _solve_legs(legs, params, warm=False)
    over = _overshoot(q, shortfall, clip.fps)
    if over > 1.0:
        other = _solve_legs(legs, params, warm=True)
        if _overshoot(other[0], other[3], clip.fps) < over:
            q, root_pos, lowered, shortfall = other
    # a sole a little below the ground (the solve's tolerance, a few tenths of a mm): the root up by as much
    depth = -float(sole_corners_world(legs.kin, clip.feet, root_pos, clip.root_quat, q)[..., 2].min())
    lifted = depth if 0.0 < depth <= params.lift else 0.0
    root_pos[:, 2] += lifted
    out = dataclasses.replace(
        clip,
        root_pos=root_pos,
        joint_pos=q,
        header={
            **clip.header,
            "retarget": f"contact (stance height {params.height:g} m, speed {params.speed:g} m/s, "
            f"pitch {params.pitch_limit:g} rad)",
        },
    )
    info = {
        "left_stance_frames": float(legs.mask[:, 0].sum()),
        "right_stance_frames": float(legs.mask[:, 1].sum()),
        "root_lowered_m": float(lowered.max()),
        "root_lowered_mean_m": float(lowered.mean()),
        "max_stance_error_m": shortfall,
        "root_lifted_m": lifted,
    }
    return out, info
