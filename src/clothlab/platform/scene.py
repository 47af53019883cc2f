"""The scene configuration: table, cloth, material, resolution, solver and device."""

from __future__ import annotations

from dataclasses import dataclass, field

from clothlab.cloth.materials import ClothMaterialCfg, get_material
from clothlab.cloth.objects import ClothObjectCfg, get_object
from clothlab.cloth.resolution import ResolutionCfg, get_resolution
from clothlab.errors import ConfigError
from clothlab.platform.clock import ClockCfg
from clothlab.platform.head_scene import HeadPlacementCfg
from clothlab.platform.table import TableCfg
from clothlab.platform.watchdog import WatchdogCfg
from clothlab.validate import require_range

DEVICES = ("cpu", "cuda")


SELF_CONTACT_TRUNCATIONS = ("once-per-pair", "newton")
"""``SolverCfg.self_contact_truncation``'s names (see :mod:`clothlab.platform.truncation`)."""


@dataclass(frozen=True)
class SolverCfg:
    """Newton VBD solver settings that are not part of the resolution preset."""

    self_contact: bool = False
    """Cloth–cloth contact (needed for folded and crumpled cloth; costs about 2×)."""
    self_contact_gated: bool = False
    """With ``self_contact``: step without it in frames where no two parts of the cloth are near
    each other (:mod:`clothlab.platform.contact_gate`), with it in the others and
    ``self_contact_hold_s`` after. About 2× cheaper a frame for a single layer on the CPU.
    A batch gates by its worlds: on while any world's gate is open."""
    self_contact_hold_s: float = 0.1
    """The gate stays open this long after the last near pair [s]."""
    self_contact_buffer_vertex: int = 64
    """Self-contact pairs kept per vertex (Newton's default 32 drops pairs in tight folds)."""
    self_contact_buffer_edge: int = 128
    """Self-contact pairs kept per edge (Newton's default 64)."""
    contact_stiffness_n_m: float = 1.0e4
    """Cloth–shape contact stiffness, ``model.soft_contact_ke`` and shape ``ke`` [N/m]."""
    contact_damping: float = 1.0e-2
    """Cloth–shape contact damping, ``model.soft_contact_kd`` [s]."""
    air_damping_per_s: float = 2.0
    """Linear air drag on every vertex, force ``−c m v`` [1/s]: damps swinging cloth as air does
    (a hanging towel stops swinging within seconds); 0 turns it off."""
    graph_capture: bool = True
    """Replay each frame as a captured graph (CPU and CUDA; 1.2–2× faster on the CPU)."""
    self_contact_truncation: str = "once-per-pair"
    """VBD's penetration-free truncation with self-contact: ``"once-per-pair"`` builds each
    edge-edge pair's division plane once (:mod:`clothlab.platform.truncation`; a folded towel's
    frame −20 % on the CPU), ``"newton"`` twice, as Newton's own kernel does."""

    def __post_init__(self) -> None:
        if self.self_contact_truncation not in SELF_CONTACT_TRUNCATIONS:
            raise ConfigError(
                f"unknown self-contact truncation {self.self_contact_truncation!r}; choose one "
                f"of {', '.join(SELF_CONTACT_TRUNCATIONS)}"
            )
        require_range("self-contact vertex buffer", self.self_contact_buffer_vertex, 8, 1024)
        require_range("self-contact edge buffer", self.self_contact_buffer_edge, 8, 2048)
        require_range("contact stiffness", self.contact_stiffness_n_m, 1.0, 1.0e8, "N/m")
        require_range("contact damping", self.contact_damping, 0.0, 1.0e3)
        require_range("air damping", self.air_damping_per_s, 0.0, 100.0, "1/s")
        require_range("self-contact hold", self.self_contact_hold_s, 0.0, 10.0, "s")


@dataclass(frozen=True)
class SceneCfg:
    """Everything needed to build a cloth world: what is in it and how it is simulated."""

    cloth: ClothObjectCfg = field(default_factory=lambda: get_object("towel-big"))
    """The cloth object."""
    material: ClothMaterialCfg | None = None
    """Its material; ``None`` takes the object's registered material."""
    table: TableCfg = field(default_factory=TableCfg)
    """The table."""
    resolution: ResolutionCfg = field(default_factory=lambda: get_resolution("coarse"))
    """Mesh and physics resolution."""
    solver: SolverCfg = field(default_factory=SolverCfg)
    """Solver settings."""
    control_rate_hz: float = 1000.0
    """Control and sensor rate [Hz]."""
    watchdog: WatchdogCfg = field(default_factory=WatchdogCfg)
    """When to stop a trial that went wrong."""
    device: str = "cpu"
    """Warp device: ``cpu`` or ``cuda`` (or ``cuda:N``)."""
    gravity_m_s2: float = 9.81
    """Magnitude of gravity, along −z [m/s²]."""
    ground_friction: float = 0.5
    """Friction of the floor [-]."""
    team: str | None = None
    """Robot team in the world (:data:`clothlab.robots.mjcf.TEAMS`), or ``None`` for none."""
    head: HeadPlacementCfg | None = None
    """The dressing head on its podium (Task 3), or ``None`` for none."""

    def __post_init__(self) -> None:
        if self.device.split(":")[0] not in DEVICES:
            raise ConfigError(f"unknown device {self.device!r}; choose one of: cpu, cuda, cuda:N")
        require_range("gravity", self.gravity_m_s2, 0.0, 100.0, "m/s²")
        require_range("ground friction", self.ground_friction, 0.0, 2.0)
        self.clock  # validates the rate pair  # noqa: B018
        if self.team is not None:
            from clothlab.robots.mjcf import get_team

            get_team(self.team)

    @property
    def resolved_material(self) -> ClothMaterialCfg:
        """The material in use."""
        return self.material or get_material(self.cloth.material)

    @property
    def clock(self) -> ClockCfg:
        """The control clock with this preset's physics rate."""
        return ClockCfg(self.control_rate_hz, self.resolution.physics_rate_hz)
