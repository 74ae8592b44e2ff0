#!/usr/bin/env python3
"""Whole-process speed of `sextant ins` against KF-GINS on KF-GINS's own input files, in one run.

For every scenario folder under DATA (default ../shared/data/gnss-ins-sim) that has a
`kf-gins/` folder, copies its imu.txt, gnss.txt and kf-gins.yaml into a scratch folder and runs,
interleaved ROUNDS times (KF-GINS, build 1, build 2, ..., KF-GINS, ...):

    KF-GINS kf-gins.yaml                                         (in the scratch folder)
    sextant ins --kf-gins kf-gins.yaml --kf-gins-initial-state -o nav.csv

Both start from the configuration's initial state (`--self-align` drops
`--kf-gins-initial-state`), read the same text files and write a solution at every IMU sample
(KF-GINS three text files, Sextant its navigation CSV). Prints the median and fastest wall
time of each and the ratio of KF-GINS's median to each build's median.

KF-GINS (i2Nav-WHU, GPL-3) is not part of this repository: build it from its own sources and
pass the executable with --kf-gins.

Usage: python3 bench/gnss-ins/kf_gins_speed.py --kf-gins PATH BUILD [BUILD ...]
                                              [--data DIR] [--rounds N] [--self-align]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import glob
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd, cwd):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return dt


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("builds", nargs="+", help="sextant executables")
    ap.add_argument("--kf-gins", required=True, help="the KF-GINS executable")
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "gnss-ins-sim"))
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--self-align", action="store_true", help="Sextant aligns itself (no initial state)")
    args = ap.parse_args()
    kf_gins = os.path.abspath(args.kf_gins)
    builds = [os.path.abspath(b) for b in args.builds]
    folders = sorted(glob.glob(os.path.join(args.data, "*", "kf-gins", "kf-gins.yaml")))
    if not folders:
        sys.exit(f"no */kf-gins/kf-gins.yaml under {args.data}")
    for yaml in folders:
        src = os.path.dirname(yaml)
        name = os.path.basename(os.path.dirname(src))
        with tempfile.TemporaryDirectory() as tmp:
            for f in ("imu.txt", "gnss.txt", "kf-gins.yaml"):
                shutil.copy(os.path.join(src, f), tmp)
            with open(os.path.join(tmp, "imu.txt"), "rb") as f:
                samples = sum(1 for _ in f)
            cmds = {"KF-GINS": [kf_gins, "kf-gins.yaml"]}
            for b in builds:
                cmd = [b, "ins", "--kf-gins", "kf-gins.yaml", "-o", "nav.csv"]
                if not args.self_align:
                    cmd.append("--kf-gins-initial-state")
                cmds[b] = cmd
            wall = {k: [] for k in cmds}
            for _ in range(args.rounds):
                for k, cmd in cmds.items():
                    wall[k].append(timed(cmd, tmp))
            ref = statistics.median(wall["KF-GINS"])
            print(f"\n### {name} ({samples} IMU samples, {args.rounds} rounds)\n")
            print("| program | fastest ms | median ms | M samples/s (median) | KF-GINS median / median |")
            print("|---|---|---|---|---|")
            for k in cmds:
                med = statistics.median(wall[k])
                print(f"| {k} | {min(wall[k]) * 1e3:.1f} | {med * 1e3:.1f} | {samples / med / 1e6:.2f} | {ref / med:.1f}× |")


if __name__ == "__main__":
    main()
