"""Reach tests: TeamMotion.reachable agrees with plan and moves nothing."""

import numpy as np
import pytest

from clothlab.errors import UnreachableError
from clothlab.robots.ik import IKSolver
from clothlab.robots.mjcf import build_team_model
from clothlab.robots.motion import TeamMotion, grasp_pose


@pytest.fixture(scope="module")
def dressing_motion():
    model = build_team_model("panda-pair-dressing")
    return model, TeamMotion(model, IKSolver(model))


def test_reachable_agrees_with_plan_and_moves_nothing(dressing_motion):
    model, motion = dressing_motion
    base = np.asarray(model.members["left"].cfg.base_xyz_m, dtype=float)
    near = grasp_pose(model, "left", base + np.array([0.0, 0.45, 0.10]))  # in front of the base
    far = grasp_pose(model, "left", base + np.array([0.0, 1.40, 0.0]))  # beyond a Panda's 0.86 m
    before = motion.qpos.copy()
    assert motion.reachable({"left": near})
    assert not motion.reachable({"left": far})
    np.testing.assert_array_equal(motion.qpos, before)
    with pytest.raises(UnreachableError):
        motion.plan({"left": far})
    assert motion.plan({"left": near}) > 0.0
