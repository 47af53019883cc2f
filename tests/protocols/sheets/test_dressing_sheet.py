"""Task 3 (partial dressing) score sheets: the halved .xlsx blocks and the reports.

The official Task 3 template has one block per start configuration, the small head ``[sh]`` on
its left half (columns B–N) and the big head ``[bh]`` on its right (Q–AC, label in P).
"""

import csv
import io
from functools import partial
from html.parser import HTMLParser

import openpyxl
import pytest

from clothlab.errors import ConfigError
from clothlab.protocols.results import (
    ForceStats,
    SegmentResult,
    TrialResult,
    only_successful,
    resolve_phases,
)
from clothlab.protocols.sheet import build_sheet
from clothlab.protocols.sheets import write_all
from clothlab.protocols.sheets.html import render_html
from clothlab.protocols.sheets.layout import LAYOUTS, shift_column
from clothlab.protocols.sheets.markdown import render_markdown
from clothlab.protocols.sheets.table_csv import render_csv
from clothlab.protocols.sheets.xlsx import cell_values, fill_template, template_path
from clothlab.protocols.tasks import get_protocol

PROVENANCE = {"clothlab_version": "0.1.0", "git_revision": "abc", "git_dirty": False}
USED = frozenset({"head_position", "head_shape", "cloth_dimensions", "cloth_position",
                  "illumination"})  # fmt: skip
NEW = ("T-shirt laid out flat, neck hole up", "head height known")
GRASPS = {"GR1": [0.25, 1.0], "GR2": [0.75, 1.0]}
# trial → raw phase outcome; 3 drops the second grasp, 5 grasps both but does not dress the head
RAW = {
    1: {"MAN": True},
    2: {"MAN": True},
    3: {"GR1": True, "GR2": False},
    4: {"MAN": True},
    5: {"GR1": True, "GR2": True, "MAN": False},
}
OFFSET = {"sh": 0, "bh": 15}  # the [bh] half lies 15 columns right of the [sh] half
FIRST = {"pg2": 6, "pg1": 19, "cr": 32, "ft": 45, "fd": 58}


def head_force(trial: int) -> dict[str, float | None]:
    if trial == 4:  # not recorded
        return dict.fromkeys(("head_force_min_N", "head_force_avg_N", "head_force_max_N"))
    return {
        "head_force_min_N": 0.1 * trial,
        "head_force_avg_N": 1.0 + 0.1 * trial,
        "head_force_max_N": 2.5 + 0.1 * trial,
    }


def dressing_trial(start: str, head: str, trial: int) -> TrialResult:
    spec = get_protocol("dressing")
    raw = RAW.get(trial, {"MAN": True})
    (phases,) = resolve_phases([spec.phases(start)], [raw])
    reached = "MAN" in raw
    seg = only_successful(
        SegmentResult(
            phases=phases,
            measurements=head_force(trial) if reached else {},
            time_s=(30.0 if head == "sh" else 40.0) + trial,
            forces={
                "left": ForceStats(0.4 + 0.01 * trial, 3.0, 7.0 + trial),
                "right": ForceStats(0.5, 3.2 + 0.1 * trial, 7.5),
            }
            if reached
            else {},
            notes=() if phases["MAN"] else ("head not through the neck hole",),
        )
    )
    return TrialResult("dressing", "hm-s", start, "dress-head", trial, 3000 + trial, (seg,),
                       planned_grasps=GRASPS)  # fmt: skip


def make_dressing_sheet(start: str, head: str, n: int = 5) -> dict:
    return build_sheet(
        get_protocol("dressing"),
        object_name="hm-s",
        object_size_m=(0.70, 0.52),
        table_size_m=(0.80, 0.60, 0.75),
        start=start,
        strategy="dress-head",
        team="panda-pair-dressing",
        assumptions=USED,
        new_assumptions=NEW,
        trials=[dressing_trial(start, head, t) for t in range(1, n + 1)],
        config={"preset": "fast", "head": head},
        provenance=PROVENANCE,
        variant=head,
    )


def col(column: str, head: str) -> str:
    return shift_column(column, OFFSET[head])


def load_template():
    with template_path(get_protocol("dressing")).open("rb") as f:
        return openpyxl.load_workbook(f)


def cells(ws) -> dict:
    return {c.coordinate: c.value for row in ws.iter_rows() for c in row if c.value is not None}


@pytest.fixture(scope="module")
def sheets() -> dict[tuple[str, str], dict]:
    return {(s, h): make_dressing_sheet(s, h) for s in ("pg2", "ft") for h in ("sh", "bh")}


