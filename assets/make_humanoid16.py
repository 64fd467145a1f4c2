"""Write ``humanoid16.urdf``: the 16-joint humanoid, built from boxes, cylinders and spheres.

Every link's mass, centre of mass and inertia tensor is computed from its collision geometry at
a uniform density (``DENSITY``, close to the human body's ~1000-1100 kg/m^3), so nothing in
the URDF is guessed. Run ``python assets/make_humanoid16.py`` to regenerate the file; a test
checks that the committed URDF is what this script writes.

Frames: x forward, y left, z up; at zero joint angles the robot stands straight with its arms
hanging down. Joint sign conventions (documented in ``conf/robot/humanoid16.yaml`` as well):
hip/shoulder pitch positive swings the limb backwards; knee and elbow positive flex; left hip
roll and left shoulder roll positive move the limb outwards (the right side mirrors them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DENSITY = 1000.0  # kg/m^3
OUT = Path(__file__).with_name("humanoid16.urdf")


@dataclass
class Shape:
    kind: str  # "box" | "cylinder" (axis along z) | "sphere"
    size: tuple[float, ...]  # box (x, y, z); cylinder (radius, length); sphere (radius,)
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def mass(self) -> float:
        if self.kind == "box":
            return DENSITY * math.prod(self.size)
        if self.kind == "cylinder":
            r, h = self.size
            return DENSITY * math.pi * r * r * h
        (r,) = self.size
        return DENSITY * 4.0 / 3.0 * math.pi * r**3

    def inertia_about_centre(self) -> np.ndarray:
        m = self.mass()
        if self.kind == "box":
            a, b, c = self.size
            return m / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        if self.kind == "cylinder":
            r, h = self.size
            side = m * (3 * r * r + h * h) / 12.0
            return np.diag([side, side, m * r * r / 2.0])
        (r,) = self.size
        return np.eye(3) * 0.4 * m * r * r

    def geometry_xml(self) -> str:
        if self.kind == "box":
            return '<box size="{:.4f} {:.4f} {:.4f}"/>'.format(*self.size)
        if self.kind == "cylinder":
            return '<cylinder radius="{:.4f}" length="{:.4f}"/>'.format(*self.size)
        return '<sphere radius="{:.4f}"/>'.format(*self.size)


@dataclass
class Link:
    name: str
    shapes: list[Shape]

    def inertial(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Total mass [kg], centre of mass [m] and inertia about it [kg m^2] (parallel axis)."""
        masses = np.array([s.mass() for s in self.shapes])
        centres = np.array([s.xyz for s in self.shapes])
        m = masses.sum()
        com = (masses[:, None] * centres).sum(0) / m
        inertia = np.zeros((3, 3))
        for s, ms, c in zip(self.shapes, masses, centres):
            d = c - com
            inertia += s.inertia_about_centre() + ms * (d @ d * np.eye(3) - np.outer(d, d))
        return float(m), com, inertia


@dataclass
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0  # N m
    velocity: float = 0.0  # rad/s
    kind: str = "revolute"
    extra: dict = field(default_factory=dict)


X, Y, Z, NY = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0)
THIGH, SHIN = 0.28, 0.28
UPPER_ARM, FOREARM = 0.22, 0.20


