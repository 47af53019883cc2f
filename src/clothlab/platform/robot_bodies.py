"""Robots as kinematic articulated bodies in the Newton cloth world.

The robots are built into the same Newton model as the cloth from the prepared URDFs (collision
proxies, locked joints; :func:`clothlab.robots.assets.prepared_urdf`), one copy per team member,
labelled with the member's prefix (``left/panda_joint1``). They are *kinematic*: each frame the
controller's joint positions are written and forward kinematics poses the bodies; VBD then
collides the cloth with them (``integrate_with_external_rigid_solver``). The cloth never pushes a
robot back, as on a stiff position-controlled arm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError
from clothlab.robots.mjcf import MemberCfg, TeamCfg
from clothlab.robots.registry import get_robot


@dataclass(frozen=True)
class MemberBodies:
    """Where one team member lives in the Newton model."""

    prefix: str
    """Member prefix."""
    robot: str
    """Robot registry name."""
    q_index: dict[str, int]
    """Joint name (URDF) → index into ``model.joint_q`` (1-DoF joints)."""
    base_q_start: int | None
    """Start of the free base joint's 7 coordinates (planar bases), else ``None``."""
    body_index: dict[str, int]
    """Link name (URDF) → body index."""
    base_xyz_m: tuple[float, float, float]
    """Mount position of the base [m]."""
    base_yaw_rad: float
    """Mount heading of the base [rad]."""


def add_team(builder, team: TeamCfg, wp) -> list[tuple[int, int, int, int]]:
    """Add every member's URDF to a Newton builder; returns per-member (body, joint) ranges."""
    from clothlab.robots.assets import prepared_urdf

    ranges = []
    for m in team.members:
        spec = get_robot(m.robot)
        urdf = prepared_urdf(spec, "primitive", False)
        b0, j0 = builder.body_count, builder.joint_count
        rot = wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), m.base_yaw_rad)
        builder.add_urdf(
            str(urdf),
            xform=wp.transform(m.base_xyz_m, rot),
            floating=spec.base == "planar",
            enable_self_collisions=False,
            collapse_fixed_joints=False,
        )
        _relabel(builder, m, b0, j0)
        if not team.robots_touch_cloth:
            _ignore_cloth(builder, set(range(b0, builder.body_count)))
        elif not spec.gripper.finger_joints:
            _hand_ignores_cloth(builder, m, spec.ft_frame, b0, j0)
        ranges.append((b0, builder.body_count, j0, builder.joint_count))
    return ranges


def _hand_ignores_cloth(builder, member: MemberCfg, ft_link: str, b0: int, j0: int) -> None:
    """Let a hand without finger joints (TIAGo's locked Hey5) pass through cloth.

    Its collision stand-in is a solid box around the grasp frame, which would push the cloth
    away before the pinch model could close on it; a parallel gripper's open fingers straddle
    the cloth instead. The bodies from the F/T link outwards stop colliding with particles.
    """
    labels = builder.body_label
    root = labels.index(f"{member.prefix}/{ft_link}", b0)
    hand, grew = {root}, True
    while grew:
        grew = False
        for j in range(j0, builder.joint_count):
            if builder.joint_parent[j] in hand and builder.joint_child[j] not in hand:
                hand.add(builder.joint_child[j])
                grew = True
    _ignore_cloth(builder, hand)


def _ignore_cloth(builder, bodies: set[int]) -> None:
    """Stop the shapes of ``bodies`` colliding with particles (the cloth)."""
    import newton

    off = ~int(newton.ShapeFlags.COLLIDE_PARTICLES)
    for i, body in enumerate(builder.shape_body):
        if body in bodies:
            builder.shape_flags[i] = int(builder.shape_flags[i]) & off


def _relabel(builder, member: MemberCfg, b0: int, j0: int) -> None:
    for i in range(b0, builder.body_count):
        builder.body_label[i] = f"{member.prefix}/{builder.body_label[i].split('/')[-1]}"
    for i in range(j0, builder.joint_count):
        builder.joint_label[i] = f"{member.prefix}/{builder.joint_label[i].split('/')[-1]}"


def member_bodies(model, team: TeamCfg) -> list[MemberBodies]:
    """Index maps of each member in a finalised model (by label, so order never matters)."""
    labels = list(model.joint_label)
    q_start = model.joint_q_start.numpy()
    jtype = model.joint_type.numpy()
    bodies = {label: i for i, label in enumerate(model.body_label)}
    import newton

    free = int(newton.JointType.FREE)
    out = []
    for m in team.members:
        q_index, base = {}, None
        for j, label in enumerate(labels):
            prefix, _, name = label.partition("/")
            if prefix != m.prefix:
                continue
            if jtype[j] == free:
                base = int(q_start[j])
            elif q_start[j + 1] - q_start[j] == 1:
                q_index[name] = int(q_start[j])
        body_index = {
            label.partition("/")[2]: i
            for label, i in bodies.items()
            if label.startswith(m.prefix + "/")
        }
        out.append(
            MemberBodies(m.prefix, m.robot, q_index, base, body_index, m.base_xyz_m, m.base_yaw_rad)
        )
    return out


def base_free_coordinates(member: MemberBodies, x: float, y: float, yaw: float) -> np.ndarray:
    """The 7 free-joint coordinates (position, quaternion xyzw) of a planar base pose.

    ``x``, ``y``, ``yaw`` are relative to the member's mount frame, as in the MuJoCo team model's
    ``base_x``, ``base_y``, ``base_yaw`` joints.
    """
    c, s = math.cos(member.base_yaw_rad), math.sin(member.base_yaw_rad)
    px = member.base_xyz_m[0] + c * x - s * y
    py = member.base_xyz_m[1] + s * x + c * y
    heading = member.base_yaw_rad + yaw
    return np.array(
        [px, py, member.base_xyz_m[2], 0.0, 0.0, math.sin(heading / 2), math.cos(heading / 2)]
    )


def check_joint_names(member: MemberBodies, names) -> None:
    """Refuse joint names the member does not have, listing the ones it has."""
    unknown = [n for n in names if n not in member.q_index]
    if unknown:
        raise ConfigError(
            f"{member.prefix}: unknown joints {unknown}; "
            f"it has: {', '.join(sorted(member.q_index))}"
        )
