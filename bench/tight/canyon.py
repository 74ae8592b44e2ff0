#!/usr/bin/env python3
"""Tools of the tight-coupling benchmark (bench/tight/run.sh), standard library only.

  canyon.py cut IN OUT START END N3_END      keep, from START to N3_END s, the 3 satellites
                                             highest at START, then to END s the 2 highest
  canyon.py score NAV TRUTH START END        horizontal RMS and max error (m) of NAV against
                                             TRUTH for START <= t_s <= END, as "rms max"
  canyon.py summary TABLE                    pooled RMS and per-run ratios of run.sh's table
                                             (run, canyon loose, canyon tight, sky loose, sky tight)
"""
import csv
import math
import sys


def cut(src, dst, start, end, n3_end):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    fields = list(rows[0].keys())
    first = min(float(r["t_s"]) for r in rows if float(r["t_s"]) >= start)
    at_start = sorted(
        {(float(r["elevation_deg"]), r["sat"]) for r in rows if float(r["t_s"]) == first},
        reverse=True,
    )
    keep3 = {s for _, s in at_start[:3]}
    keep2 = {s for _, s in at_start[:2]}
    with open(dst, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        for r in rows:
            t = float(r["t_s"])
            if start <= t < n3_end and r["sat"] not in keep3:
                continue
            if n3_end <= t <= end and r["sat"] not in keep2:
                continue
            w.writerow(r)


def read_positions(path):
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["lat_deg"] not in ("", "NaN") and r["lon_deg"] not in ("", "NaN"):
                out[round(float(r["t_s"]), 3)] = (float(r["lat_deg"]), float(r["lon_deg"]))
    return out


def score(nav, truth, start, end):
    est, ref = read_positions(nav), read_positions(truth)
    r_earth = 6_378_137.0
    sq, worst, n = 0.0, 0.0, 0
    for t, (lat, lon) in ref.items():
        if not (start <= t <= end) or t not in est:
            continue
        dn = math.radians(est[t][0] - lat) * r_earth
        de = math.radians(est[t][1] - lon) * r_earth * math.cos(math.radians(lat))
        e2 = dn * dn + de * de
        sq += e2
        worst = max(worst, math.sqrt(e2))
        n += 1
    if n == 0:
        sys.exit(f"{nav}: no solution rows between {start} and {end} s")
    print(f"{math.sqrt(sq / n):.4f} {worst:.4f}")


def summary(table):
    rows = []
    with open(table) as f:
        for line in f:
            cells = line.split()
            if cells and cells[0].startswith("run") and len(cells) == 5 and cells[1] != "canyon_loose":
                rows.append([float(c) for c in cells[1:]])
    n = len(rows)
    pooled = [math.sqrt(sum(r[i] ** 2 for r in rows) / n) for i in range(4)]
    canyon = sorted(r[1] / r[0] for r in rows)
    sky = sorted(r[3] / r[2] for r in rows)
    median = lambda v: 0.5 * (v[(n - 1) // 2] + v[n // 2])
    print(
        f"pooled RMS over {n} runs, m: canyon loose {pooled[0]:.3f} tight {pooled[1]:.3f} "
        f"(ratio {pooled[1] / pooled[0]:.3f}); full sky loose {pooled[2]:.3f} "
        f"tight {pooled[3]:.3f} (ratio {pooled[3] / pooled[2]:.3f})"
    )
    print(
        f"per run: canyon ratio median {median(canyon):.3f}, "
        f"{sum(x <= 0.3 for x in canyon)} of {n} runs <= 0.3; full sky ratio median "
        f"{median(sky):.3f}, worst {sky[-1]:.3f}, {sum(x <= 1.0 for x in sky)} of {n} runs <= 1"
    )


if __name__ == "__main__":
    if sys.argv[1] == "cut":
        cut(sys.argv[2], sys.argv[3], *map(float, sys.argv[4:7]))
    elif sys.argv[1] == "score":
        score(sys.argv[2], sys.argv[3], *map(float, sys.argv[4:6]))
    elif sys.argv[1] == "summary":
        summary(sys.argv[2])
    else:
        sys.exit(__doc__)