def build() -> tuple[list[Link], list[Joint]]:
    links = [
        Link("pelvis", [Shape("box", (0.12, 0.22, 0.10))]),
        Link("torso", [Shape("box", (0.13, 0.24, 0.26), (0.0, 0.0, 0.13)), Shape("sphere", (0.08,), (0.0, 0.0, 0.36))]),
    ]
    legs: list[Joint] = []
    arms: list[Joint] = []
    for side, s in (("left", 1.0), ("right", -1.0)):
        links += [
            Link(f"{side}_hip_yaw_link", [Shape("box", (0.05, 0.05, 0.04), (0.0, 0.0, -0.02))]),
            Link(f"{side}_hip_roll_link", [Shape("box", (0.06, 0.06, 0.04), (0.0, 0.0, -0.02))]),
            Link(f"{side}_thigh", [Shape("cylinder", (0.05, THIGH), (0.0, 0.0, -THIGH / 2))]),
            Link(f"{side}_shin", [Shape("cylinder", (0.04, SHIN), (0.0, 0.0, -SHIN / 2))]),
            Link(f"{side}_foot", [Shape("box", (0.22, 0.09, 0.04), (0.025, 0.0, -0.03))]),
            Link(f"{side}_shoulder", [Shape("sphere", (0.04,))]),
            Link(f"{side}_upper_arm", [Shape("cylinder", (0.03, UPPER_ARM), (0.0, 0.0, -UPPER_ARM / 2))]),
            Link(f"{side}_forearm", [Shape("cylinder", (0.025, FOREARM), (0.0, 0.0, -FOREARM / 2))]),
            Link(f"{side}_hand", [Shape("sphere", (0.035,))]),
        ]
        # Roll limits are mirrored: outward is +roll on the left, -roll on the right.
        out_lo, out_hi = (-0.35, 0.6) if s > 0 else (-0.6, 0.35)
        arm_lo, arm_hi = (-0.3, 1.6) if s > 0 else (-1.6, 0.3)
        legs += [
            Joint(f"{side}_hip_yaw", "pelvis", f"{side}_hip_yaw_link", (0.0, s * 0.075, -0.06), Z, -0.6, 0.6, 40, 12),
            Joint(
                f"{side}_hip_roll",
                f"{side}_hip_yaw_link",
                f"{side}_hip_roll_link",
                (0.0, 0.0, -0.04),
                X,
                out_lo,
                out_hi,
                80,
                12,
            ),
            Joint(
                f"{side}_hip_pitch", f"{side}_hip_roll_link", f"{side}_thigh", (0.0, 0.0, -0.04), Y, -1.8, 0.6, 100, 12
            ),
            Joint(f"{side}_knee", f"{side}_thigh", f"{side}_shin", (0.0, 0.0, -THIGH), Y, -0.05, 2.2, 100, 12),
            Joint(f"{side}_ankle_pitch", f"{side}_shin", f"{side}_foot", (0.0, 0.0, -SHIN), Y, -0.8, 0.8, 50, 12),
        ]
        arms += [
            Joint(f"{side}_shoulder_pitch", "torso", f"{side}_shoulder", (0.0, s * 0.165, 0.22), Y, -2.5, 1.0, 30, 15),
            Joint(
                f"{side}_shoulder_roll",
                f"{side}_shoulder",
                f"{side}_upper_arm",
                (0.0, 0.0, 0.0),
                X,
                arm_lo,
                arm_hi,
                30,
                15,
            ),
            Joint(
                f"{side}_elbow", f"{side}_upper_arm", f"{side}_forearm", (0.0, 0.0, -UPPER_ARM), NY, -0.05, 2.3, 20, 15
            ),
            Joint(f"{side}_hand_joint", f"{side}_forearm", f"{side}_hand", (0.0, 0.0, -FOREARM - 0.02), kind="fixed"),
        ]
    # Legs first, then the torso and arms: Newton's depth-first joint order follows the file, so
    # the simulated joint order reads left leg, right leg, left arm, right arm.
    joints = legs + [Joint("torso_joint", "pelvis", "torso", (0.0, 0.0, 0.05), kind="fixed")] + arms
    return links, joints


def _f(v) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def to_urdf(links: list[Link], joints: list[Joint]) -> str:
    out = [
        '<?xml version="1.0"?>',
        "<!-- Generated by assets/make_humanoid16.py; edit that script, not this file. -->",
        f"<!-- Inertials computed from the collision geometry at a density of {DENSITY:g} kg/m^3. -->",
        '<robot name="humanoid16">',
    ]
    for link in links:
        m, com, inertia = link.inertial()
        out.append(f'  <link name="{link.name}">')
        out.append("    <inertial>")
        out.append(f'      <origin xyz="{_f(com)}" rpy="0 0 0"/>')
        out.append(f'      <mass value="{m:.6g}"/>')
        out.append(
            f'      <inertia ixx="{inertia[0, 0]:.6g}" ixy="{inertia[0, 1]:.6g}" ixz="{inertia[0, 2]:.6g}" '
            f'iyy="{inertia[1, 1]:.6g}" iyz="{inertia[1, 2]:.6g}" izz="{inertia[2, 2]:.6g}"/>'
        )
        out.append("    </inertial>")
        for tag in ("visual", "collision"):
            for shape in link.shapes:
                out.append(f"    <{tag}>")
                out.append(f'      <origin xyz="{_f(shape.xyz)}" rpy="0 0 0"/>')
                out.append(f"      <geometry>{shape.geometry_xml()}</geometry>")
                out.append(f"    </{tag}>")
        out.append("  </link>")
    for j in joints:
        out.append(f'  <joint name="{j.name}" type="{j.kind}">')
        out.append(f'    <parent link="{j.parent}"/>')
        out.append(f'    <child link="{j.child}"/>')
        out.append(f'    <origin xyz="{_f(j.xyz)}" rpy="0 0 0"/>')
        if j.kind == "revolute":
            out.append(f'    <axis xyz="{_f(j.axis)}"/>')
            out.append(
                f'    <limit lower="{j.lower:g}" upper="{j.upper:g}" effort="{j.effort:g}" velocity="{j.velocity:g}"/>'
            )
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def main() -> None:
    links, joints = build()
    OUT.write_text(to_urdf(links, joints))
    total = sum(link.inertial()[0] for link in links)
    print(
        f"wrote {OUT} ({len(links)} links, {sum(j.kind == 'revolute' for j in joints)} revolute joints, {total:.2f} kg)"
    )


if __name__ == "__main__":
    main()
