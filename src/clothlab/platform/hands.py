"""A robot hand in the cloth world: close on cloth, carry it, open, slip under load."""

from __future__ import annotations

import dataclasses

import numpy as np

from clothlab.platform.grasp import (
    GraspCfg,
    captured,
    captured_surface,
    pinch_patch,
    slip_bound_n,
    slips,
)
from clothlab.robots.registry import get_robot


class Hand:
    """The gripper of one team member, with the pinch grasp model of :mod:`.grasp`.

    Args:
        world: The cloth world (with a robot team).
        prefix: Team member (``left``/``right``).
        cfg: Pinch geometry and slip mode; default the robot's pads.
        grip_force_n: Squeezing force [N]; default the gripper spec's.
        patch: Set ``GraspCfg.patch`` on that pinch (the pads' geometry stays); None leaves it.
    """

    def __init__(self, world, prefix: str, cfg: GraspCfg | None = None, grip_force_n=None,
                 patch: bool | None = None):  # fmt: skip
        member = world.member(prefix)
        self.world, self.prefix = world, prefix
        self.spec = get_robot(member.robot)
        flat = self.spec.gripper.flat_pads
        self.cfg = cfg or (GraspCfg.flat() if flat else GraspCfg())
        if patch is not None:
            self.cfg = dataclasses.replace(self.cfg, patch=patch)
        self.grip_force_n = self.spec.gripper.grip_force_n if grip_force_n is None else grip_force_n
        self.bound_n = slip_bound_n(self.spec.gripper, self.grip_force_n)
        self.vertices = np.zeros(0, dtype=np.int64)
        self._local = np.zeros((0, 3))
        self._turns = True  # the held vertices turn with the tool (all but a patch)
        self.closed = False
        self.slips = 0
        self._set_fingers(self.spec.gripper.opening_max_m)

    @property
    def anchor_name(self) -> str:
        """Name of the anchor that holds the captured vertices."""
        return f"grasp:{self.prefix}"

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation of the tool centre point."""
        return self.world.body_pose(self.prefix, self.spec.ee_frame)

    def sensor_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation of the wrist force/torque sensor frame."""
        return self.world.body_pose(self.prefix, self.spec.ft_frame)

    def close(self) -> int:
        """Close the gripper; captures the cloth between the pads. Returns how many vertices."""
        self.closed = True
        n = self._capture()
        self._set_fingers(2.0 * self.world.cfg.resolved_material.thickness_m if n else 0.0)
        return n

    def set_grip(self, grip_force_n: float, slip: str | None = None) -> None:
        """Squeeze with ``grip_force_n`` [N] from now on (and slip in mode ``slip``, if given).

        A loosely closed gripper (small force, ``slide``) lets an edge slide through it; the
        slip bound follows, ``2 μ F_g``.
        """
        import dataclasses

        self.bound_n = slip_bound_n(self.spec.gripper, grip_force_n)
        self.grip_force_n = grip_force_n
        if slip is not None:
            self.cfg = dataclasses.replace(self.cfg, slip=slip)

    def open(self) -> None:
        """Open the gripper and let go of the cloth."""
        self.closed = False
        self._let_go()
        self._set_fingers(self.spec.gripper.opening_max_m)

    def follow(self) -> None:
        """Move the held vertices with the tool (call after the robot moved, before a step)."""
        if self.closed and not self.vertices.size and self.cfg.slip == "slide":
            self._capture()
        if not self.vertices.size:
            return
        p, r = self.tool_pose()
        turn = r if self._turns else np.eye(3)  # a patch keeps the orientation it was caught in
        self.world.move_anchor(self.anchor_name, p + self._local @ turn.T)

    def check_slip(self, hold_force_n: np.ndarray, margin_n: float = 0.0) -> bool:
        """Let go if the hold's in-plane force exceeds ``2 μ F_g`` (plus ``margin_n``).

        Returns True on a slip. ``margin_n`` is how uncertain the reading is [N].
        """
        if not self.vertices.size:
            return False
        _, r = self.tool_pose()
        if not slips(hold_force_n, r, self.bound_n + margin_n):
            return False
        self.slips += 1
        self._let_go()
        return True

    def _set_fingers(self, opening_m: float) -> None:
        """Place the finger joints for a pad distance of ``opening_m`` (each finger moves half)."""
        joints = self.spec.gripper.finger_joints
        if joints:
            half = 0.5 * min(opening_m, self.spec.gripper.opening_max_m)
            self.world.set_joint_positions(self.prefix, dict.fromkeys(joints, half))

    def _capture(self) -> int:
        p, r = self.tool_pose()
        q = self.world.positions()
        held = set()
        for name in self.world.anchors.groups:
            if name != self.anchor_name:
                held.update(self.world.anchors.vertices(name).tolist())
        inside = captured(q, p, r, self.cfg)
        if not inside.size and self.cfg.surface:
            half = 0.5 * self.spec.gripper.opening_max_m  # the open fingers straddle a sheet
            inside = captured_surface(q, self.world.mesh.faces, p, r, self.cfg, half)
        inside = np.array([i for i in inside if i not in held], dtype=np.int64)
        caught = inside.size
        if self.cfg.patch:  # one or two vertices: a ball joint; the pads hold an area
            inside = pinch_patch(inside, q, self.world.mesh.faces, p)
        grew = inside.size > caught  # a patch round the caught vertices
        self._turns = self.cfg.patch_turns or not grew
        v = np.array([i for i in inside if i not in held], dtype=np.int64)
        if v.size:
            self._local = (q[v] - p) @ (r if self._turns else np.eye(3))
            self.world.anchor(self.anchor_name, v)
        self.vertices = v
        return int(v.size)

    def _let_go(self) -> None:
        if self.vertices.size:
            self.world.release(self.anchor_name)
        self.vertices = np.zeros(0, dtype=np.int64)
        self._local = np.zeros((0, 3))
