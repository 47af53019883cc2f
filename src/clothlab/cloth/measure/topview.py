"""Orthographic top view of a cloth state on the table: masks, visible area, table coverage.

The view is what a camera far above the table sees. Each pixel shows the topmost surface by a
painter's rule: cloth triangles entirely below the table-top level are drawn first, then the table
top (which hides them where it overlaps), then the cloth triangles at or above the level (any
corner at it), in order of increasing centroid height.

Pixels are point-sampled at their centres: a pixel belongs to a triangle when its centre lies in
the triangle's projection (closed triangle). This keeps the masks free of the half-pixel dilation
that ``cv2.fillConvexPoly`` applies (it fills both end pixels of every span, which adds about one
pixel row along every side: +1 % on a 0.5 × 0.3 m towel at 2 mm per pixel). Triangles that project
to zero area (vertical skirts) cover no pixel centre, so they add nothing to the visible area.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg
from clothlab.validate import require_non_negative, require_positive

_CHUNK_PIXELS = 1 << 22  # at most this many (pixel, triangle) pairs in memory at once


@dataclass(frozen=True)
class TopViewCfg:
    """How a top view is rasterised and coloured."""

    metres_per_pixel: float = 0.002
    """Side of one square pixel on the ground plane [m]."""
    margin_m: float = 0.05
    """Border around the union of the table and cloth bounds [m]."""
    z_tolerance_m: float = 0.02
    """A triangle is at or above the table top when its highest corner z >= top − this [m]."""
    max_pixels: int = 25_000_000
    """Largest image allowed, as a guard against exploded states [pixels]."""
    background_bgr: tuple[int, int, int] = (235, 235, 235)
    """Colour of the ground (blue, green, red; 0–255)."""
    table_bgr: tuple[int, int, int] = (70, 110, 150)
    """Colour of the table top (blue, green, red; 0–255)."""
    cloth_bgr: tuple[int, int, int] = (200, 130, 50)
    """Colour of cloth facing straight up at or above the table top (blue, green, red; 0–255)."""
    cloth_below_bgr: tuple[int, int, int] = (110, 70, 30)
    """Colour of cloth seen below the table-top level, beside the table (blue, green, red)."""

    def __post_init__(self) -> None:
        require_positive("metres_per_pixel", self.metres_per_pixel, "m")
        require_non_negative("margin_m", self.margin_m, "m")
        require_non_negative("z_tolerance_m", self.z_tolerance_m, "m")
        if self.max_pixels < 1:
            raise ConfigError(f"max_pixels must be >= 1, got {self.max_pixels!r}")
        for name in ("background_bgr", "table_bgr", "cloth_bgr", "cloth_below_bgr"):
            colour = getattr(self, name)
            if len(colour) != 3 or not all(isinstance(c, int) and 0 <= c <= 255 for c in colour):
                raise ConfigError(f"{name} must be three integers in 0–255, got {colour!r}")


@dataclass(frozen=True, eq=False)
class TopView:
    """A rendered top view.

    Attributes:
        image: ``(H, W, 3)`` uint8 BGR picture; +y world is up, +x world is right.
        cloth_mask: ``(H, W)`` pixels whose topmost surface is cloth.
        table_mask: ``(H, W)`` pixels of the table top (visible or covered).
        cloth_on_table_mask: ``(H, W)`` table-top pixels covered by cloth at or above its level.
        origin_xy: World x, y of the outer corner of pixel (0, 0), the top-left one [m].
        metres_per_pixel: Pixel side [m].
    """

    image: np.ndarray
    cloth_mask: np.ndarray
    table_mask: np.ndarray
    cloth_on_table_mask: np.ndarray
    origin_xy: tuple[float, float]
    metres_per_pixel: float

    def world_to_pixel(self, xy: np.ndarray) -> np.ndarray:
        """Continuous ``(col, row)`` image coordinates of world points.

        Pixel ``(row, col)`` spans ``[col, col + 1) × [row, row + 1)``; its centre is at
        ``col + 0.5, row + 0.5``.

        Args:
            xy: ``(..., 2)`` world x, y [m].

        Returns:
            ``(..., 2)`` float array of column, row [pixels].
        """
        xy = np.asarray(xy, dtype=float)
        col = (xy[..., 0] - self.origin_xy[0]) / self.metres_per_pixel
        row = (self.origin_xy[1] - xy[..., 1]) / self.metres_per_pixel
        return np.stack([col, row], axis=-1)

    @property
    def visible_area_m2(self) -> float:
        """Area of cloth seen from above [m²]."""
        return float(np.count_nonzero(self.cloth_mask)) * self.metres_per_pixel**2

    @property
    def table_coverage(self) -> float:
        """Fraction of the table top covered by cloth at or above its level [-]."""
        n_table = np.count_nonzero(self.table_mask)
        if n_table == 0:
            raise ConfigError("the view has no table pixels; pass a table to render_top_view")
        return float(np.count_nonzero(self.cloth_on_table_mask)) / n_table


def _check_state(positions: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pos = np.asarray(positions, dtype=float)
    tri = np.asarray(faces)
    if pos.ndim != 2 or pos.shape[1] != 3 or pos.shape[0] == 0:
        raise ConfigError(f"positions must have shape (N, 3) with N >= 1, got {pos.shape}")
    if not np.isfinite(pos).all():
        raise ConfigError("positions contain NaN or infinite values")
    if tri.ndim != 2 or tri.shape[1] != 3 or not np.issubdtype(tri.dtype, np.integer):
        raise ConfigError(f"faces must be an integer array of shape (F, 3), got {tri.shape}")
    if tri.size and (tri.min() < 0 or tri.max() >= pos.shape[0]):
        raise ConfigError("faces refer to vertices that do not exist")
    return pos, tri.astype(np.int64)


def _grid(
    pos: np.ndarray, table: TableCfg | None, cfg: TopViewCfg
) -> tuple[float, float, int, int]:
    lo, hi = pos[:, :2].min(axis=0), pos[:, :2].max(axis=0)
    if table is not None:
        half = np.array(table.half_extents_m)
        lo, hi = np.minimum(lo, -half), np.maximum(hi, half)
    lo, hi = lo - cfg.margin_m, hi + cfg.margin_m
    width = max(1, int(np.ceil((hi[0] - lo[0]) / cfg.metres_per_pixel)))
    height = max(1, int(np.ceil((hi[1] - lo[1]) / cfg.metres_per_pixel)))
    if width * height > cfg.max_pixels:
        raise ConfigError(
            f"top view of {width} × {height} pixels exceeds max_pixels={cfg.max_pixels}; "
            "the state is very spread out or metres_per_pixel is too small"
        )
    return float(lo[0]), float(hi[1]), width, height


def _rasterise(tri_px: np.ndarray, ranks: np.ndarray, buf: np.ndarray) -> None:
    """Write ``max(rank)`` of the triangles covering each pixel centre into ``buf``.

    Scanline rasteriser: for every triangle and every pixel row its bounding box spans, the span
    of pixel centres inside the (closed) triangle is found analytically, then spans are expanded
    to pixels. Triangles of zero projected area are skipped.

    Args:
        tri_px: ``(T, 3, 2)`` triangle corners in continuous (col, row) pixel coordinates.
        ranks: ``(T,)`` draw order of each triangle; later (larger) ones win.
        buf: ``(H, W)`` int64 rank buffer, updated in place.
    """
    h, w = buf.shape
    e1, e2 = tri_px[:, 1] - tri_px[:, 0], tri_px[:, 2] - tri_px[:, 0]
    keep = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) > 1e-12
    tri_px, ranks = tri_px[keep], ranks[keep]
    r0 = np.clip(np.ceil(tri_px[:, :, 1].min(axis=1) - 0.5), 0, h).astype(np.int64)
    r1 = np.clip(np.floor(tri_px[:, :, 1].max(axis=1) - 0.5), -1, h - 1).astype(np.int64)
    n_rows = np.maximum(r1 - r0 + 1, 0)
    t = np.repeat(np.arange(len(ranks)), n_rows)
    row = r0[t] + np.arange(t.size) - np.repeat(np.cumsum(n_rows) - n_rows, n_rows)
    xl, xr = _spans(tri_px[t], row + 0.5)
    c0 = np.clip(np.ceil(xl - 0.5), 0, w).astype(np.int64)
    n_px = np.maximum(np.clip(np.floor(xr - 0.5), -1, w - 1).astype(np.int64) - c0 + 1, 0)
    start = row * w + c0
    chunk_id = (np.cumsum(n_px) - n_px) // _CHUNK_PIXELS
    flat_buf = buf.reshape(-1)
    for idx in np.split(np.arange(len(n_px)), np.flatnonzero(np.diff(chunk_id)) + 1):
        n = n_px[idx]
        offset = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
        np.maximum.at(flat_buf, np.repeat(start[idx], n) + offset, np.repeat(ranks[t[idx]], n))


def _spans(tri: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left and right x where the horizontal line at ``y`` meets each triangle (closed).

    Args:
        tri: ``(M, 3, 2)`` triangle corners (x, y).
        y: ``(M,)`` heights of the lines, each within its triangle's y range.

    Returns:
        ``(xl, xr)``, each ``(M,)``; ``xl > xr`` where the line misses the triangle.
    """
    xl = np.full(y.shape, np.inf)
    xr = np.full(y.shape, -np.inf)
    for i in range(3):
        a, b = tri[:, i], tri[:, (i + 1) % 3]
        lo, hi = np.minimum(a[:, 1], b[:, 1]), np.maximum(a[:, 1], b[:, 1])
        hit = (lo <= y) & (y <= hi) & (hi > lo)
        dy = np.where(hit, b[:, 1] - a[:, 1], 1.0)
        x = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / dy
        xl = np.where(hit, np.minimum(xl, x), xl)
        xr = np.where(hit, np.maximum(xr, x), xr)
    return xl, xr


