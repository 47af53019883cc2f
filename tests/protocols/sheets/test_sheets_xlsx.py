import openpyxl
import pytest

from clothlab.errors import ConfigError
from clothlab.protocols.sheets.layout import LAYOUTS
from clothlab.protocols.sheets.xlsx import cell_values, fill_template, template_path
from clothlab.protocols.tasks import get_protocol


def load_template(task: str):
    with template_path(get_protocol(task)).open("rb") as f:
        return openpyxl.load_workbook(f)


def cells(ws) -> dict:
    return {c.coordinate: c.value for row in ws.iter_rows() for c in row if c.value is not None}


def assert_template_kept(template, out, written: set[str]) -> None:
    """Same sheets, size and merges; every formula intact; other cells changed only if written."""
    assert out.sheetnames == template.sheetnames
    ws_t, ws_o = template.worksheets[0], out.worksheets[0]
    assert ws_o.dimensions == ws_t.dimensions
    assert sorted(map(str, ws_o.merged_cells.ranges)) == sorted(map(str, ws_t.merged_cells.ranges))
    before, after = cells(ws_t), cells(ws_o)
    formulas = {k: v for k, v in before.items() if isinstance(v, str) and v.startswith("=")}
    assert formulas, "the template has formulas"
    for coord, formula in formulas.items():
        assert after.get(coord) == formula, coord
    changed = {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}
    assert changed <= written


@pytest.mark.parametrize("task", sorted(LAYOUTS))
def test_layout_labels_match_the_template(task):
    ws = load_template(task).worksheets[0]
    layout = LAYOUTS[task]
    assert set(layout.first_row) == set(get_protocol(task).starts)
    for start, row in layout.first_row.items():
        assert ws[f"A{row}"].value.strip() == f"[{start}]"
        for fold in layout.folds:  # input cells are empty in the template
            for col in [*fold.phases.values(), fold.time, *fold.forces]:
                assert ws[f"{col}{row}"].value is None


def test_towel_workbook(tmp_path, towel_factory):
    pg2, cr = towel_factory("pg2"), towel_factory("cr")
    out = fill_template([pg2, cr], tmp_path / "score_sheet.xlsx")
    wb = openpyxl.load_workbook(out)
    ws = wb.worksheets[0]
    assert ws["B14"].value == "[bt]" and ws["B53"].value == "[bt]"
    assert (ws["B4"].value, ws["B5"].value) == (100.0, 50.0)
    # pg2 fold 1 has MAN only: GR1 and GR2 stay blank
    assert [ws[f"{c}18"].value for c in "BCD"] == [None, None, 1]
    assert [ws[f"D{r}"].value for r in range(18, 23)] == [1, 1, 0, 1, 1]
    assert ws["E18"].value == pytest.approx(5000.0)  # cm²
    assert ws["F19"].value == pytest.approx(2640.0)
    assert ws["H18"].value == pytest.approx(21.0) and ws["H20"].value is None
    # fold 2 of trial 2: GR1 made, GR2 failed
    assert [ws[f"{c}19"].value for c in "IJK"] == [1, 0, 0]
    assert ws["L18"].value == "=F18"  # fold 2's area before is the template's formula
    assert ws["M18"].value == pytest.approx(1370.0)
    assert ws["T18"].value == pytest.approx(720.0) and ws["V18"].value == pytest.approx(31.0)
    # cr has every phase in fold 1
    assert [ws[f"{c}57"].value for c in "BCD"] == [1, 1, 1]
    assert [ws[f"X{r}"].value for r in range(18, 23)] == ["NO", "YES", "NO", "NO", "YES"]
    assert ws["Z18"].value == "NO"
    assert "g2 (a, b) = (0.000, 0.500)" in ws["E8"].value
    assert "[pg2]" in ws["E8"].value and "[cr]" in ws["E8"].value
    assert ws["B27"].value == "[bt] or [st]"  # the pg1 block was not filled
    assert_template_kept(load_template("towel"), wb, set(cell_values([pg2, cr])))


def test_tablecloth_workbook(tmp_path, tablecloth_factory):
    pg1, cr = tablecloth_factory("pg1"), tablecloth_factory("cr")
    wb = openpyxl.load_workbook(fill_template([pg1, cr], tmp_path / "t1.xlsx"))
    ws = wb.worksheets[0]
    assert (ws["C4"].value, ws["C5"].value, ws["F4"].value, ws["F5"].value) == (120, 70, 240, 145)
    assert [ws[f"{c}23"].value for c in "BCD"] == [1, 1, None]  # MAN, GR2, (no GR1 in pg1)
    assert [ws[f"{c}23"].value for c in "EFGHIJ"] == pytest.approx([43, 38.5, 35, 63, 37, 55])
    assert [ws[f"{c}23"].value for c in "NOPQ"] == pytest.approx([61.0, 0.4, 3.1, 7.5])
    # failed trials (3: GR2 failed, 5: MAN failed) keep their drops and forces off the sheet
    assert [ws[f"B{r}"].value for r in range(23, 28)] == [1, 1, 0, 1, 0]
    assert ws["E25"].value is None and ws["E27"].value is None and ws["O27"].value is None
    assert [ws[f"{c}35"].value for c in "BCD"] == [1, 1, 1]
    assert [ws[f"S{r}"].value for r in range(23, 28)] == ["NO", "YES", "NO", "YES", "NO"]
    assert ws["U23"].value == "YES"
    assert ws["V23"].value == "cloth starts flat on the table"
    assert ws["K23"].value == "=(ATAN(E23-G23)/$C$4)/(PI()/4)"
    assert_template_kept(load_template("tablecloth"), wb, set(cell_values([pg1, cr])))


def test_units_agree_with_the_template_formulas(tablecloth_sheet):
    """The sheet's length formula |h6 − h4| / (F4 − C4), on the cm cells, is clothlab's value."""
    v = cell_values([tablecloth_sheet])
    seg = tablecloth_sheet["trials"][0]["segments"][0]
    assert abs(v["J23"] - v["H23"]) / (v["F4"] - v["C4"]) == pytest.approx(seg["quality"]["length"])
    assert abs(v["F23"] - v["I23"]) / (v["F5"] - v["C5"]) == pytest.approx(seg["quality"]["width"])


def test_merged_new_assumptions_are_joined(tmp_path, towel_factory):
    sheet = towel_factory("pg1", new_assumptions=("towel starts flat", "corners are visible"))
    ws = openpyxl.load_workbook(fill_template([sheet], tmp_path / "t.xlsx")).worksheets[0]
    assert ws["AA31"].value == "towel starts flat; corners are visible"  # AA31:AA35 is merged


def test_refusals_leave_no_file(tmp_path, towel_sheet, tablecloth_factory, towel_factory):
    out = tmp_path / "x.xlsx"
    with pytest.raises(ConfigError, match="one task"):
        fill_template([towel_sheet, tablecloth_factory("pg1")], out)
    with pytest.raises(ConfigError, match="one sheet per start"):
        fill_template([towel_sheet, towel_factory("pg2")], out)
    with pytest.raises(ConfigError, match="5 trials"):
        fill_template([tablecloth_factory("pg2", n=6)], out)
    other = {**towel_factory("cr"), "object_size_m": [0.9, 0.5]}
    with pytest.raises(ConfigError, match="disagree on the cloth length"):
        fill_template([towel_sheet, other], out)
    with pytest.raises(ConfigError, match="at least one"):
        fill_template([], out)
    assert list(tmp_path.iterdir()) == []
