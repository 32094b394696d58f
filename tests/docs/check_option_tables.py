#!/usr/bin/python3
"""docs/command_line.md's option tables against the build's own (CTest docs.option_tables).

The tables of `harness.`, `stop.`, `lfopc.`, `dynamic-q.`, `nlopt.` and `ceres.` options are
written by hand, for people; the build lists its options from the code's option tables
(`vsopt optimise --help` for harness and stop, `vsopt list optimisers` for the optimisers). Fails,
naming the prefix and the key, when an option the build has is missing from its documented table
(a new option, undocumented) or a documented key is one the build does not have (a renamed or
removed one). `ipopt.` is a pass-through of Ipopt's own options: the keys the build lists for it
(vsopt's own and the defaults it sets) must be named on its paragraph. Before checking the build it checks itself on a small page with one
fault of each kind.

Usage: check_option_tables.py VSOPT SOURCE_DIR
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

TABLE_PREFIXES = ["harness", "stop", "lfopc", "dynamic-q", "nlopt", "ceres"]
# A line of the build's listings: "  nlopt.xtol_rel = ...: ..." (two spaces, prefix.key, " = ").
_LISTED = re.compile(r"^  ([a-z-]+)\.([A-Za-z0-9_.]+) = ")
# The paragraph that opens a prefix's table: "`nlopt.`:", "### `harness.` (every optimiser)", or
# "`lfopc.` (and, ...):"
_OPENER = re.compile(r"^(?:#+\s*)?`([a-z-]+)\.`")
_CELL_KEY = re.compile(r"`([A-Za-z0-9_.<>]+)`")


def build_options(vsopt: str) -> dict[str, set[str]]:
    """prefix -> the keys the build lists (the `sub.` keys of Dynamic-Q's subproblem aside:
    the docs give them as `sub.<key>`, LFOPC's keys)."""
    text = subprocess.run([vsopt, "optimise", "--help"], capture_output=True, text=True,
                          check=True).stdout
    text += subprocess.run([vsopt, "list", "optimisers"], capture_output=True, text=True,
                           check=True).stdout
    keys: dict[str, set[str]] = {}
    for line in text.splitlines():
        m = _LISTED.match(line)
        if m:
            prefix, key = m.groups()
            if prefix == "dynamic-q" and key.startswith("sub."):
                key = "sub.<key>"
            keys.setdefault(prefix, set()).add(key)
    return keys


def documented_options(page: str) -> tuple[dict[str, set[str]], dict[str, str]]:
    """prefix -> the keys of the first column of its table; prefix -> the paragraph opening it
    (for the pass-through prefixes, which have none)."""
    tables: dict[str, set[str]] = {}
    paragraphs: dict[str, str] = {}
    current = None
    for line in page.splitlines():
        opener = _OPENER.match(line)
        if opener:
            current = opener.group(1)
            paragraphs[current] = line
            continue
        if current is None:
            continue
        if line.startswith("|"):
            first = line.split("|")[1]
            if set(first.strip()) <= set("-: ") or first.strip() == "key":
                continue
            tables.setdefault(current, set()).update(_CELL_KEY.findall(first))
        elif line.strip() and current in tables:
            current = None  # the table has ended
        elif current in paragraphs and current not in tables:
            paragraphs[current] += " " + line
    return tables, paragraphs


def problems(built: dict[str, set[str]], page: str) -> list[str]:
    tables, paragraphs = documented_options(page)
    found = []
    for prefix in TABLE_PREFIXES:
        have, written = built.get(prefix, set()), tables.get(prefix, set())
        if not have:
            found.append(f"{prefix}.: the build lists no options (is the listing's format new?)")
        for key in sorted(have - written):
            found.append(f"{prefix}.{key}: an option of the build missing from its table")
        for key in sorted(written - have):
            found.append(f"{prefix}.{key}: documented, but the build has no such option")
    for key in sorted(built.get("ipopt", set())):
        if not re.search(r"`(?:ipopt\.)?" + re.escape(key) + r"[`=]", paragraphs.get("ipopt", "")):
            found.append(f"ipopt.{key}: listed by the build, not named on the ipopt. paragraph")
    return found


def self_test() -> None:
    built = {p: {"a", "b"} for p in TABLE_PREFIXES}
    built["ipopt"] = {"x_scaling"}
    page = "\n".join(
        [f"`{p}.`:\n\n| key | default | meaning |\n|---|---|---|\n| `a`, `b` | 1 | x |\n\nend"
         for p in TABLE_PREFIXES] + ["`ipopt.`: any option; vsopt's own `ipopt.x_scaling`."])
    assert problems(built, page) == [], problems(built, page)
    missing = page.replace("| `a`, `b` |", "| `a` |", 1)
    assert problems(built, missing) == ["harness.b: an option of the build missing from its table"]
    stale = page.replace("| `a`, `b` |", "| `a`, `b`, `c` |", 1)
    assert problems(built, stale) == ["harness.c: documented, but the build has no such option"]
    no_ipopt = page.replace("`ipopt.x_scaling`", "")
    assert problems(built, no_ipopt) == [
        "ipopt.x_scaling: listed by the build, not named on the ipopt. paragraph"]


def main() -> int:
    vsopt, source = sys.argv[1], Path(sys.argv[2])
    self_test()
    found = problems(build_options(vsopt), (source / "docs" / "command_line.md").read_text())
    for p in found:
        print(f"docs/command_line.md: {p}", file=sys.stderr)
    if not found:
        print("docs/command_line.md: every option table matches the build's")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
