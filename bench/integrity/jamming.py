#!/usr/bin/env python3
"""Jamming detection benchmark of `sextant ins` (docs/gnss_ins.md, "Jamming detection").

Simulates `--runs` seeds of examples/scenarios/gnss_raw.toml (a car, GPS L1/L2 at 1 Hz) with
`jamming_s = [[100, 130]]` added to its [gnss_raw] section (every satellite's C/N0 15 dB
lower, `jamming_cn0_drop_db`'s default) and as shipped (clean), runs
`sextant ins --coupling tight --gnss-raw gnss_raw.csv --nav … --events` on each, and reports
the detection latency (first `gnss_jamming_suspected` at or after 100 s) and the clearing
delay (first `gnss_jamming_cleared` at or after 130 s), and every false alarm (an event before
100 s, or on a clean run). Then the shared real walk (its RXM-RAWX, tight and loose), which
must raise none.

    python3 bench/integrity/jamming.py target/release/sextant [--runs 20] [--work DIR]

Run from the repository root. Exits 1 when a requirement fails (detection within 3 s in every
jammed seed, no false alarm anywhere).
"""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from spoofing import bench_args  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCENARIO = os.path.join(ROOT, "examples", "scenarios", "gnss_raw.toml")
NAV = os.path.join(ROOT, "examples", "scenarios", "data", "07590920.05n")
WALK = os.path.join(ROOT, "..", "shared", "data", "real", "rtklibexplorer-walk_0827")
JAM_S = (100.0, 130.0)
DETECT_WITHIN_S = 3.0


def events(exe, args, path):
    """The (event, t_s) of the jamming events of one `sextant ins` run."""
    subprocess.run([exe, "ins", "--quiet", "--events", path] + args, check=True)
    with open(path, newline="") as f:
        return [(r["event"], float(r["t_s"])) for r in csv.DictReader(f) if r["event"].startswith("gnss_jamming")]


def scenario(work, jam):
    """The scenario file: the shipped one with an absolute navigation path, jammed or not."""
    text = open(SCENARIO).read().replace('nav = "data/07590920.05n"', f'nav = "{os.path.abspath(NAV)}"')
    if jam:
        text = text.replace("[gnss_raw]\n", f"[gnss_raw]\njamming_s = [[{JAM_S[0]}, {JAM_S[1]}]]\n")
    path = os.path.join(work, f"scenario_{'jammed' if jam else 'clean'}.toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def main():
    a, work = bench_args(__doc__, "sextant-jamming-")
    os.makedirs(work, exist_ok=True)
    ok = True
    for jam in (True, False):
        name = "jammed" if jam else "clean"
        out = os.path.join(work, name)
        subprocess.run([a.sextant, "simulate", scenario(work, jam), "-o", out, "--runs", str(a.runs), "--seed", "1", "--quiet"], check=True)
        raised, cleared, alarms = [], [], 0
        for k in range(a.runs):
            d = os.path.join(out, f"run_{k:03}") if a.runs > 1 else out
            ev = events(a.sextant, ["--profile", "car", "--imu", f"{d}/imu.csv", "--gnss-raw", f"{d}/gnss_raw.csv", "--nav", NAV, "--coupling", "tight", "-o", f"{d}/nav.csv"], f"{d}/events.csv")
            early = [t for e, t in ev if e == "gnss_jamming_suspected" and (not jam or t < JAM_S[0])]
            alarms += len(early)
            if jam:
                on = [t - JAM_S[0] for e, t in ev if e == "gnss_jamming_suspected" and t >= JAM_S[0]]
                off = [t - JAM_S[1] for e, t in ev if e == "gnss_jamming_cleared" and t >= JAM_S[1]]
                raised.append(on[0] if on else None)
                cleared.append(off[0] if off else None)
        if jam:
            hits = [x for x in raised if x is not None and x <= DETECT_WITHIN_S]
            ok &= len(hits) == a.runs
            done = [x for x in cleared if x is not None]
            print(f"jammed 100–130 s, {a.runs} seeds: detected in {len(hits)}/{a.runs} within {DETECT_WITHIN_S:.0f} s "
                  f"(latency {min(hits, default=float('nan')):.1f}–{max(hits, default=float('nan')):.1f} s), "
                  f"cleared in {len(done)}/{a.runs} ({min(done, default=float('nan')):.1f}–{max(done, default=float('nan')):.1f} s after the end); "
                  f"{alarms} alarm(s) before the jammer")
        else:
            print(f"clean, {a.runs} seeds: {alarms} false alarm(s)")
        ok &= alarms == 0
    if os.path.isdir(WALK):
        for coupling in ("tight", "loose"):
            ev = events(a.sextant, ["--profile", "pedestrian", "--lever-arm-m=0,0,0", "--imu", os.path.join(WALK, "sextant-csv", "imu.csv"), "--gnss-raw", os.path.join(WALK, "gnss_1730.ubx"), "--coupling", coupling, "-o", os.path.join(work, f"walk_{coupling}.csv")], os.path.join(work, f"walk_{coupling}_events.csv"))
            print(f"real walk, RXM-RAWX, {coupling}: {len(ev)} jamming event(s)")
            ok &= not ev
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