@pytest.fixture(scope="module")
def workbook(sheets, tmp_path_factory):
    order = [("pg2", "sh"), ("ft", "bh"), ("pg2", "bh"), ("ft", "sh")]  # any order, any mix
    path = fill_template([sheets[k] for k in order], tmp_path_factory.mktemp("x") / "t3.xlsx")
    return openpyxl.load_workbook(path)


def test_sheet_identity(sheets):
    sh, bh = sheets["pg2", "sh"], sheets["ft", "bh"]
    assert (sh["object_code"], sh["variant"], sh["object"]) == ("[sh]", "sh", "hm-s")
    assert bh["object_code"] == "[bh]"
    assert [a["key"] for a in sh["assumptions"]] == [
        "head_position", "head_color", "head_shape", "cloth_color", "cloth_dimensions",
        "illumination",
    ]  # fmt: skip
    assert sh["summary"]["assumptions_count"] == "4/6"
    assert bh["summary"]["assumptions_count"] == "5/7"


def test_layout_halves_match_the_template():
    ws = load_template().worksheets[0]
    layout = LAYOUTS["dressing"]
    assert layout.codes == ("[sh]", "[bh]")
    for code, head in (("[sh]", "sh"), ("[bh]", "bh")):
        half = layout.for_code(code)
        assert half.label_column == col("A", head)
        for start, row in FIRST.items():
            assert ws[f"{half.label_column}{row}"].value.strip() == f"[{start}]"
            assert ws[f"{col('B', head)}{row - 3}"].value == code  # "Head size [sh]"
            fold = half.folds[0]
            for c in [*fold.phases.values(), fold.time, *fold.forces, half.grasps_column]:
                assert ws[f"{c}{row}"].value is None, (c, row)
            assert ws[f"{col('K', head)}{row + 6}"].value.startswith("=COUNTIF(")


@pytest.mark.parametrize("head", ["sh", "bh"])
def test_pg2_block(workbook, sheets, head):
    ws = workbook.worksheets[0]
    c = partial(col, head=head)
    t0 = 30.0 if head == "sh" else 40.0
    rows = range(6, 11)
    # pg2 has MAN only: GR2 and GR1 stay blank
    assert [ws[f"{c('B')}{r}"].value for r in rows] == [1, 1, 0, 1, 0]
    assert all(ws[f"{c(x)}{r}"].value is None for x in "CD" for r in rows)
    assert [ws[f"{c('E')}{r}"].value for r in rows] == [t0 + 1, t0 + 2, None, t0 + 4, None]
    # force min of the minima, mean of the means, max of the maxima; failed trials blank
    assert ws[f"{c('F')}6"].value == pytest.approx(0.41)
    assert ws[f"{c('G')}6"].value == pytest.approx((3.0 + 3.3) / 2)
    assert ws[f"{c('H')}6"].value == pytest.approx(8.0)
    assert all(ws[f"{c(x)}{r}"].value is None for x in "FGH" for r in (8, 10))
    assert [ws[f"{c('I')}{r}"].value for r in rows] == [
        "GR1 (a, b) = (0.250, 1.000); GR2 (a, b) = (0.750, 1.000)"
    ] * 5
    # head position, color, shape, T-shirt color, dimensions; T-shirt position does not apply
    assert [ws[f"{c('K')}{r}"].value for r in rows] == ["YES", "NO", "YES", "NO", "YES"]
    assert ws[f"{c('M')}6"].value is None and ws[f"{c('L')}6"].value == "T-shirt position"
    assert ws[f"{c('M')}7"].value == "YES"  # illumination
    assert ws[f"{c('N')}6"].value == "; ".join(NEW)  # N6:N10 is merged
    # the summary's success rates are plain 0 cells in the template: the sheet's rates go there
    assert ws[f"{c('B')}12"].value == pytest.approx(0.6)
    assert ws[f"{c('C')}12"].value is None and ws[f"{c('D')}12"].value is None
    assert ws[f"{c('K')}12"].value == f'=COUNTIF({c("K")}6:{c("K")}10,"=YES")+COUNTIF(' \
        f'{c("M")}6:{c("M")}10,"=YES") &"/6"'  # fmt: skip


