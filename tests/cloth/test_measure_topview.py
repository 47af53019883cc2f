"""Top view: visible area, table coverage, occlusion and image orientation.

Pixels are point-sampled at their centres (2 mm pixels by default). Rectangles whose sides are
whole multiples of 2 mm and whose edges fall on pixel boundaries come out exact; for arbitrary
placement the area error is bounded by about one pixel row along each side, i.e.
(perimeter / 2) · 2 mm; for the 0.5 × 0.3 m towel that is 0.8 mm·m / 0.15 m² ≈ 1 % worst case
and a few 0.1 % typical (errors along a slanted edge average out).
"""

import time

import numpy as np
import pytest

from clothlab.cloth.measure import (
    TopViewCfg,
    render_top_view,
    save_png,
    table_coverage,
    visible_area_m2,
)
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg

TABLE = TableCfg()  # 1.20 × 0.70 m, top at 0.73 m


def flat(length, width, z, cells=20, shift=(0.0, 0.0), angle_deg=0.0):
    mesh = rectangle_mesh(length, width, cells)
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    xy = mesh.rest_uv @ np.array([[c, s], [-s, c]]) + np.asarray(shift)
    return np.c_[xy, np.full(len(xy), z)], mesh


def test_flat_towel_area_and_coverage():
    pos, mesh = flat(0.5, 0.3, TABLE.height_m + 0.005)
    view = render_top_view(pos, mesh.faces, TABLE)
    assert view.visible_area_m2 == pytest.approx(0.15, rel=0.01)
    assert view.table_coverage == pytest.approx(0.15 / 0.84, rel=0.01)
    assert visible_area_m2(pos, mesh.faces, TABLE) == pytest.approx(0.15, rel=0.01)
    assert table_coverage(pos, mesh.faces, TABLE) == pytest.approx(0.15 / 0.84, rel=0.01)


def test_rotated_towel_keeps_its_area():
    pos, mesh = flat(0.5, 0.3, TABLE.height_m + 0.005, angle_deg=30.0)
    assert visible_area_m2(pos, mesh.faces, TABLE) == pytest.approx(0.15, rel=0.01)
    assert table_coverage(pos, mesh.faces, TABLE) == pytest.approx(0.15 / 0.84, rel=0.01)


def test_towel_folded_in_half_shows_half_its_area():
    pos, mesh = flat(0.5, 0.3, TABLE.height_m + 0.005, cells=20)
    u = mesh.rest_uv[:, 0]
    folded = pos.copy()
    folded[u > 0, 0] = -u[u > 0]  # mirror the +u half onto the -u half ...
    folded[u > 0, 2] += 0.005  # ... 5 mm higher
    assert visible_area_m2(folded, mesh.faces, TABLE) == pytest.approx(0.075, rel=0.01)


def test_tablecloth_covers_the_whole_table():
    pos, mesh = flat(2.4, 1.45, TABLE.height_m, cells=48)
    view = render_top_view(pos, mesh.faces, TABLE)
    assert view.table_coverage == 1.0
    assert view.visible_area_m2 == pytest.approx(2.4 * 1.45, rel=1e-3)


def test_cloth_on_the_floor_is_hidden_by_the_table():
    pos, mesh = flat(0.5, 0.3, 0.001)  # entirely under the 1.2 × 0.7 m top
    view = render_top_view(pos, mesh.faces, TABLE)
    assert view.visible_area_m2 == 0.0
    assert view.table_coverage == 0.0
    # without the table it is seen in full
    assert visible_area_m2(pos, mesh.faces, None) == pytest.approx(0.15, rel=0.01)


def test_cloth_on_the_floor_beside_the_table_is_partly_seen():
    # x from 0.45 to 0.95 m: the 0.35 m beyond the table edge at x = 0.6 are visible
    pos, mesh = flat(0.5, 0.3, 0.001, shift=(0.7, 0.1))
    view = render_top_view(pos, mesh.faces, TABLE)
    assert view.visible_area_m2 == pytest.approx(0.35 * 0.3, rel=0.01)
    assert view.table_coverage == 0.0
    below = np.all(view.image[view.cloth_mask] == TopViewCfg().cloth_below_bgr, axis=-1)
    assert below.all()


def test_image_shape_and_orientation():
    cfg = TopViewCfg(metres_per_pixel=0.01, margin_m=0.1)
    pos, mesh = flat(0.2, 0.1, TABLE.height_m + 0.005, shift=(0.3, 0.2))
    view = render_top_view(pos, mesh.faces, TABLE, cfg)
    # bounds are the table (the towel lies inside it) plus 0.1 m: 1.4 × 0.9 m at 1 cm
    assert view.image.shape == (90, 140, 3)
    assert view.image.dtype == np.uint8
    assert view.cloth_mask.shape == view.table_mask.shape == (90, 140)
    assert view.origin_xy == pytest.approx((-0.7, 0.45))
    col, row = view.world_to_pixel(np.array([0.3, 0.2]))
    assert (col, row) == pytest.approx((100.0, 25.0))
    # +y is up: the towel at y = 0.2 is in the upper half, at x = 0.3 in the right half
    rows, cols = np.nonzero(view.cloth_mask)
    assert rows.max() < 45 and cols.min() > 70
    assert view.cloth_mask[25, 100] and not view.cloth_mask[65, 100]
    assert view.table_mask.sum() == 120 * 70


def test_png_is_written(tmp_path):
    pos, mesh = flat(0.5, 0.3, TABLE.height_m + 0.005)
    view = render_top_view(pos, mesh.faces, TABLE)
    out = save_png(view, tmp_path / "sub" / "top.png")
    assert out.is_file() and out.stat().st_size > 0


def test_bad_inputs_are_refused():
    pos, mesh = flat(0.5, 0.3, TABLE.height_m)
    with pytest.raises(ConfigError):
        render_top_view(pos[:, :2], mesh.faces, TABLE)
    with pytest.raises(ConfigError):
        render_top_view(pos, mesh.faces + len(pos), TABLE)
    with pytest.raises(ConfigError):
        TopViewCfg(metres_per_pixel=0.0)
    with pytest.raises(ConfigError):
        TopViewCfg(cloth_bgr=(0, 0, 300))


def test_a_3000_triangle_tablecloth_renders_fast():
    pos, mesh = flat(2.4, 1.45, TABLE.height_m, cells=50)  # 3000 triangles, 1250 × 775 px
    render_top_view(pos, mesh.faces, TABLE)  # warm-up
    start = time.perf_counter()
    render_top_view(pos, mesh.faces, TABLE)
    assert time.perf_counter() - start < 0.5  # about 0.04 s measured
