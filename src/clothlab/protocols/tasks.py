"""The benchmark's tasks as data: objects, start configurations, phases, assumptions (SPEC §1–§3).

A :class:`ProtocolSpec` is everything the runner and the score sheets need to know about a task;
nothing about a task is hard-coded elsewhere. The registry :data:`PROTOCOLS` holds ``tablecloth``
(Task 1, spreading), ``towel`` (Task 2, folding) and ``dressing`` (Task 3, partial dressing, whose
sub-tasks also vary by head size: its *variants* ``sh`` and ``bh``).

Phases (SPEC §2): GR1 grasps the first point, GR2 the second with the other hand, MAN is the
manipulation. pg2 starts with both points grasped (MAN only), pg1 with one (GR2, MAN); every
other start has all three. The towel task scores up to three folds, each on its own, and each
fold after the first starts from the released towel, so it grasps again (GR1, GR2, MAN).
"""

from __future__ import annotations

from dataclasses import dataclass

from clothlab.errors import ConfigError
from clothlab.registry import lookup

#: The phases in execution order.
PHASES = ("GR1", "GR2", "MAN")


@dataclass(frozen=True)
class Assumption:
    """One of the six assumptions a benchmark document lists for its task."""

    key: str
    """Short machine name, e.g. ``"table_position"``."""
    text: str
    """The assumption as the score sheet lists it."""
    starts: tuple[str, ...] = ()
    """The start configurations it applies to; empty for all (Task 3's T-shirt position is
    listed for ``ft`` and ``fd`` only)."""


def _assumptions(cloth: str) -> tuple[Assumption, ...]:
    return (
        Assumption("table_color", "Table color"),
        Assumption("table_position", "Table position"),
        Assumption("cloth_color", f"{cloth} color"),
        Assumption("cloth_position", f"{cloth} position"),
        Assumption("cloth_dimensions", f"{cloth} dimensions"),
        Assumption("illumination", "Illumination changes"),
    )


@dataclass(frozen=True)
class ProtocolSpec:
    """A benchmark task."""

    name: str
    """Registry name (``tablecloth``, ``towel``)."""
    task: int
    """The benchmark's task number (1, 2, 3)."""
    title: str
    """Human title."""
    objects: tuple[str, ...]
    """Cloth objects allowed (registry names of :mod:`clothlab.cloth.objects`)."""
    codes: tuple[str, ...]
    """The benchmark's code of each object (``[bt]``, ``[st]``; ``""`` where it has none)."""
    starts: tuple[str, ...]
    """Start configurations of the task, in the score sheet's order."""
    assumptions: tuple[Assumption, ...]
    """The assumptions of the benchmark document (six; Task 3 lists seven, one for ft/fd)."""
    folds: int
    """Manipulation segments scored on their own: 1 for spreading, up to 3 folds for the towel."""
    measurements: tuple[str, ...]
    """Names of the per-segment measurements on the sheet (drops h1…h6, or areas)."""
    template: str
    """File name of the official scoring-sheet template (shipped in ``protocols/templates``)."""
    default_team: str
    """The robot team of the task's baseline."""
    variants: tuple[str, ...] = ()
    """Further sub-task parameter (Task 3: the head size ``sh``/``bh``); empty for none."""
    variant_codes: tuple[str, ...] = ()
    """The benchmark's code of each variant (``[sh]``); it keys the sheet blocks and Table C.2."""
    force_series: str = "ft_force_world"
    """Recorded series the end-effector forces come from (``ft_force_world`` is the wrist F/T
    sensor; ``ee_force_estimate_world`` the estimate from the Panda's joint torques)."""

    def __post_init__(self) -> None:
        if len(self.assumptions) < 6:
            raise ConfigError(f"{self.name}: a benchmark lists at least six assumptions")
        if len(self.codes) != len(self.objects):
            raise ConfigError(f"{self.name}: one code per object")
        if len(self.variant_codes) != len(self.variants):
            raise ConfigError(f"{self.name}: one code per variant")

    def assumptions_for(self, start: str) -> tuple[Assumption, ...]:
        """The assumptions that apply to a start configuration (the sheet's ``n`` of ``k/n``)."""
        return tuple(a for a in self.assumptions if not a.starts or start in a.starts)

    def check_variant(self, variant: str | None) -> None:
        """Refuse a missing, unknown or superfluous variant (listing the valid ones)."""
        if not self.variants:
            if variant is not None:
                raise ConfigError(f"task {self.name!r} has no variants (got {variant!r})")
            return
        if variant not in self.variants:
            raise ConfigError(
                f"task {self.name!r} needs one of {', '.join(self.variants)} (got {variant!r})"
            )

    def sheet_code(self, obj: str, variant: str | None = None) -> str:
        """The code that keys a sub-task's sheet block: the variant's, else the object's."""
        if self.variants:
            self.check_variant(variant)
            return self.variant_codes[self.variants.index(variant)]
        return self.code(obj)

    def phases(self, start: str, segment: int = 0) -> tuple[str, ...]:
        """The phases a trial from ``start`` has in manipulation segment ``segment`` (0-based)."""
        self.check_start(start)
        if segment > 0:
            return PHASES
        return {"pg2": ("MAN",), "pg1": ("GR2", "MAN")}.get(start, PHASES)

    def check_start(self, start: str) -> None:
        """Refuse a start configuration the task does not have (listing those it has)."""
        if start not in self.starts:
            raise ConfigError(
                f"task {self.name!r} has no start configuration {start!r}; "
                f"choose one of {', '.join(self.starts)}"
            )

    def check_object(self, name: str) -> None:
        """Refuse a cloth object the task does not use (listing those it uses)."""
        if name not in self.objects:
            raise ConfigError(
                f"task {self.name!r} uses the objects {', '.join(self.objects)}, not {name!r}"
            )

    def code(self, obj: str) -> str:
        """The benchmark's code of an object (``[bt]``)."""
        self.check_object(obj)
        return self.codes[self.objects.index(obj)]


