"""Task 3's success test on constructed shirt states: dressed, caught on top, beside."""

from __future__ import annotations

import numpy as np
import pytest

from clothlab.protocols.dressed import dressing_state, winding_number

AXIS = np.array([0.1, -0.05])
CUT = 0.90


def _ring(centre_xy, radius, z, n=24):
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.c_[
        centre_xy[0] + radius * np.cos(a), centre_xy[1] + radius * np.sin(a), np.full(n, z)
    ]


def _shirt(ring, body_top_z):
    """A ring plus a 'body' of vertices hanging from it down to 0.3 m below the cut plane."""
    body = ring.copy()
    body[:, 2] = body_top_z
    skirt = ring.copy()
    skirt[:, 2] = CUT - 0.3
    return np.vstack([ring, body, skirt]), list(range(len(ring)))


def test_winding_number_counts_turns_around_a_point():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert winding_number(square, (0.5, 0.5)) == 1
    assert winding_number(square[::-1], (0.5, 0.5)) == -1
    assert winding_number(square, (1.5, 0.5)) == 0


def test_a_shirt_over_the_head_and_below_its_top_part_is_dressed():
    pos, ring = _shirt(_ring(AXIS, 0.06, CUT - 0.05), CUT - 0.02)
    state = dressing_state(pos, ring, AXIS, CUT)
    assert state.dressed and state.label == "dressed"
    assert state.highest_above_cut_m == pytest.approx(-0.02)


def test_a_shirt_caught_on_top_of_the_head_is_not_dressed():
    pos, ring = _shirt(_ring(AXIS, 0.05, CUT + 0.06), CUT + 0.04)
    state = dressing_state(pos, ring, AXIS, CUT)
    assert state.encloses and not state.dressed and state.label == "on top"
    assert "+6.0 cm" in state.note()


def test_a_shirt_beside_the_head_is_not_dressed_even_when_low():
    pos, ring = _shirt(_ring(AXIS + np.array([0.2, 0.0]), 0.06, CUT - 0.05), CUT - 0.1)
    state = dressing_state(pos, ring, AXIS, CUT)
    assert not state.encloses and not state.dressed and state.label == "beside"
    # one vertex above the plane spoils an otherwise dressed state
    pos, ring = _shirt(_ring(AXIS, 0.06, CUT - 0.05), CUT - 0.02)
    pos[-1, 2] = CUT + 0.001
    assert not dressing_state(pos, ring, AXIS, CUT).dressed
