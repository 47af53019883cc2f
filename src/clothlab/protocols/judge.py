"""Scoring a trial from its recording alone: phases, measurements, quality, time and forces.

Pure functions of a :class:`~clothlab.platform.recording.Recording` (its events, snapshots, series
and meta), so ``protocol report`` recomputes every score sheet from the stored recordings.

Rules (SPEC §3, with the simulator's exact observables):

- **Grasp phases.** GR1 is made when at least one hand holds cloth at the end of the phase; GR2
  when two do. It is *held* if at least as many hands still hold cloth when the segment's MAN
  phase starts (a grasp lost on the way fails it), or, where the trial stopped before MAN (a
  failed GR2), at the end of the segment's last phase: a GR1 made and kept succeeds although
  the GR2 after it failed, as in the paper's Table C.2.
- **Fold (Task 2).** After MAN, opposite corners must lie together: fold 1 succeeds when the four
  corners pair up across a fold line (along the length or the width) with each pair closer than
  ``corner_tolerance_m``; fold 2 when all four corners lie together; fold 3 when they still do and
  the area halved again (``A_f / A_i`` within ``area_ratio_band``).
- **Areas.** ``A_f`` is the top-view area after the fold. ``A_i`` is the area of the spread towel
  (its rest shape) for the first fold — a towel that starts in the robots' hands or crumpled has
  no meaningful area before it is spread — and the previous fold's ``A_f`` for the later ones.
- **Spreading (Task 1).** MAN succeeds when every table edge has cloth hanging over it (all six
  drops measurable) and the cloth covers the table top (``coverage_min``); the drops h1…h6 feed
  the paper's quality formulas.
- **Dressing (Task 3).** MAN succeeds when, at its end, the neck ring encloses the head's axis
  and every vertex is below the head's cut plane (:mod:`clothlab.protocols.dressed`). A robot
  touching the head (a ``head_collision`` event) fails every phase. The head's contact force
  (min/avg/max of its norm during MAN) is the sub-task's measurement, a dressing-safety figure
  beyond the benchmark; the end-effector forces are the Panda's joint-torque estimate.
- **Time.** From the segment's first robot motion to the end of its MAN phase.
- **Forces.** Per robot, the norms of its wrist force readings (world axes) during MAN, over the
  samples with a valid reading (``force_converged``: the solve converged, or nothing was held,
  and the sensor's filter holds nothing of earlier unconverged solves); the fraction used is
  kept. A robot that held the cloth in MAN without one valid reading while holding gets no
  figures, and a note says so: its samples with nothing held read zero, not the cloth.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.errors import RecordingError
from clothlab.protocols.results import (
    ForceStats,
    SegmentResult,
    TrialResult,
    only_successful,
    resolve_phases,
)
from clothlab.protocols.tasks import get_protocol

_PAIRINGS = (
    (("-u-v", "-u+v"), ("+u-v", "+u+v")),  # the width folded in half
    (("-u-v", "+u-v"), ("-u+v", "+u+v")),  # the length folded in half
)


@dataclass(frozen=True)
class JudgeCfg:
    """Tolerances of the success tests."""

    corner_tolerance_m: float = 0.04
    """Two corners "lie together" when closer than this [m]."""
    area_ratio_band: tuple[float, float] = (0.35, 0.65)
    """Fold 3: ``A_f / A_i`` must fall in this band [-]."""
    coverage_min: float = 0.98
    """Task 1: fraction of the table top the spread cloth must cover [-]."""
    corner_inset_m: float = 0.05
    """Task 1: h1 and h3 are measured this far from the front edge's ends towards its middle:
    at the very corner a draped cloth hangs in a diagonal fold, longer than its skirt [m]."""


def phase_events(rec) -> dict[tuple[int, str], dict]:
    """(segment, phase) → its ``phase_start`` and ``phase_end`` events, by kind."""
    out: dict[tuple[int, str], dict] = {}
    for e in rec.events:
        if e.kind in ("phase_start", "phase_end"):
            key = (int(e.detail["segment"]), e.detail["phase"])
            out.setdefault(key, {})[e.kind] = e
    return out


def snapshot_at(rec, time_s: float) -> np.ndarray:
    """The cloth snapshot taken at (or just after) ``time_s``."""
    t = rec.snapshots_time_s
    if not len(t):
        raise RecordingError("the recording has no cloth snapshots")
    i = int(np.clip(np.searchsorted(t, time_s - 1e-12), 0, len(t) - 1))
    return np.asarray(rec.snapshots_positions[i], dtype=float)


def _holding(event) -> int:
    return sum(1 for n in event.detail.get("holding", {}).values() if n > 0)


def _raw_phases(phases, events, seg: int, rec) -> dict[str, bool | None]:
    """GR1/GR2: the grasp was made, still held when MAN began, and not lost during MAN.

    A hand that slips (loses the cloth) during MAN takes its grasp with it; the release a
    strategy ends MAN with is not a loss.
    """
    raw: dict[str, bool | None] = {}
    man = events.get((seg, "MAN"), {})
    man_start = man.get("phase_start")
    if man_start is not None:
        held = _holding(man_start)
    else:  # the segment stopped before MAN: a grasp made is held if it lasted to its last phase
        ends = [ev["phase_end"] for (s, _), ev in events.items() if s == seg and "phase_end" in ev]
        held = _holding(max(ends, key=lambda e: e.time_s)) if ends else 0
    if man_start is not None:
        t1 = man["phase_end"].time_s if "phase_end" in man else float("inf")
        lost = {e.detail["member"] for e in rec.events
                if e.kind == "slip" and man_start.time_s <= e.time_s <= t1}  # fmt: skip
        held -= len(lost)
    for need, p in ((1, "GR1"), (2, "GR2")):
        end = events.get((seg, p), {}).get("phase_end")
        if p in phases and end is not None:
            raw[p] = _holding(end) >= need and held >= need
    return raw


def _forces(rec, t0: float, t1: float, members, series: str = "ft_force_world",
            pause: bool = False):  # fmt: skip
    """Per robot, force-norm statistics over the MAN samples whose force solve converged.

    ``series`` names the recorded force (``<series>_<member>``). With ``pause`` (Task 3, whose
    sheet pauses the forces while re-grasping), samples while a robot holds nothing do not
    count for that robot.
    """
    t = rec.series["time_s"]
    inside = (t >= t0) & (t <= t1)
    ok = np.asarray(rec.series.get("force_converged", np.ones_like(t, dtype=bool)), dtype=bool)
    used = inside & ok
    out, notes = {}, []
    fraction = float(used.sum() / max(inside.sum(), 1))
    if inside.any() and fraction < 1.0:
        notes.append(f"forces from the {fraction * 100:.0f} % of MAN samples with a valid "
                     "reading (a converged solve, or nothing held)")  # fmt: skip
    for m in members:
        key = f"{series}_{m}"
        held = _holds(rec, m, t)
        if (inside & held).any() and not (used & held).any():
            # only samples with nothing held are left: their zeros are not the held cloth's
            notes.append(f"{m}: no valid force reading while it held the cloth")
            continue
        mine = used & held if pause else used
        if key in rec.series and mine.any():
            norm = np.linalg.norm(rec.series[key][mine], axis=1)
            out[m] = ForceStats(float(norm.min()), float(norm.mean()), float(norm.max()), fraction)
    return out, notes


def _holds(rec, member: str, t: np.ndarray) -> np.ndarray:
    """Per sample, whether ``member``'s gripper held cloth (from its close/open events)."""
    held = np.ones_like(t, dtype=bool)
    kinds = ("close", "open", "slip")
    mine = [e for e in rec.events if e.kind in kinds and e.detail.get("member") == member]
    changes = [(e.time_s, e.kind == "close" and bool(e.detail.get("captured"))) for e in mine]
    if not changes:
        return held
    state = np.zeros_like(t, dtype=bool)
    first, closes = changes[0]
    state[t < first] = not closes  # a first open or slip: it held from the start (a pre-grasp)
    for (t0, on), (t1, _) in zip(changes, [*changes[1:], (np.inf, False)], strict=True):
        state[(t >= t0) & (t < t1)] = on
    return state


