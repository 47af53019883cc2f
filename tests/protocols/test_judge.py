"""Scoring from a recording alone, against hand-built cloth states (exact geometry)."""

import dataclasses

import numpy as np
import pytest

from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.platform.recording import Recording
from clothlab.platform.table import TableCfg
from clothlab.protocols.judge import JudgeCfg, judge_trial

L, W, TOP = 0.5, 0.3, 0.73


def _recording(folded: np.ndarray, start="pg2", grasps=None, man=True) -> Recording:
    mesh = rectangle_mesh(L, W, 10)
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, TOP + 0.004)]
    rec = Recording(meta={
        "task": "towel", "object": "towel-small", "start": start, "strategy": "test",
        "trial": 1, "seed": 7, "members": ["left", "right"], "corners": dict(mesh.corners),
        "cloth_area_m2": L * W, "cloth_size_m": [L, W], "table": dataclasses.asdict(TableCfg()),
        "planned_grasps": {},
    })  # fmt: skip
    t = 0.0
    for phase in grasps or ():
        rec.add_event(t, "phase_start", phase=phase, segment=0, holding={"left": 1})
        t += 1.0
        rec.add_event(t, "phase_end", phase=phase, segment=0, holding=grasps[phase])
    rec.add_snapshot(t, flat)
    if not man:  # the strategy stopped after its grasps
        rec.final = {"positions": flat, "faces": mesh.faces, "rest_uv": mesh.rest_uv}
        return rec.finish()
    rec.add_event(t, "phase_start", phase="MAN", segment=0, holding={"left": 1, "right": 1})
    rec.add_event(t + 0.5, "move", members=["left", "right"], duration_s=2.0)
    for k in range(11):  # wrist forces: left 3 N constant, right ramps 0 → 10 N
        tk = t + 0.5 * k
        rec.add_sample(tk, ft_force_world_left=np.array([0.0, 3.0, 0.0]),
                       ft_force_world_right=np.array([0.0, 0.0, -1.0 * k]))  # fmt: skip
    rec.add_snapshot(t + 5.0, folded)
    rec.add_event(t + 5.0, "phase_end", phase="MAN", segment=0, holding={"left": 0, "right": 0})
    rec.final = {"positions": folded, "faces": mesh.faces, "rest_uv": mesh.rest_uv}
    return rec.finish()


def _folded(shift_m=0.0):
    mesh = rectangle_mesh(L, W, 10)
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, TOP + 0.004)]
    out = fold_over_line(flat, np.array([0.0, shift_m]), np.array([0.0, -1.0]), 0.008)
    return out


def test_a_fold_in_half_succeeds_with_its_area_time_and_forces():
    r = judge_trial(_recording(_folded()))
    seg = r.segments[0]
    assert seg.phases == {"GR1": None, "GR2": None, "MAN": 1}
    assert seg.measurements["area_before_m2"] == pytest.approx(L * W)
    assert seg.measurements["area_after_m2"] == pytest.approx(L * W / 2, rel=0.03)
    assert seg.quality["fold_error_percent"] < 3.0
    assert seg.time_s == pytest.approx(4.5)  # first motion 0.5 s after MAN began
    assert seg.forces["left"].min_N == pytest.approx(3.0) and seg.forces["left"].max_N == 3.0
    assert seg.forces["right"].min_N == 0.0 and seg.forces["right"].max_N == pytest.approx(10.0)
    assert seg.forces["right"].avg_N == pytest.approx(5.0)
    assert [s.phases["MAN"] for s in r.segments[1:]] == [0, 0]  # folds 2 and 3 never ran


def test_a_fold_off_the_middle_leaves_corners_apart_and_fails():
    seg = judge_trial(_recording(_folded(shift_m=0.04))).segments[0]  # corners ~7 cm apart
    assert seg.phases["MAN"] == 0 and seg.time_s is None and seg.quality is None
    gap_cm = float(seg.notes[0].split()[2])
    assert 5.0 < gap_cm < 9.0
    loose = judge_trial(_recording(_folded(0.04)), JudgeCfg(corner_tolerance_m=0.09))
    assert loose.segments[0].phases["MAN"] == 1  # the tolerance is what decides


def test_a_grasp_not_made_fails_it_and_everything_after():
    grasps = {"GR1": {"left": 3}, "GR2": {"left": 3, "right": 0}}
    seg = judge_trial(_recording(_folded(0.04), start="ft", grasps=grasps)).segments[0]
    assert seg.phases == {"GR1": 1, "GR2": 0, "MAN": 0}  # the second hand never held cloth


