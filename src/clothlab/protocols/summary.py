"""The score sheet's summary of a sub-task (SPEC §5), computed from its trials.

Per segment (the spreading, or each fold): the success rate of every phase the start has, over
all trials; the mean of each quality function over the trials whose MAN succeeded; the mean and
variance of the execution time and of the force minimum, mean and maximum over successful trials.
Variances are sample variances (``n − 1``, the spreadsheet's ``VAR``); with fewer than two
successful trials they are ``None``, as are means over no trial.
"""

from __future__ import annotations

from statistics import mean, variance
from typing import Any

from clothlab.protocols.results import TrialResult
from clothlab.protocols.tasks import PHASES, ProtocolSpec


def _mean_var(values: list[float]) -> dict[str, float | None]:
    return {
        "mean": mean(values) if values else None,
        "var": variance(values) if len(values) > 1 else None,
        "n": len(values),
    }


def segment_summary(trials: list[TrialResult], index: int) -> dict[str, Any]:
    """Summary of segment ``index`` over ``trials``."""
    segs = [t.segments[index] for t in trials if len(t.segments) > index]
    rates = {}
    for p in PHASES:
        marks = [s.phases.get(p) for s in segs if s.phases.get(p) is not None]
        rates[p] = sum(marks) / len(marks) if marks else None
    ok = [s for s in segs if s.success]
    quality_keys = list(dict.fromkeys(k for s in ok for k in (s.quality or {})))  # first seen
    quality = {k: _mean_var([s.quality[k] for s in ok if k in (s.quality or {})])["mean"]
               for k in quality_keys}  # fmt: skip
    stats = [s.force_stats() for s in ok if s.force_stats() is not None]
    return {
        "trials": len(segs),
        "success_rate": rates,
        "quality_mean": quality,
        "time_s": _mean_var([s.time_s for s in ok if s.time_s is not None]),
        "force_min_N": _mean_var([f.min_N for f in stats]),
        "force_avg_N": _mean_var([f.avg_N for f in stats]),
        "force_max_N": _mean_var([f.max_N for f in stats]),
    }


def summary(
    spec: ProtocolSpec,
    trials: list[TrialResult],
    assumptions: frozenset[str],
    new_assumptions: tuple[str, ...],
    start: str | None = None,
) -> dict[str, Any]:
    """The sub-task summary: one entry per segment, plus the assumptions used."""
    segments = max((len(t.segments) for t in trials), default=0)
    start = start or (trials[0].start if trials else spec.starts[0])
    listed = spec.assumptions_for(start)
    return {
        "trials": len(trials),
        "segments": [segment_summary(trials, i) for i in range(segments)],
        "assumptions_used": [a.key for a in listed if a.key in assumptions],
        "assumptions_count": f"{sum(a.key in assumptions for a in listed)}/{len(listed)}",
        "new_assumptions": list(new_assumptions),
    }
