"""Top-camera images of the folding towel, and the camera's pixel ↔ table mapping.

An orthographic camera above the table sees a square of :attr:`FoldTaskCfg.view_side_m` centred
on the origin. Pixel coordinates are those of Paper B's actions: a 256 × 256 canvas, ``row``
from the top (``+y`` edge) and ``col`` from the left (``-x`` edge), 0–255, whatever the stored
image size. Triangles are painted back to front by centroid height (painter's rule, anti-aliased
on a 256 px canvas, then area-resized to the image size). The towel's two sides have their own
colours — the front blue, the back yellow — so a folded-over flap shows its back; every triangle
is shaded by how far its normal tilts from vertical.

Appearance noise (:class:`FoldRenderCfg`): per render, a random in-plane rigid shift and rotation
of the cloth (the cloth lying a little elsewhere; its state does not change) and a random global
brightness gain. :func:`render_fold` returns the transform it drew with, so actions can be
expressed in the frame of the picture.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.validate import require_non_negative, require_range

__all__ = ["CANVAS_PX", "FoldRenderCfg", "pixel_to_xy", "render_fold", "xy_to_pixel"]

CANVAS_PX = 256
"""Side of the drawing canvas and of the action pixel grid [px]."""


@dataclass(frozen=True)
class FoldRenderCfg:
    """Image size, colours and appearance noise."""

    image_size: int = 64
    """Stored image side [px] (Paper B: 256; 64 trains on a CPU)."""
    shift_m: float = 0.008
    """Largest random shift of the cloth per render, per axis [m]."""
    rotation_rad: float = 0.05
    """Largest random rotation of the cloth about the view centre per render [rad]."""
    gain: float = 0.08
    """Largest random change of the overall brightness per render [-]."""
    table_rgb: tuple[int, int, int] = (120, 90, 60)
    """Table colour (red, green, blue)."""
    front_rgb: tuple[int, int, int] = (60, 140, 200)
    """Colour of the towel's front (up when flat)."""
    back_rgb: tuple[int, int, int] = (230, 190, 90)
    """Colour of the towel's back."""

    def __post_init__(self) -> None:
        require_range("image size", self.image_size, 16, CANVAS_PX)
        require_non_negative("shift", self.shift_m, "m")
        require_range("rotation", self.rotation_rad, 0.0, 0.5, "rad")
        require_range("gain", self.gain, 0.0, 0.5)


def xy_to_pixel(xy: np.ndarray, view_side_m: float) -> np.ndarray:
    """Table coordinates ``(..., 2)`` [m] → canvas ``(..., 2)`` (row, col) [px, float]."""
    xy = np.asarray(xy, dtype=float)
    scale = CANVAS_PX / view_side_m
    col = (xy[..., 0] + 0.5 * view_side_m) * scale - 0.5
    row = (0.5 * view_side_m - xy[..., 1]) * scale - 0.5
    return np.stack([row, col], axis=-1)


def pixel_to_xy(rc: np.ndarray, view_side_m: float) -> np.ndarray:
    """Inverse of :func:`xy_to_pixel`: canvas (row, col) [px] → table ``(x, y)`` [m]."""
    rc = np.asarray(rc, dtype=float)
    scale = view_side_m / CANVAS_PX
    x = (rc[..., 1] + 0.5) * scale - 0.5 * view_side_m
    y = 0.5 * view_side_m - (rc[..., 0] + 0.5) * scale
    return np.stack([x, y], axis=-1)


def _rigid(rng: np.random.Generator | None, cfg: FoldRenderCfg) -> tuple[np.ndarray, np.ndarray]:
    if rng is None:
        return np.eye(2), np.zeros(2)
    a = rng.uniform(-cfg.rotation_rad, cfg.rotation_rad)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]]), rng.uniform(-cfg.shift_m, cfg.shift_m, size=2)


def render_fold(
    positions: np.ndarray,
    faces: np.ndarray,
    view_side_m: float,
    cfg: FoldRenderCfg = FoldRenderCfg(),
    rng: np.random.Generator | None = None,
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Render the towel seen from above.

    Args:
        positions: ``(N, 3)`` vertex positions [m].
        faces: ``(F, 3)`` triangles (counter-clockwise seen from the front side).
        view_side_m: Side of the viewed square [m].
        cfg: Size, colours, noise.
        rng: Source of the appearance noise; ``None`` renders without any.

    Returns:
        ``(image, (R, t))``: the ``(S, S, 3)`` uint8 RGB image and the rigid transform
        ``xy' = R xy + t`` the cloth was drawn with.
    """
    import cv2

    rot, shift = _rigid(rng, cfg)
    p = np.asarray(positions, dtype=float).copy()
    p[:, :2] = p[:, :2] @ rot.T + shift
    tri = p[np.asarray(faces)]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nz = n[:, 2] / np.maximum(np.linalg.norm(n, axis=1), 1e-12)
    gain = 1.0 + (rng.uniform(-cfg.gain, cfg.gain) if rng is not None else 0.0)
    img = np.empty((CANVAS_PX, CANVAS_PX, 3), np.uint8)
    img[:] = np.clip(np.array(cfg.table_rgb) * gain, 0, 255).astype(np.uint8)
    px = xy_to_pixel(tri[:, :, :2], view_side_m)[..., ::-1]  # (x, y) = (col, row); OpenCV
    # puts pixel centres on whole numbers, as xy_to_pixel does
    front, back = np.array(cfg.front_rgb, float), np.array(cfg.back_rgb, float)
    for f in np.argsort(tri[:, :, 2].mean(axis=1), kind="stable"):
        colour = (front if nz[f] > 0 else back) * (0.55 + 0.45 * abs(nz[f])) * gain
        pts = np.round(px[f] * 16).astype(np.int32)
        rgb = tuple(int(v) for v in np.clip(colour, 0, 255))
        cv2.fillConvexPoly(img, pts, rgb, lineType=cv2.LINE_AA, shift=4)
    if cfg.image_size != CANVAS_PX:
        img = cv2.resize(img, (cfg.image_size, cfg.image_size), interpolation=cv2.INTER_AREA)
    return img, (rot, shift)
