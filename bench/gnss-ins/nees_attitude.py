#!/usr/bin/env python3
"""Where the attitude NEES of bench/gnss-ins/nees.py comes from: per axis, error against σ.

For each scenario (default nees_car.toml and nees_walk.toml), `sextant simulate --runs N`
(seeds 1..N) and `sextant ins --json` with the scenario's `# ins:` configuration, as nees.py
does. The simulator mounts the IMU along the vehicle axes, so the mounting the run reports
(`imu_mounting_rpy_deg` of the summary) is the error of the mounting it found. Prints

1. per run: the mounting found and its reported 1-σ, and the roll, pitch and yaw errors (mean
   over the last 20 s) with the σ columns at the end;
2. over the runs, every 10 s from 10 s after alignment: RMS error and RMS σ of each axis, and
   the same over all those epochs.

With --smooth the rows are the RTS smoother's (`sextant ins --smooth`).

Usage: python3 bench/gnss-ins/nees_attitude.py [--runs 5] [--sextant PATH] [--scenario S.toml ...]
                                               [--smooth]

Python packages: bench/requirements.txt (numpy, scipy).
"""

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nees  # noqa: E402

AXES = nees.BLOCKS["attitude"]


def main():
    root = os.path.normpath(os.path.join(nees.HERE, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--scenario", nargs="*", default=[os.path.join(nees.HERE, "nees_car.toml"), os.path.join(nees.HERE, "nees_walk.toml")])
    ap.add_argument("--smooth", action="store_true", help="score the smoother's rows")
    args = ap.parse_args()
    for scenario in args.scenario:
        cfg, _ = nees.scenario_configs(scenario)
        name = os.path.splitext(os.path.basename(scenario))[0]
        with tempfile.TemporaryDirectory(prefix="sextant-nees-") as tmp:
            sim = os.path.join(tmp, "sim")
            subprocess.check_call([args.sextant, "simulate", scenario, "-o", sim, "--seed", "1", "--runs", str(args.runs)], stdout=subprocess.DEVNULL)
            runs = [nees.run_errors(args.sextant, os.path.join(sim, f"run_{k:03d}"), cfg, tmp, "white", args.smooth) for k in range(args.runs)]
        print(f"\n## {name}\n")
        print("| run | mounting found r / p / y ° | its 1-σ ° | error r / p / y ° (last 20 s) | σ r / p / y ° (end) |")
        print("|---|---|---|---|---|")
        for k, (t, e, sol, summary) in enumerate(runs):
            m = summary.get("mounting") or {}
            found = " / ".join(f"{x:.2f}" for x in m.get("imu_mounting_rpy_deg", [np.nan] * 3))
            sig = " / ".join(f"{x:.2f}" for x in m.get("sigma_deg", [np.nan] * 3))
            last = t >= t[-1] - 20.0
            err = " / ".join(f"{np.nanmean(e[a][last]):.2f}" for a, _ in AXES)
            sg = " / ".join(f"{sol[s][-1]:.3f}" for _, s in AXES)
            print(f"| {k + 1} | {found} | {sig} | {err} | {sg} |")
        m = min(len(r[0]) for r in runs)
        print("\n| s after alignment + 10 | RMS error r / p / y ° | RMS σ r / p / y ° |")
        print("|---|---|---|")
        for i in range(0, m, 10):
            err = " / ".join(f"{np.sqrt(np.nanmean([r[1][a][i] ** 2 for r in runs])):.3f}" for a, _ in AXES)
            sg = " / ".join(f"{np.sqrt(np.nanmean([r[2][s][i] ** 2 for r in runs])):.3f}" for _, s in AXES)
            print(f"| {i} | {err} | {sg} |")
        err = " / ".join(f"{np.sqrt(np.nanmean([r[1][a][:m] ** 2 for r in runs])):.3f}" for a, _ in AXES)
        sg = " / ".join(f"{np.sqrt(np.nanmean([r[2][s][:m] ** 2 for r in runs])):.3f}" for _, s in AXES)
        print(f"| all | {err} | {sg} |")


if __name__ == "__main__":
    main()
