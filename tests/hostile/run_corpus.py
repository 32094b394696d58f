"""Runs the corpus of hostile inputs (tests/hostile/<class>/<case>/case.toml) against vsopt.

Each case is a folder with the hostile files and case.toml:

    what = "driver seat 500 m ahead of the centre of gravity"
    args = ["simulate", "--vehicle", "vehicle.toml", "--road", "{root}/model/roads/ditch_bump.toml",
            "--speed", "20"]
    status = 2                    # the exit status vsopt must give
    names = ["vehicle.toml", "driver.x"]   # what its one line on stderr must name
    # optional:
    fifo = ["pipe.toml"]          # FIFOs made in the work folder before the run (git keeps none)
    folders = ["empty_folder"]    # empty folders made there (git keeps none)
    absent = ["out.h5"]           # files that must not exist after the run
    tmpfs = "full"                # a 64 KB tmpfs mounted there (root only; skipped otherwise)
    tmpfs_options = "ro"          # more mount options for it ("ro": a read-only file system)
    result_defect = "f_best_missing"   # run.h5 written there: a run with that defect
                                       # (result/make_files.py)

The case runs in a copy of its folder (so outputs never land in the repository), with `{root}`
replaced by the repository (in `args` and inside its .toml and .csv files) and `{work}` by the
copy. Every case must: end within the timeout (a
hang is a failure), exit with `status`, print exactly one line on stderr starting "vsopt: " that
names every entry of `names` (and no C++ internals: "filesystem error", "std::", "terminate",
"bad_alloc"), print nothing on stdout when refused (status 2), and leave no temporary file
(*.tmp*) behind.

usage: run_corpus.py VSOPT ROOT [--class CLASS]... [--jobs N] [--list]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
FORBIDDEN = ["filesystem error", "std::", "terminate called", "bad_alloc", "Segmentation"]
TIMEOUT_S = 20.0
# Files whose `{root}` is replaced by the repository (a study naming a shipped vehicle).
TEXT_SUFFIXES = {".toml", ".csv"}


def cases(classes: list[str]) -> list[Path]:
    found = sorted(p.parent for p in HERE.glob("*/*/case.toml"))
    return [c for c in found if not classes or c.parent.name in classes]


def can_mount() -> bool:
    return os.geteuid() == 0 and shutil.which("mount") is not None


def run_case(vsopt: str, root: Path, case: Path) -> tuple[Path, list[str], str]:
    """The problems of one case ([] when it passes) and a note (skipped, or the message)."""
    spec = tomllib.loads((case / "case.toml").read_text())
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="vsopt_hostile_") as tmp:
        work = Path(tmp) / case.name
        shutil.copytree(case, work, symlinks=True)
        for path in work.rglob("*"):
            if path.is_file() and not path.is_symlink() and path.suffix in TEXT_SUFFIXES:
                text = path.read_text(errors="surrogateescape")
                if "{root}" in text:
                    path.write_text(text.replace("{root}", str(root)), errors="surrogateescape")
        if "result_defect" in spec:
            if str(HERE / "result") not in sys.path:
                sys.path.insert(0, str(HERE / "result"))
            import make_files  # h5py: only the result cases need it
            make_files.write_defective(spec["result_defect"], work / "run.h5")
        for name in spec.get("fifo", []):
            os.mkfifo(work / name)
        for name in spec.get("folders", []):
            (work / name).mkdir(parents=True, exist_ok=True)
        mounted = None
        if "tmpfs" in spec:
            if not can_mount():
                return case, [], "skipped (mounting a tmpfs needs root)"
            mounted = work / spec["tmpfs"]
            mounted.mkdir(exist_ok=True)
            options = ",".join(["size=64k", *filter(None, [spec.get("tmpfs_options")])])
            done = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(mounted)],
                                  capture_output=True, text=True)
            if done.returncode != 0:
                return case, [], f"skipped (mount not allowed here: {done.stderr.strip()})"
        try:
            args = [a.replace("{root}", str(root)).replace("{work}", str(work))
                    for a in spec["args"]]
            try:
                done = subprocess.run([vsopt, *args], cwd=work, stdin=subprocess.DEVNULL,
                                      capture_output=True, text=True, timeout=TIMEOUT_S)
            except subprocess.TimeoutExpired:
                return case, [f"hung: no exit within {TIMEOUT_S:g} s"], ""
            lines = done.stderr.splitlines()
            if done.returncode != spec["status"]:
                problems.append(f"exit status {done.returncode}, expected {spec['status']}")
            if len(lines) != 1 or not lines[0].startswith("vsopt: "):
                problems.append(f"{len(lines)} lines on stderr, expected one 'vsopt: ...' line")
            message = "\n".join(lines)
            for name in spec.get("names", []):
                if name not in message:
                    problems.append(f"the message does not name {name!r}")
            for word in FORBIDDEN:
                if word in done.stderr:
                    problems.append(f"the message shows {word!r}")
            if spec["status"] == 2 and done.stdout.strip():
                problems.append("refused, but printed on stdout: " + done.stdout.strip()[:200])
            for name in spec.get("absent", []):
                if (work / name).exists():
                    problems.append(f"{name} exists after the run")
            left = [str(p.relative_to(work)) for p in work.rglob("*") if ".tmp" in p.name]
            if left:
                problems.append("temporaries left behind: " + ", ".join(left))
            if problems:
                problems.append("stderr was: " + done.stderr.strip()[:500])
            note = f"exit {done.returncode}: {done.stderr.strip()}"
        finally:
            if mounted is not None:
                subprocess.run(["umount", str(mounted)], capture_output=True)
    return case, problems, note


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("vsopt")
    parser.add_argument("root", type=Path)
    parser.add_argument("--class", dest="classes", action="append", default=[])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--list", action="store_true", help="list the cases and their counts")
    parser.add_argument("--show", action="store_true", help="print every message")
    args = parser.parse_args()
    args.vsopt = str(Path(args.vsopt).resolve())
    args.root = args.root.resolve()
    selected = cases(args.classes)
    if not selected:
        print("run_corpus: no cases found", file=sys.stderr)
        return 1
    if args.list:
        by_class: dict[str, int] = {}
        for case in selected:
            spec = tomllib.loads((case / "case.toml").read_text())
            by_class[case.parent.name] = by_class.get(case.parent.name, 0) + 1
            print(f"{case.parent.name}/{case.name}: exit {spec['status']}: {spec['what']}")
        print(", ".join(f"{k} {v}" for k, v in by_class.items()), f"= {len(selected)} cases")
        return 0
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for case, problems, note in pool.map(lambda c: run_case(args.vsopt, args.root, c),
                                             selected):
            label = f"{case.parent.name}/{case.name}"
            if problems:
                failed += 1
                print(f"FAIL {label}")
                for p in problems:
                    print(f"     {p}")
            elif note.startswith("skipped") or args.show:
                print(f"{'note' if note.startswith('skipped') else 'ok  '} {label}: {note}")
    print(f"{len(selected) - failed} of {len(selected)} hostile inputs refused as expected")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
