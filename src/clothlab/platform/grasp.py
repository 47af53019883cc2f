"""The grasp model: a pinch that holds the cloth between the pads, bounded by friction.

Closing a gripper captures the cloth vertices inside the pads' closing volume (a box in the tool
frame: the pads' width and length, and the closing gap). Captured vertices are held rigidly in
the tool frame (kinematic anchors that follow the hand every frame) — a pinch that does not
creep, unlike a frictional pinch in VBD (Newton issue #3943: its friction vanishes at zero slip).

The hold is bounded the way a real pinch is: the pads press with the grip force ``F_g`` from both
sides, so friction can carry at most ``2 μ F_g`` in the pad plane. The hold force is the converged
reaction of the captured vertices (:mod:`clothlab.platform.equilibrium`); when its in-plane part
exceeds the bound the grasp slips: in ``release`` mode the cloth is let go (a lost grasp), in
``slide`` mode it is let go and whatever lies between the pads is captured again on the next
frame, so an edge slides through a loosely closed gripper.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError
from clothlab.robots.spec import GripperSpec
from clothlab.validate import require_positive, require_range

SLIP_MODES = ("release", "slide")


@dataclass(frozen=True)
class GraspCfg:
    """Geometry and friction of a pinch grasp."""

    pad_half_width_m: float = 0.011
    """Half width of a pad across the fingers (tool x) [m] (stock Panda pad ≈ 2.2 cm)."""
    pad_half_length_m: float = 0.012
    """Half length of a pad along the fingers (tool z) [m]."""
    capture_half_gap_m: float = 0.012
    """Cloth within this distance of the closing plane (tool y = 0) is between the pads [m]."""
    slip: str = "release"
    """What a slip does: ``release`` (the grasp is lost) or ``slide`` (recapture next frame)."""

    def __post_init__(self) -> None:
        require_positive("pad half width", self.pad_half_width_m, "m")
        require_positive("pad half length", self.pad_half_length_m, "m")
        require_positive("capture half gap", self.capture_half_gap_m, "m")
        if self.slip not in SLIP_MODES:
            raise ConfigError(
                f"unknown slip mode {self.slip!r}; choose one of: {', '.join(SLIP_MODES)}"
            )

    @classmethod
    def flat(cls) -> GraspCfg:
        """Wide flat pads for textile strips (Paper D): 8.5 cm across, 2 cm along the strip."""
        return cls(pad_half_width_m=0.0425, pad_half_length_m=0.01, capture_half_gap_m=0.012)


def captured(
    positions: np.ndarray, tool_p: np.ndarray, tool_r: np.ndarray, cfg: GraspCfg
) -> np.ndarray:
    """Indices of vertices inside the closing volume of a tool pose (position, rotation)."""
    local = (positions - tool_p) @ tool_r  # world → tool coordinates
    inside = (
        (np.abs(local[:, 0]) <= cfg.pad_half_width_m)
        & (np.abs(local[:, 1]) <= cfg.capture_half_gap_m)
        & (np.abs(local[:, 2]) <= cfg.pad_half_length_m)
    )
    return np.flatnonzero(inside)


def slip_bound_n(gripper: GripperSpec, grip_force_n: float) -> float:
    """Largest in-plane hold force of a two-pad pinch, ``2 μ F_g`` [N]."""
    require_range("grip force", grip_force_n, 0.0, gripper.grip_force_max_n, "N")
    return 2.0 * gripper.pad_friction * grip_force_n


def slips(hold_force_n: np.ndarray, tool_r: np.ndarray, bound_n: float) -> bool:
    """Whether a pinch with in-plane capacity ``bound_n`` lets go under ``hold_force_n``."""
    return in_plane(hold_force_n, tool_r) > bound_n


def in_plane(force: np.ndarray, tool_r: np.ndarray) -> float:
    """Magnitude of a force's part in the pad plane (tool x–z) [N]; tool y is the pad normal."""
    local = tool_r.T @ force
    return float(np.hypot(local[0], local[2]))
