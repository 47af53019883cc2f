"""Drop lengths h1 … h6: planar, shifted, rotated and draped tablecloths, towels, long skirts.

The section of a planar (or piecewise planar, draped) cloth by a vertical plane is exact whatever
the mesh, so the expectations hold to round-off (1e-6 m allows for it).
"""

import math

import numpy as np
import pytest

from clothlab.cloth.measure import DROP_STATIONS, drop_lengths, drop_stations
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg

TABLE = TableCfg()  # 1.20 × 0.70 m, top at 0.73 m
HL, HW = 0.6, 0.35
CL, CW = 2.4, 1.45
TOL = 1e-6


def planar(length=CL, width=CW, cells=48, shift=(0.0, 0.0), angle=0.0, z=TABLE.height_m):
    mesh = rectangle_mesh(length, width, cells)
    c, s = math.cos(angle), math.sin(angle)
    xy = mesh.rest_uv @ np.array([[c, s], [-s, c]]) + np.asarray(shift)
    return np.c_[xy, np.full(len(xy), z)], mesh.faces


def draped(length=CL, width=CW, cells=96):
    """Top face on the table, skirts hanging straight down."""
    mesh = rectangle_mesh(length, width, cells)
    u, v = mesh.rest_uv.T
    x, y = np.clip(u, -HL, HL), np.clip(v, -HW, HW)
    z = TABLE.height_m - np.maximum(np.abs(u) - HL, 0) - np.maximum(np.abs(v) - HW, 0)
    return np.c_[x, y, z], mesh.faces


def assert_drops(h, expected):
    for name, value in expected.items():
        assert h[name] == pytest.approx(value, abs=TOL), name


def test_station_layout():
    st = {s.name: s for s in drop_stations(TABLE)}
    assert [s[0] for s in DROP_STATIONS] == ["h1", "h2", "h3", "h4", "h5", "h6"]
    assert st["h1"].point_xy == (-HL, -HW) and st["h1"].outward == (0.0, -1.0)
    assert st["h2"].point_xy == (0.0, -HW) and st["h3"].point_xy == (HL, -HW)
    assert st["h4"].point_xy == (-HL, 0.0) and st["h4"].outward == (-1.0, 0.0)
    assert st["h5"].point_xy == (0.0, HW) and st["h5"].outward == (0.0, 1.0)
    assert st["h6"].point_xy == (HL, 0.0) and st["h6"].outward == (1.0, 0.0)


def test_flat_centred_tablecloth_gives_the_overhangs():
    pos, faces = planar()
    h = drop_lengths(pos, faces, TABLE)
    assert_drops(h, {"h1": 0.375, "h2": 0.375, "h3": 0.375, "h4": 0.6, "h5": 0.375, "h6": 0.6})


def test_flat_shifted_tablecloth():
    # cloth spans x in [-1.1, 1.3], y in [-0.775, 0.675]
    pos, faces = planar(shift=(0.1, -0.05))
    h = drop_lengths(pos, faces, TABLE)
    assert_drops(h, {"h1": 0.425, "h2": 0.425, "h3": 0.425, "h4": 0.5, "h5": 0.325, "h6": 0.7})


def test_flat_rotated_tablecloth():
    # The front edge v = -c_w/2 rotated by θ is the line y = x tanθ − (c_w/2)/cosθ, so the
    # overhang at station x_s is (c_w/2)/cosθ − x_s tanθ − t_w/2; the short edges give
    # (c_l/2)/cosθ − t_l/2 at y = 0.
    theta = math.radians(3.0)
    pos, faces = planar(angle=theta)
    h = drop_lengths(pos, faces, TABLE)
    front = 0.5 * CW / math.cos(theta) - HW
    side = 0.5 * CL / math.cos(theta) - HL
    expected = {
        "h1": front + HL * math.tan(theta),
        "h2": front,
        "h3": front - HL * math.tan(theta),
        "h4": side,
        "h5": front,
        "h6": side,
    }
    assert_drops(h, expected)
    assert h["h1"] - h["h3"] == pytest.approx(1.2 * math.tan(theta), abs=TOL)


def test_draped_tablecloth_middle_stations():
    h = drop_lengths(*draped(), TABLE)
    assert_drops(h, {"h2": 0.375, "h4": 0.6, "h5": 0.375, "h6": 0.6})


def test_only_the_part_beyond_the_edge_is_counted():
    # 25 cells along 2.4 m (0.096 m): the vertex columns nearest the edge x = -0.6 are u = -0.528
    # (on the top) and u = -0.624 (x = -0.6, z = top - 0.024); the strip between them slants
    # over the table and is clipped away, the hanging part from u = -0.624 to -1.2 remains
    pos, faces = draped(cells=25)
    h = drop_lengths(pos, faces, TABLE)
    assert h["h4"] == pytest.approx(0.576, abs=TOL)
    assert h["h6"] == pytest.approx(0.576, abs=TOL)


def test_towel_on_the_table_hangs_nowhere():
    pos, faces = planar(0.5, 0.3, cells=20, z=TABLE.height_m + 0.005)
    assert drop_lengths(pos, faces, TABLE) == dict.fromkeys(("h1", "h2", "h3", "h4", "h5", "h6"))


def test_towel_on_the_floor_beyond_the_edge_does_not_hang():
    # lies on the floor 0.2 m in front of the table: crosses the h2 plane but not the edge
    pos, faces = planar(0.5, 0.3, cells=20, shift=(0.0, -0.7), z=0.0)
    assert drop_lengths(pos, faces, TABLE)["h2"] is None


def test_skirt_longer_than_the_table_height_is_measured_in_full():
    # 3.2 m long: 1.0 m skirts at the short edges, longer than the 0.73 m table height
    h = drop_lengths(*draped(length=3.2, cells=128), TABLE)
    assert_drops(h, {"h4": 1.0, "h6": 1.0, "h2": 0.375})


def test_cloth_slightly_above_the_edge_still_counts():
    pos, faces = planar(z=TABLE.height_m + 0.01)
    assert drop_lengths(pos, faces, TABLE)["h2"] == pytest.approx(0.375, abs=TOL)
    pos, faces = planar(z=TABLE.height_m + 0.05)
    assert drop_lengths(pos, faces, TABLE)["h2"] is None


def test_bad_state_is_refused():
    pos, faces = planar()
    with pytest.raises(ConfigError):
        drop_lengths(pos[:, :2], faces, TABLE)


def test_coarse_mesh_draped_over_the_edge_is_still_measured():
    """10 cm cells: the triangle edges cut the table edge's corner by several centimetres."""
    pos, faces = draped(cells=24)  # the coarse preset's tablecloth
    h = drop_lengths(pos, faces, TABLE)
    middle = {"h2": 0.375, "h4": 0.6, "h5": 0.375, "h6": 0.6}  # the corners hang diagonally
    for name, value in middle.items():  # the clipped coarse vertices lose up to one cell's sag
        assert h[name] is not None and h[name] == pytest.approx(value, abs=0.07), (name, h)
    assert drop_lengths(pos, faces, TABLE, edge_tolerance_m=0.01)["h2"] is None  # too strict
