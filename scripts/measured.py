#!/usr/bin/env python3
"""Which sources a measurement page of the book measured, and whether they are still the ones.

A measurement (the timings of `make timings`, the benchmarks of `make bench-report`, the first
build of `make build-timings`) is of the code as it was when it ran. Its page carries a stamp: the date, the commit and a fingerprint of
the files that decide the numbers. `make test` checks every stamp against the sources as they
are now, and fails on a page older than the code it measures: rerun the make target it names
(on a quiet machine) and commit the page.

  measured.py stamp KIND          print the stamp of KIND (timings, benchmarks, build) for the page
  measured.py check PAGE [PAGE]   exit 1 if a page's stamp is missing or no longer matches

The fingerprint is a SHA-256 over the path and content of every file under KIND's paths that
git tracks (read from the working tree, so a measurement of uncommitted changes matches once
they are committed as measured); outside a git checkout, of every file under them.
Standard library only.
"""

import hashlib
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# What decides the numbers of each page: the code that runs, its inputs and the script that
# measures. (The benchmarks measure the model crate and the SciPy peers.)
PATHS = {
    "timings": ["src", "Cargo.toml", "Cargo.lock", "data/params", "scripts/timings.py"],
    "benchmarks": ["src/model", "benches", "bench", "Cargo.toml", "Cargo.lock"],
    "build": ["Cargo.toml", "Cargo.lock", "src/model/Cargo.toml", "src/replication/Cargo.toml",
              "src/explorer/Cargo.toml", "scripts/build-timings.py"],
}

# The make target that remeasures each kind.
REMEASURE = {"timings": "timings", "benchmarks": "bench-report", "build": "build-timings"}

STAMP = re.compile(r"<!-- measured: (\w+) sha256:([0-9a-f]{64}) -->")


def files(paths):
    try:
        out = subprocess.run(["git", "ls-files", "-z", "--", *paths], cwd=ROOT, check=True,
                             capture_output=True).stdout
        return sorted(p for p in out.decode().split("\0") if p)
    except (OSError, subprocess.CalledProcessError):
        found = []
        for p in paths:
            full = os.path.join(ROOT, p)
            if os.path.isfile(full):
                found.append(p)
            for d, _, names in os.walk(full):
                found.extend(os.path.relpath(os.path.join(d, n), ROOT) for n in names)
        return sorted(found)


def fingerprint(kind):
    h = hashlib.sha256()
    for p in files(PATHS[kind]):
        full = os.path.join(ROOT, p)
        if not os.path.isfile(full):  # tracked but deleted in the working tree
            continue
        h.update(p.encode() + b"\0")
        with open(full, "rb") as f:
            h.update(f.read())
        h.update(b"\0")
    return h.hexdigest()


def commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, check=True,
                              capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def stamp(kind):
    return (f"Measured on {time.strftime('%Y-%m-%d', time.gmtime())} on the sources of commit "
            f"`{commit()}` (their fingerprint is checked by `make test`: a page older than the code "
            f"it measures fails it).\n<!-- measured: {kind} sha256:{fingerprint(kind)} -->")


def check(pages):
    stale = []
    for page in pages:
        with open(page, encoding="utf-8") as f:
            m = STAMP.search(f.read())
        if not m:
            stale.append(f"{page}: no measurement stamp")
        elif m.group(1) not in PATHS:
            stale.append(f"{page}: unknown kind {m.group(1)}")
        elif m.group(2) != fingerprint(m.group(1)):
            stale.append(f"{page}: measured other sources than these ({', '.join(PATHS[m.group(1)])} "
                         f"changed since): rerun `make {REMEASURE[m.group(1)]}` on a quiet machine and "
                         "commit the page")
    for s in stale:
        print(f"measured: {s}")
    if not stale:
        print(f"measured: {', '.join(pages)} measured the current sources")
    return 1 if stale else 0


def main(argv):
    if len(argv) == 2 and argv[0] == "stamp" and argv[1] in PATHS:
        print(stamp(argv[1]))
        return 0
    if len(argv) >= 2 and argv[0] == "check":
        return check(argv[1:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
