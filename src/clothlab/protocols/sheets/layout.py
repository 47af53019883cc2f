"""Where the official scoring-sheet templates take their inputs, as data (one entry per task).

Read off the templates with openpyxl (``protocols/templates/Scoring_sheet_Task{1,2,3}_*.xlsx``).
Each start configuration has a block of five trial rows; :attr:`TemplateLayout.first_row` gives
the row of its first trial. Columns are the same in every block. The Task 3 template has two
halves side by side in every block, the small head ``[sh]`` on the left and the big head ``[bh]``
on the right, with the same columns shifted (:attr:`TemplateLayout.column_offsets`;
:meth:`TemplateLayout.for_code` gives the columns of one half). Lengths are entered in
centimetres and areas in square centimetres: the Task 1 formulas divide drop differences by the
dimension cells ``C4`` (table length 120) and ``F4`` (tablecloth length 240), which are in cm;
the Task 2 fold formula is a ratio of areas, so any unit works and clothlab uses cm² to match
the sheet's dimensions in cm.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from clothlab.errors import ConfigError
from clothlab.registry import lookup


def shift_column(column: str, by: int) -> str:
    """The spreadsheet column ``by`` columns right of ``column``.

    ``shift_column("B", 15)`` is ``"Q"``; a negative ``by`` goes left.

    Raises:
        ConfigError: ``column`` is not a column name, or the result would lie left of ``A``.
    """
    if not column.isascii() or not column.isalpha():
        raise ConfigError(f"not a spreadsheet column: {column!r}")
    n = 0
    for ch in column.upper():
        n = 26 * n + ord(ch) - ord("A") + 1
    n += by
    if n < 1:
        raise ConfigError(f"column {column} shifted by {by} lies left of column A")
    out = ""
    while n:
        n, r = divmod(n - 1, 26)
        out = chr(ord("A") + r) + out
    return out


@dataclass(frozen=True)
class FoldColumns:
    """Input columns of one manipulation segment (the spreading, or one fold)."""

    phases: Mapping[str, str]
    """Phase (``GR1``, ``GR2``, ``MAN``) → column of its 1/0 cell."""
    measurements: Mapping[str, str]
    """Measurement key of :class:`~clothlab.protocols.results.SegmentResult` → column."""
    time: str
    """Column of the execution time [s]."""
    forces: tuple[str, ...] = ()
    """Columns of the force norm's min, avg and max [N]; empty where the sheet has none."""

    def shifted(self, by: int) -> FoldColumns:
        """The same columns, ``by`` columns to the right."""
        return FoldColumns(
            {p: shift_column(c, by) for p, c in self.phases.items()},
            {k: shift_column(c, by) for k, c in self.measurements.items()},
            shift_column(self.time, by),
            tuple(shift_column(c, by) for c in self.forces),
        )


@dataclass(frozen=True)
class TemplateLayout:
    """The input cells of one task's template."""

    first_row: Mapping[str, int]
    """Start configuration → row of its first trial (its label ``[start]`` is in
    :attr:`label_column`)."""
    folds: tuple[FoldColumns, ...]
    """Columns of each segment, in order."""
    assumptions: Mapping[str, tuple[str, int]]
    """Assumption key → (column of its YES/NO cell, row offset from the block's first row);
    the assumption's text is in the column to its left."""
    new_assumptions: str
    """Column of the new-assumptions cells (one per trial row; merged in some blocks)."""
    cloth_dims: Mapping[str, tuple[str, str]]
    """Object code → cells of the cloth's length and width [cm]; these codes are the objects the
    template takes, unless :attr:`column_offsets` names them (Task 3 has no dimension cells)."""
    table_dims: tuple[str, str] | None
    """Cells of the table's length and width [cm]; None where the sheet has none."""
    grasps_cell: str | None
    """Free cell under the sheet's "Indicate planned grasping points" label (one line per start);
    None where the template has a grasping-points column per trial instead."""
    object_cell: tuple[str, int] | None = None
    """(column, row offset from the first row) of the block's object code (``[bt]``). Where the
    template has a half per code, the cell names the half's code already: it is checked, and
    written unchanged."""
    grasps_column: str | None = None
    """Column of a grasping-points cell per trial row (Task 3); None where the sheet has none."""
    column_offsets: Mapping[str, int] = field(default_factory=dict)
    """Object code → how many columns right of the given ones its half of each block lies
    (Task 3: ``[sh]`` 0, ``[bh]`` 15). Empty where a block holds one object: every code uses the
    given columns, and a workbook holds one sheet per start configuration."""
    rates_row: int | None = None
    """Row offset from the first row of the block's summary row where the template holds the
    success rates as plain values, not formulas (Task 3: constants 0): the sheet's rates go into
    the phase columns there (fractions; the cells show percent). None where formulas compute
    them (Tasks 1 and 2)."""
    failed_measurements: bool = True
    """Whether a failed segment's measurements are entered (see :data:`LAYOUTS`)."""
    rows: int = 5
    """Trial rows per block."""
    length_per_m: float = 100.0
    """Sheet length unit per metre (centimetres)."""
    area_per_m2: float = 1e4
    """Sheet area unit per square metre (square centimetres)."""
    label_column: str = "A"
    """Column holding each block's ``[start]`` label."""

    def scale(self, key: str) -> float:
        """Factor from clothlab's SI value of measurement ``key`` to the sheet's unit."""
        return self.area_per_m2 if key.endswith("_m2") else self.length_per_m

    @property
    def codes(self) -> tuple[str, ...]:
        """The object codes the template takes."""
        return tuple(self.column_offsets or self.cloth_dims)

    def column_offset(self, code: str) -> int:
        """How far right of the given columns the object ``code``'s half of a block lies.

        0 where a block has no halves.
        """
        return self.column_offsets.get(code, 0)

    def for_code(self, code: str) -> TemplateLayout:
        """The layout of ``code``'s half of every block, with no further halves.

        Each block column is shifted by :meth:`column_offset`; the header cells
        (:attr:`cloth_dims`, :attr:`table_dims`, :attr:`grasps_cell`) stay where they are.
        """
        if not self.column_offsets:
            return self
        by = self.column_offset(code)

        def col(c: str) -> str:
            return shift_column(c, by)

        obj = None if self.object_cell is None else (col(self.object_cell[0]), self.object_cell[1])
        return replace(
            self,
            folds=tuple(f.shifted(by) for f in self.folds),
            assumptions={k: (col(c), off) for k, (c, off) in self.assumptions.items()},
            new_assumptions=col(self.new_assumptions),
            grasps_column=None if self.grasps_column is None else col(self.grasps_column),
            object_cell=obj,
            label_column=col(self.label_column),
            column_offsets={},
        )