def _head_force(rec, t0: float, t1: float) -> dict[str, float | None]:
    """Min, mean and max of the head's contact force norm during MAN [N] (None if unrecorded)."""
    t = rec.series["time_s"]
    ok = np.asarray(rec.series.get("force_converged", np.ones_like(t, dtype=bool)), dtype=bool)
    inside = (t >= t0) & (t <= t1) & ok
    if "head_force_world" not in rec.series or not inside.any():
        return {"head_force_min_N": None, "head_force_avg_N": None, "head_force_max_N": None}
    norm = np.linalg.norm(rec.series["head_force_world"][inside], axis=1)
    return {"head_force_min_N": float(norm.min()), "head_force_avg_N": float(norm.mean()),
            "head_force_max_N": float(norm.max())}  # fmt: skip


def _dressed(pos, meta) -> tuple[bool, str]:
    """Task 3: the head through the neck ring and the shirt below the head's top part."""
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.dressed import dressing_state

    place = HeadPlacementCfg.from_dict(meta["head"])
    cut = place.planes(meta["table"]["height_m"])["cut"]
    state = dressing_state(pos, meta["neck_ring"], place.xy_m, cut)
    return state.dressed, state.note()


def _corner_gaps(pos: np.ndarray, corners: dict[str, int]) -> list[float]:
    """Per pairing, the larger of its two corner-pair distances [m]."""
    return [
        max(float(np.linalg.norm(pos[corners[a]] - pos[corners[b]])) for a, b in pairing)
        for pairing in _PAIRINGS
    ]


