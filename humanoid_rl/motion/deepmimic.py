"""Import DeepMimic humanoid3d motions (JSON with ``Loop`` and ``Frames``) onto this robot.

A humanoid3d frame is ``[dt, root position (3), root quaternion w x y z (4), chest (4), neck (4),
right hip (4), right knee (1), right ankle (4), right shoulder (4), right elbow (1), left hip (4),
left knee (1), left ankle (4), left shoulder (4), left elbow (1)]``; DeepMimic is y-up with the
character facing +x, so its z axis points to the character's right.

The retargeting, in order:

1. Frames: ours = C dm with C = [[1,0,0],[0,0,-1],[0,1,0]] (x stays forward, y up becomes z up,
   z right becomes -y). Rotations are conjugated, R = C R_dm C^T.
2. Joints (each rotation is relative to its parent, as in DeepMimic):
   hip -> R = Rz(yaw) Rx(roll) Ry(pitch), our hip chain's order; knee and elbow (DeepMimic
   revolute joints about its z) -> the angle about our joint's axis, ``angle * (C z) . axis``
   (knee = -dm, elbow = +dm); ankle -> the pitch of R = Ry(pitch) Rx(.) Rz(.) (our ankle has no
   roll or yaw); shoulder -> R = Ry(pitch) Rx(roll) Rz(.) (the twist is dropped). Chest and neck
   are dropped: our torso is one rigid body. Angles are clamped to the joint limits and the number
   of clamped values is reported.
3. Lengths: the root path is scaled by ``scale`` (by default our hip-pitch-to-ankle length, the
   third joint of the leg chain down to the foot, over humanoid3d's 0.831 m).
4. Time: resampled by linear interpolation (slerp for the root) from the file's ``dt`` to ``fps``.
   A ``wrap`` clip's closing frame repeats the first up to noise; the difference is spread
   linearly over the cycle, so the loop closes without a jump.
A robot whose hip joints chain in another order than yaw, roll, pitch (the G1's pitch, roll, yaw)
cannot take copied hip angles: for it, humanoid3d's joint positions (its forward kinematics, from
the joint offsets of DeepMimic's ``humanoid3d.txt``) go through the limb-direction retargeting
that the BVH importer uses (:mod:`humanoid_rl.motion.limbs`) instead of steps 2 and 3.

5. Contact (``contact=True``, the default): :func:`humanoid_rl.motion.retarget.plant_feet` re-solves
   the legs so that stance feet stay planted. With ``contact=False`` the copied angles are kept
   and the root height is set per frame so that the lowest sole corner touches the ground; the
   feet then slide wherever the robot's legs differ from the source's.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from humanoid_rl.robot import RobotSpec

from .clip import Clip, ClipError, robot_path
from .gait import sole_corners_world
from .kinematics import Kinematics, axis_angle_matrix, euler_yxz, euler_zxy, quat_from_matrix, quat_to_matrix
from .limbs import RobotLimbs, clip_from_keypoints
from .retarget import close_loop, copies_hip_angles, plant_feet

__all__ = ["DEEPMIMIC_LEG_LENGTH", "import_deepmimic", "joint_matrices", "C"]

C = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # DeepMimic y-up -> ours z-up
DEEPMIMIC_LEG_LENGTH = 0.831  # m, humanoid3d hip -> knee (0.4215) + knee -> ankle (0.4099)
FRAME_SIZE = 44
# humanoid3d's joint offsets from their parent joints (data/characters/humanoid3d.txt), DeepMimic axes, the
# right side (z points to the character's right); the toe is the front bottom edge of its foot box
OFFSETS = {
    "chest": (0.0, 0.236151, 0.0),
    "hip": (0.0, 0.0, 0.084887),
    "knee": (0.0, -0.421546, 0.0),
    "ankle": (0.0, -0.409870, 0.0),
    "toe": (0.1335, -0.05, 0.0),
    "shoulder": (-0.02405, 0.24350, 0.18311),
    "elbow": (0.0, -0.274788, 0.0),
    "wrist": (0.0, -0.258947, 0.0),
}
# (name, offset, size) of a humanoid3d frame after dt
LAYOUT = (
    ("root_pos", 1, 3),
    ("root_quat", 4, 4),
    ("chest", 8, 4),
    ("neck", 12, 4),
    ("right_hip", 16, 4),
    ("right_knee", 20, 1),
    ("right_ankle", 21, 4),
    ("right_shoulder", 25, 4),
    ("right_elbow", 29, 1),
    ("left_hip", 30, 4),
    ("left_knee", 34, 1),
    ("left_ankle", 35, 4),
    ("left_shoulder", 39, 4),
    ("left_elbow", 43, 1),
)


def _wxyz_to_matrix(q: np.ndarray) -> np.ndarray:
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return quat_to_matrix(q[..., [1, 2, 3, 0]])


def joint_matrices(frames: np.ndarray) -> dict[str, np.ndarray]:
    """The humanoid3d fields of ``frames`` (F, 44), rotations as matrices in our z-up frame."""
    out = {}
    for name, off, size in LAYOUT:
        v = frames[:, off : off + size]
        if name == "root_pos":
            out[name] = v @ C.T
        elif size == 4:
            out[name] = C @ _wxyz_to_matrix(v) @ C.T
        else:
            out[name] = v[:, 0]
    return out


def import_deepmimic(
    path: str | Path, spec: RobotSpec, *, fps: float = 60.0, scale: float | None = None, contact: bool = True
) -> tuple[Clip, dict[str, float]]:
    """Read a humanoid3d motion file and retarget it onto ``spec``'s robot (module docstring).

    Returns the clip and ``{"clamped": number of angles clamped to the joint limits}``, with what
    :func:`~humanoid_rl.motion.retarget.plant_feet` did when ``contact`` is on."""
    path = Path(path)
    frames, loop = _read(path)
    kin = Kinematics(spec.description, spec.joint_names)
    m = joint_matrices(frames)
    rs = _Resampler(frames[:, 0], fps, wrap=loop == "wrap")  # 4. time: the file's frame durations to fps
    if not copies_hip_angles(spec, kin):
        points = _keypoints(rs.rot, rs.vec, m)
        header = {"source": f"DeepMimic {path.name}"}
        clip, info = clip_from_keypoints(
            RobotLimbs(spec), points, fps=fps, loop=loop, contact=contact, header=header, source=str(path), scale=scale
        )
        return clip, info
    q = _joint_angles(spec, kin, rs, m)  # 2. joints
    lo, hi = np.array(spec.joint_lower), np.array(spec.joint_upper)
    clamped = int(((q < lo) | (q > hi)).sum())
    q = np.clip(q, lo, hi)
    if scale is None:  # 3. lengths: the leg-length ratio scales the root path
        scale = _leg_length(spec, kin) / DEEPMIMIC_LEG_LENGTH
    root_rot = rs.rot(m["root_quat"])
    root_pos = rs.vec(m["root_pos"]) * scale
    if loop == "wrap":  # DeepMimic's closing frame repeats the first pose up to noise
        q, root_pos, root_quat = close_loop(q, root_pos, root_rot, lo, hi)
    else:
        root_quat = quat_from_matrix(root_rot)
    if not contact:  # each frame's lowest sole point on the ground
        root_pos[:, 2] = 0.0
        root_pos[:, 2] = -sole_corners_world(kin, spec.feet, root_pos, root_quat, q)[..., 2].min(axis=(1, 2))
    clip = Clip(
        robot=robot_path(spec.description),
        fps=fps,
        loop=loop,
        feet=tuple(spec.feet),
        joint_names=spec.joint_names,
        root_pos=root_pos,
        root_quat=root_quat,
        joint_pos=q,
        header={"source": f"DeepMimic {path.name}", "retarget_scale": f"{scale:.4f}"},
        source=str(path),
    )
    info = {"clamped": clamped}
    if contact:
        clip, planted = plant_feet(clip, spec)
        info.update(planted)
    return clip, info


def _read(path: Path) -> tuple[np.ndarray, str]:
    """The file's frames (F, FRAME_SIZE) and its loop mode, checked."""
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ClipError(f"{path}: not a DeepMimic motion file (JSON with 'Loop' and 'Frames'): {e}") from e
    if not isinstance(data, dict) or "Frames" not in data:
        raise ClipError(f"{path}: missing 'Frames'")
    try:
        frames = np.asarray(data["Frames"], dtype=np.float64)
    except (TypeError, ValueError):
        raise ClipError(f"{path}: 'Frames' must be a list of rows of {FRAME_SIZE} numbers (humanoid3d)") from None
    if frames.ndim != 2 or frames.shape[1] != FRAME_SIZE or len(frames) < 2:
        raise ClipError(f"{path}: expected at least 2 frames of {FRAME_SIZE} numbers (humanoid3d), got {frames.shape}")
    if not np.isfinite(frames).all():
        raise ClipError(f"{path}: frame {int(np.argwhere(~np.isfinite(frames))[0, 0])} has a non-finite value")
    return frames, {"wrap": "wrap", "none": "none"}.get(str(data.get("Loop", "none")).lower(), "none")


