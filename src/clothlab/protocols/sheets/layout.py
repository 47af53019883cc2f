"""Where the official scoring-sheet templates take their inputs, as data (one entry per task).

Read off the templates with openpyxl (``protocols/templates/Scoring_sheet_Task{1,2}_*.xlsx``).
Each start configuration has a block of five trial rows; :attr:`TemplateLayout.first_row` gives
the row of its first trial. Columns are the same in every block. Lengths are entered in
centimetres and areas in square centimetres: the Task 1 formulas divide drop differences by the
dimension cells ``C4`` (table length 120) and ``F4`` (tablecloth length 240), which are in cm;
the Task 2 fold formula is a ratio of areas, so any unit works and clothlab uses cm² to match
the sheet's dimensions in cm.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from clothlab.registry import lookup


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


@dataclass(frozen=True)
class TemplateLayout:
    """The input cells of one task's template."""

    first_row: Mapping[str, int]
    """Start configuration → row of its first trial (its label ``[start]`` is in column A)."""
    folds: tuple[FoldColumns, ...]
    """Columns of each segment, in order."""
    assumptions: Mapping[str, tuple[str, int]]
    """Assumption key → (column of its YES/NO cell, row offset from the block's first row);
    the assumption's text is in the column to its left."""
    new_assumptions: str
    """Column of the new-assumptions cells (one per trial row; merged in some blocks)."""
    cloth_dims: Mapping[str, tuple[str, str]]
    """Object code → cells of the cloth's length and width [cm]."""
    table_dims: tuple[str, str] | None
    """Cells of the table's length and width [cm]; None where the sheet has none."""
    grasps_cell: str
    """Free cell under the sheet's "Indicate planned grasping points" label."""
    object_cell: tuple[str, int] | None = None
    """(column, row offset from the first row) of the block's object code (``[bt]``)."""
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


#: Task registry name → the layout of its template. Task 1's quality means divide the sum over
#: all five rows by the number of successes, so a failed trial's drops must stay blank (its
#: quality cells then read 0); Task 2 weights each fold error by its MAN cell, so a failed
#: fold's areas may be entered (a blank area turns the row's error, and the mean, into "-").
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
}


def get_layout(task: str) -> TemplateLayout:
    """The template layout of a task.

    Raises:
        UnknownNameError: The task has no layout (the message lists the tasks that have one).
    """
    return lookup(LAYOUTS, task, "official .xlsx template layout")
