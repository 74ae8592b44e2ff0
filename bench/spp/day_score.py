#!/usr/bin/env python3
"""Scores whole-day SPP solutions against a station's reference ECEF coordinates.

usage: day_score.py REF_X,REF_Y,REF_Z LABEL FILE [FILE ...]
Each FILE is a `sextant spp` CSV (`.csv`) or an RTKLIB `.pos` with ECEF output (`rnx2rtkp -e`,
GPST time stamps). Prints one Markdown row per file: epochs with a fix, horizontal and vertical
RMS and 95th percentile (m) in the local east-north-up frame of the reference point.

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""
import csv
import sys

import numpy as np


def enu_rotation(ref):
    """Rotation ECEF → ENU at `ref` (geodetic latitude by fixed-point iteration, WGS84)."""
    x, y, z = ref
    lon = np.arctan2(y, x)
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    p = np.hypot(x, y)
    lat = np.arctan2(z, p * (1 - e2))
    for _ in range(10):
        n = a / np.sqrt(1 - e2 * np.sin(lat) ** 2)
        h = p / np.cos(lat) - n
        lat = np.arctan2(z, p * (1 - e2 * n / (n + h)))
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    return np.array([[-so, co, 0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


def read(path):
    xyz = []
    if path.endswith(".csv"):
        with open(path) as f:
            for row in csv.DictReader(f):
                if float(row["fix"]) != 0:
                    xyz.append([float(row["x_m"]), float(row["y_m"]), float(row["z_m"])])
    else:
        with open(path) as f:
            for line in f:
                if line.startswith("%") or not line.strip():
                    continue
                parts = line.split()
                xyz.append([float(parts[2]), float(parts[3]), float(parts[4])])
    return np.array(xyz)


def main():
    ref = np.array([float(v) for v in sys.argv[1].split(",")])
    label = sys.argv[2]
    rot = enu_rotation(ref)
    for path in sys.argv[3:]:
        xyz = read(path)
        enu = (xyz - ref) @ rot.T
        h = np.hypot(enu[:, 0], enu[:, 1])
        v = np.abs(enu[:, 2])
        rms = lambda a: float(np.sqrt(np.mean(a**2)))
        name = path.rsplit("/", 1)[-1]
        print(
            f"| {label} | {name} | {len(xyz)} | {rms(h):.2f} | {rms(v):.2f} | "
            f"{np.percentile(h, 95):.2f} | {np.percentile(v, 95):.2f} |"
        )


if __name__ == "__main__":
    main()
