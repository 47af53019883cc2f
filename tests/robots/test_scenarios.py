"""The robot scenarios against physical truths (slow: minutes on a laptop CPU)."""

import numpy as np
import pytest

from clothlab.robots.scenarios import StretchStripCfg, stretch_strip


@pytest.mark.slow
def test_stretch_strip_tension_is_equal_and_opposite_and_grows_with_the_stretch():
    along = []
    for stretch in (0.005, 0.01, 0.02):
        s, _ = stretch_strip("panda-pair", cfg=StretchStripCfg(stretch_m=stretch))
        axis = np.asarray(s["pull_axis"])
        left = float(np.dot(s["arms"]["left"]["ft_force_world_mean_N"], axis))
        right = float(np.dot(s["arms"]["right"]["ft_force_world_mean_N"], axis))
        assert left > 0 > right  # each hand is pulled towards the other
        assert left == pytest.approx(-right, rel=0.10)
        assert left > 100 * 0.03  # far above the sensor noise (0.03 N)
        vertical = (
            s["arms"]["left"]["ft_force_world_mean_N"][2]
            + s["arms"]["right"]["ft_force_world_mean_N"][2]
        )
        assert -vertical == pytest.approx(s["cloth_weight_N"], rel=0.10)
        # the Panda's way: the force estimated back from the (noisy) joint torques agrees
        for arm in s["arms"].values():
            est, ft = (
                np.asarray(arm["ee_force_estimate_world_mean_N"]),
                np.asarray(arm["ft_force_world_mean_N"]),
            )
            assert np.abs(est - ft).max() < 0.01 * np.abs(ft).max() + 0.05
        along.append(left)
    assert along[0] < along[1] < along[2]
