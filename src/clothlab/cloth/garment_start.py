"""Start layouts of a two-panel garment (the T-shirt of Task 3).

They follow the rectangle's (:mod:`clothlab.cloth.start`) but keep the panels apart: the front
panel lies ``gap`` above the back one (flat, folded) or in front of it (hanging), the shared seam
vertices between, so cloth–cloth contact starts separated rather than interpenetrating.

- ``ft`` — flat on the surface, front up, neck towards the robots (−y), at the layout's centre;
- ``fd`` — the protocol's folding steps: both sides with their sleeves folded in over the back,
  then the lower half up over the upper (clothlab's reading of the protocol's figure, which the
  reference text does not carry);
- ``cr`` — hung from ``cr_grasp`` (the left shoulder point) and dropped, as the rectangle's;
- ``pg1`` / ``pg2`` — held at the collar's neck points (``neck_left``; both).
"""

from __future__ import annotations

import numpy as np

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.start import StartCfg, hanging

#: Named points each pre-grasped start holds.
PREGRASP_POINTS = {"pg2": ("neck_left", "neck_right"), "pg1": ("neck_left",)}
#: Where a lying garment's centre is on the table, world x, y [m] (the dressing layout: beyond
#: the head, :class:`clothlab.platform.head_scene.HeadPlacementCfg`, towards the left robot so
#: that its hand reaches the neck point on its side past the head; the hem ends at the table's
#: far edge).
LAYOUT_CENTRE_XY_M = (-0.08, 0.33)
#: ``cr``: the point the shirt is held above and dropped, world x, y [m]: nearer the left robot
#: than the lying layout (a Panda reaches the table top there) and clear of the head.
DROP_XY_M = (-0.25, 0.25)


def layer_gap_m(thickness_m: float) -> float:
    """Distance kept between the front and back panels in a layout [m]."""
    return 2.5 * thickness_m


def _rotation(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def _place(p: np.ndarray, table, rng, cfg: StartCfg, centre_xy) -> np.ndarray:
    """Centre a lying layout (material frame) on the table, neck towards −y, with jitter."""
    p = p.copy()
    p[:, :2] -= 0.5 * (p[:, :2].min(axis=0) + p[:, :2].max(axis=0))
    yaw = np.pi + rng.uniform(-cfg.yaw_jitter_rad, cfg.yaw_jitter_rad)
    offset = np.asarray(centre_xy) + rng.uniform(-cfg.placement_jitter_m, cfg.placement_jitter_m, 2)
    p[:, :2] = p[:, :2] @ _rotation(yaw).T + offset
    p[:, 2] += table.height_m + cfg.lay_height_m - p[:, 2].min()
    return p


def garment_flat(mesh, table, rng, cfg: StartCfg, thickness_m: float,
                 centre_xy=LAYOUT_CENTRE_XY_M) -> np.ndarray:  # fmt: skip
    """``(N, 3)`` positions of the garment lying flat, front up."""
    return _place(mesh.flat_positions(layer_gap_m(thickness_m)), table, rng, cfg, centre_xy)


def garment_folded(mesh, table, rng, cfg: StartCfg, thickness_m: float,
                   centre_xy=LAYOUT_CENTRE_XY_M) -> np.ndarray:  # fmt: skip
    """``(N, 3)`` positions of the garment folded by the protocol's steps (see the docstring)."""
    p = mesh.flat_positions(layer_gap_m(thickness_m))
    p[:, 2] = -p[:, 2]  # folded over the back: the back panel lies up while folding
    u, v = mesh.rest_uv[:, 0], mesh.rest_uv[:, 1]
    body = v < v.min() + 0.02  # along the hem: the body's full width
    side = 0.25 * float(np.ptp(u[body]))  # fold lines a quarter of the width in from the sides
    gap = max(cfg.fold_gap_m, layer_gap_m(thickness_m))
    for sign in (1.0, -1.0):  # each side with its sleeve over the middle
        p = fold_over_line(p, np.array([sign * side, 0.0]), np.array([sign, 0.0]), gap)
    p = fold_over_line(p, np.array([0.0, 0.5 * (v.min() + v.max())]), np.array([0.0, -1.0]), gap)
    p[:, 2] -= p[:, 2].min()
    return _place(p, table, rng, cfg, centre_xy)


def garment_hanging(mesh, held, top, across, away, floor_z: float, lay: float,
                    thickness_m: float) -> np.ndarray:  # fmt: skip
    """:func:`~clothlab.cloth.start.hanging` with the front panel in front of the back one."""
    p = hanging(mesh, tuple(held), top, across, away, floor_z, lay)
    across = np.asarray(across, dtype=float)
    normal = np.cross(across / np.linalg.norm(across), [0.0, 0.0, 1.0])
    return p + 0.5 * layer_gap_m(thickness_m) * np.outer(mesh.layer.astype(float), normal)


def garment_held_open(mesh, top, opening_m: float, thickness_m: float) -> np.ndarray:
    """``(N, 3)`` positions of a garment hanging from its front and back collar, held open.

    The panels hang in vertical planes ``opening_m`` apart at the collar (front towards −y),
    curving to meet at the side seams (a half cosine across the body), the sleeves flat beside;
    the neck points are at height ``top[2]``, the collar's centre above ``top[:2]``. Not quite
    isometric (the curve lengthens the body's width a few per cent); the cloth relaxes it in
    the first steps.
    """
    u, v = mesh.rest_uv[:, 0], mesh.rest_uv[:, 1]
    layer = mesh.layer.astype(float)
    half = 0.5 * float(np.ptp(u[v < v.min() + 0.02]))  # half the body's width (at the hem)
    inside = np.abs(u) < half
    bulge = np.where(inside, 0.5 * opening_m * np.cos(0.5 * np.pi * u / half), 0.0)
    y = -layer * bulge - 0.5 * layer_gap_m(thickness_m) * layer
    z = top[2] - (v.max() - v)
    return np.c_[top[0] + u, top[1] + y, z]