def _fold_ok(seg: int, pos, corners, ratio, cfg: JudgeCfg) -> tuple[bool, str]:
    tol = cfg.corner_tolerance_m
    gaps = _corner_gaps(pos, corners)
    if seg == 0:
        ok = min(gaps) <= tol
        return ok, f"corner pairs {min(gaps) * 100:.1f} cm apart (tolerance {tol * 100:.0f} cm)"
    spread = max(gaps)
    ok = spread <= tol
    if seg == 2:
        lo, hi = cfg.area_ratio_band
        ok = ok and lo <= ratio <= hi
    return ok, f"corners within {spread * 100:.1f} cm, area ratio {ratio:.2f}"


def judge_trial(rec, cfg: JudgeCfg | None = None) -> TrialResult:
    """Score one trial's recording (its meta names the task, start, strategy, seed)."""
    from clothlab.cloth.measure.topview import visible_area_m2

    cfg = cfg or JudgeCfg()
    meta = rec.meta
    spec = get_protocol(meta["task"])
    events = phase_events(rec)
    corners, faces = meta["corners"], rec.final["faces"]
    members = meta["members"]
    segments, raws = [], []
    area_prev = float(meta["cloth_area_m2"])
    n_segments = spec.folds
    existing = [spec.phases(meta["start"], i) for i in range(n_segments)]
    for seg in range(n_segments):
        raw = _raw_phases(existing[seg], events, seg, rec)
        man = events.get((seg, "MAN"), {})
        meas, note, forces, time_s, quality = {}, [], {}, None, None
        if "phase_end" in man:
            t0, t1 = man["phase_start"].time_s, man["phase_end"].time_s
            pos = snapshot_at(rec, t1)
            forces, force_notes = _forces(rec, t0, t1, members, spec.force_series,
                                          pause=spec.task == 3)  # fmt: skip
            note.extend(force_notes)
            seg_t0 = _seg_t0(events, seg)
            moves = [e.time_s for e in rec.events if e.kind == "move" and e.time_s >= seg_t0]
            time_s = (t1 - min(moves)) if moves else None
            if spec.task == 2:
                area = visible_area_m2(pos, faces, None)
                ratio = area / area_prev
                meas = {"area_before_m2": area_prev, "area_after_m2": area}
                ok, why = _fold_ok(seg, pos, corners, ratio, cfg)
                raw["MAN"] = ok
                note.append(why)
                quality = {"fold_error_percent": 200.0 * abs(ratio - 0.5)}
                area_prev = area
            elif spec.task == 3:
                raw["MAN"], why = _dressed(pos, meta)
                meas = _head_force(rec, t0, t1)
                note.append(why)
            else:
                raw["MAN"], meas, quality, why = _spread(pos, faces, meta, cfg)
                note.append(why)
        else:
            note.append("MAN not reached")
        note.extend(_strategy_notes(rec, seg))
        hits = [e for e in rec.events if e.kind == "head_collision"]
        if hits:  # a robot touching the head fails every phase (protocol)
            raw = {p: False for p in existing[seg]}
            note.append(f"the {hits[0].detail.get('member', '?')} robot touched the head at "
                        f"t = {hits[0].time_s:.2f} s: every phase fails")  # fmt: skip
        raws.append(raw)
        segments.append((meas, quality, time_s, forces, tuple(note)))
    resolved = resolve_phases(existing, raws)
    out = []
    for phases, (meas, quality, time_s, forces, note) in zip(resolved, segments, strict=True):
        seg = SegmentResult(phases=phases, measurements=meas, quality=quality, time_s=time_s,
                            forces=forces, notes=note)  # fmt: skip
        out.append(only_successful(seg))
    return TrialResult(
        task=spec.name, object_name=meta["object"], start=meta["start"],
        strategy=meta["strategy"], trial=int(meta["trial"]), seed=int(meta["seed"]),
        segments=tuple(out), planned_grasps=meta.get("planned_grasps", {}),
        wall_time_s=float(meta.get("wall_time_s", 0.0)),
        sim_time_s=float(meta.get("sim_time_s", 0.0)),
    )  # fmt: skip


