def test_a_dressing_sheet_notes_its_layout_and_neckband():
    from clothlab.protocols.sheet import dressing_scene_note

    now = dressing_scene_note({"layout": "pedestals", "collar_stretch_n_m": 300.0})
    assert "'pedestals'" in now and "0.13 m pedestals" in now and "300 N/m" in now
    old = dressing_scene_note({"collar_stretch_n_m": None})  # a run from before the layouts
    assert "'table'" in old and "no neckband" in old
    assert "no neckband" in dressing_scene_note({"layout": "pedestals", "collar_stretch_n_m": 0.0})


def test_a_run_written_before_the_layouts_reads_as_the_table_layout_with_no_band():
    from clothlab.protocols.dressing_layout import as_written

    assert as_written({"collar_stretch_n_m": None}) == ("table", 0.0)
    assert as_written({}) == ("table", 0.0)
    assert as_written({"layout": "pedestals", "collar_stretch_n_m": 300}) == ("pedestals", 300.0)


def test_a_sheet_without_recordings_shows_the_layouts_table(tmp_path):
    """A run whose recordings are not there (none made yet, or left behind when it was copied)
    still shows the table its layout puts under the head, not the protocol's default table."""
    import json

    from clothlab.platform.provenance import provenance
    from clothlab.protocols.report import build_run_sheet
    from clothlab.protocols.runner import RUN_FILE, RunCfg

    for layout, old in (("pedestals", False), ("table", False), ("table", True)):
        cfg = RunCfg(task="dressing", start="pg2", object_name="hm-s", strategy="dressing",
                     head="sh", layout=layout).to_dict()  # fmt: skip
        if old:  # written before the layouts: no key
            del cfg["layout"]
        (tmp_path / RUN_FILE).write_text(json.dumps(
            {"config": cfg, "seeds": {"1": 1}, "provenance": provenance()}))  # fmt: skip
        height = {"pedestals": 0.60, "table": 0.73}[layout]
        assert build_run_sheet(tmp_path)["table_size_m"] == [1.40, 1.20, height]
    cfg = RunCfg(task="towel", start="pg2", object_name="towel-big", strategy="towel-fold")
    (tmp_path / RUN_FILE).write_text(json.dumps(
        {"config": cfg.to_dict(), "seeds": {"1": 1}, "provenance": provenance()}))  # fmt: skip
    assert build_run_sheet(tmp_path)["table_size_m"][2] == 0.73