PROTOCOLS: dict[str, ProtocolSpec] = {
    "tablecloth": ProtocolSpec(
        name="tablecloth",
        task=1,
        title="Task 1: tablecloth spreading",
        objects=("tablecloth",),
        codes=("",),
        starts=("pg2", "pg1", "cr", "fd"),
        assumptions=_assumptions("Tablecloth"),
        folds=1,
        measurements=("h1", "h2", "h3", "h4", "h5", "h6"),
        template="Scoring_sheet_Task1_RAL-SI-2020-B19-0832_1-V1.0.xlsx",
        default_team="tiago-pair",
    ),
    "towel": ProtocolSpec(
        name="towel",
        task=2,
        title="Task 2: towel folding",
        objects=("towel-big", "towel-small"),
        codes=("[bt]", "[st]"),
        starts=("pg2", "pg1", "ft", "cr"),
        assumptions=_assumptions("Towel"),
        folds=3,
        measurements=("area_before_m2", "area_after_m2"),
        template="Scoring_sheet_Task2_RAL-SI-2020-B19-0832_2-V1.0.xlsx",
        default_team="panda-pair",
    ),
}


def _dressing_assumptions() -> tuple[Assumption, ...]:
    return (
        Assumption("head_position", "Head position"),
        Assumption("head_color", "Head color"),
        Assumption("head_shape", "Head shape"),
        Assumption("cloth_color", "T-shirt color"),
        Assumption("cloth_dimensions", "T-shirt dimensions"),
        Assumption("cloth_position", "T-shirt position", starts=("ft", "fd")),
        Assumption("illumination", "Illumination changes"),
    )


PROTOCOLS["dressing"] = ProtocolSpec(
    name="dressing",
    task=3,
    title="Task 3: partial dressing",
    objects=("zara-l", "hm-s", "hm-female-s", "custom"),
    codes=("", "", "", ""),
    starts=("pg2", "pg1", "cr", "ft", "fd"),
    assumptions=_dressing_assumptions(),
    folds=1,
    measurements=("head_force_min_N", "head_force_avg_N", "head_force_max_N"),
    template="Scoring_sheet_Task3_RAL-SI-2020-B19-0832_3-V1.0.xlsx",
    default_team="panda-pair-dressing",
    variants=("sh", "bh"),
    variant_codes=("[sh]", "[bh]"),
    force_series="ee_force_estimate_world",
)


def get_protocol(name: str) -> ProtocolSpec:
    """A task by registry name (the error lists the valid names)."""
    return lookup(PROTOCOLS, name, "protocol")
