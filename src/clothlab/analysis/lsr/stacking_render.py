"""Rendering of box-stacking states: a front view, slightly from above, with position noise.

The scene is drawn on a 256 × 256 RGB canvas and resized (area interpolation) to
:attr:`StackRenderCfg.image_size`. The camera looks at the grid from the front and a little from
above (orthographic): each box shows its textured front face (a ``BOX_PX`` square) and, above
it, a lighter strip for its top face (``TOP_FRACTION`` of the box side). Columns are ``PITCH_PX``
apart (the *cell pitch*); the ground line is at ``GROUND_Y`` on a light wall, with a darker
floor below.

Position noise (Paper B's "~17 % along x and y"): every box, independently and in every
render, is displaced by ``δx, δy ~ U(−n, n) · PITCH_PX`` with ``n =``
:attr:`StackRenderCfg.position_noise` (0.17), i.e. relative to the cell pitch (the distance
between neighbouring cell centres, 72 px on the 256-px canvas). ``δx`` moves the box sideways in
the image; ``δy`` is the depth on the ground plane and, through the slightly elevated view, moves
the box up (further away) or down by ``TOP_FRACTION · δy``. Noise never changes the state.

Variants: ``normal`` — four clearly different textures (colours and patterns), fixed lighting.
``hard`` — four similar tan textures that differ only in a low-contrast pattern, and random
lighting per render: a global gain, a per-channel tint and a linear gradient in a random
direction (a multiplicative gain field, see :func:`lighting_gain`). Renders are deterministic
for a given seed or ``numpy.random.Generator`` state.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from clothlab.analysis.lsr.stacking import N_COLS, StackState, check_state
from clothlab.errors import ConfigError, UnknownNameError

__all__ = [
    "BOX_PX",
    "CANVAS_PX",
    "FLOOR_RGB",
    "GROUND_Y",
    "PITCH_PX",
    "TOP_FRACTION",
    "VARIANTS",
    "WALL_RGB",
    "StackRenderCfg",
    "box_texture",
    "column_center_x",
    "lighting_gain",
    "render_state",
]

CANVAS_PX = 256
"""Side of the drawing canvas [px]; images are resized from it."""
PITCH_PX = 72
"""Cell pitch: distance between neighbouring column centres on the canvas [px]."""
BOX_PX = 46
"""Side of a box's front face, and the height of one grid level, on the canvas [px]."""
GROUND_Y = 214
"""Canvas row of the ground line (bottom of the level-0 boxes at zero depth noise) [px]."""
TOP_FRACTION = 0.4
"""Drawn height of a top face, and the screen shift per unit depth, as a fraction of depth."""
WALL_RGB = (190.0, 196.0, 202.0)
"""Unlit wall colour (RGB, 0–255)."""
FLOOR_RGB = (112.0, 116.0, 122.0)
"""Unlit floor colour (RGB, 0–255)."""
VARIANTS = ("normal", "hard")
"""Task variants: Paper B's normal and hard stacking."""

_TEX = 64  # texture side [px]


@dataclass(frozen=True)
class StackRenderCfg:
    """How a stacking state becomes an image."""

    variant: str = "normal"
    """``normal`` (distinct textures, fixed light) or ``hard`` (similar textures, random light)."""
    image_size: int = 256
    """Output side [px] (Paper B: 256); smaller sizes are area-resized from the canvas."""
    position_noise: float = 0.17
    """Half-width of the uniform box displacement along x and depth, as a fraction of the cell
    pitch (Paper B: ~17 %)."""
    gain_range: tuple[float, float] = (0.65, 1.1)
    """Hard variant: range of the global light gain (1 = unlit colours)."""
    gradient_max: float = 0.25
    """Hard variant: largest relative gain change per half canvas along the gradient."""
    tint: float = 0.08
    """Hard variant: half-width of the per-channel gain factor around 1."""

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise UnknownNameError("stacking variant", self.variant, VARIANTS)
        if not 16 <= self.image_size <= 1024:
            raise ConfigError(f"image_size must be in [16, 1024] px, got {self.image_size}")
        if not 0.0 <= self.position_noise <= 0.25:
            raise ConfigError(
                f"position_noise must be in [0, 0.25] of the cell pitch (boxes would touch "
                f"beyond), got {self.position_noise}"
            )
        lo, hi = self.gain_range
        if not 0.0 < lo <= hi:
            raise ConfigError(f"gain_range must satisfy 0 < low <= high, got {self.gain_range}")
        if not (0.0 <= self.gradient_max < 0.5 and 0.0 <= self.tint < 0.5):
            raise ConfigError("gradient_max and tint must be in [0, 0.5)")


def column_center_x(col: int) -> float:
    """Canvas x of a column's centre [px]."""
    return CANVAS_PX / 2 + (col - (N_COLS - 1) / 2) * PITCH_PX


