"""Robot specs: the single source of truth for a robot's joints, limits, frames and gripper.

Every other part of clothlab (MuJoCo IK model, Pinocchio dynamics, ruckig trajectories, the Newton
bodies in the cloth world) reads joint names, limits and frames from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.errors import ConfigError


@dataclass(frozen=True)
class JointLimits:
    """Limits of the actuated joints, in the order of :attr:`RobotSpec.arm_joints`."""

    position_min: tuple[float, ...]
    """Lower position limits [rad or m]."""
    position_max: tuple[float, ...]
    """Upper position limits [rad or m]."""
    velocity: tuple[float, ...]
    """Velocity limits [rad/s or m/s]."""
    acceleration: tuple[float, ...]
    """Acceleration limits [rad/s² or m/s²]."""
    jerk: tuple[float, ...]
    """Jerk limits [rad/s³ or m/s³]."""
    torque: tuple[float, ...]
    """Effort limits [N·m or N]."""

    def __post_init__(self) -> None:
        n = len(self.position_min)
        for name in ("position_max", "velocity", "acceleration", "jerk", "torque"):
            if len(getattr(self, name)) != n:
                raise ConfigError(
                    f"joint limits: {name} has {len(getattr(self, name))} entries, expected {n}"
                )
        if any(lo >= hi for lo, hi in zip(self.position_min, self.position_max, strict=True)):
            raise ConfigError("joint limits: every position_min must be below its position_max")
        for name in ("velocity", "acceleration", "jerk", "torque"):
            if any(v <= 0 for v in getattr(self, name)):
                raise ConfigError(f"joint limits: {name} must be > 0")

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self.position_min)


@dataclass(frozen=True)
class GripperSpec:
    """A parallel gripper."""

    finger_joints: tuple[str, ...]
    """Prismatic finger joints (URDF names); a mimic finger is listed too."""
    opening_max_m: float
    """Largest distance between the pads [m]."""
    grip_force_n: float
    """Default squeezing force of the pads [N] (the textile experiment grips with 20 N)."""
    grip_force_max_n: float
    """Largest squeezing force [N]."""
    pad_friction: float
    """Coulomb friction of pad on cloth [-]; a pinch holds up to 2 × μ × grip force."""
    flat_pads: bool = False
    """Flat, wide pads (the textile experiment's grippers) instead of the stock fingertips."""


@dataclass(frozen=True)
class RobotSpec:
    """A robot model built from an ``example-robot-data`` URDF.

    Joints of the URDF that are neither in :attr:`arm_joints` nor gripper finger joints (wheels,
    casters, head, the fingers of TIAGo's hand) are locked at zero in every engine; a ``planar``
    base adds x, y and yaw in front of the arm joints.
    """

    name: str
    """Registry name."""
    description: str
    """What it is."""
    urdf: str
    """URDF path relative to the ``example-robot-data`` robots folder."""
    base: str
    """``fixed`` or ``planar`` (x, y, yaw of a mobile base, differential drive)."""
    arm_joints: tuple[str, ...]
    """Actuated joints the controllers command, base to tip (URDF names)."""
    limits: JointLimits
    """Limits of ``arm_joints``."""
    home: tuple[float, ...]
    """Home configuration of ``arm_joints`` (inside the limits)."""
    ee_frame: str
    """Tool centre point frame (URDF link)."""
    ft_frame: str
    """Frame of the wrist force/torque sensor (URDF link)."""
    gripper: GripperSpec
    """The gripper."""

    def __post_init__(self) -> None:
        if self.base not in ("fixed", "planar"):
            raise ConfigError(f"{self.name}: base must be 'fixed' or 'planar', got {self.base!r}")
        if len(self.arm_joints) != self.limits.dof or len(self.home) != self.limits.dof:
            raise ConfigError(f"{self.name}: arm_joints, limits and home must have equal lengths")
        for q, lo, hi, j in zip(
            self.home,
            self.limits.position_min,
            self.limits.position_max,
            self.arm_joints,
            strict=True,
        ):
            if not lo <= q <= hi:
                raise ConfigError(f"{self.name}: home value {q} of {j} is outside [{lo}, {hi}]")
