#!/usr/bin/env python3
"""Spoofing of one constellation in tight coupling (docs/gnss_ins.md, "Spoofing and jamming").

Simulates `--runs` seeds of galileo_drag.toml (the Galileo signals dragged east at 0.5 m/s from
100 s to 160 s, GPS true) and of the same scenario without its [[gnss_raw.spoofing]] table,
runs `sextant ins --coupling tight --profile car` on each (with `--spoofing-policy flag`, and on
the spoofed runs also `exclude`), and reports per seed the detection latency (the first
`gnss_constellation_inconsistent_galileo` event after 100 s), any false alarm (a constellation
event before 100 s, one naming GPS, or any on a clean run), and the largest horizontal error
against truth.csv over 100–160 s with either policy. Then the shared real walk's RXM-RAWX
(tight coupling as crates/sextant-cli/tests/tight_walk.rs runs it), which must raise none.

    python3 bench/constellation/run.py target/release/sextant [--runs 20] [--work DIR]

Run from the repository root. Exits 1 when a requirement fails (detection within 10 s in every
spoofed seed, naming Galileo; no false alarm anywhere).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "galileo_drag.toml")
NAV = os.path.join(HERE, "walk_0827.nav")
SPOOF_S = (100.0, 160.0)
DETECT_WITHIN_S = 10.0
WALK = "../shared/data/real/rtklibexplorer-walk_0827"
WALK_SETUP = ["--profile", "pedestrian", "--gyro-noise", "0.0038deg/s/rtHz",
              "--accel-noise", "70ug/rtHz", "--lever-arm-m=0,0,0"]


def without_spoofer(text):
    """The scenario text without its [[gnss_raw.spoofing]] tables."""
    out, skip = [], False
    for line in text.splitlines(keepends=True):
        if line.strip().startswith("["):
            skip = line.strip() == "[[gnss_raw.spoofing]]"
        if not skip:
            out.append(line)
    return "".join(out)


def events(path):
    with open(path, newline="") as f:
        return [(float(r["t_s"]), r["event"]) for r in csv.DictReader(f)
                if r["event"].startswith("gnss_constellation_inconsistent")]


def ins(exe, args, out, ev):
    subprocess.run([exe, "ins", "--quiet", "--coupling", "tight", "-o", out,
                    "--events", ev] + args, check=True)
    return events(ev)


def max_horizontal_error(nav, truth, t0, t1):
    def rows(p):
        with open(p, newline="") as f:
            return {round(float(r["t_s"]), 2): (float(r["lat_deg"]), float(r["lon_deg"]))
                    for r in csv.DictReader(f) if r["lat_deg"] not in ("", "nan")}
    tr, worst = rows(truth), 0.0
    for t, (lat, lon) in rows(nav).items():
        if t0 <= t <= t1 and t in tr:
            dn = math.radians(lat - tr[t][0]) * 6371000.0
            de = math.radians(lon - tr[t][1]) * 6371000.0 * math.cos(math.radians(lat))
            worst = max(worst, math.hypot(dn, de))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sextant")
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--work")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="constellation-")
    os.makedirs(work, exist_ok=True)
    clean_toml = os.path.join(work, "clean.toml")
    with open(SCENARIO) as f, open(clean_toml, "w") as g:
        g.write(without_spoofer(f.read()))
    shutil.copy(NAV, work)
    for name, toml in (("drag", SCENARIO), ("clean", clean_toml)):
        subprocess.run([a.sextant, "simulate", toml, "-o", os.path.join(work, name),
                        "--runs", str(a.runs), "--seed", "1", "--quiet"], check=True)
    failures = []
    print(f"{'run':8} {'latency_s':>10} {'named':>8} {'false':>6} {'clean':>6} "
          f"{'err_flag_m':>11} {'err_exclude_m':>14}")
    for k in range(a.runs):
        run = f"run_{k:03d}" if a.runs > 1 else ""
        d, c = os.path.join(work, "drag", run), os.path.join(work, "clean", run)
        common = ["--profile", "car", "--nav", NAV, "--rate-hz", "10"]
        errs = []
        for policy in ("flag", "exclude"):
            ev = ins(a.sextant, common + ["--imu", f"{d}/imu.csv", "--gnss-raw",
                                          f"{d}/gnss_raw.csv", "--spoofing-policy", policy],
                     f"{d}/nav_{policy}.csv", f"{d}/events_{policy}.csv")
            errs.append(max_horizontal_error(f"{d}/nav_{policy}.csv", f"{d}/truth.csv", *SPOOF_S))
            if policy == "flag":
                flag_events = ev
        after = [(t, e) for t, e in flag_events if t >= SPOOF_S[0]]
        false = [(t, e) for t, e in flag_events if t < SPOOF_S[0] or not e.endswith("galileo")]
        latency = after[0][0] - SPOOF_S[0] if after else math.inf
        named = after[0][1].rsplit("_", 1)[1] if after else "-"
        clean = ins(a.sextant, common + ["--imu", f"{c}/imu.csv", "--gnss-raw",
                                         f"{c}/gnss_raw.csv"], f"{c}/nav.csv", f"{c}/events.csv")
        print(f"{run or 'run':8} {latency:10.1f} {named:>8} {len(false):6d} {len(clean):6d} "
              f"{errs[0]:11.2f} {errs[1]:14.2f}")
        if not latency <= DETECT_WITHIN_S or named != "galileo":
            failures.append(f"{run}: detected after {latency} s, named {named}")
        if false or clean:
            failures.append(f"{run}: false alarms {false} {clean}")
    if os.path.isdir(WALK):
        ev = ins(a.sextant, ["--imu", f"{WALK}/sextant-csv/imu.csv", "--gnss-raw",
                             f"{WALK}/gnss_1730.ubx"] + WALK_SETUP,
                 os.path.join(work, "walk_nav.csv"), os.path.join(work, "walk_events.csv"))
        print(f"real walk: {len(ev)} constellation event(s)")
        if ev:
            failures.append(f"real walk: {ev}")
    else:
        print(f"real walk: {WALK} absent, skipped")
    for f in failures:
        print("FAIL", f, file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