def _pattern(kind: str) -> np.ndarray:
    """A ``(64, 64)`` bool mask of the second colour."""
    yy, xx = np.mgrid[0:_TEX, 0:_TEX]
    masks = {
        "checker3": ((xx * 3 // _TEX) + (yy * 3 // _TEX)) % 2 == 1,
        "checker2": ((xx * 2 // _TEX) + (yy * 2 // _TEX)) % 2 == 1,
        "hstripes": (yy * 5 // _TEX) % 2 == 1,
        "vstripes": (xx * 5 // _TEX) % 2 == 1,
        "disc": (xx - 31.5) ** 2 + (yy - 31.5) ** 2 < 20.0**2,
        "diagonal": xx + yy > _TEX,
        "frame": (np.minimum(np.minimum(xx, yy), np.minimum(_TEX - 1 - xx, _TEX - 1 - yy)) < 12),
    }
    return masks[kind]


_NORMAL = (
    ("checker3", (200, 40, 40), (235, 235, 235)),
    ("hstripes", (40, 160, 60), (225, 230, 150)),
    ("disc", (40, 70, 190), (230, 200, 40)),
    ("diagonal", (235, 140, 30), (110, 50, 140)),
)
_HARD = (
    ("vstripes", (172, 132, 92), (140, 104, 70)),
    ("hstripes", (166, 128, 94), (134, 100, 72)),
    ("checker2", (176, 138, 98), (144, 108, 74)),
    ("frame", (168, 130, 88), (136, 102, 66)),
)


@cache
def box_texture(box: int, variant: str = "normal") -> np.ndarray:
    """The ``(64, 64, 3)`` uint8 RGB front-face texture of ``box`` (read-only)."""
    if variant not in VARIANTS:
        raise UnknownNameError("stacking variant", variant, VARIANTS)
    kind, c0, c1 = (_NORMAL if variant == "normal" else _HARD)[box]
    tex = np.where(_pattern(kind)[..., None], np.array(c1), np.array(c0)).astype(np.uint8)
    tex.setflags(write=False)
    return tex


def lighting_gain(rng: np.random.Generator, cfg: StackRenderCfg) -> np.ndarray:
    """A ``(256, 256, 3)`` multiplicative light field for one render (ones for ``normal``).

    ``gain(x, y, ch) = g · t_ch · (1 + a · ((x − 128) cos θ + (y − 128) sin θ) / 128)`` with
    ``g ~ U(gain_range)``, ``t_ch ~ U(1 ± tint)``, ``a ~ U(0, gradient_max)``, ``θ ~ U(0, 2π)``:
    affine in the pixel position per channel.
    """
    if cfg.variant == "normal":
        return np.ones((CANVAS_PX, CANVAS_PX, 3))
    g = rng.uniform(*cfg.gain_range)
    tint = rng.uniform(1 - cfg.tint, 1 + cfg.tint, size=3)
    a, theta = rng.uniform(0, cfg.gradient_max), rng.uniform(0, 2 * np.pi)
    half = CANVAS_PX / 2
    yy, xx = np.mgrid[0:CANVAS_PX, 0:CANVAS_PX].astype(float)
    ramp = 1 + a * ((xx - half) * np.cos(theta) + (yy - half) * np.sin(theta)) / half
    return g * ramp[..., None] * tint


def _paste(canvas: np.ndarray, patch: np.ndarray, x0: int, y0: int) -> None:
    h, w = patch.shape[:2]
    xa, ya, xb, yb = max(x0, 0), max(y0, 0), min(x0 + w, CANVAS_PX), min(y0 + h, CANVAS_PX)
    if xa < xb and ya < yb:
        canvas[ya:yb, xa:xb] = patch[ya - y0 : yb - y0, xa - x0 : xb - x0]


def _draw_box(canvas: np.ndarray, tex: np.ndarray, x0: int, y0: int) -> None:
    """Top face (a lighter squashed texture) above the front face whose top-left is (x0, y0)."""
    import cv2

    top_h = round(TOP_FRACTION * BOX_PX)
    front = cv2.resize(tex, (BOX_PX, BOX_PX), interpolation=cv2.INTER_AREA).astype(float)
    top = cv2.resize(tex, (BOX_PX, top_h), interpolation=cv2.INTER_AREA).astype(float)
    top = np.clip(top * 1.18 + 12, 0, 255)
    _paste(canvas, top, x0, y0 - top_h)
    _paste(canvas, front, x0, y0)
    canvas[max(y0, 0), x0 : x0 + BOX_PX] *= 0.6  # the edge between top and front faces


def render_state(
    state: StackState,
    rng: np.random.Generator | int,
    cfg: StackRenderCfg | None = None,
) -> np.ndarray:
    """Draw ``state`` as an ``(S, S, 3)`` uint8 RGB image, ``S = cfg.image_size``.

    Args:
        state: The stacking state (columns of box ids, ground first).
        rng: Generator (or seed) for the position noise and, for ``hard``, the lighting.
        cfg: Rendering settings (defaults: normal variant, 256 px, 17 % noise).

    Returns:
        The image; the same ``state``, seed and ``cfg`` give the same pixels.
    """
    import cv2

    cfg = cfg or StackRenderCfg()
    rng = np.random.default_rng(rng)
    cols = check_state(state)
    canvas = np.empty((CANVAS_PX, CANVAS_PX, 3))
    canvas[:GROUND_Y] = WALL_RGB
    canvas[GROUND_Y:] = FLOOR_RGB
    noise = cfg.position_noise * PITCH_PX
    for c, col in enumerate(cols):
        for level, box in enumerate(col):  # ground first: upper boxes occlude lower top faces
            dx, depth = rng.uniform(-noise, noise, size=2)
            x0 = round(column_center_x(c) - BOX_PX / 2 + dx)
            y0 = round(GROUND_Y - (level + 1) * BOX_PX - TOP_FRACTION * depth)
            _draw_box(canvas, box_texture(box, cfg.variant), x0, y0)
    img = np.clip(canvas * lighting_gain(rng, cfg), 0, 255)
    img = np.round(img).astype(np.uint8)
    if cfg.image_size != CANVAS_PX:
        interp = cv2.INTER_AREA if cfg.image_size < CANVAS_PX else cv2.INTER_LINEAR
        img = cv2.resize(img, (cfg.image_size, cfg.image_size), interpolation=interp)
    return img
