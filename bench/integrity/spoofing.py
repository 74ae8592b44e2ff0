#!/usr/bin/env python3
"""Spoofing detection benchmark of `sextant ins` (docs/gnss_ins.md, "Spoofing and jamming").

Simulates `--runs` seeds of drag_off.toml (a 0.5 m/s drag-off from 90 s) and of clean.toml
(the same drive, no spoof) with `sextant simulate`, runs `sextant ins --profile car --events`
on each, and reports the detection latency (first `spoofing_suspected` event after the spoof
start) and every false alarm (a `spoofing_suspected` event before the spoof, or on a clean
run). Then the shared real walk and the gnss-ins-sim scenarios, which must raise none.

    python3 bench/integrity/spoofing.py target/release/sextant [--runs 20] [--work DIR]

Run from the repository root. Exits 1 when a requirement fails (detection within 10 s in
every spoofed seed, no false alarm anywhere).
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SPOOF_START_S = 90.0
DETECT_WITHIN_S = 10.0


def suspected_times(events_csv):
    with open(events_csv, newline="") as f:
        return [float(r["t_s"]) for r in csv.DictReader(f) if r["event"] == "spoofing_suspected"]


def ins(exe, args, events):
    subprocess.run([exe, "ins", "--quiet", "--events", events] + args, check=True)
    return suspected_times(events)


def bench_args(doc, prefix):
    """The command line of an integrity benchmark (the binary, --runs, --work) and its work
    folder (a fresh temporary one named `prefix…` without --work)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("sextant")
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--work", default=None)
    a = ap.parse_args()
    return a, a.work or tempfile.mkdtemp(prefix=prefix)


def main():
    a, work = bench_args(__doc__, "sextant-integrity-")
    ok = True
    for name in ("drag_off", "clean"):
        out = os.path.join(work, name)
        subprocess.run(
            [a.sextant, "simulate", os.path.join(HERE, f"{name}.toml"), "-o", out,
             "--runs", str(a.runs), "--seed", "1", "--quiet"],
            check=True,
        )
        latencies, alarms = [], 0
        for k in range(a.runs):
            d = os.path.join(out, f"run_{k:03}") if a.runs > 1 else out
            t = ins(a.sextant, ["--profile", "car", "--imu", f"{d}/imu.csv", "--gnss",
                                f"{d}/gnss.csv", "-o", f"{d}/nav.csv", "--rate-hz", "10"],
                    f"{d}/events.csv")
            if name == "clean":
                alarms += len(t)
                continue
            alarms += sum(1 for x in t if x < SPOOF_START_S)
            after = [x - SPOOF_START_S for x in t if x >= SPOOF_START_S]
            latencies.append(after[0] if after else float("inf"))
        if name == "drag_off":
            hits = sum(1 for x in latencies if x <= DETECT_WITHIN_S)
            print(f"drag-off 0.5 m/s: detected within {DETECT_WITHIN_S:.0f} s in {hits}/{a.runs} "
                  f"seeds, latency max {max(latencies):.2f} s, mean "
                  f"{sum(latencies) / len(latencies):.2f} s; false alarms before the spoof: {alarms}")
            ok &= hits == a.runs and alarms == 0
        else:
            print(f"clean: {alarms} false alarm(s) in {a.runs} seeds")
            ok &= alarms == 0
    walk = os.path.join("..", "shared", "data", "real", "rtklibexplorer-walk_0827", "sextant-csv")
    t = ins(a.sextant, ["--profile", "pedestrian", "--imu", f"{walk}/imu.csv", "--gnss",
                        f"{walk}/gnss.csv", "-o", os.path.join(work, "walk.csv")],
            os.path.join(work, "walk_events.csv"))
    print(f"real walk: {len(t)} false alarm(s)")
    ok &= not t
    gis = os.path.join("..", "shared", "data", "gnss-ins-sim")
    for s in sorted(os.listdir(gis)):
        if not os.path.isdir(os.path.join(gis, s)):
            continue
        t = ins(a.sextant, ["--gnss-ins-sim", os.path.join(gis, s), "-o",
                            os.path.join(work, f"{s}.csv")], os.path.join(work, f"{s}_events.csv"))
        print(f"gnss-ins-sim {s}: {len(t)} false alarm(s)")
        ok &= not t
    car = os.path.join(work, "car_tunnel")
    subprocess.run([a.sextant, "simulate", os.path.join("examples", "scenarios", "car_tunnel.toml"),
                    "-o", car, "--seed", "1", "--quiet"], check=True)
    for name, extra in (("default", []),
                        ("ins_car_tunnel.toml", ["--config", os.path.join(
                            "examples", "configs", "ins_car_tunnel.toml")])):
        t = ins(a.sextant, ["--imu", f"{car}/imu.csv", "--gnss", f"{car}/gnss.csv", "-o",
                            f"{car}/nav.csv"] + extra, f"{car}/events.csv")
        print(f"car_tunnel seed 1 ({name}): {len(t)} false alarm(s)")
        ok &= not t
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
