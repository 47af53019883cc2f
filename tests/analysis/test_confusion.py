import numpy as np
import pytest
from PIL import Image

from clothlab.analysis.confusion import check_confusion, plot_confusion, row_percent
from clothlab.errors import ConfigError


def test_row_percent_by_hand():
    pct = row_percent([[18, 2, 0], [3, 15, 2], [0, 0, 0]])
    np.testing.assert_allclose(pct[0], [90.0, 10.0, 0.0])
    np.testing.assert_allclose(pct[1], [15.0, 75.0, 10.0])
    assert np.isnan(pct[2]).all()  # a class with no test examples


def test_bad_matrices_are_refused():
    with pytest.raises(ConfigError, match=r"2 classes .* need \(2, 2\)"):
        check_confusion([[1, 2, 3], [4, 5, 6]], ["woven", "knitted"])
    with pytest.raises(ConfigError, match="≥ 0"):
        check_confusion([[1, -1], [0, 2]], ["woven", "knitted"])
    with pytest.raises(ConfigError, match="at least one class"):
        check_confusion(np.zeros((0, 0)), [])


def test_plot_writes_a_png(tmp_path):
    path = plot_confusion([[40, 0], [5, 35]], ["woven", "knitted"], tmp_path / "c" / "m.png", "t")
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size[0] > 200 and im.size[1] > 200
