"""The published real-robot baselines (Paper C, Table C.2; SPEC §5), for every report's comparison.

Rates are fractions; quality errors are fractions (Task 1: rotation, length, width) or percent
(Task 2 fold error, as the benchmark writes it; the Task 2 row is the first fold — the only one the
paper reports); times in seconds; forces in newtons. ``None``
means the paper reports no value (the phase does not exist, or the figure was not measured).
"""

from __future__ import annotations

from typing import Any

_T1_PG2 = {"rotation": 0.0144, "length": 0.0823, "width": 0.1767}
_T1_PG1 = {"rotation": 0.0161, "length": 0.0750, "width": 0.46}


def _row(man, gr2=None, gr1=None, quality=None, time_s=None, forces=None) -> dict[str, Any]:
    return {
        "success_rate": {"MAN": man, "GR2": gr2, "GR1": gr1},
        "quality": quality,
        "time_s": time_s,
        "force_N": None
        if forces is None
        else dict(zip(("min", "avg", "max"), forces, strict=True)),
    }


#: (task, object code, start) → the published row. Task 1 has no object code ("").
PUBLISHED: dict[tuple[int, str, str], dict[str, Any]] = {
    (1, "", "pg2"): _row(0.8, quality=_T1_PG2, time_s=18.28),
    (1, "", "pg1"): _row(0.6, gr2=0.8, quality=_T1_PG1, time_s=72.24),
    (1, "", "cr"): _row(0.0, gr2=0.0),
    (1, "", "fd"): _row(0.0, gr2=0.0),
    (2, "[bt]", "pg2"): _row(0.8, quality={"fold_error_percent": 2.77}, time_s=24.35),
    (3, "[sh]", "pg2"): _row(1.0, time_s=29.30, forces=(0.54, 3.02, 7.29)),
    (3, "[sh]", "pg1"): _row(1.0, time_s=65.48, forces=(0.49, 3.89, 9.34)),
    (3, "[sh]", "cr"): _row(0.4, 0.8, 0.8, time_s=138.50, forces=(0.41, 3.25, 6.43)),
    (3, "[sh]", "ft"): _row(0.0, 0.6, 0.8),
    (3, "[sh]", "fd"): _row(0.0, 0.2, 0.6),
    (3, "[bh]", "pg2"): _row(1.0, time_s=30.76, forces=(0.38, 2.94, 7.46)),
    (3, "[bh]", "pg1"): _row(0.8, time_s=66.98, forces=(0.94, 4.76, 9.88)),
    (3, "[bh]", "cr"): _row(0.2, 0.6, 0.6, time_s=127.4, forces=(0.39, 4.32, 8.15)),
    (3, "[bh]", "ft"): _row(0.0, 0.8, 1.0),
    (3, "[bh]", "fd"): _row(0.0, 0.2, 0.4),
}


def published_row(task: int, code: str, start: str) -> dict[str, Any] | None:
    """The published row for a sub-task, or None where the paper reports none."""
    return PUBLISHED.get((task, code, start))
