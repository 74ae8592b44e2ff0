#!/usr/bin/env python3
"""GNSS/INS benchmark: `sextant ins` against KF-GINS on gnss-ins-sim scenarios.

For every scenario folder under DATA (default ../shared/data/gnss-ins-sim), runs

    sextant ins --gnss-ins-sim DIR -o filter.csv                 (forward filter, timed)
    sextant ins --gnss-ins-sim DIR -o smoothed.csv --smooth      (filter + RTS smoother, timed)

self-aligned (no initial state given; the configuration is gnss-ins-sim.toml: the defaults
plus the vehicle's non-holonomic constraint), scores both
against the scenario's truth (ref_*.csv) with `score.py`, scores KF-GINS's own solution
(kf-gins/KF_GINS_Navresult.nav, started from the true state) the same way, and prints one table
per scenario with the ratios to KF-GINS and the throughput (IMU samples per second, whole
process: files in, file out, the fastest of --repeat runs).

Usage: python3 bench/gnss-ins/run.py [--data DIR] [--sextant PATH] [--config ins.toml]
                                     [--repeat N] [--json OUT.json]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import score  # noqa: E402

KF_GINS_TIME_OFFSET_S = 100000.0  # the kf-gins/ files are shifted by this into the GPS week


def timed(cmd, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True)
        dt = time.perf_counter() - t0
        if r.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
        best = min(best, dt)
    return best


def count_lines(path):
    with open(path, "rb") as f:
        return sum(1 for _ in f) - 1


def row(name, m, ref=None):
    def ratio(k):
        if ref is None or not ref.get(k) or ref[k] != ref[k]:
            return ""
        return f" ({m[k] / ref[k]:.2f}×)"

    cols = ["h_rms_m", "v_rms_m", "h_max_m", "outage_peak_m", "roll_rms_deg", "pitch_rms_deg", "yaw_rms_deg"]
    return f"| {name} | " + " | ".join(f"{m[k]:.3f}{ratio(k)}" for k in cols) + " |"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "gnss-ins-sim"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--config", default=os.path.join(here, "gnss-ins-sim.toml"),
                    help="ins.toml passed to both runs (default: bench/gnss-ins/gnss-ins-sim.toml)")
    ap.add_argument("--repeat", type=int, default=7, help="runs per measurement; the fastest counts (default 7)")
    ap.add_argument("--json", help="write all metrics here")
    args = ap.parse_args()
    if not os.path.exists(args.sextant):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "sextant-cli"], cwd=root)
    folders = [f for f in sorted(glob.glob(os.path.join(args.data, "*", ""))) if os.path.exists(os.path.join(f, "time.csv"))]
    if not folders:
        sys.exit(f"no gnss-ins-sim scenario folders (with time.csv) under {args.data}")
    results = {}
    extra = ["--config", args.config] if args.config else []
    with tempfile.TemporaryDirectory() as tmp:
        for folder in folders:
            name = os.path.basename(os.path.normpath(folder))
            ref = score.gnss_ins_sim_truth(folder)
            windows = score.outage_windows(folder)
            f_csv, s_csv = os.path.join(tmp, f"{name}.filter.csv"), os.path.join(tmp, f"{name}.smoothed.csv")
            base = [args.sextant, "ins", "--gnss-ins-sim", folder] + extra
            t_f = timed(base + ["-o", f_csv], args.repeat)
            t_s = timed(base + ["-o", s_csv, "--smooth"], args.repeat)
            n = count_lines(f_csv)
            m_f = score.metrics(score.nav_csv(f_csv), ref, windows)
            m_s = score.metrics(score.nav_csv(s_csv), ref, windows)
            kf_path = os.path.join(folder, "kf-gins", "KF_GINS_Navresult.nav")
            m_k = score.metrics(score.kf_gins_nav(kf_path, KF_GINS_TIME_OFFSET_S), ref, windows) if os.path.exists(kf_path) else None
            results[name] = {
                "kf_gins": m_k,
                "filter": m_f,
                "smoother": m_s,
                "imu_samples": n,
                "filter_s": t_f,
                "smoother_s": t_s,
                "filter_samples_per_s": n / t_f,
                "smoother_samples_per_s": n / t_s,
            }
            print(f"\n### {name}  (outages: {', '.join(f'{a:.1f}–{b:.1f} s' for a, b in windows) or 'none'})\n")
            print("| solution | horizontal RMS m | vertical RMS m | max horizontal m | outage peak m | roll RMS ° | pitch RMS ° | yaw RMS ° |")
            print("|---|---|---|---|---|---|---|---|")
            if m_k:
                print(row("KF-GINS (true initial state)", m_k))
            print(row("Sextant filter (self-aligned)", m_f, m_k))
            print(row("Sextant smoother", m_s, m_k))
            kf_yaml = os.path.join(folder, "kf-gins", "kf-gins.yaml")
            if os.path.exists(kf_yaml):
                # KF-GINS's own inputs (positions only, no magnetometer), no configuration and
                # no initial state: the filter aligns itself from the course of the fixes.
                for label, extra_kf in (("filter", []), ("smoother", ["--smooth"])):
                    out = os.path.join(tmp, f"{name}.kf-gins.{label}.csv")
                    subprocess.run([args.sextant, "ins", "--kf-gins", kf_yaml, "-o", out] + extra_kf, check=True, capture_output=True)
                    sol = score.nav_csv(out)
                    sol["t_s"] = sol["t_s"] - KF_GINS_TIME_OFFSET_S
                    m = score.metrics(sol, ref, windows)
                    results[name][f"kf_gins_inputs_{label}"] = m
                    print(row(f"Sextant {label} on KF-GINS's inputs (self-aligned)", m, m_k))
            print(
                f"\n{n} IMU samples: filter {t_f:.3f} s ({n / t_f / 1e6:.2f} M samples/s), "
                f"filter + smoother {t_s:.3f} s ({n / t_s / 1e6:.2f} M samples/s)"
            )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