def _assumptions(yes: str, illumination: str) -> dict[str, tuple[str, int]]:
    keys = ("table_color", "table_position", "cloth_color", "cloth_position", "cloth_dimensions")
    return {**{k: (yes, i) for i, k in enumerate(keys)}, "illumination": (illumination, 0)}


_DROPS = {f"h{i + 1}": col for i, col in enumerate("EFGHIJ")}


def _towel_fold(gr1: str, gr2: str, man: str, before: str, after: str, time: str) -> FoldColumns:
    return FoldColumns(
        {"GR1": gr1, "GR2": gr2, "MAN": man},
        {"area_before_m2": before, "area_after_m2": after},
        time,
    )


_DRESSING_ASSUMPTIONS = {
    **{
        k: ("K", i)
        for i, k in enumerate(
            ("head_position", "head_color", "head_shape", "cloth_color", "cloth_dimensions")
        )
    },
    "cloth_position": ("M", 0),  # listed in every block, counted (…&"/7") in [ft] and [fd] only
    "illumination": ("M", 1),
}

#: Task registry name → the layout of its template. Task 1's quality means divide the sum over
#: all five rows by the number of successes, so a failed trial's drops must stay blank (its
#: quality cells then read 0); Task 2 weights each fold error by its MAN cell, so a failed
#: fold's areas may be entered (a blank area turns the row's error, and the mean, into "-").
#: Task 3 has no measurement columns (the head force is clothlab's figure, not the sheet's) and
#: no dimension cells; its T-shirt-position cell ``M`` stays blank in the ``[pg2]``, ``[pg1]``
#: and ``[cr]`` blocks, where the assumption does not apply and the template counts ``k/6``.
LAYOUTS: dict[str, TemplateLayout] = {
    "tablecloth": TemplateLayout(
        first_row={"pg2": 11, "pg1": 23, "cr": 35, "fd": 47},
        folds=(FoldColumns({"MAN": "B", "GR2": "C", "GR1": "D"}, _DROPS, "N", ("O", "P", "Q")),),
        assumptions=_assumptions("S", "U"),
        new_assumptions="V",
        cloth_dims={"": ("F4", "F5")},
        table_dims=("C4", "C5"),
        grasps_cell="N8",
        failed_measurements=False,
    ),
    "towel": TemplateLayout(
        first_row={"pg2": 18, "pg1": 31, "ft": 44, "cr": 57},
        folds=(
            _towel_fold("B", "C", "D", "E", "F", "H"),
            _towel_fold("I", "J", "K", "L", "M", "O"),  # L is "=F" (fold 1's area after)
            _towel_fold("P", "Q", "R", "S", "T", "V"),  # S is "=M" (fold 2's area after)
        ),
        assumptions=_assumptions("X", "Z"),
        new_assumptions="AA",
        cloth_dims={"[bt]": ("B4", "B5"), "[st]": ("E4", "E5")},
        table_dims=None,
        grasps_cell="E8",
        object_cell=("B", -4),
    ),
    "dressing": TemplateLayout(
        first_row={"pg2": 6, "pg1": 19, "cr": 32, "ft": 45, "fd": 58},
        folds=(FoldColumns({"MAN": "B", "GR2": "C", "GR1": "D"}, {}, "E", ("F", "G", "H")),),
        assumptions=_DRESSING_ASSUMPTIONS,
        new_assumptions="N",
        cloth_dims={},
        table_dims=None,
        grasps_cell=None,
        object_cell=("B", -3),  # "Head size [sh]" / "[bh]" above each block
        grasps_column="I",
        column_offsets={"[sh]": 0, "[bh]": 15},  # [bh] half: B → Q, …, N → AC; label in P
        rates_row=6,  # "Summary:" B12 … D64: the template's 0 placeholders
    ),
}


def get_layout(task: str) -> TemplateLayout:
    """The template layout of a task.

    Raises:
        UnknownNameError: The task has no layout (the message lists the tasks that have one).
    """
    return lookup(LAYOUTS, task, "official .xlsx template layout")
