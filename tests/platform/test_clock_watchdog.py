import numpy as np
import pytest

from clothlab.errors import ConfigError
from clothlab.platform.clock import ClockCfg
from clothlab.platform.table import TableCfg
from clothlab.platform.watchdog import WatchdogCfg, check_state


def test_clock_substeps_and_frames():
    c = ClockCfg(1000.0, 4000.0)
    assert (c.substeps_per_frame, c.ticks_per_frame, c.frame_dt_s) == (4, 1, 1e-3)
    c = ClockCfg(1000.0, 500.0)
    assert (c.substeps_per_frame, c.ticks_per_frame, c.frame_dt_s) == (1, 2, 2e-3)
    with pytest.raises(ConfigError, match="integer multiples"):
        ClockCfg(1000.0, 600.0)


def _healthy(n=10):
    q = np.zeros((n, 3))
    q[:, 0] = np.linspace(-0.3, 0.3, n)
    q[:, 2] = 0.74
    return q, np.zeros((n, 3))


@pytest.mark.parametrize(
    ("spoil", "reason"),
    [
        (lambda q, v: q.__setitem__((0, 0), np.nan), "non-finite"),
        (lambda q, v: v.__setitem__((1, 2), 40.0), "exploding"),
        (lambda q, v: q.__setitem__((2, 2), -0.2), "penetration"),
        (lambda q, v: q.__setitem__((3, 2), 0.4), "penetration"),  # inside the table box
    ],
)
def test_watchdog_reasons(spoil, reason):
    q, v = _healthy()
    cfg, table = WatchdogCfg(), TableCfg()
    assert check_state(q, v, 0.0, cfg, table) is None
    spoil(q, v)
    assert check_state(q, v, 0.0, cfg, table) == reason


def test_watchdog_time_limit():
    q, v = _healthy()
    assert check_state(q, v, 61.0, WatchdogCfg(time_limit_s=60.0), None) == "time-limit"


def test_table_ranges():
    with pytest.raises(ConfigError, match=r"table height must lie in \[0.72, 0.75\]"):
        TableCfg(height_m=0.9)
    assert TableCfg(height_m=0.9, enforce_protocol_ranges=False).height_m == 0.9
