#!/usr/bin/python3
"""The size limits of Meadow's code (issue #25's rule): no function in viewer/ or pipeline/
(tests excluded) over 80 lines, no file over 700. Functions and files already past them when the
rule came are listed in scripts/size_baseline.txt with their length then: each may shrink, not
grow, and a new one may not join them. Exit 1 with one line per breach (file, line, what and by
how much), 0 when all hold; lengths come from universal-ctags (a function from its first line to
its closing brace).

    scripts/check_sizes.py [--write-baseline]   (--write-baseline: record today's offenders)
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASELINE = os.path.join(ROOT, "scripts", "size_baseline.txt")
FUNCTION_LINES, FILE_LINES = 80, 700
DIRS = ("viewer", "pipeline")
SOURCES = (".cpp", ".h", ".hpp")


def sources():
    """The project's own files (git's list when this is a checkout: no build output or stray
    copies), under DIRS."""
    try:
        listed = subprocess.run(["git", "ls-files", *DIRS], cwd=ROOT, check=True, capture_output=True,
                                text=True).stdout.split()
        return [f for f in listed if f.endswith(SOURCES)]
    except (OSError, subprocess.CalledProcessError):
        found = []
        for d in DIRS:
            for base, _, files in os.walk(os.path.join(ROOT, d)):
                found += [os.path.relpath(os.path.join(base, f), ROOT) for f in files if f.endswith(SOURCES)]
        return found


def ctags(files):
    """universal-ctags' JSON tags of the functions in `files`, or exit 2 saying what is missing."""
    try:
        version = subprocess.run(["ctags", "--version"], capture_output=True, text=True).stdout
    except OSError:
        version = ""
    if "Universal Ctags" not in version:
        sys.exit("check_sizes: error: needs universal-ctags (Debian's universal-ctags; scripts/setup.sh "
                 "installs it) as ctags" + (f", found: {version.splitlines()[0]}" if version else ""))
    run = subprocess.run(["ctags", "--output-format=json", "--c++-kinds=f", "--fields=+neS", "-f", "-", *files],
                         cwd=ROOT, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"check_sizes: error: ctags failed: {run.stderr.strip()}")
    return run.stdout


def measure():
    """{key: (lines, where)} for every function and file past the limits."""
    files = sorted(sources())
    out = ctags(files)
    over = {}
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get("kind") != "function" or "end" not in tag:
            continue
        n = tag["end"] - tag["line"] + 1
        if n <= FUNCTION_LINES:
            continue
        scope = tag.get("scope", "")
        # Anonymous namespaces get a made-up name per run: not part of a function's identity.
        scope = "::".join(p for p in scope.split("::") if not p.startswith("__anon"))
        # The signature too: an overload is a function of its own.
        key = f"function {tag['path']} {scope + '::' if scope else ''}{tag['name']}{tag.get('signature', '')}"
        if n > over.get(key, (0, ""))[0]:
            over[key] = (n, f"{tag['path']}:{tag['line']}")
    for f in files:
        with open(os.path.join(ROOT, f), encoding="utf-8", errors="replace") as fh:
            n = sum(1 for _ in fh)
        if n > FILE_LINES:
            over[f"file {f}"] = (n, f"{f}:1")
    return over


def read_baseline():
    base = {}
    if os.path.exists(BASELINE):
        with open(BASELINE) as f:
            for line in f:
                line = line.strip()
                if line and not line.startswith("#"):
                    n, key = line.split(" ", 1)
                    base[key] = int(n)
    return base


def main():
    over = measure()
    if "--write-baseline" in sys.argv[1:]:
        with open(BASELINE, "w") as f:
            f.write("# Functions over 80 lines and files over 700 when the limits came (scripts/check_sizes.py):\n"
                    "# each may shrink, none may grow. Remove a line once its function or file is within the limit.\n")
            for key in sorted(over):
                f.write(f"{over[key][0]} {key}\n")
        print(f"check_sizes: {len(over)} offenders recorded in {os.path.relpath(BASELINE, ROOT)}")
        return 0
    base = read_baseline()
    breaches = []
    for key, (n, where) in sorted(over.items()):
        kind, name = key.split(" ", 1)
        limit = FUNCTION_LINES if kind == "function" else FILE_LINES
        if key not in base:
            breaches.append(f"{where}: {kind} {name} is {n} lines, over the limit of {limit}")
        elif n > base[key]:
            breaches.append(f"{where}: {kind} {name} grew to {n} lines (it was {base[key]}; the limit is {limit})")
    for key in sorted(set(base) - set(over)):
        print(f"check_sizes: note: {key.split(' ', 1)[1]} is within the limit now: remove it from "
              f"{os.path.relpath(BASELINE, ROOT)}")
    for b in breaches:
        print(b, file=sys.stderr)
    if breaches:
        return 1
    rest = f", but {len(over)} recorded before the rule, none grown" if over else ""
    print(f"check_sizes: every function within {FUNCTION_LINES} lines and file within {FILE_LINES}{rest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