@pytest.mark.parametrize("head", ["sh", "bh"])
def test_ft_block(workbook, head):
    ws = workbook.worksheets[0]
    c = partial(col, head=head)
    rows = range(45, 50)
    assert [[ws[f"{c(x)}{r}"].value for x in "BCD"] for r in rows] == [
        [1, 1, 1], [1, 1, 1], [0, 0, 1], [1, 1, 1], [0, 1, 1],
    ]  # fmt: skip
    assert ws[f"{c('E')}45"].value == (31.0 if head == "sh" else 41.0)
    assert ws[f"{c('M')}45"].value == "YES" and ws[f"{c('M')}46"].value == "YES"
    assert [ws[f"{c('K')}{r}"].value for r in rows] == ["YES", "NO", "YES", "NO", "YES"]
    assert [ws[f"{c(x)}51"].value for x in "BCD"] == pytest.approx([0.6, 0.8, 1.0])


def test_unfilled_blocks_and_formulas_kept(workbook):
    template, ws = load_template(), workbook.worksheets[0]
    ws_t = template.worksheets[0]
    before, after = cells(ws_t), cells(ws)
    formulas = {k: v for k, v in before.items() if isinstance(v, str) and v.startswith("=")}
    assert len(formulas) > 200
    for coord, formula in formulas.items():
        assert after.get(coord) == formula, coord
    assert sorted(map(str, ws.merged_cells.ranges)) == sorted(map(str, ws_t.merged_cells.ranges))
    for start in ("pg1", "cr", "fd"):  # not filled
        first = FIRST[start]
        for letter in "BEKN":
            for head in OFFSET:
                assert ws[f"{col(letter, head)}{first}"].value is None
        assert ws[f"B{first + 6}"].value == 0 and ws[f"Q{first + 6}"].value == 0  # as it was
    assert workbook.calculation.fullCalcOnLoad


def test_only_the_written_cells_change(sheets, workbook):
    written = set(cell_values(list(sheets.values())))
    before, after = cells(load_template().worksheets[0]), cells(workbook.worksheets[0])
    changed = {k for k in before.keys() | after.keys() if before.get(k) != after.get(k)}
    assert changed <= written
    assert not any(k.startswith(("A", "P")) and k[1:].isdigit() for k in changed)  # labels
    for (_, head), sheet in sheets.items():  # each sheet stays in its half: B–N or Q–AC
        left, right = col("B", head), col("N", head)
        for coord in cell_values([sheet]):
            letters = coord.rstrip("0123456789")
            assert (len(left), left) <= (len(letters), letters) <= (len(right), right), coord


def test_same_start_both_heads_but_not_twice(sheets, tmp_path):
    both = [sheets["pg2", "sh"], sheets["pg2", "bh"]]
    assert fill_template(both, tmp_path / "ok.xlsx").is_file()
    with pytest.raises(ConfigError, match=r"one sheet per start configuration and object code"):
        cell_values([sheets["pg2", "sh"], make_dressing_sheet("pg2", "sh")])
    with pytest.raises(ConfigError, match="no object"):
        cell_values([{**sheets["pg2", "sh"], "object_code": "[xl]"}])
    with pytest.raises(ConfigError, match="5 trials"):
        cell_values([make_dressing_sheet("cr", "bh", n=6)])


def test_pg1_and_cr_leave_the_tshirt_position_blank(tmp_path):
    pg1, cr = make_dressing_sheet("pg1", "bh"), make_dressing_sheet("cr", "sh")
    ws = openpyxl.load_workbook(fill_template([pg1, cr], tmp_path / "t.xlsx")).worksheets[0]
    assert [ws[f"{c}19"].value for c in "QRS"] == [1, 1, None]  # [bh] pg1: MAN, GR2, no GR1
    assert [ws[f"{c}21"].value for c in "QRS"] == [0, 0, None]
    assert [ws[f"{c}32"].value for c in "BCD"] == [1, 1, 1]  # [sh] cr
    assert ws["AB19"].value is None and ws["AB20"].value == "YES"
    assert ws["M32"].value is None and ws["M33"].value == "YES"
    assert ws["B19"].value is None and ws["Q32"].value is None  # the other halves


def test_write_all_writes_the_workbook(sheets, tmp_path):
    paths = write_all(sheets["ft", "bh"], tmp_path)
    assert set(paths) == {"json", "csv", "md", "html", "xlsx"}
    ws = openpyxl.load_workbook(paths["xlsx"]).worksheets[0]
    assert ws["Q45"].value == 1 and ws["B45"].value is None


