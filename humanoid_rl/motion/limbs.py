"""Retargeting by limb directions: a source's joint positions onto the robot's joint angles.

A source (a BVH file's forward kinematics, turned into our axes: z up, metres) gives per frame
the positions of a few keypoints per side: ``hip`` (the thigh's top), ``knee``, ``ankle``,
``toe`` (optional), ``shoulder`` (the upper arm's top), ``elbow`` and ``wrist`` (optional). The
robot's joint roles give the same points on the robot: the hip_roll joint (else hip_pitch,
hip_yaw: on the G1 the roll joint is the one straight above the knee), the knee, the ankle_pitch
joint (else ankle_roll, else the foot link); the shoulder_roll joint (else shoulder_pitch,
shoulder_yaw), the elbow, and the first wrist joint (else the arm's end-effector link).

Only directions are matched, never lengths, so the source's proportions, rest pose and the
order of its rotation channels do not matter:

1. **Root**: the pelvis frame of the source, left along the hip line, up along the trunk (hips'
   midpoint to the shoulders' midpoint). A robot whose base link is its chest, above the waist
   joints, takes the chest frame instead: left along the shoulder line, up along the trunk.
2. **Chains**, each solved by Gauss-Newton for all frames at once within the joint limits:
   the waist (the shoulder line; the hip line below a chest base), each arm (upper arm and forearm
   directions) and each leg (thigh and shin directions and the foot's forward axis). The source
   foot's ankle-to-toe direction points down at rest; its pitch at stance (the median over the
   frames where the ankle is lowest) is taken out, so a flat source foot is a flat robot foot.
3. **Root path**: the source's hip midpoint scaled by the leg-length ratio (robot hip-knee-ankle
   over the source's), less the robot's own hip midpoint offset from its base (legs at zero, the waist
   as solved).

Joints without a role hold the default pose. :func:`clip_from_keypoints` then makes the clip: turned
to face +x at its start, a ``wrap`` cycle closed (its turn taken out of the path too) and the stance
feet planted (:func:`humanoid_rl.motion.retarget.plant_feet`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_rl.errors import RobotError
from humanoid_rl.robot import RobotSpec

from .clip import Clip, ClipError, robot_path
from .gait import sole_corners_world
from .kinematics import Kinematics, axis_angle_matrix, gauss_newton, quat_from_matrix
from .retarget import close_loop, plant_feet

__all__ = [
    "KEYPOINTS",
    "RobotLimbs",
    "clip_from_keypoints",
    "foot_pitch_at_stance",
    "pelvis_frames",
    "retarget_limbs",
]

KEYPOINTS = ("hip", "knee", "ankle", "toe", "shoulder", "elbow", "wrist")
SIDES = ("left", "right")


@dataclass(frozen=True)
class _Point:
    link: int  # index into Kinematics.link_names: the point is that link frame's origin
    name: str  # what it is on the robot, for messages


class RobotLimbs:
    """The robot's side of the retargeting: keypoints and chains from the joint roles."""

    def __init__(self, spec: RobotSpec) -> None:
        self.spec = spec
        self.kin = kin = Kinematics(spec.description, spec.joint_names)
        self.default = np.asarray(spec.default_joint_pos, dtype=np.float64)
        zero = kin.link_transforms(np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, spec.num_joints)))
        self.zero_pose = zero[0]  # (L, 4, 4) every link frame at the zero pose, root at the origin
        child = {j.name: j.child for j in kin.joints}
        link = {name: i for i, name in enumerate(kin.link_names)}

        def role_point(side: str, roles: tuple[str, ...]) -> _Point | None:
            for role in roles:
                name = spec.joint(f"{side}_{role}")
                if name is not None:
                    return _Point(link[child[name]], name)
            return None

        self.points: dict[str, _Point] = {}
        self.dofs: dict[str, list[int]] = {}
        self.foot_forward: dict[str, np.ndarray] = {}
        index = {n: i for i, n in enumerate(spec.joint_names)}
        for side, foot in zip(SIDES, spec.feet):
            knee = role_point(side, ("knee",))
            if knee is None:
                raise RobotError(
                    f"robot '{spec.name}' ({spec.description.name}) has no {side}_knee role; "
                    f"retargeting needs the roles {side}_knee and at least one {side}_hip_* (conf/robot/*.yaml 'roles')"
                )
            hip = role_point(side, ("hip_roll", "hip_pitch", "hip_yaw"))
            if hip is None:
                raise RobotError(f"robot '{spec.name}' ({spec.description.name}) has no {side}_hip_roll/pitch/yaw role")
            ankle = role_point(side, ("ankle_pitch", "ankle_roll")) or _Point(link[foot], foot)
            self.points.update({f"{side}_hip": hip, f"{side}_knee": knee, f"{side}_ankle": ankle})
            self.points[f"{side}_foot"] = _Point(link[foot], foot)
            # the foot's forward axis in its own frame: the world's x at the zero pose
            self.foot_forward[side] = self.zero_pose[link[foot], :3, :3].T @ np.array([1.0, 0.0, 0.0])
            self.dofs[f"{side}_leg"] = [
                index[n]
                for role in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
                if (n := spec.joint(f"{side}_{role}")) is not None
            ]
            elbow = role_point(side, ("elbow",))
            shoulder = role_point(side, ("shoulder_roll", "shoulder_pitch", "shoulder_yaw"))
            if elbow is None or shoulder is None:
                continue  # an armless robot (or one whose arms have no roles): the arms hold the default pose
            hand = role_point(side, ("wrist_roll", "wrist_pitch", "wrist_yaw")) or self._hand(side, elbow, link)
            self.points.update({f"{side}_shoulder": shoulder, f"{side}_elbow": elbow})
            if hand is not None:
                self.points[f"{side}_wrist"] = hand
            self.dofs[f"{side}_arm"] = [
                index[n]
                for role in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
                if (n := spec.joint(f"{side}_{role}")) is not None
            ]
        self.dofs["waist"] = [
            index[n] for role in ("waist_yaw", "waist_roll", "waist_pitch") if (n := spec.joint(role))
        ]
        # a base link above the waist (the chest, as the Booster T1's): the waist joints carry the legs
        hip_chain = kin.chain_joints(kin.link_names[self.points["left_hip"].link])
        self.waist_carries_legs = any(spec.joint_names[i] in hip_chain for i in self.dofs["waist"])
        self.leg_length = float(
            np.mean(
                [self._distance(f"{s}_hip", f"{s}_knee") + self._distance(f"{s}_knee", f"{s}_ankle") for s in SIDES]
            )
        )

    def _distance(self, a: str, b: str) -> float:
        return float(
            np.linalg.norm(self.zero_pose[self.points[a].link, :3, 3] - self.zero_pose[self.points[b].link, :3, 3])
        )

    def _hand(self, side: str, elbow: _Point, link: dict[str, int]) -> _Point | None:
        """The end effector below the elbow (a hand link with no wrist joint), if the yaml names one."""
        parent = {j.child: j.parent for j in self.kin.joints}
        forearm = self.kin.link_names[elbow.link]
        for ee in self.spec.end_effectors:
            node = ee
            while node in parent and node != forearm:
                node = parent[node]
            if node == forearm and ee != forearm:
                return _Point(link[ee], ee)
        return None