class _Resampler:
    """From frames of the given durations (the file's first column) to ``fps``: linear for vectors,
    normalized-linear quaternions for rotations. A wrapped clip keeps its last frame at its end."""

    def __init__(self, durations: np.ndarray, fps: float, *, wrap: bool) -> None:
        times = np.concatenate([[0.0], np.cumsum(durations[:-1])])
        t = np.arange(0.0, times[-1] + 1e-9, 1.0 / fps)
        if wrap and abs(t[-1] - times[-1]) > 1e-9:
            t = np.linspace(0.0, times[-1], int(round(times[-1] * fps)) + 1)
        self.frames = len(t)
        self.idx = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        self.w = ((t - times[self.idx]) / np.maximum(times[self.idx + 1] - times[self.idx], 1e-12))[:, None]

    def rot(self, r: np.ndarray) -> np.ndarray:
        """(F_file, ..., 3, 3) rotations -> (F, ..., 3, 3)."""
        q0, q1 = quat_from_matrix(r[self.idx]), quat_from_matrix(r[self.idx + 1])
        q1 = np.where((q0 * q1).sum(-1, keepdims=True) < 0, -q1, q1)
        q = q0 * (1 - self.w) + q1 * self.w
        return quat_to_matrix(q / np.linalg.norm(q, axis=-1, keepdims=True))

    def vec(self, v: np.ndarray) -> np.ndarray:
        w = self.w.reshape((-1,) + (1,) * (v.ndim - 1))
        return v[self.idx] * (1 - w) + v[self.idx + 1] * w


