"""Sharing identical pictures of a saved workbook package."""

import zipfile

from clothlab.protocols.sheets.xlsx_media import share_media

REL = '<Relationship Type="image" Target="{}" Id="rId{}"/>'  # the shape of a drawing's relations


def _package(path, targets: list[str]) -> None:
    rels = (
        "<Relationships>"
        + "".join(REL.format(t, i) for i, t in enumerate(targets))
        + "</Relationships>"
    )
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("xl/media/image1.png", b"picture A")
        z.writestr("xl/media/image2.png", b"picture B")
        z.writestr("xl/media/image10.png", b"picture A")
        z.writestr("xl/media/image3.png", b"picture A")
        z.writestr("xl/drawings/_rels/drawing1.xml.rels", rels)
        z.writestr("xl/worksheets/sheet1.xml", b"<worksheet>../media/image3.png</worksheet>")


def test_duplicates_are_dropped_and_every_relation_retargeted(tmp_path):
    path = tmp_path / "w.xlsx"
    targets = [
        "/xl/media/image1.png",
        "/xl/media/image2.png",
        "../media/image10.png",
        "/xl/media/image3.png",
        "/xl/worksheets/sheet1.xml",
    ]
    _package(path, targets)
    assert share_media(path) == 2
    with zipfile.ZipFile(path) as z:
        assert sorted(n for n in z.namelist() if "media" in n) == [
            "xl/media/image1.png",
            "xl/media/image2.png",
        ]
        rels = z.read("xl/drawings/_rels/drawing1.xml.rels").decode()
        assert z.read("xl/media/image2.png") == b"picture B"
        # parts other than relations are copied byte for byte
        assert z.read("xl/worksheets/sheet1.xml") == b"<worksheet>../media/image3.png</worksheet>"
    assert rels.count('Target="/xl/media/image1.png"') == 2
    assert 'Target="../media/image1.png"' in rels
    assert (
        'Target="/xl/media/image2.png"' in rels and "image3" not in rels and "image10" not in rels
    )
    assert 'Target="/xl/worksheets/sheet1.xml"' in rels


def test_a_package_without_duplicates_is_left_alone(tmp_path):
    path = tmp_path / "w.xlsx"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("xl/media/image1.png", b"A")
        z.writestr("xl/media/image2.png", b"B")
    before = path.read_bytes()
    assert share_media(path) == 0
    assert path.read_bytes() == before
