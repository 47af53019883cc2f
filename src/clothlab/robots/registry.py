"""The robot registry: Franka Emika Panda (stock and flat-finger) and PAL TIAGo."""

from __future__ import annotations

import dataclasses

from clothlab.registry import lookup
from clothlab.robots.spec import GripperSpec, JointLimits, RobotSpec

#: Franka's published joint limits (SPEC §7; position limits from the URDF / Franka datasheet).
PANDA_LIMITS = JointLimits(
    position_min=(-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973),
    position_max=(2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973),
    velocity=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
    acceleration=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
    jerk=(7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0),
    torque=(87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0),
)

PANDA = RobotSpec(
    name="panda",
    description="Franka Emika Panda, 7 DoF, fixed base, parallel gripper",
    urdf="panda_description/urdf/panda.urdf",
    base="fixed",
    arm_joints=tuple(f"panda_joint{i}" for i in range(1, 8)),
    limits=PANDA_LIMITS,
    home=(0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
    ee_frame="panda_hand_tcp",
    ft_frame="panda_hand",
    gripper=GripperSpec(
        finger_joints=("panda_finger_joint1", "panda_finger_joint2"),
        opening_max_m=0.08,
        grip_force_n=20.0,
        grip_force_max_n=70.0,
        pad_friction=0.8,
    ),
)

PANDA_FLAT = dataclasses.replace(
    PANDA,
    name="panda-flat",
    description="Franka Emika Panda with flat, wide pads for textile strips (Paper D)",
    gripper=dataclasses.replace(PANDA.gripper, flat_pads=True),
)

#: TIAGo torso and arm limits from the URDF (positions, velocities, efforts); PAL publishes no
#: acceleration or jerk limits, so these are conservative assumptions: 2 rad/s² and 20 rad/s³ per
#: arm joint, 0.2 m/s² and 2 m/s³ for the torso.
TIAGO_LIMITS = JointLimits(
    position_min=(0.0, 0.0, -1.5708, -3.5343, -0.3927, -2.0944, -1.4137, -2.0944),
    position_max=(0.35, 2.7489, 1.0908, 1.5708, 2.3562, 2.0944, 1.4137, 2.0944),
    velocity=(0.07, 2.7, 3.66, 4.58, 4.58, 1.95, 1.76, 1.76),
    acceleration=(0.2, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0),
    jerk=(2.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0),
    torque=(2000.0, 39.0, 39.0, 17.86, 17.86, 3.0, 6.6, 6.6),
)

TIAGO = RobotSpec(
    name="tiago",
    description="PAL TIAGo: differential-drive base, torso lift, 7-DoF arm, gripper",
    urdf="tiago_description/robots/tiago.urdf",
    base="planar",
    arm_joints=("torso_lift_joint", *(f"arm_{i}_joint" for i in range(1, 8))),
    limits=TIAGO_LIMITS,
    home=(0.15, 0.2, -1.34, -0.2, 1.94, -1.57, 1.37, 0.0),
    ee_frame="hand_grasping_frame",
    ft_frame="wrist_ft_link",
    gripper=GripperSpec(
        finger_joints=(),
        opening_max_m=0.09,
        grip_force_n=20.0,
        grip_force_max_n=40.0,
        pad_friction=0.8,
    ),
)

ROBOTS: dict[str, RobotSpec] = {r.name: r for r in (PANDA, PANDA_FLAT, TIAGO)}


def get_robot(name: str) -> RobotSpec:
    """Look up a registered robot by name."""
    return lookup(ROBOTS, name, "robot")