def pelvis_frames(left_hip: np.ndarray, right_hip: np.ndarray, trunk_top: np.ndarray) -> np.ndarray:
    """(F, 3, 3) pelvis rotations from the hip joints and the trunk's top (F, 3) each: y along the hip
    line (right to left), z along the trunk made square to it, x = y cross z forward."""
    mid = (left_hip + right_hip) / 2
    up = _unit(trunk_top - mid)
    left = left_hip - right_hip
    left = _unit(left - up * np.sum(left * up, -1, keepdims=True))
    return np.stack([np.cross(left, up), left, up], axis=-1)


def foot_pitch_at_stance(ankle: np.ndarray, toe: np.ndarray) -> float:
    """The median pitch [rad] (positive down) of the ankle-to-toe direction over the frames where the
    ankle is in the lowest fifth of its height range: what a flat foot looks like in this source."""
    d = _unit(toe - ankle)
    h = ankle[:, 2]
    low = h <= h.min() + 0.2 * (h.max() - h.min())
    return float(np.median(-np.arcsin(np.clip(d[low, 2], -1, 1))))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True).clip(1e-9)


def _level(d: np.ndarray, pitch: float, left: np.ndarray) -> np.ndarray:
    """Directions (F, 3) turned up by ``pitch`` [rad] about the lateral axis ``left`` (F, 3) made square to
    them: an ankle-to-toe line into a foot's forward axis. The lateral axis is the pelvis's, not the
    direction's own horizontal normal: at toe-off a source's ankle-to-toe line can point almost straight
    down, where its heading is noise and flips by half a turn as it passes the vertical (a foot that
    turned backwards for a few frames, and an ankle thrown against its limit to follow it)."""
    axis = _unit(left - d * np.sum(left * d, -1, keepdims=True))
    return d * np.cos(pitch) + np.cross(d, axis) * np.sin(pitch)  # d x left: forward turns up, down forward


