"""What the baselines see: cloth pixels of the top view in world coordinates."""

import numpy as np

from clothlab.protocols.baselines.vision import (
    cloth_points,
    extreme_cloth_point,
    far_edge_y,
    nearest_cloth_point,
)
from clothlab.protocols.strategy import Observation


def _view(x0, x1, y0, y1, mpp=0.01, origin=(-1.0, 1.0), shape=(200, 200)):
    """A top view with a blue cloth rectangle [x0, x1] × [y0, y1] on a grey table."""
    img = np.full((*shape, 3), 128, dtype=np.uint8)
    cols = np.arange(shape[1])
    rows = np.arange(shape[0])
    xs, ys = origin[0] + (cols + 0.5) * mpp, origin[1] - (rows + 0.5) * mpp
    inside = ((ys >= y0) & (ys <= y1))[:, None] & ((xs >= x0) & (xs <= x1))[None, :]
    img[inside] = (200, 80, 40)  # BGR: blue well above red
    return Observation(0.0, img, mpp, origin, {}, {}, {})


def test_cloth_pixels_map_to_the_world():
    obs = _view(-0.2, 0.3, -0.1, 0.4)
    pts = cloth_points(obs)
    assert np.isclose(pts[:, 0].min(), -0.195) and np.isclose(pts[:, 0].max(), 0.295)
    assert np.isclose(pts[:, 1].min(), -0.095) and np.isclose(pts[:, 1].max(), 0.395)
    np.testing.assert_allclose(extreme_cloth_point(obs, (1.0, 0.0)), (0.295, pts[0, 1]))
    np.testing.assert_allclose(nearest_cloth_point(obs, (-0.9, -0.9)), (-0.195, -0.095))
    assert np.isclose(far_edge_y(obs, 0.0, 0.0), 0.395)
    assert far_edge_y(obs, 0.6, 0.0) is None  # no cloth in that column


def test_nothing_seen_gives_none():
    obs = _view(5.0, 6.0, 5.0, 6.0)
    assert nearest_cloth_point(obs, (0.0, 0.0)) is None
    assert extreme_cloth_point(obs, (0.0, 1.0)) is None