def _strategy_notes(rec, seg: int) -> list[str]:
    """What happened to a segment's grasps (an empty close, an unreachable pose, an error)."""
    out = []
    for (s, phase), ev in phase_events(rec).items():
        if s != seg or "phase_start" not in ev:
            continue
        t0 = ev["phase_start"].time_s
        t1 = ev["phase_end"].time_s if "phase_end" in ev else float("inf")
        for e in rec.events:
            if e.kind == "close" and not e.detail.get("captured") and t0 <= e.time_s <= t1:
                out.append(f"in {phase}: the {e.detail['member']} gripper caught nothing")
    for e in rec.events:
        if e.kind in ("unreachable", "strategy_error") and e.detail.get("segment", seg) == seg:
            where = f" in {e.detail['phase']}" if "phase" in e.detail else ""
            out.append(f"{e.kind.replace('_', ' ')}{where}: {str(e.detail.get('error', ''))[:160]}")
    return out


def _seg_t0(events, seg: int) -> float:
    starts = [v["phase_start"].time_s for (s, _), v in events.items()
              if s == seg and "phase_start" in v]  # fmt: skip
    return min(starts) if starts else 0.0


def _spread(pos, faces, meta, cfg: JudgeCfg):
    """Task 1: success, drops, quality errors and a note from the spread cloth."""
    from clothlab.cloth.measure.drops import drop_lengths
    from clothlab.cloth.measure.topview import table_coverage
    from clothlab.platform.table import TableCfg
    from clothlab.protocols.quality import tablecloth_errors

    table = TableCfg(**meta["table"])
    drops = drop_lengths(pos, faces, table, corner_inset_m=cfg.corner_inset_m)
    coverage = table_coverage(pos, faces, table)
    meas = {k: (None if v is None else float(v)) for k, v in drops.items()}
    ok = coverage >= cfg.coverage_min and all(v is not None for v in meas.values())
    quality = None
    if ok:
        e = tablecloth_errors(meas, table.length_m, table.width_m, *meta["cloth_size_m"])
        quality = {"rotation": e.rotation, "length": e.length, "width": e.width}
    return ok, meas, quality, f"table covered {coverage * 100:.1f} %"