def retarget_limbs(
    limbs: RobotLimbs,
    source: dict[str, np.ndarray],
    *,
    scale: float | None = None,
    iters: int = 40,
    stay: float = 0.05,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, float]]:
    """Joint angles (F, J), root positions (F, 3) and root rotations (F, 3, 3) that point the robot's
    limbs along the source's (module docstring). ``source`` maps ``{side}_{keypoint}`` to (F, 3)
    positions in our axes and metres. Also returns what was measured: the scale, the foot pitch
    calibration and each chain's mean direction error [deg]. ``scale`` multiplies the source's positions
    (default: the robot's leg length over the source's)."""
    f = len(source["left_hip"])
    shoulders = [source.get(f"{s}_shoulder") for s in SIDES]
    if any(s is None for s in shoulders):
        raise RobotError("the source has no shoulders: the trunk's direction is unknown")
    trunk_top = (shoulders[0] + shoulders[1]) / 2
    hip_mid_src = (source["left_hip"] + source["right_hip"]) / 2
    if limbs.waist_carries_legs:  # the base is the chest: its frame, and the waist turns the hips below it
        rot = pelvis_frames(shoulders[0], shoulders[1], 2 * trunk_top - hip_mid_src)
    else:
        rot = pelvis_frames(source["left_hip"], source["right_hip"], trunk_top)
    src_leg = np.median(
        np.mean(
            [
                np.linalg.norm(source[f"{s}_knee"] - source[f"{s}_hip"], axis=-1)
                + np.linalg.norm(source[f"{s}_ankle"] - source[f"{s}_knee"], axis=-1)
                for s in SIDES
            ],
            axis=0,
        )
    )
    scale = limbs.leg_length / float(src_leg) if scale is None else scale
    root_quat = quat_from_matrix(rot)
    q = np.tile(limbs.default, (f, 1))
    info: dict[str, float] = {"scale": scale}
    for chain, bone in _bones(limbs, source, rot, info).items():
        if limbs.dofs[chain]:
            info[f"{chain}_direction_error_deg"] = _solve_chain(limbs, chain, *bone, q, root_quat, iters, stay)
    # the base where the robot's hip midpoint lies on the source's (scaled): the hips as the base and the
    # solved waist hold them, the legs' own joints at zero
    waist_only = np.zeros_like(q)
    waist_only[:, limbs.dofs["waist"]] = q[:, limbs.dofs["waist"]]
    tf = limbs.kin.link_transforms(np.zeros((f, 3)), root_quat, waist_only)
    hips = (tf[:, limbs.points["left_hip"].link, :3, 3] + tf[:, limbs.points["right_hip"].link, :3, 3]) / 2
    root_pos = hip_mid_src * scale - hips
    return q, root_pos, rot, info


def _bones(limbs: RobotLimbs, source: dict[str, np.ndarray], rot: np.ndarray, info: dict) -> dict[str, list]:
    """Per chain (the waist first, then each leg and arm): its (from, to, weight) point pairs, the unit
    directions they should point along (per frame), the foot's forward direction (legs) and the side.
    The legs' foot pitch calibration goes into ``info``."""
    bones: dict[str, list] = {}
    for side in SIDES:
        leg = [(f"{side}_hip", f"{side}_knee", 1.0), (f"{side}_knee", f"{side}_ankle", 1.0)]
        targets = [
            _unit(source[f"{side}_knee"] - source[f"{side}_hip"]),
            _unit(source[f"{side}_ankle"] - source[f"{side}_knee"]),
        ]
        foot = None
        if source.get(f"{side}_toe") is not None:
            pitch = foot_pitch_at_stance(source[f"{side}_ankle"], source[f"{side}_toe"])
            info[f"{side}_foot_pitch_at_stance_deg"] = float(np.degrees(pitch))
            foot = _level(_unit(source[f"{side}_toe"] - source[f"{side}_ankle"]), pitch, rot[:, :, 1])
        bones[f"{side}_leg"] = [leg, targets, foot, side]
        if f"{side}_arm" in limbs.dofs and source.get(f"{side}_elbow") is not None:
            arm = [(f"{side}_shoulder", f"{side}_elbow", 1.0)]
            arm_targets = [_unit(source[f"{side}_elbow"] - source[f"{side}_shoulder"])]
            if f"{side}_wrist" in limbs.points and source.get(f"{side}_wrist") is not None:
                arm.append((f"{side}_elbow", f"{side}_wrist", 1.0))
                arm_targets.append(_unit(source[f"{side}_wrist"] - source[f"{side}_elbow"]))
            bones[f"{side}_arm"] = [arm, arm_targets, None, side]
    if limbs.dofs["waist"] and limbs.waist_carries_legs:
        hip_line = _unit(source["left_hip"] - source["right_hip"])
        bones = {"waist": [[("right_hip", "left_hip", 1.0)], [hip_line], None, None], **bones}
    elif limbs.dofs["waist"] and all(f"{s}_shoulder" in limbs.points for s in SIDES):
        shoulder_line = _unit(source["left_shoulder"] - source["right_shoulder"])
        bones = {"waist": [[("right_shoulder", "left_shoulder", 1.0)], [shoulder_line], None, None], **bones}
    return bones


