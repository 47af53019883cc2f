from clothlab.protocols.sheet import ROTATION_NOTE
from clothlab.protocols.sheets.markdown import render_markdown


def test_towel_markdown(towel_sheet):
    md = render_markdown(towel_sheet)
    assert md.startswith("# Task 2: towel folding — towel-big [bt], start [pg2]")
    for heading in (
        "### Fold 1",
        "### Fold 2",
        "### Fold 3",
        "## Summary",
        "## Comparison with the published baseline",
        "## Provenance",
    ):
        assert heading in md
    # fold 1: MAN 4/5, fold error mean of 4.8, 5.6, 7.2, 8.0; time 21, 22, 24, 25
    assert "| Fold 1 | 5 | n/a | n/a | 80.0 | 6.40 | 23.00 ± 3.33 |" in md
    assert "| Fold 2 | 5 | 80.0 | 60.0 | 60.0 |" in md
    assert "| fold error [%] | 6.40 | 2.77 |" in md  # the published 2.77 % is percent already
    assert "| time [s] | 23.00 | 24.35 |" in md
    assert "| F max [N] | 9.75 | not reported |" in md
    assert "Assumptions used: 2/6" in md and "- Towel dimensions: used" in md
    assert "- g2: (a, b) = (0.000, 0.500) of the length and width" in md
    assert "0123456789abcdef0123456789abcdef01234567" in md
    assert "1001, 1002, 1003, 1004, 1005" in md
    assert "MAN failed: fold not flat" in md
    assert "[trial1/video.mp4](trial1/video.mp4)" in md


def test_tablecloth_markdown(tablecloth_sheet):
    md = render_markdown(tablecloth_sheet)
    assert "| 1 | 2001 | 1 | 1 | 0.430 | 0.385 |" in md  # trial, seed, GR2, MAN, h1 [m], h2
    assert "| rotation error [%] |" in md and "| 46.00 |" in md  # published width error
    assert "| GR1 success [%] | n/a | not reported |" in md
    assert "- cloth starts flat on the table" in md
    assert ROTATION_NOTE in md
    assert "Assumptions used: 3/6" in md


def test_no_published_row(towel_factory):
    sheet = towel_factory("cr")
    assert sheet["published"] is None
    md = render_markdown(sheet)
    assert "no real-robot baseline" in md and "| time [s] | 23.00 | not reported |" in md