def _table_mask(
    view_origin: tuple[float, float], shape: tuple[int, int], table: TableCfg | None, mpp: float
) -> np.ndarray:
    mask = np.zeros(shape, dtype=bool)
    if table is None:
        return mask
    hl, hw = table.half_extents_m
    xc = view_origin[0] + (np.arange(shape[1]) + 0.5) * mpp
    yc = view_origin[1] - (np.arange(shape[0]) + 0.5) * mpp
    mask[np.ix_(np.abs(yc) <= hw, np.abs(xc) <= hl)] = True
    return mask


def _shade(pos: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Brightness factor per triangle: 1 facing straight up, 0.55 standing vertical."""
    p = pos[tri]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    norm = np.linalg.norm(n, axis=1)
    nz = np.divide(np.abs(n[:, 2]), norm, out=np.zeros_like(norm), where=norm > 0)
    return 0.55 + 0.45 * nz


def _draw_order(cz: np.ndarray, below: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Painter's order: triangles below the table level, the table (``-1``), the rest; by height.

    Returns:
        ``order`` (triangle index at each draw position, ``-1`` for the table), ``ranks`` (draw
        position of each triangle) and the draw position of the table.
    """
    idx_below, idx_above = np.flatnonzero(below), np.flatnonzero(~below)
    order = np.concatenate(
        [idx_below[np.argsort(cz[idx_below], kind="stable")], [-1],
         idx_above[np.argsort(cz[idx_above], kind="stable")]]
    )  # fmt: skip
    ranks = np.empty(len(cz), dtype=np.int64)
    ranks[order[order >= 0]] = np.flatnonzero(order >= 0)
    return order, ranks, len(idx_below)


def render_top_view(
    positions: np.ndarray,
    faces: np.ndarray,
    table: TableCfg | None,
    cfg: TopViewCfg = TopViewCfg(),
) -> TopView:
    """Render the orthographic top view of a cloth state.

    Args:
        positions: ``(N, 3)`` world vertex positions, z up [m].
        faces: ``(F, 3)`` vertex indices of the triangles.
        table: The table, or ``None`` for cloth alone (then every triangle counts as above).
        cfg: Pixel size, margin, height tolerance and colours.

    Returns:
        The picture and its masks.

    Raises:
        ConfigError: Malformed state, or an image larger than ``cfg.max_pixels``.
    """
    pos, tri = _check_state(positions, faces)
    x0, y0, w, h = _grid(pos, table, cfg)
    mpp = cfg.metres_per_pixel
    cz = pos[tri, 2].mean(axis=1)
    below = np.zeros(len(tri), dtype=bool)
    if table is not None:
        # A triangle reaching the table-top level with any corner counts as at that level: a
        # coarse triangle bending over a table edge covers the edge band of the top.
        below = pos[tri, 2].max(axis=1) < table.height_m - cfg.z_tolerance_m
    order, ranks, table_rank = _draw_order(cz, below)
    xy = pos[tri, :2]
    tri_px = np.stack([(xy[..., 0] - x0) / mpp, (y0 - xy[..., 1]) / mpp], axis=-1)
    buf = np.full((h, w), -1, dtype=np.int64)
    _rasterise(tri_px, ranks, buf)
    table_mask = _table_mask((x0, y0), (h, w), table, mpp)
    buf[table_mask] = np.maximum(buf[table_mask], table_rank)
    above_mask = buf > table_rank
    cloth_mask = above_mask | ((buf >= 0) & (buf < table_rank))
    image = _paint(buf, order, table_rank, _shade(pos, tri), cfg)
    return TopView(
        image=image,
        cloth_mask=cloth_mask,
        table_mask=table_mask,
        cloth_on_table_mask=table_mask & above_mask,
        origin_xy=(x0, y0),
        metres_per_pixel=mpp,
    )


def _paint(
    buf: np.ndarray, order: np.ndarray, table_rank: int, shade: np.ndarray, cfg: TopViewCfg
) -> np.ndarray:
    """Colour the rank buffer: ground, table, cloth below (flat colour), cloth above (shaded)."""
    lut = np.empty((len(order) + 1, 3), dtype=np.uint8)  # row 0: background (rank -1)
    lut[0] = cfg.background_bgr
    lut[1 : table_rank + 1] = cfg.cloth_below_bgr
    lut[table_rank + 1] = cfg.table_bgr
    factor = shade[order[table_rank + 1 :]][:, None]
    lut[table_rank + 2 :] = np.clip(np.round(factor * np.array(cfg.cloth_bgr)), 0, 255)
    return lut[buf + 1]


def visible_area_m2(
    positions: np.ndarray,
    faces: np.ndarray,
    table: TableCfg | None = None,
    cfg: TopViewCfg = TopViewCfg(),
) -> float:
    """Cloth area seen from above [m²], what a top camera measures.

    Cloth hidden under other cloth or under the table top does not count; hanging vertical parts
    add (almost) nothing. Arguments as for :func:`render_top_view`.
    """
    return render_top_view(positions, faces, table, cfg).visible_area_m2


def table_coverage(
    positions: np.ndarray,
    faces: np.ndarray,
    table: TableCfg,
    cfg: TopViewCfg = TopViewCfg(),
) -> float:
    """Fraction of the table top covered by cloth at or above its level, in [0, 1] [-].

    Arguments as for :func:`render_top_view`.
    """
    return render_top_view(positions, faces, table, cfg).table_coverage


def save_png(view: TopView, path: str | Path) -> Path:
    """Write the picture of a top view as a PNG file, creating parent folders.

    Args:
        view: The rendered view.
        path: Destination file [path].

    Returns:
        The path written.

    Raises:
        OSError: OpenCV could not write the file.
    """
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), view.image):
        raise OSError(f"could not write PNG image to {path}")
    return path
