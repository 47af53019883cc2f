"""What the baselines see in the top view: the cloth segmented by its known colour.

The simulated top camera shades cloth by how much it faces up but keeps its hue (blue-dominant
in the default colours), so a colour threshold — the benchmark's "cloth colour is known"
assumption — segments it. Pixel ↔ world conversions use the calibrated camera
(``Observation.top_view_origin_m`` and ``top_view_mpp``).
"""

from __future__ import annotations

import numpy as np


def cloth_mask(image: np.ndarray, margin: int = 30) -> np.ndarray:
    """``(H, W)`` pixels whose colour is the cloth's (blue well above red)."""
    b, r = image[..., 0].astype(int), image[..., 2].astype(int)
    return b > r + margin


def far_edge_y(obs, x_m: float, from_y_m: float, band_m: float = 0.01) -> float | None:
    """The cloth's farthest extent along +y in the column at world ``x`` (beyond ``from_y``).

    Args:
        obs: An :class:`~clothlab.protocols.strategy.Observation`.
        x_m: World x of the column [m].
        from_y_m: Only cloth beyond this y counts [m].
        band_m: Half-width of the column [m].

    Returns:
        World y of the far edge [m], or None where no cloth is seen.
    """
    mask, mpp = cloth_mask(obs.top_view), obs.top_view_mpp
    x0, y0 = obs.top_view_origin_m
    c0 = int(np.floor((x_m - band_m - x0) / mpp))
    c1 = int(np.ceil((x_m + band_m - x0) / mpp))
    cols = mask[:, max(c0, 0) : max(c1, 0) + 1]
    rows = np.flatnonzero(cols.any(axis=1))
    if not rows.size:
        return None
    y = y0 - (rows + 0.5) * mpp  # row 0 is the top (largest y)
    y = y[y > from_y_m]
    return float(y.max()) if y.size else None


def cloth_points(obs) -> np.ndarray:
    """``(K, 2)`` world x, y of the centres of the pixels that see cloth [m]."""
    mask, mpp = cloth_mask(obs.top_view), obs.top_view_mpp
    rows, cols = np.nonzero(mask)
    x0, y0 = obs.top_view_origin_m
    return np.c_[x0 + (cols + 0.5) * mpp, y0 - (rows + 0.5) * mpp]


def nearest_cloth_point(obs, xy_m) -> np.ndarray | None:
    """World x, y of the seen cloth pixel nearest to ``xy_m`` [m], or None if no cloth is seen."""
    pts = cloth_points(obs)
    if not len(pts):
        return None
    return pts[np.argmin(np.linalg.norm(pts - np.asarray(xy_m, dtype=float), axis=1))]


def extreme_cloth_point(obs, direction_xy) -> np.ndarray | None:
    """World x, y of the seen cloth pixel farthest along ``direction_xy`` [m], or None."""
    pts = cloth_points(obs)
    if not len(pts):
        return None
    return pts[np.argmax(pts @ np.asarray(direction_xy, dtype=float))]


def head_mask(image: np.ndarray, tolerance: int = 40) -> np.ndarray:
    """``(H, W)`` pixels of the head's known colour (``head_color`` assumption)."""
    from clothlab.platform.head_scene import HEAD_BGR

    diff = np.abs(image.astype(int) - np.asarray(HEAD_BGR, dtype=int)).max(axis=-1)
    return diff <= tolerance


def _pixel_offsets(obs, centre_xy) -> tuple[np.ndarray, np.ndarray]:
    """World x of every pixel column and y of every row, minus ``centre_xy`` [m]."""
    h, w = obs.top_view.shape[:2]
    mpp, (x0, y0) = obs.top_view_mpp, obs.top_view_origin_m
    xs = x0 + (np.arange(w) + 0.5) * mpp - centre_xy[0]
    ys = y0 - (np.arange(h) + 0.5) * mpp - centre_xy[1]
    return xs, ys


def _half_fractions(obs, mask, centre_xy, r_in: float, r_out: float, yaw: float):
    """Fraction of ``mask`` pixels in each half of the ring ``r_in <= r < r_out`` (see below)."""
    xs, ys = _pixel_offsets(obs, centre_xy)
    r2 = xs[None, :] ** 2 + ys[:, None] ** 2
    ring = (r2 >= r_in**2) & (r2 < r_out**2)
    side = np.cos(yaw) * xs[None, :] + np.sin(yaw) * ys[:, None]
    out = []
    for half in (ring & (side < 0), ring & (side >= 0)):
        n = int(half.sum())
        out.append(float((mask & half).sum() / n) if n else 0.0)
    return out[0], out[1]


def head_free_halves(obs, centre_xy, radius_m: float, yaw: float) -> tuple[float, float]:
    """Free (seen) fraction of each half of the head's circle in the top view.

    The circle of the head (known position and size) is split by the line through its centre
    along the formation's axis, ``(-sin yaw, cos yaw)``: the first half lies towards
    ``(cos yaw, sin yaw)``'s negative side (the left at yaw 0), the second towards its positive.

    Returns:
        ``(left, right)``: the fraction of each half's pixels that see the head, not cloth.
    """
    return _half_fractions(obs, head_mask(obs.top_view), centre_xy, 0.0, radius_m, yaw)


def head_rim_cloth_halves(obs, centre_xy, radius_m: float, yaw: float,
                          width_m: float = 0.02) -> tuple[float, float]:  # fmt: skip
    """Cloth fraction of each half of the ring ``width_m`` wide just outside the head's circle.

    Split as :func:`head_free_halves`. Where the head is seen through the neck opening the shirt
    lies all round it (the rim is cloth on both sides); where a panel's edge crosses the head,
    the rim beyond the free part sees the table.
    """
    return _half_fractions(obs, cloth_mask(obs.top_view), centre_xy, radius_m,
                           radius_m + width_m, yaw)  # fmt: skip


def head_cloth_centroid(obs, centre_xy, radius_m: float) -> tuple[np.ndarray | None, float]:
    """Where the cloth lying on the head is, seen from above, and how much of the head is seen.

    Inside the head's circle (known position and size) the top view shows the head where no
    cloth covers it, and cloth only where it lies on the head (the head hides what hangs below
    its top surface). On a shirt caught on the crown that cloth is the collar and the panels'
    edges beside it, and it lies on the side the neck ring is off the axis: the ring's offset
    is about twice its centroid's (measured on recorded dressing trials:
    ``benchmarks/dressing_view_vs_ring.py``, docs/dressing.md).

    Args:
        obs: An :class:`~clothlab.protocols.strategy.Observation`.
        centre_xy: The head's axis, world x, y [m].
        radius_m: The head's radius [m].

    Returns:
        ``(offset, seen)``: the cloth pixels' centroid minus ``centre_xy``, world x, y [m]
        (None where no cloth lies on the head), and the fraction of the circle that sees the
        head.
    """
    xs, ys = _pixel_offsets(obs, centre_xy)
    disc = xs[None, :] ** 2 + ys[:, None] ** 2 < radius_m**2
    n = int(disc.sum())
    if not n:
        return None, 0.0
    seen = float((head_mask(obs.top_view) & disc).sum() / n)
    rows, cols = np.nonzero(cloth_mask(obs.top_view) & disc)
    if not rows.size:
        return None, seen
    return np.array([xs[cols].mean(), ys[rows].mean()]), seen