def _solve_chain(limbs, chain, pairs, targets, foot, side, q, root_quat, iters: int, stay: float) -> float:
    """Gauss-Newton on ``chain``'s joints of ``q`` (in place) so that its pairs point along ``targets``
    (and its foot along ``foot``), staying near the default pose by ``stay``; returns the mean
    direction error [deg]."""
    spec, kin, f = limbs.spec, limbs.kin, len(q)
    lo, hi = np.asarray(spec.joint_lower, dtype=np.float64), np.asarray(spec.joint_upper, dtype=np.float64)
    dofs = limbs.dofs[chain]
    m = len(dofs) + 1
    roots = np.tile(np.zeros((1, 3)), (m * f, 1)), np.tile(root_quat, (m, 1))
    tgt = [np.tile(t, (m, 1)) for t in targets]
    foot_tgt = None if foot is None else np.tile(foot, (m, 1))
    default = limbs.default[dofs]

    links = {limbs.points[name].link for pair in pairs for name in pair[:2]}
    if foot_tgt is not None:
        links.add(limbs.points[f"{side}_foot"].link)
    links = tuple(sorted(links))

    def residual(qq):
        tf = kin.link_transforms(*roots, qq, links=links)
        parts = []
        for (a, b, w), t in zip(pairs, tgt):
            d = tf[:, limbs.points[b].link, :3, 3] - tf[:, limbs.points[a].link, :3, 3]
            parts.append(w * (_unit(d) - t))
        if foot_tgt is not None:
            r_foot = tf[:, limbs.points[f"{side}_foot"].link, :3, :3]
            parts.append(0.5 * (r_foot @ limbs.foot_forward[side] - foot_tgt))
        parts.append(stay * (qq[:, dofs] - default))
        return np.concatenate(parts, 1)

    gauss_newton(
        residual, q, dofs, iters=iters, eps=1e-6, damping=1e-3, tol=1e-6, lower=lo[dofs], upper=hi[dofs], max_step=0.3
    )
    r = residual(np.tile(q, (m, 1)))[:f, : 3 * len(pairs)].reshape(f, len(pairs), 3)
    chord = np.linalg.norm(r, axis=-1).clip(0, 2)
    return float(np.degrees(2 * np.arcsin(chord / 2)).mean())


def _face_forward(root_pos: np.ndarray, root_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The motion turned about z so that its first frame faces +x, and moved to start above the origin."""
    heading = np.arctan2(root_rot[0, 1, 0], root_rot[0, 0, 0])
    turn = axis_angle_matrix(np.array([0.0, 0.0, 1.0]), -heading)
    return (root_pos - root_pos[0] * [1.0, 1.0, 0.0]) @ turn.T, turn @ root_rot


def clip_from_keypoints(
    limbs: RobotLimbs,
    points: dict[str, np.ndarray],
    *,
    fps: float,
    loop: str,
    contact: bool,
    header: dict[str, str],
    source: str = "<memory>",
    scale: float | None = None,
) -> tuple[Clip, dict[str, float]]:
    """A clip of ``limbs.spec``'s robot from source keypoints (our axes, metres, at ``fps``; see
    :func:`retarget_limbs`), and what was measured and done (module docstring)."""
    spec = limbs.spec
    q, root_pos, root_rot, info = retarget_limbs(limbs, points, scale=scale)
    for name, value in (("joint angles", q), ("root path", root_pos), ("root rotation", root_rot)):
        if not np.isfinite(value).all():
            frame = int(np.argwhere(~np.isfinite(value.reshape(len(value), -1)))[0, 0])
            raise ClipError(f"{source}: the retargeted {name} is not finite at frame {frame} (a degenerate pose?)")
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    info["clamped"] = int(((q <= lo + 1e-9) | (q >= hi - 1e-9)).sum())  # angles held at a joint limit
    root_pos, root_rot = _face_forward(root_pos, root_rot)
    if loop == "wrap":  # the cycle's last frame repeats its first up to noise
        q, root_pos, root_quat = close_loop(q, root_pos, root_rot, lo, hi, straighten=True)
    else:
        root_quat = quat_from_matrix(root_rot)
    if not contact:  # each frame's lowest sole point on the ground
        root_pos[:, 2] -= sole_corners_world(limbs.kin, spec.feet, root_pos, root_quat, q)[..., 2].min(axis=(1, 2))
    clip = Clip(
        robot=robot_path(spec.description),
        fps=fps,
        loop=loop,
        feet=tuple(spec.feet),
        joint_names=tuple(spec.joint_names),
        root_pos=root_pos,
        root_quat=root_quat,
        joint_pos=q,
        header={**header, "retarget_method": "limb directions"},
        source=source,
    )
    if contact:
        clip, planted = plant_feet(clip, spec)
        info.update(planted)
    return clip, info
