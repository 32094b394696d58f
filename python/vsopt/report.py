"""The HTML report: one static page per result file, readable offline and sent on as one file.

    vsopt report F.h5 --html DIR [--csv DIR]          (the command line runs this module)
    /usr/bin/python3 -m vsopt.report F.h5 --html DIR [--csv DIR] [--title TEXT]

DIR/index.html holds everything (figures embedded as PNG data, no script, no network); --csv
writes the tidy tables (runs.csv, history.csv, fronts.csv) for pandas and spreadsheets. The
page reads only the file (a merged suite file or a suite's folder), like the notebooks, and
computes every number with vsopt.stats, whose docstring states the definitions. Its numbers
are also embedded as JSON (<script type="application/json" id="vsopt-numbers">), so that a test
or a notebook can check them: read_numbers(page) gives them back.

Exit status: 0 done; 2 bad input (no such file, not a result file, an output that is a file),
before any work; 1 a missing Python package (the line names the Debian package) or a failure.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
from pathlib import Path

# Debian's packages of the modules the report needs (docs/interface.md §13: Debian's python3).
REQUIRED = {"numpy": "python3-numpy", "pandas": "python3-pandas", "scipy": "python3-scipy",
            "h5py": "python3-h5py", "matplotlib": "python3-matplotlib"}
NUMBERS_ID = "vsopt-numbers"


def missing_packages() -> list[str]:
    """The Debian packages to install for the modules that are not importable."""
    return [package for module, package in REQUIRED.items()
            if importlib.util.find_spec(module) is None]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="vsopt report",
                                     description="The HTML report of a result file.")
    parser.add_argument("file", type=Path, help="result file, or folder of result files")
    parser.add_argument("--html", type=Path, help="folder of the page (index.html)")
    parser.add_argument("--csv", type=Path, help="folder of the tidy CSV tables")
    parser.add_argument("--title", help="title of the page (default: the file's name)")
    parser.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)),
                        help="processes drawing the figures (default: the cores available)")
    args = parser.parse_args(argv)
    where = "vsopt: report"
    if not args.html and not args.csv:
        print(f"{where}: give --html DIR and/or --csv DIR", file=sys.stderr)
        return 2
    if not args.file.exists():
        print(f"{where}: no file or folder '{args.file}'", file=sys.stderr)
        return 2
    for option, folder in (("--html", args.html), ("--csv", args.csv)):
        if folder is not None and folder.exists() and not folder.is_dir():
            print(f"{where}: {option}: '{folder}' is a file, not a folder", file=sys.stderr)
            return 2
    missing = missing_packages()
    if missing:
        print(f"{where}: Python modules missing under {sys.executable}: install "
              f"{' '.join(missing)} (apt-get install {' '.join(missing)})", file=sys.stderr)
        return 1

    from vsopt import resultfiles
    try:
        results = resultfiles.read(args.file)
    except resultfiles.ResultFileError as error:
        print(f"{where}: {error}", file=sys.stderr)
        return 2
    if args.csv:
        for path in resultfiles.write_csv(results, args.csv):
            print(f"wrote {path}", file=sys.stderr)
    if args.html:
        args.html.mkdir(parents=True, exist_ok=True)
        title = args.title or args.file.name
        page = build_page(results, title, links=_csv_links(args.html, args.csv),
                          jobs=max(1, args.jobs))
        target = args.html / "index.html"
        temporary = args.html / ".index.html.tmp"
        temporary.write_text(page, encoding="utf-8")
        temporary.replace(target)
        print(f"wrote {target}", file=sys.stderr)
    return 0


def _csv_links(html: Path, csv: Path | None) -> list[str]:
    if csv is None:
        return []
    if csv.resolve() == html.resolve():
        return ["runs.csv", "history.csv"]
    return [str((csv / name).resolve()) for name in ("runs.csv", "history.csv")]


def read_numbers(page) -> dict:
    """The numbers a page embeds (read back with json; inf as "inf", NaN as null)."""
    import json
    text = Path(page).read_text(encoding="utf-8")
    start = text.index(f'<script type="application/json" id="{NUMBERS_ID}">')
    start = text.index(">", start) + 1
    end = text.index("</script>", start)
    return json.loads(text[start:end].replace("<\\/", "</"))


# ------------------------------------------------------------------------------------------------
# The page


def build_page(results, title: str, links=(), jobs: int = 1) -> str:
    """The whole page as one string (see the module's docstring); `jobs` processes draw its
    sections."""
    from vsopt._page import Page
    return Page(results, title, list(links), jobs).html()


if __name__ == "__main__":
    sys.exit(main())