def test_a_first_grasp_kept_counts_when_the_second_fails_and_man_never_starts():
    grasps = {"GR1": {"left": 3}, "GR2": {"left": 3, "right": 0}}
    seg = judge_trial(_recording(_folded(), start="ft", grasps=grasps, man=False)).segments[0]
    assert seg.phases == {"GR1": 1, "GR2": 0, "MAN": 0}  # as the paper's ft rows: GR1 > GR2
    lost = {"GR1": {"left": 3}, "GR2": {"left": 0, "right": 0}}  # dropped on the way
    seg = judge_trial(_recording(_folded(), start="ft", grasps=lost, man=False)).segments[0]
    assert seg.phases == {"GR1": 0, "GR2": 0, "MAN": 0}


def test_a_successful_fold_counts_its_grasps_as_made():
    grasps = {"GR1": {"left": 3}, "GR2": {"left": 3, "right": 0}}
    seg = judge_trial(_recording(_folded(), start="ft", grasps=grasps)).segments[0]
    assert seg.phases == {"GR1": 1, "GR2": 1, "MAN": 1}  # the benchmark's rule


def test_an_empty_close_is_noted_in_its_phase():
    mesh = rectangle_mesh(L, W, 10)
    flat = np.c_[mesh.rest_uv, np.full(mesh.vertex_count, TOP + 0.004)]
    rec = _recording(flat, start="ft", grasps={"GR1": {"left": 0}})
    rec.add_event(0.5, "close", member="left", captured=0)
    seg = judge_trial(rec).segments[0]
    assert "in GR1: the left gripper caught nothing" in seg.notes
    assert seg.phases["GR1"] == 0


def test_a_grasp_lost_during_man_fails_it():
    grasps = {"GR1": {"left": 3}, "GR2": {"left": 3, "right": 3}}
    rec = _recording(_folded(0.04), start="ft", grasps=grasps)  # a failed fold, grasps held
    assert judge_trial(rec).segments[0].phases == {"GR1": 1, "GR2": 1, "MAN": 0}
    rec.add_event(2.5, "slip", member="right", bound_n=5.0)  # during MAN
    assert judge_trial(rec).segments[0].phases == {"GR1": 1, "GR2": 0, "MAN": 0}


def _held_then_released(valid) -> Recording:
    """MAN from 0 to 5 s; both hands hold 40 N and 2 N until they open at 3 s, then read zero;
    ``valid(t)`` says which samples have a valid reading."""
    mesh = rectangle_mesh(L, W, 10)
    folded = _folded()
    rec = Recording(meta={
        "task": "towel", "object": "towel-small", "start": "pg2", "strategy": "test",
        "trial": 1, "seed": 7, "members": ["left", "right"], "corners": dict(mesh.corners),
        "cloth_area_m2": L * W, "cloth_size_m": [L, W], "table": dataclasses.asdict(TableCfg()),
        "planned_grasps": {},
    })  # fmt: skip
    rec.add_snapshot(0.0, folded)
    rec.add_event(0.0, "phase_start", phase="MAN", segment=0, holding={"left": 1, "right": 1})
    rec.add_event(0.5, "move", members=["left", "right"], duration_s=2.0)
    rec.add_event(3.0, "open", member="left")
    rec.add_event(3.0, "open", member="right")
    for k in range(11):
        tk, held = 0.5 * k, 0.5 * k < 3.0
        rec.add_sample(tk, ft_force_world_left=np.array([0.0, 0.0, 40.0 if held else 0.0]),
                       ft_force_world_right=np.array([0.0, 0.0, -2.0 if held else 0.0]),
                       force_converged=bool(valid(tk)))  # fmt: skip
    rec.add_snapshot(5.0, folded)
    rec.add_event(5.0, "phase_end", phase="MAN", segment=0, holding={"left": 0, "right": 0})
    rec.final = {"positions": folded, "faces": mesh.faces, "rest_uv": mesh.rest_uv}
    return rec.finish()


def test_robots_without_a_valid_reading_while_they_held_get_no_force_figures():
    """Measured on the coarse tablecloth trial: no solve converged while the cloth was held, so
    only the samples after the release counted, and the figures were those of empty hands."""
    seg = judge_trial(_held_then_released(lambda t: t >= 3.0)).segments[0]
    assert seg.forces == {}
    notes = " ".join(seg.notes)
    assert "left: no valid force reading while it held the cloth" in notes
    assert "right: no valid force reading while it held the cloth" in notes
    assert "45 % of MAN samples with a valid reading" in notes
    # one valid sample while holding is enough: the zeros after the release count with it
    seg = judge_trial(_held_then_released(lambda t: t >= 3.0 or t == 1.0)).segments[0]
    assert seg.forces["left"].max_N == pytest.approx(40.0) and seg.forces["left"].min_N == 0.0
    assert "no valid force reading" not in " ".join(seg.notes)
