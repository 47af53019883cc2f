import json

import openpyxl
import pytest

from clothlab.errors import ConfigError
from clothlab.platform.atomic import to_jsonable
from clothlab.protocols.sheets import FILE_NAMES, write_all


def test_write_all(towel_sheet, run_dir):
    paths = write_all(towel_sheet, run_dir)
    assert set(paths) == {"json", "csv", "md", "html", "xlsx"}
    for kind, path in paths.items():
        assert path == run_dir / FILE_NAMES[kind] and path.is_file()
        assert path.name == f"score_sheet.{kind}"
    assert json.loads(paths["json"].read_text()) == to_jsonable(towel_sheet)
    assert openpyxl.load_workbook(paths["xlsx"]).worksheets[0]["D18"].value == 1
    assert not list(run_dir.glob(".*.tmp"))


def test_xlsx_only_where_the_template_holds_the_sheet(tablecloth_factory, tmp_path):
    eight = tablecloth_factory("pg2", n=8)
    paths = write_all(eight, tmp_path / "auto")
    assert "xlsx" not in paths and paths["md"].is_file()
    assert not (tmp_path / "auto" / "score_sheet.xlsx").exists()
    assert "xlsx" not in write_all(tablecloth_factory("pg2"), tmp_path / "off", xlsx=False)
    with pytest.raises(ConfigError, match="5 trials"):
        write_all(eight, tmp_path / "on", xlsx=True)
    assert (tmp_path / "on" / "score_sheet.json").is_file()  # the canonical record came first
