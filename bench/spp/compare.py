#!/usr/bin/env python3
"""Scores `sextant spp` CSV output against the reference coordinates and RTKLIB's .pos files.

usage: compare.py OURS.csv RTKLIB.pos REF_X,REF_Y,REF_Z LABEL [--ours-only]
Prints one Markdown table row per solution (ours, RTKLIB): epochs, H/V RMS and 95 %, and the
per-epoch difference ours − RTKLIB (median and max of the 3-D difference), matched by nearest
time within 0.1 s.

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""
import csv
import sys

import numpy as np


def enu_rotation(ref):
    x, y, z = ref
    lon = np.arctan2(y, x)
    # Geodetic latitude (Bowring, WGS84) is enough for rotating metre-level errors.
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


def read_ours(path):
    t, xyz = [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            if float(row["fix"]) == 0:
                continue
            t.append(float(row["t_gps_s"]))
            xyz.append([float(row["x_m"]), float(row["y_m"]), float(row["z_m"])])
    return np.array(t), np.array(xyz)


def read_pos(path):
    t, xyz = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("%") or not line.strip():
                continue
            parts = line.split()
            hh, mm, ss = parts[1].split(":")
            # The shared files are all on 2005-04-02 = GPS week 1316 day 6 (518400 s).
            t.append(518400.0 + int(hh) * 3600 + int(mm) * 60 + float(ss))
            xyz.append([float(parts[2]), float(parts[3]), float(parts[4])])
    return np.array(t), np.array(xyz)


def stats(xyz, ref, rot):
    enu = (xyz - ref) @ rot.T
    h = np.hypot(enu[:, 0], enu[:, 1])
    v = np.abs(enu[:, 2])
    rms = lambda a: float(np.sqrt(np.mean(a**2)))
    return rms(h), rms(v), float(np.percentile(h, 95)), float(np.percentile(v, 95))


def main():
    ours_path, pos_path, ref_text, label = sys.argv[1:5]
    ref = np.array([float(v) for v in ref_text.split(",")])
    rot = enu_rotation(ref)
    t1, x1 = read_ours(ours_path)
    t2, x2 = read_pos(pos_path)
    d = []
    for t, x in zip(t1, x1):
        k = np.argmin(np.abs(t2 - t))
        if abs(t2[k] - t) < 0.1:
            d.append(np.linalg.norm(x - x2[k]))
    d = np.array(d)
    runs = [("sextant", (t1, x1)), ("RTKLIB 2.4.3", (t2, x2))]
    if "--ours-only" in sys.argv[5:]:
        runs = runs[:1]
    for name, (t, x) in runs:
        hr, vr, h95, v95 = stats(x, ref, rot)
        diff = f"{np.median(d):.3f} / {d.max():.3f} ({len(d)})" if name == "sextant" else "–"
        print(f"| {label} | {name} | {len(t)} | {hr:.2f} | {vr:.2f} | {h95:.2f} | {v95:.2f} | {diff} |")


if __name__ == "__main__":
    main()
