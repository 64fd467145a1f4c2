"""The walking env's observation and action reflected left to right (:mod:`humanoid_rl.motion.mirror`).

For left-right symmetry in training: with ``observation_mirror(env)`` and ``action_mirror(env)``, a
collected step (observation, action) has a mirrored twin that is as valid an experience. Block by
block of the observation (``WalkEnv.observation_layout``), in the heading frame, with the reflection
``M = diag(1, -1, 1)``: positions and linear velocities ``M v``; angular velocities ``-M w``; a body's
rotation (its matrix's first two columns, ``rot6d``) ``M R M``, i.e. ``M c0`` and ``-M c1``; each body
takes its twin's entries, each joint its twin's angle times the joint's sign; the command ``(vx, -vy)``;
the gait phase half a cycle on (``sin`` and ``cos`` negated), where the other leg is.
"""

from __future__ import annotations

from humanoid_rl.motion.mirror import Mirror, joint_mirror, link_mirror

__all__ = ["action_mirror", "observation_mirror"]

_POS, _AXIAL, _ROT6D = (1.0, -1.0, 1.0), (-1.0, 1.0, -1.0), (1.0, -1.0, 1.0, -1.0, 1.0, -1.0)


def action_mirror(env) -> Mirror:
    """The action's mirror map: one entry per joint, as the joint angles'."""
    return joint_mirror(env.sim.robot.reordered(list(env.sim.joint_names)))


def observation_mirror(env) -> Mirror:
    """The flat observation's mirror map (module docstring)."""
    joints = action_mirror(env)
    bodies = link_mirror(env.sim.robot, env.sim.body_names)
    index: list[int] = []
    sign: list[float] = []

    def items(start: int, twins, width: int, signs) -> None:  # one entry of `width` numbers per item
        for i, twin in enumerate(twins):
            index.extend(start + twin * width + c for c in range(width))
            sign.extend(signs[c] if isinstance(signs[0], float) else signs[i][c] for c in range(width))

    joint_signs = [(s,) for s in joints.sign]
    for name, part in env.observation_layout.items():
        start, size = part.start, part.stop - part.start
        if name == "body_pos" or name == "body_lin_vel":
            items(start, bodies, 3, _POS)
        elif name == "body_ang_vel":
            items(start, bodies, 3, _AXIAL)
        elif name == "body_rot6d":
            items(start, bodies, 6, _ROT6D)
        elif name in ("joint_pos", "joint_vel"):
            items(start, joints.index, 1, joint_signs)
        elif name == "ref_joint_pos":  # the reference ahead: one block of joints per target frame
            j = len(joints.index)
            for k in range(size // j):
                items(start + k * j, joints.index, 1, joint_signs)
        elif name in ("ref_root_pos", "ref_root_lin_vel"):
            items(start, range(size // 3), 3, _POS)
        elif name == "command":
            items(start, range(1), 2, (1.0, -1.0))
        elif name == "phase":
            items(start, range(1), 2, (-1.0, -1.0))
        else:
            raise KeyError(f"observation block '{name}' has no mirror rule (humanoid_rl/envs/symmetry.py)")
    return Mirror(tuple(index), tuple(sign))
