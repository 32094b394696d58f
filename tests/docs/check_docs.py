#!/usr/bin/python3
"""The repository documents itself: checks its citations, its links and the hostile corpus's count
(CTest docs.citations).

Fails, naming the file and line, when
  1. a tracked file cites the design material outside the repository (a path into a `shared/`
     folder next to the checkout, or INTERFACE.md / MODEL.md / ... by name) instead of docs/;
  2. a `docs/<page>.md` cited anywhere does not exist;
  3. a `docs/interface.md §N` cited is not a section of docs/interface.md;
  4. a relative link in docs/*.md or README.md points to a missing file or heading;
  5. a count of the hostile inputs, "`tests/hostile/` (N cases", is not the number of case
     folders tests/hostile/<class>/<case>/.
Before checking the repository it checks itself on a small tree with one fault of each kind.

Usage: check_docs.py SOURCE_DIR
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

# Built from pieces so that this file does not cite what it forbids.
_SHARED = "sha" + "red"
_OUTSIDE = [
    (re.compile(r"(?:\.\./)+" + _SHARED + r"\b|\b" + _SHARED + r"/(?:reference|design)/"),
     "a path outside the repository"),
    (re.compile(r"\bINTER" + r"FACE(?:\.md)?\s*§"), "the design's interface (cite docs/interface.md §N)"),
]
_DESIGN_FILES = ["INTER" + "FACE", "MO" + "DEL", "ALGO" + "RITHMS", "COM" + "FORT", "RO" + "ADS",
                 "VEHI" + "CLES", "TEST_" + "PROBLEMS", "LIBRA" + "RIES", "ARCHI" + "TECTURE",
                 "ST" + "YLE"]
_OUTSIDE.append((re.compile(r"(?<![\w/])(?:" + "|".join(_DESIGN_FILES) + r")\.md\b"),
                 "a design document outside the repository (cite its docs/ page)"))

_DOCS_CITATION = re.compile(r"(?<![\w./-])docs/([\w-]+)\.md")
_INTERFACE_SECTIONS = re.compile(
    r"(?<![\w./-])docs/interface\.md((?:\s*(?:,|and|or|to|–)?\s*§\s*\d+)+)")
_LINK = re.compile(r"!?\[[^\]]*\]\(([^()\s]+)(?:\s+\"[^\"]*\")?\)")
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_HOSTILE_COUNT = re.compile(r"`tests/hostile/`\s*\((\d+) cases")


def tracked_files(root: Path) -> list[Path]:
    """The files git tracks under root; every file when root is not a git checkout."""
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], check=True,
                             capture_output=True).stdout
        return [root / p for p in out.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = [d for d in dirnames if d != ".git" and not d.startswith("build")]
            files += [Path(dirpath) / f for f in filenames]
        return files


def text_of(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError):
        return None  # binary (HDF5 baselines, ...) or unreadable: nothing to cite


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]|<[^>]*>", "", heading).strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -")
    return text.replace(" ", "-")


def anchors(markdown: str) -> set[str]:
    found: set[str] = set()
    counts: dict[str, int] = {}
    fenced = False
    for line in markdown.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        m = None if fenced else _HEADING.match(line)
        if m:
            base = slug(m.group(2))
            n = counts.get(base, 0)
            counts[base] = n + 1
            found.add(base if n == 0 else f"{base}-{n}")
    return found


def interface_sections(root: Path) -> set[int]:
    text = text_of(root / "docs" / "interface.md") or ""
    return {int(m.group(1)) for m in re.finditer(r"^## (\d+)\.\s", text, re.MULTILINE)}


def hostile_cases(root: Path) -> int:
    """The case folders of the corpus of hostile inputs, tests/hostile/<class>/<case>/."""
    corpus = root / "tests" / "hostile"
    if not corpus.is_dir():
        return 0
    return sum(1 for c in corpus.iterdir() if c.is_dir() for case in c.iterdir() if case.is_dir())


def check(root: Path) -> list[str]:
    root = root.resolve()
    problems: list[str] = []
    sections = interface_sections(root)
    cases = hostile_cases(root)
    files = tracked_files(root)
    itself = Path(__file__).resolve()  # its self-test holds faults on purpose
    for path in files:
        if path.resolve() == itself:
            continue
        text = text_of(path)
        if text is None:
            continue
        rel = path.relative_to(root)
        for number, line in enumerate(text.splitlines(), 1):
            where = f"{rel}:{number}"
            for pattern, what in _OUTSIDE:
                for m in pattern.finditer(line):
                    problems.append(f"{where}: cites {what}: '{m.group(0)}'")
            for m in _DOCS_CITATION.finditer(line):
                if not (root / "docs" / f"{m.group(1)}.md").is_file():
                    problems.append(f"{where}: cites docs/{m.group(1)}.md, which does not exist")
            for m in _INTERFACE_SECTIONS.finditer(line):
                for n in map(int, re.findall(r"\d+", m.group(1))):
                    if n not in sections:
                        problems.append(f"{where}: cites docs/interface.md §{n}, which is not a "
                                        f"section (sections: {sorted(sections)})")
            for m in _HOSTILE_COUNT.finditer(line):
                if int(m.group(1)) != cases:
                    problems.append(f"{where}: counts {m.group(1)} hostile cases; tests/hostile/ "
                                    f"has {cases}")

    pages = [p for p in files if p.suffix == ".md" and
             (p.parent == root / "docs" or root / "docs" in p.parents or p == root / "README.md")]
    for page in pages:
        text = text_of(page) or ""
        rel = page.relative_to(root)
        fenced = False
        for number, line in enumerate(text.splitlines(), 1):
            if line.lstrip().startswith("```"):
                fenced = not fenced
            if fenced:
                continue
            for m in _LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                file_part, _, anchor = target.partition("#")
                resolved = (page.parent / file_part).resolve() if file_part else page
                where = f"{rel}:{number}"
                if not resolved.exists():
                    problems.append(f"{where}: link to '{target}': no such file")
                    continue
                if anchor and resolved.suffix == ".md":
                    if anchor not in anchors(text_of(resolved) or ""):
                        problems.append(f"{where}: link to '{target}': no heading "
                                        f"'#{anchor}' in {resolved.relative_to(root)}")
    return problems


def self_test() -> None:
    """One fault of each kind in a small tree must be found, and nothing else."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        (root / "docs").mkdir()
        (root / "docs" / "interface.md").write_text("# I\n\n## 1. One\n\n## 2. Two `x`\n")
        (root / "docs" / "model.md").write_text(
            "[ok](interface.md#2-two-x) [bad anchor](interface.md#3-three) [gone](nothing.md)\n"
            "```\n[inside a code block](ignored.md)\n```\n")
        (root / "README.md").write_text("[ok](docs/model.md) [web](https://example.org/x.md)\n"
                                        "`tests/hostile/` (2 cases) and `tests/hostile/` (3 cases)\n")
        for case in ("vehicle/a", "vehicle/b"):
            (root / "tests" / "hostile" / case).mkdir(parents=True)
        (root / "code.cpp").write_text(
            "// docs/model.md, docs/interface.md §1 and §2: fine\n"
            "// see ../" + _SHARED + "/design/x.md\n"
            "// docs/missing.md\n"
            "// docs/interface.md §2, §7\n"
            "// MO" + "DEL.md says\n")
        found = check(root)
        expected = [
            "code.cpp:2: cites a path outside",
            "code.cpp:3: cites docs/missing.md",
            "code.cpp:4: cites docs/interface.md §7",
            "code.cpp:5: cites a design document",
            "docs/model.md:1: link to 'interface.md#3-three'",
            "docs/model.md:1: link to 'nothing.md'",
            "README.md:2: counts 3 hostile cases",
        ]
        missing = [e for e in expected if not any(f.startswith(e) for f in found)]
        extra = [f for f in found if not any(f.startswith(e) for e in expected)]
        if missing or extra or len(found) != len(expected):
            sys.exit("check_docs.py self-test failed:\n  not found: " + repr(missing) +
                     "\n  unexpected: " + repr(extra) + "\n  all: " + repr(found))


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    self_test()
    problems = check(Path(sys.argv[1]))
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s): cite docs/<page>.md (docs/README.md lists them) and "
              "docs/interface.md §N", file=sys.stderr)
        return 1
    print("docs: citations and links ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
