"""The wrist sensor's readings: what an invalid (unconverged) wrench leaves in its filter."""

import numpy as np
import pytest

from clothlab.platform.sensors import SensorFT, SensorFTCfg


def _after_invalid(cfg: SensorFTCfg, n_bad: int = 5, n_zero: int = 20):
    sensor = SensorFT(cfg, np.random.default_rng(0))
    bad = np.r_[0.0, 0.0, 1100.0, 0.0, 0.0, 0.0]  # an unconverged solve's wrench
    for k in range(n_bad):
        sensor.read(bad, valid=False)
        delayed = k < round(cfg.delay_s * cfg.rate_hz)  # the delay line still gives its zeros
        assert sensor.last_valid == delayed
    out = []
    for _ in range(n_zero):  # released: the true wrench is zero, and a reading again
        f = np.linalg.norm(sensor.read(np.zeros(6))[:3])
        out.append((f, sensor.last_valid))
    return out


def test_readings_after_an_invalid_wrench_stay_invalid_until_the_filter_forgot_it():
    """Measured on the coarse tablecloth trial: 1100 N decayed through 313, 89, 25, 7 N after
    the release, and those samples counted as readings."""
    out = _after_invalid(SensorFTCfg())
    first = next(k for k, (_, ok) in enumerate(out) if ok)
    assert 5 <= first <= 12  # (1 - α)^k of 1100 N under the 0.03 N noise: k ≈ 9
    assert all(f > 0.1 for f, _ in out[: first - 1])  # what was excluded was not noise
    assert all(f < 0.2 and ok for f, ok in out[first:])  # what counts is the empty hand


def test_the_validity_travels_with_the_delay_and_without_a_filter():
    delay = SensorFTCfg(delay_s=0.003)
    out = _after_invalid(delay)
    undelayed = _after_invalid(SensorFTCfg())
    first = [next(k for k, (_, ok) in enumerate(o) if ok) for o in (out, undelayed)]
    assert first[0] == first[1] + 3
    plain = _after_invalid(SensorFTCfg(lowpass_hz=None))
    assert plain[0][1] and plain[0][0] == pytest.approx(0.0, abs=0.2)


def test_valid_wrenches_always_give_valid_readings():
    sensor = SensorFT(SensorFTCfg(), np.random.default_rng(1))
    for k in range(50):
        sensor.read(np.r_[0.0, 0.0, 10.0 * np.sin(k), 0.0, 0.0, 0.0])
        assert sensor.last_valid
