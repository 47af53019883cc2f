"""The HTML report works in a real browser: headless Chromium loads it, its tables are there and
every image and video it references loads (slow: needs Debian's chromium; `make test-all`
installs it when missing)."""

import json
import re
import shutil
import subprocess

import pytest

from clothlab.protocols.runner import RunCfg, run_subtask

CHECK = """
<script>
window.addEventListener("load", () => {
  const imgs = [...document.images];
  const vids = [...document.querySelectorAll("video")];
  const done = () => {
    const out = {
      summary: !!document.getElementById("summary"),
      published: !!document.getElementById("published"),
      images: imgs.length, images_ok: imgs.filter(i => i.complete && i.naturalWidth > 0).length,
      videos: vids.length, videos_ok: vids.filter(v => v.readyState >= 1 && !v.error).length,
    };
    document.body.setAttribute("data-check", JSON.stringify(out));
  };
  Promise.all(vids.map(v => new Promise(r => {
    if (v.readyState >= 1 || v.error) return r();
    v.addEventListener("loadedmetadata", r); v.addEventListener("error", r);
  }))).then(done);
});
</script>
"""


@pytest.mark.slow
def test_the_html_report_loads_with_its_tables_images_and_video(tmp_path):
    browser = shutil.which("chromium")
    if browser is None:
        pytest.fail("chromium is missing: run `make test-all` (installs Debian's chromium)")
    cfg = RunCfg(task="towel", start="pg2", object_name="towel-small", strategy="idle", trials=2)
    run_subtask(cfg, tmp_path)
    page = (
        tmp_path / "check.html"
    )  # the report plus a probe script, beside it (same relative paths)
    html = (tmp_path / "score_sheet.html").read_text()
    page.write_text(html.replace("</body>", CHECK + "</body>"))
    dom = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
         "--virtual-time-budget=10000", "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120, check=True,
    ).stdout  # fmt: skip
    found = re.search(r'data-check="([^"]*)"', dom)
    assert found, "the probe did not run"
    check = json.loads(found.group(1).replace("&quot;", '"'))
    assert check["summary"] and check["published"]
    assert check["images"] >= 2 and check["images_ok"] == check["images"]
    assert check["videos"] == 2 and check["videos_ok"] == 2
    shot = tmp_path / "shot.png"
    subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                    f"--screenshot={shot}", "--window-size=1200,1600",
                    (tmp_path / "score_sheet.html").as_uri()],
                   capture_output=True, timeout=120, check=True)  # fmt: skip
    assert shot.stat().st_size > 10_000  # something was drawn