def test_markdown(sheets):
    md = render_markdown(sheets["pg2", "sh"])
    assert md.startswith("# Task 3: partial dressing — hm-s, head size [sh], start [pg2]")
    assert "| head size | [sh] |" in md and "| object | hm-s |" in md
    assert "head force min [N] | head force avg [N] | head force max [N]" in md
    assert "| 1 | 3001 | 1 | 0.100 | 1.100 | 2.600 | 31.00 |" in md
    assert "| 4 | 3004 | 1 | n/a | n/a | n/a | 34.00 |" in md
    assert "beyond the benchmark" in md
    assert "Assumptions used: 4/6" in md
    assert "- T-shirt position: does not apply to [pg2]" in md
    assert "| time [s] | 32.33 | 29.30 |" in md  # published [sh] pg2 of Table C.2
    ft = render_markdown(sheets["ft", "bh"])
    assert "[bh]" in ft and "Assumptions used: 5/7" in ft and "- T-shirt position: used" in ft
    assert "does not apply" not in ft


class _Text(HTMLParser):
    def __init__(self):
        super().__init__()
        self.text = []

    def handle_data(self, data):
        self.text.append(data)


def test_html(sheets, tmp_path):
    page = _Text()
    page.feed(render_html(sheets["ft", "bh"], tmp_path))
    text = "".join(page.text)
    assert "head size [bh]" in text and "head force max [N]" in text
    assert "2.600" in text and "Assumptions used: 5/7" in text


def test_csv(sheets):
    rows = list(csv.DictReader(io.StringIO(render_csv(sheets["pg2", "bh"]))))
    assert len(rows) == 5
    assert list(rows[0])[:5] == ["task", "object", "object_code", "variant", "start"]
    first = rows[0]
    assert (first["object"], first["object_code"], first["variant"]) == ("hm-s", "[bh]", "bh")
    assert float(first["head_force_max_N"]) == pytest.approx(2.6)
    assert rows[3]["head_force_min_N"] == ""  # not recorded
    assert rows[2]["head_force_min_N"] == ""  # MAN never ran: nothing measured
    assert float(rows[4]["head_force_avg_N"]) == pytest.approx(1.5)  # failed, still measured
    assert (rows[0]["GR1"], rows[0]["GR2"], rows[0]["MAN"]) == ("", "", "1")


@pytest.mark.slow
def test_the_template_recomputes_the_filled_blocks(sheets, tmp_path, recompute):
    xlsx = fill_template(list(sheets.values()), tmp_path / "t3.xlsx")
    rows = recompute(xlsx)

    def cell(ref: str) -> str:
        letters = ref.rstrip("0123456789")
        index = sum(26**i * (ord(ch) - 64) for i, ch in enumerate(reversed(letters))) - 1
        return rows[int(ref[len(letters) :]) - 1][index]

    assert not any(v.startswith(("Err:", "#")) for row in rows for v in row)
    for head, t0 in (("sh", 30.0), ("bh", 40.0)):
        c = partial(col, head=head)
        assert cell(f"{c('K')}12") == "4/6" and cell(f"{c('K')}51") == "5/7"
        assert cell(f"{c('N')}12") == "YES" and cell(f"{c('N')}25") == "NO"  # new assumptions
        mean = (3 * t0 + 1 + 2 + 4) / 3  # successful trials only
        assert float(cell(f"{c('E')}51").removeprefix("avg: ")) == pytest.approx(mean, abs=5e-3)
        assert float(cell(f"{c('B')}12").rstrip("%")) == pytest.approx(60.0)
        assert cell(f"{c('I')}72") == "4/6" and cell(f"{c('I')}78") == "5/7"  # overview
    # the [bh] pg2 averages lack the template's TEXT(…, "0.00") rounding (a template defect)
    assert cell("T12").startswith("avg: 42.3333") and cell("T51") == "avg: 42.33"


def test_the_template_picture_is_stored_once(sheets, tmp_path):
    """The template's T-shirt picture sits at every anchor, all naming one media part."""
    import zipfile

    with template_path(get_protocol("dressing")).open("rb") as f:
        anchors = len(openpyxl.load_workbook(f).worksheets[0]._images)
    path = fill_template([sheets["pg2", "sh"]], tmp_path / "t3.xlsx")
    with zipfile.ZipFile(path) as z:
        media = [n for n in z.namelist() if n.startswith("xl/media/")]
    assert anchors > 10 and len(media) == 1
    assert len(openpyxl.load_workbook(path).worksheets[0]._images) == anchors
    assert path.stat().st_size < 4 * template_path(get_protocol("dressing")).stat().st_size
