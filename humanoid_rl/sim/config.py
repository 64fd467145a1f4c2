"""Plain, typed settings for the simulation core, built from mappings (Hydra config at the edge).

``humanoid_rl.config.dataclass_from_dict`` builds them and rejects unknown keys by name, so a typo
in a config or an override fails loudly instead of being ignored.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from humanoid_rl.config import register_dataclass
from humanoid_rl.errors import ConfigError

__all__ = [
    "ActionLatency",
    "EncoderOffset",
    "FrictionRandomization",
    "GainRandomization",
    "MassRandomization",
    "MotorStrength",
    "ObservationNoise",
    "PayloadRandomization",
    "PushRandomization",
    "RandomizationConfig",
    "SimConfig",
    "TerrainConfig",
]

GROUND_CONTACT = ("all", "feet", "studs")  # sim.ground_contact: which robot shapes touch the ground


@dataclass(frozen=True)
class SimConfig:
    """Time stepping and solver settings.

    The policy acts at ``policy_hz`` (the paper's 60 Hz); each action is held for ``substeps``
    physics steps of ``1 / (policy_hz * substeps)`` seconds (1/240 s by default).
    """

    policy_hz: float = 60.0
    substeps: int = 4
    solver: str = "mujoco"
    iterations: int = 10  # MuJoCo Newton-solver iterations per physics step
    ls_iterations: int = 20  # line-search iterations
    njmax: int = 256  # constraint rows per world (a robot lying on rough ground used < 100)
    nconmax: int = 128  # contact candidates per world (lying on rough ground: ~90)
    contact_force_threshold: float = 1.0  # N: a body touches the ground above this normal force
    graph_capture: bool = True
    # Which robot shapes collide with the ground. "all": every shape, and fallen (paper eq. 15) is a
    # body other than a foot pushing on the ground with more than contact_force_threshold. "feet":
    # only the feet's shapes (sole box and studs) collide; "studs": only the sole studs. With either
    # of these, fallen is geometric: a non-colliding shape's lowest point at or below the ground
    # under it. A checkpoint's config without this key (before 2026-12-16) is loaded as "all"
    # (ADDED_KEYS in agents/checkpoint.py), whatever the default.
    ground_contact: str = "all"

    def __post_init__(self) -> None:
        if self.policy_hz <= 0 or self.substeps < 1:
            raise ConfigError(f"sim.policy_hz must be > 0 and sim.substeps >= 1, got {self.policy_hz}, {self.substeps}")
        if self.solver != "mujoco":
            raise ConfigError(f"sim.solver: only 'mujoco' (SolverMuJoCo) is supported, got {self.solver!r}")
        if self.ground_contact not in GROUND_CONTACT:
            raise ConfigError(f"sim.ground_contact must be one of {list(GROUND_CONTACT)}, got {self.ground_contact!r}")
        if self.njmax < 1 or self.nconmax < 1:
            raise ConfigError(f"sim.njmax and sim.nconmax must be >= 1, got {self.njmax}, {self.nconmax}")

    @property
    def physics_dt(self) -> float:
        return 1.0 / (self.policy_hz * self.substeps)

    @property
    def policy_dt(self) -> float:
        return 1.0 / self.policy_hz


@dataclass(frozen=True)
class TerrainConfig:
    """Ground: ``flat`` plane or ``rough`` heightfield (paper §4.1.2: heights within +-0.05 m).

    Rough ground is random heights on a coarse grid of ``bump_size`` metres, bilinearly
    interpolated onto a heightfield of ``resolution`` metres, so slopes stay walkable. MuJoCo
    collides with the heightfield's triangles; with ``resolution == bump_size`` the triangles span
    the random heights themselves, the cheapest field that shows them.
    """

    kind: str = "rough"
    size: float = 60.0  # m, side of the square heightfield centred on the origin
    height_range: float = 0.05  # m, heights uniform in [-height_range, +height_range]
    bump_size: float = 0.4  # m, spacing of the random heights
    resolution: float = 0.1  # m, heightfield cell size
    friction: float = 1.0  # static and dynamic friction (MuJoCo has one sliding coefficient)
    seed: int = 0
    spawn_xy_range: float = 5.0  # m, a reset places the root at a uniform x, y offset in +-this

    def __post_init__(self) -> None:
        if self.friction <= 0 or self.height_range < 0 or self.resolution <= 0 or self.bump_size < self.resolution:
            raise ConfigError(
                "terrain needs friction > 0, height_range >= 0 and bump_size >= resolution > 0, got "
                f"friction={self.friction} height_range={self.height_range} "
                f"bump_size={self.bump_size} resolution={self.resolution}"
            )
        if self.kind not in ("flat", "rough"):
            raise ConfigError(f"terrain.kind must be 'flat' or 'rough', got {self.kind!r}")
        if self.kind == "rough" and self.spawn_xy_range + 2.0 > self.size / 2:
            raise ConfigError(
                f"terrain.spawn_xy_range={self.spawn_xy_range} leaves no room on a heightfield of size {self.size} m"
            )


def _check_range(value: tuple[float, float], name: str, *, minimum: float) -> None:
    if len(value) != 2 or not minimum <= value[0] <= value[1]:
        raise ConfigError(f"{name} must be [low, high] with {minimum} <= low <= high, got {list(value)}")


@register_dataclass
@dataclass(frozen=True)
class FrictionRandomization:
    """Per-world friction of the robot's shapes, drawn once at start-up (paper: U(0.25, 1.75))."""

    enabled: bool = True
    range: tuple[float, float] = (0.25, 1.75)

    def __post_init__(self) -> None:
        _check_range(self.range, "randomization.friction.range", minimum=0.0)


@register_dataclass
@dataclass(frozen=True)
class MassRandomization:
    """Per-world mass (and inertia) scale of the named links, drawn once at start-up (paper: 5%)."""

    enabled: bool = True
    range: tuple[float, float] = (0.95, 1.05)
    # link-name patterns, or "legs": the base, the links welded to it and every link below a hip joint
    links: tuple[str, ...] = ("legs",)

    def __post_init__(self) -> None:
        _check_range(self.range, "randomization.mass.range", minimum=1e-3)


@register_dataclass
@dataclass(frozen=True)
class PushRandomization:
    """Periodic pushes: every ``interval_s`` each world's base gets a horizontal velocity change of
    uniform direction and a magnitude uniform in [0, max_velocity] m/s.

    A velocity impulse is used instead of the paper's 0.3 N force, which would barely move a 25 kg
    robot: 0.5 m/s on 25 kg is an impulse of 12.5 N s (for example 125 N for 0.1 s).
    """

    enabled: bool = True
    interval_s: float = 5.0
    max_velocity: float = 0.5

    def __post_init__(self) -> None:
        if self.interval_s <= 0 or self.max_velocity < 0:
            raise ConfigError(
                "randomization.push needs interval_s > 0 and max_velocity "
                f">= 0, got {self.interval_s}, {self.max_velocity}"
            )


@register_dataclass
@dataclass(frozen=True)
class GainRandomization:
    """Per-world scale of every joint's PD stiffness and of its damping, each uniform in its range
    and drawn once at start-up: a real servo's gains are not the datasheet's (sim-to-real work draws
    0.8-1.2). Off by default: the paper's setup has fixed gains."""

    enabled: bool = False
    stiffness: tuple[float, float] = (0.8, 1.2)
    damping: tuple[float, float] = (0.8, 1.2)

    def __post_init__(self) -> None:
        _check_range(self.stiffness, "randomization.gains.stiffness", minimum=0.0)
        _check_range(self.damping, "randomization.gains.damping", minimum=0.0)


@register_dataclass
@dataclass(frozen=True)
class MotorStrength:
    """Per-world scale of every joint's torque limit (the robot's efforts), uniform in ``range`` and
    drawn once at start-up: a motor's strength varies with its temperature, its battery and its
    unit. Off by default (the paper's setup has none)."""

    enabled: bool = False
    range: tuple[float, float] = (0.8, 1.2)

    def __post_init__(self) -> None:
        _check_range(self.range, "randomization.motor_strength.range", minimum=1e-3)


@register_dataclass
@dataclass(frozen=True)
class PayloadRandomization:
    """Per-world mass added to the base [kg], uniform in ``mass``, and a shift of the base's centre of
    mass [m], uniform in +-``com`` on each axis, drawn once at start-up: a battery, a sensor, an
    error of the model. Off by default (not in the paper's setup)."""

    enabled: bool = False
    mass: tuple[float, float] = (-1.0, 3.0)
    com: float = 0.05

    def __post_init__(self) -> None:
        if len(self.mass) != 2 or not self.mass[0] <= self.mass[1] or self.com < 0:
            raise ConfigError(
                f"randomization.payload needs mass [low, high] (kg) and com >= 0 (m), got {list(self.mass)}, {self.com}"
            )


@register_dataclass
@dataclass(frozen=True)
class ObservationNoise:
    """Uniform noise, drawn every step, on what the policy observes: joint positions [rad] and
    velocities [rad/s], the bodies' angular velocities [rad/s] (the base's is the IMU's gyro) and
    orientations (the rotation matrices' columns, which carry the gravity direction the IMU gives).
    Each value is the noise's half-width. Off by default (the paper's observation is exact)."""

    enabled: bool = False
    joint_pos: float = 0.01
    joint_vel: float = 1.5
    ang_vel: float = 0.2
    orientation: float = 0.05

    def __post_init__(self) -> None:
        if min(self.joint_pos, self.joint_vel, self.ang_vel, self.orientation) < 0:
            raise ConfigError("randomization.observation_noise: every half-width must be >= 0")


@register_dataclass
@dataclass(frozen=True)
class EncoderOffset:
    """A per-world constant error of each joint's measured angle, uniform in +-``range`` rad, drawn
    once at start-up: an encoder's calibration. The policy observes the angle plus the error, and the
    PD loop, which closes on the measured angle as a real servo's does, holds the true angle at the
    target minus the error. Off by default."""

    enabled: bool = False
    range: float = 0.02

    def __post_init__(self) -> None:
        if self.range < 0:
            raise ConfigError(f"randomization.encoder_offset.range must be >= 0 rad, got {self.range}")


@register_dataclass
@dataclass(frozen=True)
class ActionLatency:
    """Each world's PD targets take effect ``0..max_substeps`` physics substeps after the policy
    sets them (the previous targets held until then), the lag drawn per world once at start-up: a
    real robot's observation-to-actuation delay. Off by default (the paper's targets act at once)."""

    enabled: bool = False
    max_substeps: int = 2

    def __post_init__(self) -> None:
        if isinstance(self.max_substeps, bool) or not isinstance(self.max_substeps, int) or self.max_substeps < 0:
            raise ConfigError(
                f"randomization.latency.max_substeps must be a whole number >= 0, got {self.max_substeps!r}"
            )


@register_dataclass
@dataclass(frozen=True)
class RandomizationConfig:
    friction: FrictionRandomization = field(default_factory=FrictionRandomization)
    mass: MassRandomization = field(default_factory=MassRandomization)
    push: PushRandomization = field(default_factory=PushRandomization)
    gains: GainRandomization = field(default_factory=GainRandomization)
    motor_strength: MotorStrength = field(default_factory=MotorStrength)
    payload: PayloadRandomization = field(default_factory=PayloadRandomization)
    observation_noise: ObservationNoise = field(default_factory=ObservationNoise)
    encoder_offset: EncoderOffset = field(default_factory=EncoderOffset)
    latency: ActionLatency = field(default_factory=ActionLatency)
