"""The force-solve schedule: full rate, doubling back-off on failure, up to a cap."""

from itertools import pairwise

import pytest

from clothlab.errors import ConfigError
from clothlab.robots.solve_schedule import BACKOFF_MAX_S, SolveSchedule


def _run(schedule: SolveSchedule, frames: int, converged) -> list[int]:
    """The frames that solve, with ``converged(frame)`` telling each solve's outcome."""
    solved = []
    for f in range(frames):
        if schedule.due(f):
            solved.append(f)
            schedule.solved(f, converged(f))
    return solved


def test_full_rate_while_converging():
    s = SolveSchedule.from_rates(frame_dt_s=0.002, solve_rate_hz=100.0, backoff_max_s=0.2)
    assert s.every == 5 and s.backoff_max == 100
    assert _run(s, 30, lambda f: True) == [0, 5, 10, 15, 20, 25]


def test_failures_double_the_wait_up_to_the_cap_and_a_success_restores_the_rate():
    s = SolveSchedule(every=5, backoff_max=40)
    solved = _run(s, 300, lambda f: f >= 200)
    gaps = [b - a for a, b in pairwise(solved)]
    # 10, 20, 40, then capped at 40 until the first converged solve (at or after frame 200)
    assert gaps[:5] == [10, 20, 40, 40, 40]
    first_ok = next(f for f in solved if f >= 200)
    after = [b - a for a, b in pairwise(solved) if a >= first_ok]
    assert after and set(after) == {5}


def test_the_default_cap_is_a_second_of_frames():
    s = SolveSchedule.from_rates(frame_dt_s=0.002, solve_rate_hz=100.0, backoff_max_s=BACKOFF_MAX_S)
    assert BACKOFF_MAX_S == 1.0 and s.backoff_max == 500


def test_a_cap_below_the_rate_is_the_rate_and_bad_rates_are_refused():
    assert SolveSchedule(every=5, backoff_max=2).backoff_max == 5
    with pytest.raises(ConfigError):
        SolveSchedule.from_rates(0.002, 0.0, 0.2)
    with pytest.raises(ConfigError):
        SolveSchedule(every=0, backoff_max=10)
