#!/usr/bin/env python3
"""Scores one `sextant ins --aiding` run over a GNSS outage against the simulator's truth.

usage: score.py NAV.csv TRUTH.csv START_S END_S [SUMMARY.json SCENARIO.toml]
       score.py --summary NAME   (the JSON lines of several runs on standard input)

Prints one JSON object: the largest horizontal error inside the outage window (truth
interpolated linearly to each nav.csv row, north/east on the local radii of WGS84), the
distance travelled in the window (truth, horizontal), their ratio in %, and, with the run's
`--json` summary and the scenario, the error of the estimated horizontal wind against the
scenario's `airspeed_wind_ned_m_s`.
"""

import bisect
import csv
import json
import math
import sys
import tomllib

A = 6378137.0
E2 = 6.69437999014e-3


def radii(lat):
    s = math.sin(lat)
    w = math.sqrt(1.0 - E2 * s * s)
    return A * (1.0 - E2) / w**3, A / w


def rows(path, cols):
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        out = []
        for row in r:
            vals = [row[c] for c in cols]
            if any(v in ("", "NaN", "nan") for v in vals):
                continue
            out.append([float(v) for v in vals])
        return out


def print_summary(name):
    runs = [json.loads(line) for line in sys.stdin if line.strip()]
    pct = [r["error_percent_of_distance"] for r in runs]
    s = (
        f"{name}: {len(runs)} seeds, outage {runs[0]['outage_s']:.0f} s, error % of distance "
        f"mean {sum(pct) / len(pct):.3f} max {max(pct):.3f}"
    )
    if "wind_error_m_s" in runs[0]:
        w = [r["wind_error_m_s"] for r in runs]
        s += f", wind error mean {sum(w) / len(w):.3f} max {max(w):.3f} m/s"
    print(s)


def main():
    if sys.argv[1] == "--summary":
        print_summary(sys.argv[2])
        return
    nav_path, truth_path, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    cols = ["t_s", "lat_deg", "lon_deg"]
    truth = rows(truth_path, cols)
    tt = [r[0] for r in truth]

    def truth_at(t):
        i = bisect.bisect_left(tt, t)
        if i <= 0 or i >= len(tt):
            return None
        a, b = truth[i - 1], truth[i]
        w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
        return [a[k] + (b[k] - a[k]) * w for k in (1, 2)]

    worst = 0.0
    for t, lat, lon in rows(nav_path, cols):
        if not (t0 <= t <= t1):
            continue
        ref = truth_at(t)
        if ref is None:
            continue
        rm, rn = radii(math.radians(ref[0]))
        dn = math.radians(lat - ref[0]) * rm
        de = math.radians(lon - ref[1]) * rn * math.cos(math.radians(ref[0]))
        worst = max(worst, math.hypot(dn, de))
    dist = 0.0
    prev = None
    for t, lat, lon in truth:
        if not (t0 <= t <= t1):
            continue
        if prev is not None:
            rm, rn = radii(math.radians(lat))
            dn = math.radians(lat - prev[0]) * rm
            de = math.radians(lon - prev[1]) * rn * math.cos(math.radians(lat))
            dist += math.hypot(dn, de)
        prev = (lat, lon)
    out = {
        "outage_s": t1 - t0,
        "max_horizontal_error_m": worst,
        "distance_m": dist,
        "error_percent_of_distance": 100.0 * worst / dist if dist > 0 else float("nan"),
    }
    if len(sys.argv) > 6:
        with open(sys.argv[5]) as f:
            summary = json.load(f)
        with open(sys.argv[6], "rb") as f:
            scenario = tomllib.load(f)
        wind = scenario.get("aiding", {}).get("airspeed_wind_ned_m_s")
        est = summary.get("aiding", {}).get("estimates")
        if wind and est:
            wn, we = est["wind_ne_m_s"]
            out["wind_error_m_s"] = math.hypot(wn - wind[0], we - wind[1])
            out["odometer_scale_ppm"] = est["odometer_scale"] * 1e6
            out["dvl_scale_ppm"] = est["dvl_scale"] * 1e6
        elif est:
            out["odometer_scale_ppm"] = est["odometer_scale"] * 1e6
            out["dvl_scale_ppm"] = est["dvl_scale"] * 1e6
    print(json.dumps(out))


if __name__ == "__main__":
    main()
