"""The simulated towel and its pick-and-place primitive (Newton VBD on the CPU, ~20 s)."""

import numpy as np
import pytest

from clothlab.analysis.lsr.folding import FoldAction, FoldTaskCfg, format_fold_state
from clothlab.analysis.lsr.folding_pairs import run_episode
from clothlab.analysis.lsr.folding_sim import FoldSim

FAST = FoldTaskCfg(travel_s=0.6, settle_s=0.3)


@pytest.fixture(scope="module")
def sim():
    return FoldSim(FAST)


def test_fold_then_unfold_a_corner(sim):
    rng = np.random.default_rng(0)
    assert format_fold_state(sim.state()) == "flat"
    done = sim.do(FoldAction("fold", "BR"), rng)
    assert done.grasped >= 1 and not done.top_layer
    assert format_fold_state(sim.state()) == "BR"
    tip = sim.positions()[sim.corners["BR"]]
    assert np.linalg.norm(tip[:2] - FAST.target_xy("BR")) < 0.02
    assert tip[2] > sim.table_z + 0.003  # on top of the lower layer, not through it
    done = sim.do(FoldAction("unfold", "BR"), rng)
    assert done.top_layer and done.grasped >= 1
    assert format_fold_state(sim.state()) == "flat"
    assert sim.world.check() is None


def test_a_pick_beside_the_cloth_grasps_nothing_and_changes_nothing(sim):
    before = sim.positions().copy()
    done = sim.execute(np.array([0.19, 0.19]), np.array([0.0, 0.0]), top_layer=False)
    assert done.grasped == 0
    assert np.array_equal(sim.positions(), before)


def test_an_episode_records_every_step():
    ep = run_episode((FAST, 2, 7, "cpu"))
    assert ep["positions"].shape[0] == len(ep["states"]) == len(ep["actions"]) + 1 == 3
    assert ep["states"][0] == "flat" and ep["states"][1] != "flat"
    first = ep["actions"][0]
    assert first["kind"] == "fold" and first["h"] == 0 and first["grasped"] >= 1
