#!/usr/bin/env python3
"""Stress the output writing of `piezowing figures` as the tool issue's acceptance states it.

1. Concurrency: `--rounds` rounds of two `make figures` started together in this tree; every
   run must succeed and, after each round, data/, figures/, book/src/generated/ and
   book/src/explorer/ must be exactly the committed files (`git status --porcelain`).
2. Kills: `--kills` runs killed with SIGKILL at a random moment (a seeded generator): whole
   `piezowing figures --out .` runs, killed late (in the writing phase: 80-105% of a measured
   run), and per-figure binaries, killed anywhere in their run. Then one `make figures`, after
   which `git status --porcelain --ignored` of the output folders must list nothing: no
   temporary and no half-written file is left, and every output is the committed one.

Prints a report (rounds, failures, kills by kind and phase, what git status listed) and exits
1 if any check failed. Takes minutes: not part of `make test` (the test suite has a small
version of both in tests/tool.rs).

Usage: stress.py [--rounds 20] [--kills 200] [--seed 1] [--bin target/release]
"""

import argparse
import os
import random
import signal
import subprocess
import sys
import time

OUTPUTS = ["data", "figures", "book/src/generated", "book/src/explorer"]
# Written into the outputs by `make book`, not by `make figures` (and ignored by git on purpose):
# a stress run after `make test` must not count it.
BOOK_ONLY = ["book/src/generated/citation.md"]


def git_status(ignored):
    cmd = ["git", "status", "--porcelain", "--untracked-files=all"]
    if ignored:
        cmd.append("--ignored")
    out = subprocess.run(cmd + ["--"] + OUTPUTS, capture_output=True, text=True, check=True).stdout
    return "".join(line for line in out.splitlines(keepends=True) if line[3:].strip() not in BOOK_ONLY)


def run_quiet(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def timed(cmd):
    start = time.monotonic()
    r = run_quiet(cmd)
    if r.returncode != 0:
        sys.exit(f"stress: {' '.join(cmd)} failed before the stress run: {r.stderr}")
    return time.monotonic() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--kills", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--bin", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release"))
    args = ap.parse_args()
    rng = random.Random(args.seed)
    failures = []
    if git_status(False):
        sys.exit("stress: the output folders differ from the committed files before the run; commit or restore them first")

    # 1. Concurrency.
    start = time.monotonic()
    for r in range(args.rounds):
        procs = [subprocess.Popen(["make", "-s", "figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
        for k, p in enumerate(procs):
            out, err = p.communicate()
            if p.returncode != 0:
                failures.append(f"round {r + 1}, run {k + 1}: exit {p.returncode}: {err.strip()[-300:]}")
        status = git_status(False)
        if status:
            failures.append(f"round {r + 1}: outputs differ from the committed ones:\n{status}")
    print(f"stress: {args.rounds} rounds of two concurrent `make figures`: {time.monotonic() - start:.0f} s, "
          f"{sum(f.startswith('round') for f in failures)} failure(s)")

    # 2. Kills.
    piezowing = os.path.join(args.bin, "piezowing")
    figure_bins = [f"fig{n:02d}" for n in range(6, 16)]
    whole = timed([piezowing, "figures", "--out", "."])
    single = {b: timed([os.path.join(args.bin, b)]) for b in figure_bins}
    kinds = {"whole run, writing phase": 0, "figure binary": 0}
    exited_before_kill = 0
    start = time.monotonic()
    # Runs are started until `--kills` of them have been killed before they finished (a run
    # that ends before its moment is counted apart); about a tenth are whole runs.
    whole_share = max(1, args.kills // 10)
    attempts = 0
    while sum(kinds.values()) < args.kills and attempts < 4 * args.kills:
        attempts += 1
        if kinds["whole run, writing phase"] < whole_share:
            cmd, delay, kind = [piezowing, "figures", "--out", "."], whole * rng.uniform(0.8, 1.05), "whole run, writing phase"
        else:
            b = rng.choice(figure_bins)
            cmd, delay, kind = [os.path.join(args.bin, b)], single[b] * rng.uniform(0.0, 1.1), "figure binary"
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(delay)
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            kinds[kind] += 1
        else:
            exited_before_kill += 1
        p.wait()
    if sum(kinds.values()) < args.kills:
        failures.append(f"only {sum(kinds.values())} of {args.kills} runs could be killed in {attempts} attempts")
    print(f"stress: {sum(kinds.values())} runs killed at random ({time.monotonic() - start:.0f} s): "
          + ", ".join(f"{n} {k}" for k, n in kinds.items())
          + f", {exited_before_kill} finished before their kill")
    after_kills = git_status(True)
    print(f"stress: after the kills, git status --ignored of the outputs lists {len(after_kills.splitlines())} path(s)")
    r = run_quiet(["make", "-s", "figures"])
    if r.returncode != 0:
        failures.append(f"make figures after the kills: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    final = git_status(True)
    if final:
        failures.append(f"after the kills and one make figures, git status --ignored lists:\n{final}")
    print(f"stress: after one make figures: {len(final.splitlines())} path(s) listed")
    for f in failures:
        print(f"stress: FAIL {f}")
    print("stress: ok" if not failures else f"stress: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
