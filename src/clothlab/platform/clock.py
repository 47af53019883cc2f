"""The control clock: sensor/control ticks and the physics substeps between them."""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.errors import ConfigError
from clothlab.validate import require_positive


@dataclass(frozen=True)
class ClockCfg:
    """A fixed control clock and a physics rate tied to it.

    Either the physics rate is an integer multiple of the control rate (several substeps per
    control tick) or the control rate is an integer multiple of the physics rate (a physics step
    spans several control ticks; sensors are then sampled from the held state, which is a
    legitimate model for quasi-static motions and is how the coarse preset runs).
    """

    control_rate_hz: float = 1000.0
    """Control and sensor rate [Hz] (1 kHz, as the wrist sensors of the textile experiment)."""
    physics_rate_hz: float = 1000.0
    """Physics substep rate [Hz]."""

    def __post_init__(self) -> None:
        require_positive("control rate", self.control_rate_hz, "Hz")
        require_positive("physics rate", self.physics_rate_hz, "Hz")
        hi, lo = (
            max(self.control_rate_hz, self.physics_rate_hz),
            min(self.control_rate_hz, self.physics_rate_hz),
        )
        ratio = hi / lo
        if abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(
                f"physics rate {self.physics_rate_hz:g} Hz and control rate "
                f"{self.control_rate_hz:g} Hz must be integer multiples of one another"
            )

    @property
    def control_dt_s(self) -> float:
        """Control period [s]."""
        return 1.0 / self.control_rate_hz

    @property
    def physics_dt_s(self) -> float:
        """Physics substep [s]."""
        return 1.0 / self.physics_rate_hz

    @property
    def substeps_per_frame(self) -> int:
        """Physics substeps per frame, the clock's basic step (see :attr:`frame_dt_s`)."""
        return max(1, round(self.physics_rate_hz / self.control_rate_hz))

    @property
    def ticks_per_frame(self) -> int:
        """Control ticks per frame (more than one when physics is slower than control)."""
        return max(1, round(self.control_rate_hz / self.physics_rate_hz))

    @property
    def frame_dt_s(self) -> float:
        """Duration of a frame [s]: one control tick, or one physics step if that is longer."""
        return max(self.control_dt_s, self.physics_dt_s)
