"""The HTML report in a real browser: Debian's headless Chromium opens the page that
`vsopt report --html` makes from the committed CI baseline, takes a screenshot (kept in the
test's output folder) and reports, from inside the page, that every figure loaded and how many
rows each run table has; the counts must be the file's. A second page, of zdt1 runs of
pagmo:nsga2, must show its front figure and its hypervolume table with the file's values."""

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
    }),
    hypervolume: Array.from(document.querySelectorAll("table.hypervolume")).map(function (t) {
      return Array.from(t.tBodies[0].rows).map(function (r) {
        return Array.from(r.cells).map(function (c) { return c.textContent; });
      });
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


def check_in_chromium(page_dir):
    """The page's images and tables as the check script reports them from inside Chromium,
    after asserting that every image loaded with a size."""
    page = (page_dir / "index.html").read_text()
    check = page_dir / "check.html"
    check.write_text(page.replace("</body>", CHECK + "</body>"))
    dom = chromium("--virtual-time-budget=20000", "--dump-dom", check.as_uri())
    assert dom.returncode == 0, dom.stderr[-2000:]
    found = re.search(r'<pre id="vsopt-check">(.*?)</pre>', dom.stdout, re.S)
    assert found, "the check script did not run:\n" + dom.stdout[-2000:]
    result = json.loads(html.unescape(found.group(1)))
    images = result["images"]
    assert len(images) == page.count("<img ") > 0
    for image in images:
        assert image["complete"] and image["width"] > 0 and image["height"] > 0, image
    return result


needs_chromium = pytest.mark.skipif(not shutil.which("chromium") and not shutil.which(CHROMIUM),
                                    reason="chromium is not installed (setup.sh installs it)")


@needs_chromium
def test_page_loads_in_chromium(out_dir):
    page_dir = out_dir / "page"
    shutil.rmtree(page_dir, ignore_errors=True)
    done = subprocess.run([str(VSOPT_BIN), "report", str(CI_FILE), "--html", str(page_dir)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    screenshot = out_dir / "screenshot.png"
    shot = chromium("--window-size=1280,2400", f"--screenshot={screenshot}", page_dir.as_uri()
                    + "/index.html")
    assert shot.returncode == 0, shot.stderr[-2000:]
    with Image.open(screenshot) as shot_image:
        # The page drawn, not a blank window: the header is dark, the figures have colour.
        assert shot_image.size == (1280, 2400)
        assert shot_image.convert("L").getextrema()[0] < 64
    print(f"screenshot: {screenshot}")

    result = check_in_chromium(page_dir)
    with h5py.File(CI_FILE) as f:
        expected = Counter((run.attrs["study"], run.attrs["case"]) for run in f["runs"].values())
    shown = Counter()
    for t in result["tables"]:
        shown[(t["study"], t["case"])] += t["rows"]
    assert shown == expected
    assert sum(shown.values()) == 30


@needs_chromium
def test_fronts_page_in_chromium(out_dir):
    # Two seeds of pagmo:nsga2 on zdt1, merged: the page has the fronts figure (a PNG that
    # loads) and one row of hypervolume with the two runs' median and quartiles as the file has
    # them (numpy's linear rule: of two values, q1 and q3 a quarter in from each end).
    runs = []
    for seed in (1, 2):
        runs.append(out_dir / f"zdt1_nsga2_s{seed}.h5")
        done = subprocess.run([str(VSOPT_BIN), "optimise", "--problem", "zdt1", "--optimiser",
                               "pagmo:nsga2", "--budget", "2000", "--seed", str(seed), "--out",
                               str(runs[-1])], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
    merged = out_dir / "zdt1.h5"
    merged.unlink(missing_ok=True)
    done = subprocess.run([str(VSOPT_BIN), "merge", *map(str, runs), "--out", str(merged)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    page_dir = out_dir / "fronts_page"
    shutil.rmtree(page_dir, ignore_errors=True)
    done = subprocess.run([str(VSOPT_BIN), "report", str(merged), "--html", str(page_dir)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    result = check_in_chromium(page_dir)
    assert [i["alt"] for i in result["images"]] == ["problem:zdt1: fronts and hypervolume"]
    with h5py.File(merged) as f:
        values = sorted(run["front"].attrs["hypervolume"] for run in f["runs"].values())
    low, high = values
    expected = (f"{(low + high) / 2:.6g} [{low + (high - low) / 4:.6g}, "
                f"{high - (high - low) / 4:.6g}]")
    assert 0 < low < high
    assert len(result["hypervolume"]) == 1 and len(result["hypervolume"][0]) == 1
    name, count, hypervolume, _, fraction = result["hypervolume"][0][0]
    assert (name, count, hypervolume) == ("pagmo:nsga2", "2", expected)
    # The fraction of zdt1's known front, r1 r2 - 1/3 from (1.1, 1.1) (docs/test_problems.md).
    assert fraction.split(" ")[0] == f"{(low + high) / 2 / (1.21 - 1 / 3):.4g}"
