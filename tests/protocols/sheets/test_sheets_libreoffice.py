"""The filled official templates recompute in a spreadsheet program (LibreOffice, headless).

The per-trial quality cells are the template's own formulas; filled by clothlab, LibreOffice
must compute from them what clothlab computed: the fold error and the length and width errors
agree; the rotation cell follows the template's formula, not the paper's (SPEC §4), which is
what the report says. ``make test-all`` installs ``libreoffice-calc`` if it is missing.
"""

import math

import pytest

from clothlab.protocols.sheets.xlsx import fill_template


def _cell(rows, ref: str) -> str:
    col, row = ref.rstrip("0123456789"), int(ref.lstrip("ABCDEFGHIJKLMNOPQRSTUVWXYZ"))
    return rows[row - 1][ord(col) - ord("A")]


def _percent(text: str) -> float:
    return float(text.rstrip("%"))


@pytest.mark.slow
def test_towel_fold_errors_recompute_as_clothlab_computed_them(tmp_path, towel_factory, recompute):
    sheet = towel_factory("pg2")
    rows = recompute(fill_template([sheet], tmp_path / "towel.xlsx"))
    checked = 0
    for k, trial in enumerate(sheet["trials"]):
        seg = trial["segments"][0]
        if seg["quality"] is None:
            continue
        r = 18 + k
        assert _percent(_cell(rows, f"G{r}")) == pytest.approx(
            seg["quality"]["fold_error_percent"], abs=1e-9
        )
        checked += 1
    assert checked >= 3


@pytest.mark.slow
def test_tablecloth_errors_recompute_and_the_rotation_follows_the_template(
    tmp_path, tablecloth_factory, recompute
):
    sheet = tablecloth_factory("pg1")
    rows = recompute(fill_template([sheet], tmp_path / "tablecloth.xlsx"))
    checked = 0
    for k, trial in enumerate(sheet["trials"]):
        seg = trial["segments"][0]
        if seg["quality"] is None:
            continue
        r = 23 + k
        q = seg["quality"]
        assert _percent(_cell(rows, f"L{r}")) == pytest.approx(100 * q["length"], abs=1e-9)
        assert _percent(_cell(rows, f"M{r}")) == pytest.approx(100 * q["width"], abs=1e-9)
        h1, h3 = float(_cell(rows, f"E{r}")), float(_cell(rows, f"G{r}"))  # cm
        template = math.atan(h1 - h3) / 120.0 / (math.pi / 4)  # (ATAN(E-G)/$C$4)/(PI()/4)
        assert _percent(_cell(rows, f"K{r}")) == pytest.approx(100 * template, abs=1e-9)
        assert abs(100 * q["rotation"] - 100 * template) > 1.0  # the paper's formula differs
        checked += 1
    assert checked >= 3
