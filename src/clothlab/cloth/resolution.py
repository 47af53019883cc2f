"""Resolution presets: how finely cloth is meshed and how often physics is stepped."""

from __future__ import annotations

import math
from dataclasses import dataclass

from clothlab.registry import lookup
from clothlab.validate import require_positive, require_range


@dataclass(frozen=True)
class ResolutionCfg:
    """Mesh and solver resolution.

    The cell size is ``cell_size_m`` unless that would put more than ``max_cells_along_length``
    cells along the cloth's length; then cells grow so that the count is capped (a tablecloth on
    the coarse preset has 10 cm cells, a small towel 4 cm).
    """

    name: str
    """Registry name."""
    cell_size_m: float
    """Target edge length of a mesh cell [m]."""
    max_cells_along_length: int
    """Cap on the cell count along the cloth's length [-]."""
    physics_rate_hz: float
    """Physics substep rate [Hz]; an integer multiple or divisor of the control rate."""
    iterations: int
    """VBD iterations per substep [-]."""

    def __post_init__(self) -> None:
        require_range(f"{self.name} cell size", self.cell_size_m, 1e-3, 0.5, "m")
        require_range(f"{self.name} max cells", self.max_cells_along_length, 1, 2000)
        require_positive(f"{self.name} physics rate", self.physics_rate_hz, "Hz")
        require_range(f"{self.name} iterations", self.iterations, 1, 1000)

    def cells_along_length(self, length_m: float) -> int:
        """Number of cells along a side of ``length_m`` metres under this preset."""
        return max(2, min(self.max_cells_along_length, math.ceil(length_m / self.cell_size_m)))


#: Presets: ``coarse`` for CPU tests and demos, ``default``, ``fine`` for the GPU.
RESOLUTIONS: dict[str, ResolutionCfg] = {
    r.name: r
    for r in (
        ResolutionCfg("coarse", 0.04, 24, 500.0, 5),
        ResolutionCfg("default", 0.02, 60, 1000.0, 10),
        ResolutionCfg("fine", 0.01, 240, 2000.0, 10),
    )
}


def get_resolution(name: str) -> ResolutionCfg:
    """Look up a resolution preset by name."""
    return lookup(RESOLUTIONS, name, "resolution preset")
