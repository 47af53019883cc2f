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
