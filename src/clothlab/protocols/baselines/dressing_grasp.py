"""The dressing baseline's pre-defined first grasp for the lying starts (``ft``, ``fd``, ``cr``).

The paper's baseline (its comments to the benchmark) has the left robot go to a pre-defined pose
close to the table and pinch: for ``ft`` and ``fd`` the pose is put on the neck collar near the
shoulder seam, from the T-shirt's known position on the table (the benchmark's assumption
"T-shirt position on planar surface"); for ``cr`` it is where the shirt was dropped, which
generally puts much fabric between the fingers. The left robot then carries the shirt to the
pose of the ``pg1`` start, and the ``pg1`` strategy follows (GR2 blind, then MAN).

For ``cr`` clothlab departs from a fixed pose: the simulated shirt, dropped from its shoulder
point, spreads 0.4–0.6 m across the table in a seeded random direction, so no fixed pose finds it
reliably; the baseline pinches at the shirt pixel nearest the middle of all shirt pixels in the
top view (its colour is known), 2.5 cm above the table.

This module predicts where that pose is. The robot knows the shirt's measures and how the
protocol lays it out (flat, or folded by the protocol's steps), and the camera reports the
lying shirt's centre and heading (:meth:`~clothlab.protocols.strategy.Knowledge.cloth_pose`);
the neck point's offset from the centre in the nominal layout, turned by the measured heading,
gives the pose. The real shirt is never exactly the nominal one (the fold is not exact, the
cloth settles), so the pinch can miss or take the wrong layers: the paper's GR1 and GR2 fail
too (Table C.2).
"""

from __future__ import annotations

import numpy as np

from clothlab.errors import ConfigError

#: The nominal layout is built on this mesh preset (the offsets change by millimetres with it).
LAYOUT_PRESET = "coarse"


def _nominal_layout(shirt, start: str):
    """The mesh and its nominal ``ft``/``fd`` positions (no jitter, centred at the origin)."""
    from clothlab.cloth.garment_start import garment_flat, garment_folded
    from clothlab.cloth.start import StartCfg
    from clothlab.cloth.tshirt import tshirt_mesh_for
    from clothlab.platform.table import TableCfg

    mesh = tshirt_mesh_for(shirt, LAYOUT_PRESET)
    cfg = StartCfg(placement_jitter_m=0.0, yaw_jitter_rad=0.0)
    table = TableCfg(1.40, 1.20, 0.73, enforce_protocol_ranges=False)  # heights are not used
    lay = garment_flat if start == "ft" else garment_folded
    # a 1 mm cloth: the thickness only sets the gap between the layers
    return mesh, lay(mesh, table, np.random.default_rng(0), cfg, 1e-3, centre_xy=(0.0, 0.0))


def neck_points_offsets(shirt, start: str) -> dict[str, np.ndarray]:
    """Neck point → its ``(x, y)`` offset from the lying shirt's centre at heading 0 [m].

    Heading 0 means the shirt's ``-u → +u`` direction (left neck point to right one) along +x;
    the centre is the mean of the mesh's vertices, as the camera's pose estimate reports it.
    """
    if start not in ("ft", "fd"):
        raise ConfigError(f"the neck points are predicted for ft and fd only, not {start!r}")
    mesh, p = _nominal_layout(shirt, start)
    a, b = p[mesh.vertex("neck_left")], p[mesh.vertex("neck_right")]
    yaw = float(np.arctan2(b[1] - a[1], b[0] - a[0]))
    c, s = np.cos(-yaw), np.sin(-yaw)
    turn = np.array([[c, -s], [s, c]])
    centre = p[:, :2].mean(axis=0)
    return {n: turn @ (p[mesh.vertex(n), :2] - centre) for n in ("neck_left", "neck_right")}


def predicted_neck_point(shirt, start: str, centre_m, yaw: float, towards_x: float) -> np.ndarray:
    """World ``(x, y)`` of the neck point on the ``towards_x`` side (sign of x) of the collar.

    Args:
        shirt: The T-shirt's measures (:class:`~clothlab.cloth.tshirt.TShirtCfg`).
        start: ``ft`` or ``fd``.
        centre_m: The lying shirt's centre, world [m] (x, y used).
        yaw: Its heading [rad] (:func:`neck_points_offsets`).
        towards_x: ``-1`` for the neck point at lower world x, ``+1`` for the other.
    """
    c, s = np.cos(yaw), np.sin(yaw)
    turn = np.array([[c, -s], [s, c]])
    points = [np.asarray(centre_m[:2], dtype=float) + turn @ d
              for d in neck_points_offsets(shirt, start).values()]  # fmt: skip
    return min(points, key=lambda q: -towards_x * q[0])
