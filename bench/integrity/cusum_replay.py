#!/usr/bin/env python3
"""Replays the spoofing CUSUM from the GNSS NIS of a `sextant ins --html` report
(docs/gnss_ins.md, "Spoofing detection", the walk's single-point fixes).

The report's panel "GNSS innovations: NIS against the χ² gate" holds every fix's position and
velocity NIS. This script runs `sextant::fusion::ins::SpoofingMonitor`'s CUSUM over them with
the default parameters, twice: as the NIS stand against χ² (`chi2`, the detector before each
part was judged against its own scale) and against each part's scale (`scaled`, the detector
now). It prints each run's events and its largest statistic, and with `--around T0 T1` the
velocity innovations (north, east, down, m/s) and their √S between T0 and T1 (seconds since the
report's t0).

    sextant ins --imu ../shared/data/real/rtklibexplorer-walk_0827/sextant-csv/imu.csv \\
        --gnss-raw ../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx \\
        --profile pedestrian --lever-arm-m=0,0,0 --html walk.html -o walk.csv
    python3 bench/integrity/cusum_replay.py walk.html [--around 84 92]

Times are seconds since the report's t0 (the first IMU sample: 1756402240.9615 s on the walk).
"""
import argparse
import json
import math
import re

SLACK, THRESHOLD, CAP, ARM_FIXES, ARM_NIS, TAU_P = 1.0, 100.0, 20.0, 50, 2.0, 1.0


def panels(path):
    html = open(path, encoding="utf-8").read()
    m = re.search(r'<script id="report-data" type="application/json">(.*?)</script>', html, re.S)
    found = []

    def walk(o):
        if isinstance(o, dict):
            if "title" in o and "series" in o:
                found.append(o)
            for v in o.values():
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)

    walk(json.loads(m.group(1).replace("<\\/", "</")))
    return found


def finite(v):
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


def replay(x, pos, vel, scaled):
    """The CUSUM of the module docs of integrity.rs (3 degrees of freedom per part)."""
    g, pooled, n, last, suspected = 0.0, 0.0, 0, None, False
    scale, scale_n = [0.0, 0.0], [0, 0]
    events, peak = [], 0.0
    for t, parts in zip(x, zip(pos, vel)):
        w_pos = 1.0 if last is None else min(1.0, max(0.0, (t - last) / TAU_P))
        excess, dof, nis, per_dof = 0.0, 0, 0.0, [None, None]
        for k, (part, w) in enumerate(zip(parts, (w_pos, 1.0))):
            if part is None:
                continue
            c = min(part, CAP * 3)
            dof += 3
            nis += c
            s = max(1.0, scale[k]) if scaled else 1.0
            e = c / s - (1 + SLACK) * 3
            excess += w * e if e > 0 else e
            per_dof[k] = c / 3
        if dof == 0:
            continue
        last = t
        learn = g == 0 and not suspected
        pooled += (nis / dof - pooled) * max(1 / ARM_FIXES, 1 / (n + 1))
        n += 1

        def take():
            for k in range(2):
                if per_dof[k] is not None:
                    scale[k] += (per_dof[k] - scale[k]) * max(1 / ARM_FIXES, 1 / (scale_n[k] + 1))
                    scale_n[k] += 1

        if not suspected and not (n >= ARM_FIXES and pooled <= ARM_NIS):
            g = 0.0
            take()
            continue
        if learn:
            take()
        g = max(0.0, g + excess)
        peak = max(peak, g)
        if not suspected and g > THRESHOLD:
            suspected = True
            events.append(f"spoofing_suspected at {t:.3f} s ({g:.1f})")
        elif suspected and g == 0:
            suspected = False
            events.append(f"spoofing_cleared at {t:.3f} s")
    return events, peak


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report")
    ap.add_argument("--around", nargs=2, type=float, metavar=("T0", "T1"))
    a = ap.parse_args()
    ps = panels(a.report)
    nis = next(p for p in ps if p["title"].startswith("GNSS innovations: NIS"))
    s = {q["label"]: q["y"] for q in nis["series"]}
    used, rejected = s["position NIS, used"], s["position NIS, rejected"]
    pos = [finite(u) if finite(u) is not None else finite(r) for u, r in zip(used, rejected)]
    vel = [finite(v) for v in s["velocity NIS"]]
    for mode in ("chi2", "scaled"):
        events, peak = replay(nis["x"], pos, vel, mode == "scaled")
        print(f"{mode}: largest statistic {peak:.1f}; events: {events or 'none'}")
    if a.around:
        v = next(p for p in ps if p["title"].startswith("GNSS velocity innovation"))
        s = {q["label"]: q["y"] for q in v["series"]}
        for i, t in enumerate(v["x"]):
            if a.around[0] <= t <= a.around[1]:
                row = [s[f"{ax} (m/s)"][i] for ax in ("north", "east", "down")]
                sq = s["down (m/s) +√S"][i]
                print(f"{t:8.3f}  " + "  ".join(f"{c:6.2f}" for c in row) + f"   √S {sq:.2f}")


if __name__ == "__main__":
    main()
