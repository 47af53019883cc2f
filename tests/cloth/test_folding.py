import numpy as np
import pytest

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.mesh import rectangle_mesh


def _flat(length=1.0, width=0.5, cells=40):
    mesh = rectangle_mesh(length, width, cells)
    return mesh, np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]


def test_one_fold_halves_the_footprint_and_keeps_lengths_away_from_the_crease():
    mesh, p = _flat()
    f = fold_over_line(p, np.zeros(2), np.array([1.0, 0.0]), gap_m=0.01)
    assert f[:, 0].max() <= 0.01 + 1e-12  # the crease bulges by at most the gap
    assert sorted(set(np.round(f[:, 2], 6))) == [0.0, 0.01]
    e = mesh.edges()
    far = np.abs(p[e, 0]).min(axis=1) > 0.03  # edges away from the crease are mapped rigidly
    l0 = np.linalg.norm(p[e[far, 0]] - p[e[far, 1]], axis=1)
    l1 = np.linalg.norm(f[e[far, 0]] - f[e[far, 1]], axis=1)
    np.testing.assert_allclose(l1, l0, rtol=1e-9)


def test_two_folds_make_four_ordered_layers_a_quarter_of_the_size():
    _, p = _flat()
    f = fold_over_line(p, np.zeros(2), np.array([1.0, 0.0]), gap_m=0.01)
    f = fold_over_line(f, np.zeros(2), np.array([0.0, 1.0]), gap_m=0.01)
    away = (np.abs(p[:, 0]) > 0.05) & (np.abs(p[:, 1]) > 0.05)  # crease vertices lie on arcs
    assert sorted(set(np.round(f[away, 2], 6))) == [0.0, 0.01, 0.02, 0.03]
    assert f[:, 2].min() == 0.0 and f[:, 2].max() == pytest.approx(0.03)
    assert f[:, 0].min() == pytest.approx(-0.5) and f[:, 1].min() == pytest.approx(-0.25)
    # the bottom layer wraps outermost in the second fold: the corner folded only then lies on
    # top, the corner folded twice under it, the one never moved at the bottom; all stacked
    corner = {(su, sv): np.argmax(su * p[:, 0] + sv * p[:, 1]) for su in (-1, 1) for sv in (-1, 1)}
    assert [f[corner[c], 2] for c in [(-1, 1), (1, 1), (1, -1), (-1, -1)]] == pytest.approx(
        [0.03, 0.02, 0.01, 0.0]
    )
    for c in corner.values():  # each crease uses up π × its radius of material
        np.testing.assert_allclose(f[c, :2], [-0.5, -0.25], atol=np.pi * 0.015 + 1e-9)
