"""Quality functions of SPEC §4, checked against the real baseline's filled Task 1 sheet."""

import math

import numpy as np
import pytest

from clothlab.cloth.measure import drop_lengths
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg
from clothlab.protocols.quality import (
    DROP_NAMES,
    TableclothErrors,
    fold_error_percent,
    tablecloth_errors,
    tablecloth_errors_sheet_formula,
)

# baseline sheet row: table 120 × 70 cm, cloth 240 × 145 cm, drops in cm
SIZES = (1.20, 0.70, 2.40, 1.45)
BASELINE_H = [0.42, 0.385, 0.35, 0.63, 0.37, 0.55]


def test_baseline_row_with_the_sheet_formula():
    e = tablecloth_errors_sheet_formula(BASELINE_H, *SIZES)
    # (atan(42 − 35) / 120) / (π/4) = 1.4289 / 120 / 0.7854
    assert 100 * e.rotation == pytest.approx(1.516, abs=5e-3)
    assert round(100 * e.rotation, 2) == 1.52
    assert round(100 * e.length, 2) == 6.67  # |55 − 63| / 120
    assert round(100 * e.width, 2) == 2.00  # |38.5 − 37| / 75


def test_baseline_row_with_the_paper_formula():
    e = tablecloth_errors(dict(zip(DROP_NAMES, BASELINE_H, strict=True)), *SIZES)
    # atan(7 / 120) / (π/4) = 0.058268 / 0.785398
    assert e.rotation == pytest.approx(0.074190, abs=1e-5)
    assert e.length == pytest.approx(8 / 120)
    assert e.width == pytest.approx(1.5 / 75)
    assert e.as_percent()["rotation"] == pytest.approx(7.419, abs=1e-3)


def test_centred_unrotated_cloth_has_no_error():
    h = [0.375, 0.375, 0.375, 0.6, 0.375, 0.6]
    assert tablecloth_errors(h, *SIZES) == TableclothErrors(0.0, 0.0, 0.0)
    assert tablecloth_errors_sheet_formula(h, *SIZES) == TableclothErrors(0.0, 0.0, 0.0)


def test_rotated_cloth_formulas_differ():
    # a 3° rotation: h1 − h3 = t_l tan 3°, so the paper's error is 3° / 45° exactly
    d = 1.20 * math.tan(math.radians(3.0))
    h = [0.4, 0.4 - d / 2, 0.4 - d, 0.6, 0.4 - d / 2, 0.6]
    paper = tablecloth_errors(h, *SIZES)
    sheet = tablecloth_errors_sheet_formula(h, *SIZES)
    assert paper.rotation == pytest.approx(3.0 / 45.0)
    # sheet: atan(6.289 cm) / 120 cm / (π/4) = 1.41312 / 94.2478
    assert sheet.rotation == pytest.approx(math.atan(100 * d) / 120 / (math.pi / 4))
    assert sheet.rotation == pytest.approx(0.014994, abs=1e-5)
    # mirrored rotation: the paper's error is unsigned, the sheet's changes sign
    h_mirror = [h[2], h[1], h[0], *h[3:]]
    assert tablecloth_errors(h_mirror, *SIZES).rotation == pytest.approx(paper.rotation)
    assert tablecloth_errors_sheet_formula(h_mirror, *SIZES).rotation == pytest.approx(
        -sheet.rotation
    )


def test_fold_error():
    assert fold_error_percent(0.5, 0.26) == pytest.approx(4.0)
    assert fold_error_percent(0.5, 0.25) == pytest.approx(0.0)
    assert fold_error_percent(0.15, 0.15) == pytest.approx(100.0)


@pytest.mark.parametrize(
    "h",
    [
        [0.4, 0.4, 0.4, 0.6, 0.4],  # five values
        [0.4, None, 0.4, 0.6, 0.4, 0.6],
        {"h1": 0.4, "h2": 0.4, "h3": 0.4, "h4": 0.6, "h5": 0.4},
        {"h1": 0.4, "h2": 0.4, "h3": None, "h4": 0.6, "h5": 0.4, "h6": 0.6},
        [0.4, 0.4, -0.01, 0.6, 0.4, 0.6],
    ],
)
def test_bad_drops_are_refused(h):
    with pytest.raises(ConfigError):
        tablecloth_errors(h, *SIZES)


def test_cloth_not_larger_than_the_table_is_refused():
    h = [0.0] * 6
    with pytest.raises(ConfigError):
        tablecloth_errors(h, 1.2, 0.7, 1.2, 1.45)
    with pytest.raises(ConfigError):
        tablecloth_errors_sheet_formula(h, 1.2, 0.7, 2.4, 0.6)


def test_bad_areas_are_refused():
    with pytest.raises(ConfigError):
        fold_error_percent(0.0, 0.1)
    with pytest.raises(ConfigError):
        fold_error_percent(0.1, -0.1)


def test_measured_drops_of_a_rotated_cloth_give_its_angle():
    # planar 2.4 × 1.45 m cloth rotated 2° on the 1.2 × 0.7 m table: h1 − h3 = t_l tan 2°
    table = TableCfg()
    mesh = rectangle_mesh(2.4, 1.45, 48)
    a = math.radians(2.0)
    xy = mesh.rest_uv @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    pos = np.c_[xy, np.full(len(xy), table.height_m)]
    e = tablecloth_errors(drop_lengths(pos, mesh.faces, table), *SIZES)
    assert e.rotation == pytest.approx(2.0 / 45.0, abs=1e-6)
    assert e.length == pytest.approx(0.0, abs=1e-9) and e.width == pytest.approx(0.0, abs=1e-9)
