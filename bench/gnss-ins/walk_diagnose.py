#!/usr/bin/env python3
"""Where the walk's bridging error comes from: the numbers of docs/gnss_ins.md ("Real data").

1. Runs `sextant ins` on the rtklibexplorer walk with `bench/gnss-ins/walk.py --datasheet`'s
   flags and GNSS drops, writing the forward filter (`--filter-output`), and once more with all
   GNSS and `--smooth` (the best estimate of the states the log has). Prints, at each drop's
   start, the forward filter's attitude, biases and velocity beside the smoother's: what the
   filter did not know when GNSS went away.
2. Runs `walk.py --datasheet` with the GNSS time tags shifted by SHIFT seconds (a copy of the
   GNSS file; the reference shifts with it), to see whether an IMU–GNSS time offset would fit
   the log better (the smoother's position NEES with GNSS is the measure).
3. Runs `walk.py --datasheet` with the alternatives the docs name: `--estimate-time-offset`,
   scale-factor states, a pedestrian non-holonomic constraint.

Usage: python3 bench/gnss-ins/walk_diagnose.py [--sextant PATH] [--data DIR] [--shift S ...]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import score  # noqa: E402
import walk as walk_py  # noqa: E402

FLAGS = ["--profile", "pedestrian", "--gyro-noise", "0.0038deg/s/rtHz", "--accel-noise", "70ug/rtHz", "--lever-arm-m=0,0,0"]
KEYS = ["roll_deg", "pitch_deg", "yaw_deg", "vn_m_s", "ve_m_s", "acc_bias_x_mg", "acc_bias_y_mg", "gyr_bias_x_deg_h", "gyr_bias_y_deg_h", "gyr_bias_z_deg_h"]
ALTERNATIVES = [
    ("--estimate-time-offset", ["--ins-arg=--estimate-time-offset"]),
    ("scale factors", ["--set", "estimate_scale_factors=true"]),
    ("scale factors, 2 % σ", ["--set", "estimate_scale_factors=true", "--set", "gyro_scale_factor_ppm=20000", "--set", "accel_scale_factor_ppm=20000"]),
    ("NHC 0.3 m/s + mounting states", ["--set", "nhc_enabled=true", "--set", "nhc_sigma_m_s=0.3", "--set", "estimate_mounting=true", "--set", "mounting_sigma_deg=20"]),
]


def walk(here, sextant, data, extra, tmp):
    out = os.path.join(tmp, "walk.json")
    cmd = [sys.executable, os.path.join(here, "walk.py"), "--datasheet", "--sextant", sextant, "--data", data, "--json", out] + extra
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    with open(out) as f:
        return json.load(f)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = walk_py.parser(__doc__)
    ap.add_argument("--shift", type=float, action="append", default=None, help="GNSS time shift, s (default -0.2, -0.1, 0.2)")
    args = ap.parse_args()
    data = os.path.abspath(args.data)
    imu, gnss = os.path.join(data, "imu.csv"), os.path.join(data, "gnss.csv")
    t0 = score.read_table(imu)["t_s"][0]
    windows = [(t0 + 20.0 + 30.0 * i, t0 + 35.0 + 30.0 * i) for i in range(4)]
    drops = sum((["--drop-gnss", f"{a:.3f}:{b:.3f}"] for a, b in windows), [])
    base = [args.sextant, "ins", "--imu", imu, "--gnss", gnss] + FLAGS
    with tempfile.TemporaryDirectory() as tmp:
        filt, full = os.path.join(tmp, "filter.csv"), os.path.join(tmp, "full.csv")
        subprocess.run(base + drops + ["-o", filt], check=True, capture_output=True)
        subprocess.run(base + ["--smooth", "-o", full], check=True, capture_output=True)
        f, s = score.read_table(filt), score.read_table(full)
        print("At each GNSS drop's start: forward filter (drops) / smoother (all GNSS)\n")
        print("| drop | " + " | ".join(KEYS) + " |\n|---|" + "---|" * len(KEYS))
        for a, _ in windows:
            cells = [f"{np.interp(a, f['t_s'], f[k]):.2f} / {np.interp(a, s['t_s'], s[k]):.2f}" for k in KEYS]
            print(f"| {a - t0:.0f} s | " + " | ".join(cells) + " |")
        print("\n| run | bridging RMS m (filter) | smoother RMS m | smoother position NEES with GNSS |\n|---|---|---|---|")
        r = walk(here, args.sextant, data, [], tmp)
        print(f"| as recorded | {r['filter']['bridged_rms_m']:.2f} | {r['smoother']['bridged_rms_m']:.2f} | {r['smoother']['aided_nees_mean']:.1f} |")
        for shift in args.shift or [-0.2, -0.1, 0.2]:
            d = os.path.join(tmp, f"shift{shift}")
            os.makedirs(d)
            os.symlink(imu, os.path.join(d, "imu.csv"))
            with open(gnss) as src, open(os.path.join(d, "gnss.csv"), "w") as dst:
                dst.write(src.readline())
                for line in src:
                    t, rest = line.split(",", 1)
                    dst.write(f"{float(t) + shift:.3f},{rest}")
            r = walk(here, args.sextant, d, [], tmp)
            print(f"| GNSS time tags {shift:+.2f} s | {r['filter']['bridged_rms_m']:.2f} | {r['smoother']['bridged_rms_m']:.2f} | {r['smoother']['aided_nees_mean']:.1f} |")
        for name, extra in ALTERNATIVES:
            r = walk(here, args.sextant, data, extra, tmp)
            print(f"| {name} | {r['filter']['bridged_rms_m']:.2f} | {r['smoother']['bridged_rms_m']:.2f} | {r['smoother']['aided_nees_mean']:.1f} |")


if __name__ == "__main__":
    main()
