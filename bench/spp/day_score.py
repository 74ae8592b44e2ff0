#!/usr/bin/env python3
"""Scores whole-day SPP solutions against a station's reference ECEF coordinates.

usage: day_score.py REF_X,REF_Y,REF_Z LABEL FILE [FILE ...]
Each FILE is a `sextant spp` CSV (`.csv`) or an RTKLIB `.pos` with ECEF output (`rnx2rtkp -e`,
GPST time stamps). Prints one Markdown row per file: epochs with a fix, horizontal and vertical
RMS and 95th percentile (m) in the local east-north-up frame of the reference point.

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare import enu_rotation  # noqa: E402  (the GSI bench's ECEF → ENU rotation)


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
