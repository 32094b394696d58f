"""The HTML report in a real browser: Debian's headless Chromium opens the page that
`vsopt report --html` makes from the committed CI baseline, takes a screenshot (kept in the
test's output folder) and reports, from inside the page, that every figure loaded and how many
rows each run table has; the counts must be the file's."""

import html
import json
import re
import shutil
import subprocess
import tempfile
from collections import Counter

import h5py
import pytest
from PIL import Image

from conftest import CI_FILE, VSOPT_BIN

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
# Written into a copy of the page (the page itself has no script): after the load event, the
# natural size of every image and the rows of every run table, as JSON in a <pre>.
CHECK = """<script>
window.addEventListener("load", function () {
  var out = {
    images: Array.from(document.images).map(function (i) {
      return {alt: i.alt, complete: i.complete, width: i.naturalWidth, height: i.naturalHeight};
    }),
    tables: Array.from(document.querySelectorAll("table.runs")).map(function (t) {
      return {study: t.dataset.study, "case": t.dataset.case, rows: t.tBodies[0].rows.length};
    })
  };
  var pre = document.createElement("pre");
  pre.id = "vsopt-check";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>"""


def chromium(*args, timeout=180):
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
                              capture_output=True, text=True, timeout=timeout)


@pytest.mark.skipif(not shutil.which("chromium") and not shutil.which(CHROMIUM),
                    reason="chromium is not installed (setup.sh installs it)")
def test_page_loads_in_chromium(out_dir):
    page_dir = out_dir / "page"
    shutil.rmtree(page_dir, ignore_errors=True)
    done = subprocess.run([str(VSOPT_BIN), "report", str(CI_FILE), "--html", str(page_dir)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    page = (page_dir / "index.html").read_text()
    check = page_dir / "check.html"
    check.write_text(page.replace("</body>", CHECK + "</body>"))

    screenshot = out_dir / "screenshot.png"
    shot = chromium("--window-size=1280,2400", f"--screenshot={screenshot}", page_dir.as_uri()
                    + "/index.html")
    assert shot.returncode == 0, shot.stderr[-2000:]
    with Image.open(screenshot) as shot_image:
        # The page drawn, not a blank window: the header is dark, the figures have colour.
        assert shot_image.size == (1280, 2400)
        assert shot_image.convert("L").getextrema()[0] < 64
    print(f"screenshot: {screenshot}")

    dom = chromium("--virtual-time-budget=20000", "--dump-dom", check.as_uri())
    assert dom.returncode == 0, dom.stderr[-2000:]
    found = re.search(r'<pre id="vsopt-check">(.*?)</pre>', dom.stdout, re.S)
    assert found, "the check script did not run:\n" + dom.stdout[-2000:]
    result = json.loads(html.unescape(found.group(1)))

    images = result["images"]
    assert len(images) == page.count("<img ") > 0
    for image in images:
        assert image["complete"] and image["width"] > 0 and image["height"] > 0, image

    with h5py.File(CI_FILE) as f:
        expected = Counter((run.attrs["study"], run.attrs["case"]) for run in f["runs"].values())
    shown = Counter()
    for t in result["tables"]:
        shown[(t["study"], t["case"])] += t["rows"]
    assert shown == expected
    assert sum(shown.values()) == 30
