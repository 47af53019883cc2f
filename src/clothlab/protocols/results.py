"""What one trial scored: phase successes, measurements, quality, time and forces per segment.

The phase rules of the benchmark (SPEC §3) live in :func:`resolve_phases`:

- phases run in the order GR1, GR2, MAN; a phase that failed fails every later one — across
  segments too (a towel that was not folded once is not folded twice);
- when MAN succeeds, the grasp phases before it count as successes;
- a phase the start configuration does not have is ``None`` (blank on the sheet);
- time, quality and forces belong to successful segments only; a failed segment keeps its
  measurements (they show what happened) but no time or quality.

Everything here is plain data with ``to_dict``/``from_dict``, so ``score_sheet.json`` holds it
verbatim and ``protocol report`` rebuilds it from the recordings.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from clothlab.protocols.tasks import PHASES


@dataclass(frozen=True)
class ForceStats:
    """Norms of one robot's end-effector force during a MAN phase [N]."""

    min_N: float
    avg_N: float
    max_N: float
    converged_fraction: float = 1.0
    """Fraction of the MAN samples the statistics use: those whose force solve converged [-]."""

    def to_dict(self) -> dict[str, float]:
        """Plain-data form."""
        return {"min_N": self.min_N, "avg_N": self.avg_N, "max_N": self.max_N,
                "converged_fraction": self.converged_fraction}  # fmt: skip


@dataclass(frozen=True)
class SegmentResult:
    """One scored manipulation segment (the spreading, or one fold)."""

    phases: dict[str, int | None]
    """GR1, GR2, MAN → 1 (success), 0 (failure) or None (the phase does not exist)."""
    measurements: dict[str, float | None] = field(default_factory=dict)
    """Drops h1…h6 [m] or ``area_before_m2``/``area_after_m2`` [m²]; None where not measurable."""
    quality: dict[str, float] | None = None
    """Quality functions (fractions; the fold error in percent) — successful segments only."""
    time_s: float | None = None
    """Execution time [s] — successful segments only."""
    forces: dict[str, ForceStats] = field(default_factory=dict)
    """Robot member → its force statistics during MAN (empty if MAN never ran)."""
    notes: tuple[str, ...] = ()
    """Why a phase failed, in words (shown on the report)."""

    @property
    def success(self) -> bool:
        """Whether the segment's MAN phase succeeded."""
        return self.phases.get("MAN") == 1

    def force_stats(self) -> ForceStats | None:
        """The sheet's single triple: min, mean and max over every robot's force norms.

        The mean is the mean of the robots' means (each robot's MAN phase has the same samples).
        """
        if not self.forces:
            return None
        f = list(self.forces.values())
        return ForceStats(
            min(s.min_N for s in f),
            sum(s.avg_N for s in f) / len(f),
            max(s.max_N for s in f),
            min(s.converged_fraction for s in f),
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (``score_sheet.json``)."""
        stats = self.force_stats()
        return {
            "phases": dict(self.phases),
            "success": self.success,
            "measurements": dict(self.measurements),
            "quality": None if self.quality is None else dict(self.quality),
            "time_s": self.time_s,
            "forces": {k: v.to_dict() for k, v in self.forces.items()},
            "force_stats": None if stats is None else stats.to_dict(),
            "notes": list(self.notes),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SegmentResult:
        """Inverse of :meth:`to_dict`."""
        return cls(
            phases=dict(d["phases"]),
            measurements=dict(d.get("measurements", {})),
            quality=None if d.get("quality") is None else dict(d["quality"]),
            time_s=d.get("time_s"),
            forces={k: ForceStats(**v) for k, v in d.get("forces", {}).items()},
            notes=tuple(d.get("notes", ())),
        )


@dataclass(frozen=True)
class TrialResult:
    """One trial of a sub-task: its identity and its scored segments."""

    task: str
    object_name: str
    start: str
    strategy: str
    trial: int
    """Trial number, 1-based as on the sheet."""
    seed: int
    """The trial's seed (from the run's seed and the trial number)."""
    segments: tuple[SegmentResult, ...]
    planned_grasps: dict[str, list[float]] = field(default_factory=dict)
    """Planned grasping points by label: fractions ``(a, b)`` of the cloth's length and width from
    its ``-u-v`` corner."""
    wall_time_s: float = 0.0
    """Wall-clock time the trial took [s]."""
    sim_time_s: float = 0.0
    """Simulated time of the trial [s]."""

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (``score_sheet.json``, ``result.json``)."""
        return {
            "task": self.task, "object": self.object_name, "start": self.start,
            "strategy": self.strategy, "trial": self.trial, "seed": self.seed,
            "segments": [s.to_dict() for s in self.segments],
            "planned_grasps": {k: list(v) for k, v in self.planned_grasps.items()},
            "wall_time_s": self.wall_time_s, "sim_time_s": self.sim_time_s,
        }  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrialResult:
        """Inverse of :meth:`to_dict`."""
        return cls(
            task=d["task"], object_name=d["object"], start=d["start"], strategy=d["strategy"],
            trial=int(d["trial"]), seed=int(d["seed"]),
            segments=tuple(SegmentResult.from_dict(s) for s in d["segments"]),
            planned_grasps={k: list(v) for k, v in d.get("planned_grasps", {}).items()},
            wall_time_s=float(d.get("wall_time_s", 0.0)),
            sim_time_s=float(d.get("sim_time_s", 0.0)),
        )  # fmt: skip


def resolve_phases(
    existing: list[tuple[str, ...]], raw: list[dict[str, bool | None]]
) -> list[dict[str, int | None]]:
    """Apply the benchmark's phase rules to raw per-segment outcomes.

    Args:
        existing: Per segment, the phases it has (``ProtocolSpec.phases``).
        raw: Per segment, phase → what was observed: True (made and held), False (failed) or
            None (not reached). Missing phases count as not reached.

    Returns:
        Per segment, every phase of :data:`PHASES` → 1, 0 or None (the phase does not exist).
    """
    out, failed = [], False
    for phases, seen in zip(existing, raw, strict=True):
        row: dict[str, int | None] = {p: None for p in PHASES}
        man = not failed and seen.get("MAN") is True
        for p in PHASES:
            if p not in phases:
                continue
            ok = man or (not failed and seen.get(p) is True)
            row[p] = int(ok)
            failed = failed or not ok
        out.append(row)
    return out


def only_successful(segment: SegmentResult) -> SegmentResult:
    """Drop time, quality and forces from a segment whose MAN failed (SPEC §3)."""
    if segment.success:
        return segment
    return replace(segment, time_s=None, quality=None)
