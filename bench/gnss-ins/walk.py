#!/usr/bin/env python3
"""Real-data GNSS/INS bridging: `sextant ins` on the rtklibexplorer walk with GNSS dropped.

The walk (../shared/data/real/rtklibexplorer-walk_0827/sextant-csv/: a consumer MEMS IMU at
~150 Hz and an RTK receiver at 4 Hz, 134 s) is run with GNSS removed in WINDOW-second windows
(default 15 s, one every PERIOD seconds after a LEAD-in), once as a forward filter and once with
the RTS smoother. The bridged solution is compared with the RTK *fixed* epochs (fix_quality 1,
≈ 1 cm) inside the windows, which the filter never saw. Prints per-window and overall
horizontal errors (RMS, max) of filter and smoother.

The configuration (CONFIG below) gives a consumer IMU's noise, walking-speed in-motion
alignment and the mounting; the antenna is at the IMU.

With --datasheet the run has no configuration file at all: only `--profile pedestrian`, the
README's datasheet noise (`--gyro-noise 0.0038deg/s/rtHz --accel-noise 70ug/rtHz`) and the lever
arm (`--lever-arm-m=0,0,0`, antenna at the IMU); the mounting is found by the filter.

Each solution's consistency against the same reference: the position NEES
Σ (e_i / σ_i)² over north, east and down at the RTK fixed epochs (σ the solution's own 1-σ
columns, cross-covariances not in the output), as its mean and the share of epochs above the
95 % point of χ²(3) (7.81; 5 % for a consistent filter), inside the windows and outside them.

`--set KEY=VALUE` adds configuration keys (with --datasheet: a configuration file of only
these keys beside the flags), `--ins-arg ARG` passes an argument to `sextant ins` as it is.

Usage: python3 bench/gnss-ins/walk.py [--data DIR] [--sextant PATH] [--window 15] [--period 30]
                                      [--lead 20] [--datasheet] [--set KEY=VALUE ...]
                                      [--ins-arg ARG ...] [--json OUT.json]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import score  # noqa: E402

CONFIG = """# rtklibexplorer walk: a consumer MEMS IMU held by a walker, antenna at the IMU.
# The data README gives the IMU axes as (180, 0, -90) from the body frame; with that, body x is
# not the walking direction (the in-motion alignment, which takes yaw from the course, starts
# 90 degrees off). (180, 0, 180) puts body x along the walk: z up turned down, x backwards.
imu_mounting_rpy_deg = [180.0, 0.0, 180.0]
gnss_lever_arm_b_m = [0.0, 0.0, 0.0]
# Consumer-grade IMU (primer Table 3.2 order of magnitude).
gyro_arw_deg_per_sqrt_hr = 0.6
accel_vrw_m_s_per_sqrt_hr = 0.15
gyro_bias_instability_deg_per_hr = 20.0
gyro_bias_init_deg_per_hr = 500.0
accel_bias_instability_mg = 0.5
accel_bias_init_mg = 10.0
initial_tilt_sigma_deg = 3.0
# Walking speed: align from the course above 0.7 m/s, with a loose course sigma.
align_min_speed_m_s = 0.7
align_course_sigma_deg = 20.0
"""


def parser(doc):
    """An argument parser with the walk's --data (the shared walk) and --sextant (the release build)."""
    root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "real", "rtklibexplorer-walk_0827", "sextant-csv"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    return ap


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = parser(__doc__)
    ap.add_argument("--window", type=float, default=15.0)
    ap.add_argument("--period", type=float, default=30.0)
    ap.add_argument("--lead", type=float, default=20.0)
    ap.add_argument("--datasheet", action="store_true", help="no configuration: profile, datasheet noise and lever arm only")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="add a configuration key")
    ap.add_argument("--ins-arg", action="append", default=[], metavar="ARG", help="pass an argument to sextant ins")
    ap.add_argument("--json")
    args = ap.parse_args()
    if not os.path.exists(args.sextant):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "sextant-cli"], cwd=root)
    imu, gnss = os.path.join(args.data, "imu.csv"), os.path.join(args.data, "gnss.csv")
    g = score.read_table(gnss)
    t_imu = score.read_table(imu)["t_s"]
    t0, t1 = t_imu[0], t_imu[-1]
    windows = []
    a = t0 + args.lead
    while a + args.window < t1 - 2.0:
        windows.append((a, a + args.window))
        a += args.period
    ref_mask = g["fix_quality"] == 1
    ref = {k: g[k][ref_mask] for k in ("t_s", "lat_deg", "lon_deg", "alt_m")}
    results = {"windows": [(a - t0, b - t0) for a, b in windows]}
    with tempfile.TemporaryDirectory() as tmp:
        cfg = os.path.join(tmp, "walk.toml")
        keys = "".join(f"{kv.split('=', 1)[0].strip()} = {kv.split('=', 1)[1].strip()}\n" for kv in args.set)
        with open(cfg, "w") as f:
            f.write(keys if args.datasheet else CONFIG + keys)
        drops = sum((["--drop-gnss", f"{a:.3f}:{b:.3f}"] for a, b in windows), [])
        if args.datasheet:
            setup = ["--profile", "pedestrian", "--gyro-noise", "0.0038deg/s/rtHz", "--accel-noise", "70ug/rtHz", "--lever-arm-m=0,0,0"]
            if args.set:
                setup += ["--config", cfg]
        else:
            setup = ["--config", cfg]
        base = [args.sextant, "ins", "--imu", imu, "--gnss", gnss] + setup + args.ins_arg + drops
        for name, extra in (("filter", []), ("smoother", ["--smooth"])):
            out = os.path.join(tmp, f"{name}.csv")
            r = subprocess.run(base + ["-o", out] + extra, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"failed: {' '.join(base)}\n{r.stderr}")
            nav = score.read_table(out)
            e = score.errors(score.nav_csv(out), ref)
            hor = np.hypot(e["n_m"], e["e_m"])
            sig = score.interpolate({k: nav[k] for k in ("t_s", "lat_deg", "lon_deg", "sigma_n_m", "sigma_e_m", "sigma_d_m")}, e["t_s"])
            nees = (e["n_m"] / sig["sigma_n_m"]) ** 2 + (e["e_m"] / sig["sigma_e_m"]) ** 2 + (e["d_m"] / sig["sigma_d_m"]) ** 2
            per = []
            for a, b in windows:
                m = (e["t_s"] >= a) & (e["t_s"] <= b) & np.isfinite(hor)
                per.append((float(np.sqrt(np.mean(hor[m] ** 2))) if m.any() else float("nan"), float(hor[m].max()) if m.any() else float("nan")))
            inside = np.zeros_like(hor, dtype=bool)
            for a, b in windows:
                inside |= (e["t_s"] >= a) & (e["t_s"] <= b)
            inside &= np.isfinite(hor)
            results[name] = {
                "per_window": per,
                "bridged_rms_m": float(np.sqrt(np.mean(hor[inside] ** 2))),
                "bridged_max_m": float(hor[inside].max()),
                "aided_rms_m": float(np.sqrt(np.mean(hor[~inside & np.isfinite(hor)] ** 2))),
            }
            aided = ~inside & np.isfinite(nees)
            for part, m in (("bridged", inside & np.isfinite(nees)), ("aided", aided)):
                results[name][f"{part}_nees_mean"] = float(np.mean(nees[m]))
                results[name][f"{part}_nees_above_95_share"] = float(np.mean(nees[m] > 7.815))
    print(f"walk: {len(windows)} GNSS drops of {args.window:.0f} s; reference = RTK fixed epochs inside them\n")
    print("| solution | " + " | ".join(f"window {a - t0:.0f}–{b - t0:.0f} s RMS / max m" for a, b in windows) + " | all windows RMS m | max m |")
    print("|---|" + "---|" * (len(windows) + 2))
    for name in ("filter", "smoother"):
        r = results[name]
        cells = " | ".join(f"{x:.2f} / {y:.2f}" if x == x else "no RTK fix" for x, y in r["per_window"])
        print(f"| {name} | {cells} | {r['bridged_rms_m']:.2f} | {r['bridged_max_m']:.2f} |")
    print("\n| solution | position NEES in the windows (mean, share > 7.81) | outside them |\n|---|---|---|")
    for name in ("filter", "smoother"):
        r = results[name]
        print(f"| {name} | {r['bridged_nees_mean']:.1f}, {100 * r['bridged_nees_above_95_share']:.0f} % | {r['aided_nees_mean']:.1f}, {100 * r['aided_nees_above_95_share']:.0f} % |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
