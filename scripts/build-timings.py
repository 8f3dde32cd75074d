#!/usr/bin/env python3
"""Where a first build's time goes: the book's fragment of it.

`make build-timings` runs this: `cargo build --release --bin piezowing --timings` (what `make
figures` builds) into an empty temporary target folder, so every crate is compiled as on a new
machine (the registry's downloads are not in it: cargo's own cache serves them), then reads
cargo's timing report and writes the longest compilation units, the share of polars, and the
crates built in two versions (`cargo tree --duplicates`, with what pulls each in). Like the
other measurements, the fragment carries the stamp of scripts/measured.py, and `make test`
fails when Cargo.toml or Cargo.lock have changed since.

Usage: build-timings.py --out book/src/generated/build_timings.md [--top 12]
Standard library only.
"""

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def unit_data(html):
    """The units of cargo's timing report (its `UNIT_DATA` array)."""
    m = re.search(r"const UNIT_DATA = (\[.*?\]);\s*\n", html, re.S)
    if not m:
        raise SystemExit("build-timings: no UNIT_DATA in cargo's timing report")
    return json.loads(m.group(1))


def duplicates():
    """{crate: [(version, [dependents])]} of the crates the binary builds in two versions."""
    host = subprocess.run(["rustc", "-vV"], check=True, capture_output=True, text=True).stdout
    triple = re.search(r"^host: (\S+)", host, re.M).group(1)
    out = subprocess.run(["cargo", "tree", "--duplicates", "-e", "normal,build", "--depth", "1",
                          "--target", triple, "-p", "piezowing"], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    found = {}
    for block in out.strip().split("\n\n"):
        lines = block.splitlines()
        name, version = lines[0].split()[:2]
        users = sorted({re.sub(r"^[│├└─ ]+", "", l).split()[0] for l in lines[1:]})
        found.setdefault(name, [])
        if all(v != version for v, _ in found[name]):
            found[name].append((version, users))
    return {k: v for k, v in found.items() if len(v) > 1}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--top", type=int, default=12)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="piezowing-build-") as target:
        env = dict(os.environ, CARGO_TARGET_DIR=target, CARGO_TERM_COLOR="never")
        start = time.monotonic()
        subprocess.run(["cargo", "build", "--release", "--bin", "piezowing", "--timings"], cwd=ROOT,
                       env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.monotonic() - start
        reports = sorted(glob.glob(os.path.join(target, "cargo-timings", "cargo-timing*.html")))
        with open(reports[-1], encoding="utf-8") as f:
            units = unit_data(f.read())
    total = sum(u["duration"] for u in units)
    polars = sum(u["duration"] for u in units if u["name"].startswith("polars"))
    longest = sorted(units, key=lambda u: -u["duration"])[:args.top]
    stamp = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "measured.py"), "stamp", "build"],
                           check=True, capture_output=True, text=True).stdout.strip()
    cores = os.cpu_count() or 1
    lines = [stamp, "",
             f"`cargo build --release --bin piezowing --timings` into an empty target folder (the crates "
             f"already downloaded): {wall:.0f} s of wall time on {cores} cores, {len(units)} compilation "
             f"units taking {total:.0f} s between them (units overlap on the cores); the polars crates are "
             f"{100 * polars / total:.0f}% of that. The longest units:", "",
             "| unit | version | compile time (s) |", "|---|---|---:|"]
    lines.extend(f"| `{u['name']}`{' (build script)' if 'build-script' in u.get('target', '') else ''} "
                 f"| {u['version']} | {u['duration']:.1f} |" for u in longest)
    lines += ["", "Crates built in two versions (`cargo tree --duplicates`), and what pulls each version in:", ""]
    dups = duplicates()
    if not dups:
        lines.append("- none")
    for name, versions in sorted(dups.items()):
        parts = "; ".join(f"{v} by {', '.join(f'`{u}`' for u in users)}" for v, users in versions)
        lines.append(f"- `{name}`: {parts}")
    with open(args.out, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
