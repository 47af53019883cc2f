import base64
from html.parser import HTMLParser

from clothlab.protocols.sheets.html import render_html, write_html


class Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.tables, self.images, self.videos, self.text = [], {}, [], [], []
        self._table = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        if tag == "table":
            self._table = a.get("id")
            self.tables.setdefault(self._table, [])
        elif tag == "img":
            self.images.append(a["src"])
        elif tag == "video":
            self.videos.append(a["src"])

    def handle_endtag(self, tag):
        if tag == "table":
            self._table = None

    def handle_data(self, data):
        self.text.append(data)
        if self._table is not None:
            self.tables[self._table].append(data)


def parse(text: str) -> Page:
    page = Page()
    page.feed(text)
    page.close()
    return page


def test_page_is_self_contained(towel_sheet, run_dir, png_data):
    page = parse(render_html(towel_sheet, run_dir))
    assert {"summary", "published"} <= set(page.tables)
    assert "80.0" in page.tables["summary"] and "2.77" in page.tables["published"]
    assert "not reported" in page.tables["published"]
    assert "style" in page.tags and "link" not in page.tags and "script" not in page.tags
    assert len(page.images) == 5  # two snapshots, grasps, forces, final of trial 1
    prefix = "data:image/png;base64,"
    assert all(src.startswith(prefix) for src in page.images)
    assert base64.b64decode(page.images[0][len(prefix) :]) == png_data
    assert page.videos == ["trial1/video.mp4"]
    text = "".join(page.text)
    assert "missing: trial2/snap_missing.png" in text
    assert "Task 2: towel folding" in text and "Assumptions used: 2/6" in text


def test_missing_run_folder_does_not_crash(towel_sheet, tmp_path):
    text = "".join(parse(render_html(towel_sheet, tmp_path / "nowhere")).text)
    assert "missing: trial1/grasps.png" in text and "missing: trial1/video.mp4" in text


def test_write_html_links_video_relative_to_the_page(towel_sheet, run_dir):
    path = write_html(towel_sheet, run_dir, run_dir / "report" / "page.html")
    page = parse(path.read_text(encoding="utf-8"))
    assert page.videos == ["../trial1/video.mp4"]
