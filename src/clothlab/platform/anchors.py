"""Kinematic anchors: cloth vertices held at prescribed positions (pre-grasps, lifts, drops).

An anchored vertex is taken out of the solve (its ``ParticleFlags.ACTIVE`` bit is cleared) and its
position and velocity are written before every physics substep, interpolated linearly across the
frame between the frame's start and end targets. This is how the start configurations hold cloth
before robots exist; the robots' grasp model replaces it.

Anchors live in fixed-capacity slot arrays so that a captured graph stays valid when anchors are
added, moved or released: those operations only write into the slots, on the host; the world
copies them to the device once a frame, before it steps (:meth:`AnchorSlots.upload`).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from clothlab.errors import ConfigError


@wp.kernel
def _drive_anchors(
    slot_vertex: wp.array(dtype=wp.int32),
    start: wp.array(dtype=wp.vec3),
    end: wp.array(dtype=wp.vec3),
    alpha: float,
    inv_frame_dt: float,
    q_a: wp.array(dtype=wp.vec3),
    q_b: wp.array(dtype=wp.vec3),
    qd_a: wp.array(dtype=wp.vec3),
    qd_b: wp.array(dtype=wp.vec3),
):
    t = wp.tid()
    i = slot_vertex[t]
    if i < 0:
        return
    p = start[t] * (1.0 - alpha) + end[t] * alpha
    v = (end[t] - start[t]) * inv_frame_dt
    q_a[i] = p
    q_b[i] = p
    qd_a[i] = v
    qd_b[i] = v


class AnchorSlots:
    """Fixed-capacity table of anchored vertices and their targets.

    Args:
        capacity: Most vertices that can be anchored at once.
        device: Warp device.
    """

    def __init__(self, capacity: int, device: str):
        self.capacity = capacity
        self.device = device
        self._vertex = np.full(capacity, -1, dtype=np.int32)
        self._start = np.zeros((capacity, 3), dtype=np.float32)
        self._end = np.zeros((capacity, 3), dtype=np.float32)
        self.vertex = wp.array(self._vertex, dtype=wp.int32, device=device)
        self.start = wp.array(self._start, dtype=wp.vec3, device=device)
        self.end = wp.array(self._end, dtype=wp.vec3, device=device)
        self._dirty_vertex = self._dirty_targets = False
        self.groups: dict[str, np.ndarray] = {}
        """Anchor name → slot indices."""

    def add(self, name: str, vertices: np.ndarray, targets: np.ndarray) -> None:
        """Anchor ``vertices`` at ``targets`` ``(k, 3)`` under ``name``."""
        if name in self.groups:
            raise ConfigError(f"anchor {name!r} exists already; release it first")
        free = np.flatnonzero(self._vertex < 0)
        vertices = np.asarray(vertices, dtype=np.int32).ravel()
        if len(vertices) > len(free):
            raise ConfigError(f"too many anchored vertices: {len(vertices)} > {len(free)} free")
        held = set(self._vertex[self._vertex >= 0].tolist())
        if held.intersection(vertices.tolist()):
            raise ConfigError(f"anchor {name!r} names vertices that another anchor holds")
        slots = free[: len(vertices)]
        self._vertex[slots] = vertices
        self._start[slots] = targets
        self._end[slots] = targets
        self.groups[name] = slots
        self._dirty_vertex = self._dirty_targets = True

    def move(self, name: str, targets: np.ndarray) -> None:
        """Set the end-of-frame targets ``(k, 3)`` of anchor ``name`` (start = previous end)."""
        slots = self._slots(name)
        self._start[slots] = self._end[slots]
        self._end[slots] = targets
        self._dirty_targets = True

    def hold(self) -> None:
        """Make every anchor stay at its last target during the next frame."""
        if not np.array_equal(self._start, self._end):
            self._start[:] = self._end
            self._dirty_targets = True

    def release(self, name: str) -> np.ndarray:
        """Free anchor ``name``; returns the vertices it held."""
        slots = self.groups.pop(self._check(name))
        vertices = self._vertex[slots].copy()
        self._vertex[slots] = -1
        self._dirty_vertex = True
        return vertices

    def vertices(self, name: str) -> np.ndarray:
        """Vertices held by anchor ``name``."""
        return self._vertex[self._slots(name)].copy()

    def targets(self, name: str) -> np.ndarray:
        """Current end-of-frame targets of anchor ``name``."""
        return self._end[self._slots(name)].copy()

    def upload(self) -> None:
        """Copy the slots changed since the last upload to the device (before a frame steps)."""
        if self._dirty_vertex:
            self.vertex.assign(self._vertex)
        if self._dirty_targets:
            self.start.assign(self._start)
            self.end.assign(self._end)
        self._dirty_vertex = self._dirty_targets = False

    def launch(self, alpha: float, frame_dt: float, state_a, state_b) -> None:
        """Write the anchored positions at fraction ``alpha`` of the frame into both states."""
        wp.launch(
            _drive_anchors,
            dim=self.capacity,
            inputs=[self.vertex, self.start, self.end, alpha, 1.0 / frame_dt],
            outputs=[
                state_a.particle_q,
                state_b.particle_q,
                state_a.particle_qd,
                state_b.particle_qd,
            ],
            device=self.device,
        )

    def _check(self, name: str) -> str:
        if name not in self.groups:
            held = ", ".join(sorted(self.groups)) or "none"
            raise ConfigError(f"no anchor named {name!r}; anchors held: {held}")
        return name

    def _slots(self, name: str) -> np.ndarray:
        return self.groups[self._check(name)]
