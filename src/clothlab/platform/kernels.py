"""Small warp kernels of the cloth world (imported only where the simulation runs)."""

from __future__ import annotations

import warp as wp


@wp.kernel
def air_drag(
    qd: wp.array(dtype=wp.vec3),
    mass: wp.array(dtype=float),
    c: float,
    f: wp.array(dtype=wp.vec3),
):
    """Add the linear drag force ``−c m v`` to every particle's external force."""
    i = wp.tid()
    f[i] = f[i] - c * mass[i] * qd[i]
