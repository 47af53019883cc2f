"""Slip in the cloth world: a pinch whose friction bound is below its real load lets go."""

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.resolution import get_resolution
from clothlab.platform.grasp import in_plane, slip_bound_n
from clothlab.platform.scene import SceneCfg
from clothlab.protocols.setup import build_trial


def _held_towel():
    scene = SceneCfg(cloth=get_object("towel-small"), resolution=get_resolution("coarse"),
                     team="panda-pair-wide")  # fmt: skip
    ep, _ = build_trial(scene, "pg2", 0, np.random.default_rng(0))
    eq = ep.last_eq
    assert eq is not None and eq.converged
    loads = {p: in_plane(eq.forces_N[h.anchor_name], h.tool_pose()[1]) for p, h in ep.hands.items()}
    return ep, loads


# The held towel's converged readings are not constant over the 0.3 s: measured sample by sample
# (2026-12-23, coarse), the left hand's in-plane load ranged from 0.93 to 1.29 times its first
# value, single readings jumping by a quarter (the inertia term of a towel still settling). A
# bound 1.25 times the first load was crossed at 0.662 s and the pinch rightly slipped, so the
# no-slip case sits at 1.5 times.
@pytest.mark.parametrize("ratio", [0.8, 1.5])
def test_a_pinch_slips_exactly_when_its_load_exceeds_mu_times_grip(ratio):
    ep, loads = _held_towel()
    weight = ep.world.cloth_mass_kg * ep.world.cfg.gravity_m_s2
    assert sum(loads.values()) > weight  # each corner: half the weight plus the edge tension
    hand = ep.hands["left"]
    grip = ratio * loads["left"] / (2 * hand.spec.gripper.pad_friction)  # bound = ratio × load
    hand.set_grip(grip)
    assert hand.bound_n == pytest.approx(ratio * loads["left"])
    assert hand.bound_n == pytest.approx(slip_bound_n(hand.spec.gripper, grip))
    ep.wait(0.3)
    slipped = [e for e in ep.rec.events if e.kind == "slip"]
    if ratio < 1.0:
        assert [e.detail["member"] for e in slipped] == ["left"]
        assert hand.vertices.size == 0  # the grasp is lost
        assert ep.hands["right"].vertices.size > 0  # the other hand still holds the towel
    else:
        assert not slipped and hand.vertices.size > 0


def test_a_loose_sliding_pinch_slips_and_catches_the_cloth_again():
    ep, loads = _held_towel()
    hand = ep.hands["left"]
    hand.set_grip(0.8 * loads["left"] / (2 * hand.spec.gripper.pad_friction), slip="slide")
    ep.wait(0.3)
    slipped = [e for e in ep.rec.events if e.kind == "slip" and e.detail["member"] == "left"]
    # it let go under its load, caught what lay between its pads on the next frame, and let go
    # again: the corner slides out of a loose pinch step by step (in release mode: one slip)
    assert len(slipped) >= 2
