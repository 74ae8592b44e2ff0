#!/usr/bin/env python3
"""Whole-process throughput of `sextant ins` builds compared in one interleaved run.

The shared development machine changes speed by tens of percent from minute to minute, so two
builds timed one after the other are not comparable. This script runs every build on every
scenario in turn, ROUNDS times (A B C A B C ...), and prints for each the fastest and the
median wall time, the IMU samples per second of the fastest run and the CPU time (user +
system, all threads), then the ratio of each build's median to the first build's.

Usage: python3 bench/gnss-ins/throughput.py BUILD [BUILD ...] [--data DIR] [--rounds N]
                                            [--config ins.toml] [-- EXTRA sextant ARGS]
e.g.   git worktree add /tmp/base <rev> && (cd /tmp/base && cargo build --release -p sextant-cli)
       python3 bench/gnss-ins/throughput.py /tmp/base/target/release/sextant target/release/sextant

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import glob
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("builds", nargs="+", help="sextant executables")
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "gnss-ins-sim"))
    ap.add_argument("--config", default=os.path.join(here, "gnss-ins-sim.toml"))
    ap.add_argument("--rounds", type=int, default=12)
    args = ap.parse_args(argv)
    folders = [f for f in sorted(glob.glob(os.path.join(args.data, "*", ""))) if os.path.exists(os.path.join(f, "time.csv"))]
    if not folders:
        sys.exit(f"no gnss-ins-sim scenario folders (with time.csv) under {args.data}")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "nav.csv")
        for folder in folders:
            with open(os.path.join(folder, "time.csv"), "rb") as f:
                samples = sum(1 for _ in f) - 1
            wall = {b: [] for b in args.builds}
            cpu = {b: [] for b in args.builds}
            for _ in range(args.rounds):
                for b in args.builds:
                    cmd = [b, "ins", "--gnss-ins-sim", folder, "--config", args.config, "-o", out] + extra
                    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                    t0 = time.perf_counter()
                    r = subprocess.run(cmd, capture_output=True, text=True)
                    wall[b].append(time.perf_counter() - t0)
                    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                    if r.returncode != 0:
                        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
                    cpu[b].append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
            name = os.path.basename(os.path.normpath(folder))
            print(f"\n### {name} ({samples} IMU samples, {args.rounds} rounds)\n")
            print("| build | fastest ms | M samples/s | median ms | median CPU ms | median / first build's |")
            print("|---|---|---|---|---|---|")
            first = statistics.median(wall[args.builds[0]])
            for b in args.builds:
                best, med = min(wall[b]), statistics.median(wall[b])
                print(f"| {b} | {best * 1e3:.1f} | {samples / best / 1e6:.2f} | {med * 1e3:.1f} | "
                      f"{statistics.median(cpu[b]) * 1e3:.1f} | {med / first:.2f} |")


if __name__ == "__main__":
    main()