def _joint_angles(spec: RobotSpec, kin: Kinematics, rs: _Resampler, m: dict[str, np.ndarray]) -> np.ndarray:
    """The robot's angles copied from DeepMimic's joints, role by role (module docstring, step 2)."""
    q = np.tile(np.asarray(spec.default_joint_pos, dtype=np.float64), (rs.frames, 1))
    axes = {j.name: j.axis for j in kin.joints if j.name in spec.joint_names}

    def put(role: str, values: np.ndarray) -> None:
        name = spec.joint(role)  # a robot without the role keeps its default pose there
        if name is not None:
            q[:, spec.joint_names.index(name)] = values

    dm_z = C @ np.array([0.0, 0.0, 1.0])
    for side in ("left", "right"):
        yaw, roll, pitch = euler_zxy(rs.rot(m[f"{side}_hip"]))
        put(f"{side}_hip_yaw", yaw)
        put(f"{side}_hip_roll", roll)
        put(f"{side}_hip_pitch", pitch)
        for dm, ours in (("knee", "knee"), ("elbow", "elbow")):
            role = f"{side}_{ours}"
            axis = axes.get(spec.joint(role))
            if axis is not None:
                put(role, rs.vec(m[f"{side}_{dm}"]) * float(dm_z @ (np.asarray(axis) / np.linalg.norm(axis))))
        put(f"{side}_ankle_pitch", euler_yxz(rs.rot(m[f"{side}_ankle"]))[0])
        s_pitch, s_roll, _ = euler_yxz(rs.rot(m[f"{side}_shoulder"]))
        put(f"{side}_shoulder_pitch", s_pitch)
        put(f"{side}_shoulder_roll", s_roll)
    return q


def _leg_length(spec: RobotSpec, kin: Kinematics) -> float:
    """The robot's hip-to-foot height at the zero pose [m]."""
    names = kin.chain_joints(spec.feet[0])
    tf0 = kin.link_transforms(np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]]), np.zeros((1, spec.num_joints)))
    hip_child = next(j.child for j in kin.joints if j.name == names[min(2, len(names) - 1)])
    return abs(tf0[0, kin.link_names.index(hip_child), 2, 3] - tf0[0, kin.link_names.index(spec.feet[0]), 2, 3])


def _keypoints(resample_rot, resample, m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """humanoid3d's joint positions (F, 3) in our axes, named as :mod:`humanoid_rl.motion.limbs` wants them."""

    def offset(name: str, sign: float = 1.0) -> np.ndarray:
        return C @ (np.asarray(OFFSETS[name]) * [1.0, 1.0, sign])

    hinge = C @ np.array([0.0, 0.0, 1.0])  # knees and elbows turn about DeepMimic's z
    root_rot, root = resample_rot(m["root_quat"]), resample(m["root_pos"])
    chest = root_rot @ resample_rot(m["chest"])
    out = {}
    for side, sign in (("right", 1.0), ("left", -1.0)):
        hip = root + root_rot @ offset("hip", sign)
        thigh = root_rot @ resample_rot(m[f"{side}_hip"])
        knee = hip + thigh @ offset("knee")
        shin = thigh @ axis_angle_matrix(hinge, resample(m[f"{side}_knee"]))
        ankle = knee + shin @ offset("ankle")
        foot = shin @ resample_rot(m[f"{side}_ankle"])
        shoulder = root + root_rot @ offset("chest") + chest @ offset("shoulder", sign)
        upper = chest @ resample_rot(m[f"{side}_shoulder"])
        elbow = shoulder + upper @ offset("elbow")
        fore = upper @ axis_angle_matrix(hinge, resample(m[f"{side}_elbow"]))
        out.update(
            {
                f"{side}_hip": hip,
                f"{side}_knee": knee,
                f"{side}_ankle": ankle,
                f"{side}_toe": ankle + foot @ offset("toe"),
                f"{side}_shoulder": shoulder,
                f"{side}_elbow": elbow,
                f"{side}_wrist": elbow + fore @ offset("wrist"),
            }
        )
    return out
