"""The wrist force/torque sensor: the converged wrench of the cloth on the hand.

It is reported as a real 6-axis sensor reports it (rate, delay, bias, noise, low-pass filter,
saturation).

Validity: a reading is only as good as the wrenches its filter has seen. A sample whose true
wrench is not a reading (an unconverged force solve) is passed as ``valid=False``; the filter
keeps a bound on what such inputs still contribute to its output (exact for the first-order
filter: their weights decay by ``1 − α`` a sample), and a reading counts as valid
(:attr:`SensorFT.last_valid`) only once that bound is within the force noise. Measured on the
coarse tablecloth trial before this existed: the 1100 N of an unconverged solve decayed through
313, 89, 25, 7 N in the samples after the release, and those samples counted as readings.

Sign convention: the reading is the force and torque the cloth exerts on the hand, about the
sensor frame's origin, in the sensor frame; the hand's own weight is tared out, as after a
zeroing with the gripper empty. A hand holding a hanging towel therefore reads a force pointing
down in the world (its share of the towel's weight).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.validate import require_non_negative, require_positive


@dataclass(frozen=True)
class SensorFTCfg:
    """A small optical 6-axis F/T sensor (defaults of the order of an OptoForce/Robotiq FT 300)."""

    rate_hz: float = 1000.0
    """Sample rate [Hz]."""
    delay_s: float = 0.0
    """Transport delay [s] (rounded to whole samples)."""
    force_noise_std_n: float = 0.03
    """White noise on each force axis [N]."""
    torque_noise_std_nm: float = 0.002
    """White noise on each torque axis [N·m]."""
    force_bias_n: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Constant offset of the force axes [N]."""
    torque_bias_nm: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Constant offset of the torque axes [N·m]."""
    lowpass_hz: float | None = 200.0
    """First-order low-pass cut-off [Hz], ``None`` for none."""
    force_range_n: float = 300.0
    """Saturation of each force axis [N]."""
    torque_range_nm: float = 30.0
    """Saturation of each torque axis [N·m]."""

    def __post_init__(self) -> None:
        require_positive("sensor rate", self.rate_hz, "Hz")
        require_non_negative("sensor delay", self.delay_s, "s")
        require_non_negative("force noise", self.force_noise_std_n, "N")
        require_non_negative("torque noise", self.torque_noise_std_nm, "N·m")
        if self.lowpass_hz is not None:
            require_positive("low-pass cut-off", self.lowpass_hz, "Hz")
        require_positive("force range", self.force_range_n, "N")
        require_positive("torque range", self.torque_range_nm, "N·m")


class SensorFT:
    """Turns true wrenches into sensor readings.

    Args:
        cfg: Sensor model.
        rng: Random generator of the trial (noise).
    """

    def __init__(self, cfg: SensorFTCfg, rng: np.random.Generator):
        self.cfg, self.rng = cfg, rng
        self._filtered: np.ndarray | None = None
        self._tainted = 0.0  # bound on the filtered force from invalid inputs [N]
        self._queue: list[tuple[np.ndarray, float]] = []
        self.last_valid = True
        """Whether the last reading is free of invalid inputs, within the force noise."""
        c = cfg  # per-sample constants, computed once
        self._alpha = (
            None if c.lowpass_hz is None else 1.0 - np.exp(-2.0 * np.pi * c.lowpass_hz / c.rate_hz)
        )
        self._delay = round(c.delay_s * c.rate_hz)
        self._bias = np.concatenate((c.force_bias_n, c.torque_bias_nm)).astype(float)
        self._lim = np.repeat([c.force_range_n, c.torque_range_nm], 3).astype(float)

    def read(self, true_wrench: np.ndarray, valid: bool = True) -> np.ndarray:
        """One sample: ``(6,)`` force [N] and torque [N·m] in the sensor frame.

        Args:
            true_wrench: The wrench of the cloth on the hand in the sensor frame.
            valid: Whether ``true_wrench`` is a reading (a converged solve); see the module
                docstring for what an invalid one does to the readings after it.
        """
        c, alpha = self.cfg, self._alpha
        w = np.asarray(true_wrench, dtype=float)
        bad = 0.0 if valid else float(np.linalg.norm(w[:3]))
        if alpha is not None:
            first = self._filtered is None
            self._filtered = w if first else self._filtered + alpha * (w - self._filtered)
            self._tainted = bad if first else (1.0 - alpha) * self._tainted + alpha * bad
            w = self._filtered
        else:
            self._tainted = bad
        self._queue.append((w, self._tainted))
        delay = self._delay
        w, tainted = self._queue[0] if len(self._queue) > delay else (np.zeros(6), 0.0)
        if len(self._queue) > delay:
            self._queue.pop(0)
        self.last_valid = tainted <= max(c.force_noise_std_n, 1e-6)
        noise = np.concatenate(
            (
                self.rng.normal(0.0, c.force_noise_std_n, 3),
                self.rng.normal(0.0, c.torque_noise_std_nm, 3),
            )
        )
        out = w + noise + self._bias
        return np.clip(out, -self._lim, self._lim)


def wrench_on_hand(eq, group: str, sensor_p: np.ndarray, sensor_r: np.ndarray) -> np.ndarray:
    """``(6,)`` true wrench of the cloth on a hand, in its sensor frame.

    Args:
        eq: The converged equilibrium (:class:`clothlab.platform.equilibrium.Equilibrium`).
        group: The hand's held group in ``eq``.
        sensor_p: Sensor origin [m].
        sensor_r: Sensor rotation (world ← sensor).
    """
    if group not in eq.forces_N:
        return np.zeros(6)
    force = -eq.forces_N[group]  # the cloth on the hand: opposite of the hand on the cloth
    torque = -eq.torque_about(group, sensor_p)
    return np.r_[sensor_r.T @ force, sensor_r.T @ torque]
