#!/usr/bin/env python3
"""Carrier-phase bench on simulated data (bench/rtk/sim.sh): for each seed, simulates
bench/rtk/sim_car_base.toml (car, base 5 km away, 1 m second antenna, GPS L1+L2, cycle slips,
half cycles, ionospheric gradient), runs `sextant rtk` rover-vs-base (kinematic) and
second-antenna-vs-rover (moving base, --heading-out), and scores both against truth.csv:

* fix rate: fixed epochs over all rover epochs; time to first fix from the run's JSON summary;
* wrong fix: a fixed epoch whose 3-D position error exceeds 0.10 m (half an L1 wavelength);
* float consistency: the same run with the ratio test out of reach (--ratio 1e9, every epoch
  float), each float position error in north, east and down over its reported sigma; the RMS
  of these normalized errors is 1 for an honest covariance (above 1: optimistic);
* heading: fixed moving-baseline epochs, error against the truth yaw (the lever arm is along
  the body x axis, so the baseline heading is the yaw and its elevation the pitch), RMS of the
  error and of the reported sigma (eq. 1.5: sigma = baseline sigma / length).

usage: sim.py SEXTANT_BINARY FIRST_SEED N_SEEDS OUT_DIR [SCENARIO]   (standard library only;
SCENARIO defaults to bench/rtk/sim_car_base.toml)
"""
import csv
import json
import math
import os
import subprocess
import sys

A, E2 = 6378137.0, 6.69437999014e-3
WRONG_FIX_M = 0.10


def ecef(lat_deg, lon_deg, h):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return ((n + h) * math.cos(lat) * math.cos(lon), (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1 - E2) + h) * math.sin(lat))


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def header_position(obs):
    with open(obs) as f:
        for line in f:
            if "APPROX POSITION XYZ" in line:
                return ",".join(line.split()[:3])
    raise SystemExit(f"{obs}: no APPROX POSITION XYZ")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{p.stderr}")
    return p.stdout


def one(binary, seed, out, scenario):
    d = os.path.join(out, f"seed_{seed:02d}")
    run([binary, "simulate", scenario, "-o", d, "--seed", str(seed), "--quiet"])
    j = os.path.join
    base = header_position(j(d, "base.obs"))
    kin = json.loads(run([binary, "rtk", "--rover", j(d, "rover.obs"), "--base", j(d, "base.obs"),
                          f"--base-pos={base}", "--nav", j(d, "nav.rnx"), "-o", j(d, "rtk.csv"),
                          "--json"]))
    run([binary, "rtk", "--rover", j(d, "rover.obs"), "--base", j(d, "base.obs"),
         f"--base-pos={base}", "--nav", j(d, "nav.rnx"), "-o", j(d, "float.csv"), "--ratio", "1e9",
         "--quiet"])
    mb = json.loads(run([binary, "rtk", "--rover", j(d, "antenna2.obs"), "--base",
                         j(d, "rover.obs"), "--mode", "moving-base", "--nav", j(d, "nav.rnx"),
                         "-o", j(d, "mb.csv"), "--heading-out", j(d, "heading.csv"), "--json"]))
    truth = {round(float(r["t_s"]) * 10): r for r in rows(j(d, "truth.csv"))}
    sol = rows(j(d, "rtk.csv"))
    t0 = float(sol[0]["t_s"])

    def truth_at(t_s):
        return truth.get(round((t_s - t0) * 10))

    wrong = 0
    for r in sol:
        x = truth_at(float(r["t_s"]))
        if r["fix_quality"] != "1.0" or x is None:
            continue
        p = ecef(float(x["lat_deg"]), float(x["lon_deg"]), float(x["alt_m"]))
        q = (float(r["x_m"]), float(r["y_m"]), float(r["z_m"]))
        wrong += math.dist(p, q) > WRONG_FIX_M
    normalized = []
    for r in rows(j(d, "float.csv")):
        x = truth_at(float(r["t_s"]))
        if r["fix_quality"] != "2.0" or x is None:
            continue
        lat, lon = math.radians(float(r["lat_deg"])), math.radians(float(r["lon_deg"]))
        p = ecef(float(x["lat_deg"]), float(x["lon_deg"]), float(x["alt_m"]))
        dx = [float(r[k]) - p[i] for i, k in enumerate(("x_m", "y_m", "z_m"))]
        north = (-math.sin(lat) * math.cos(lon) * dx[0] - math.sin(lat) * math.sin(lon) * dx[1]
                 + math.cos(lat) * dx[2])
        east = -math.sin(lon) * dx[0] + math.cos(lon) * dx[1]
        down = -(math.cos(lat) * math.cos(lon) * dx[0] + math.cos(lat) * math.sin(lon) * dx[1]
                 + math.sin(lat) * dx[2])
        for e, k in ((north, "sigma_n_m"), (east, "sigma_e_m"), (down, "sigma_d_m")):
            normalized.append(e / float(r[k]))
    errors, sigmas, pitch_errors = [], [], []
    for r in rows(j(d, "heading.csv")):
        x = truth_at(float(r["t_s"]))
        if r["valid"] != "1.0" or x is None:
            continue
        errors.append((float(r["heading_deg"]) - float(x["yaw_deg"]) + 180) % 360 - 180)
        pitch_errors.append(float(r["pitch_deg"]) - float(x["pitch_deg"]))
        sigmas.append(float(r["sigma_heading_deg"]))
    slips = 0
    previous = {}
    for r in rows(j(d, "gnss_raw.csv")):
        key = (r["sat"], r["band"])
        a = float(r["truth_ambiguity_cycles"])
        if key in previous and abs(a - previous[key]) >= 1:
            slips += 1
        previous[key] = a
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")
    return {
        "seed": seed, "epochs": kin["epochs"], "fixed": kin["fixed"], "wrong": wrong,
        "ttff_s": kin["time_to_first_fix_s"], "rover_slips": slips,
        "mb_epochs": mb["epochs"], "mb_fixed": mb["fixed"], "heading_rms_deg": rms(errors),
        "heading_max_deg": max(map(abs, errors)) if errors else float("nan"),
        "sigma_rms_deg": rms(sigmas), "pitch_rms_deg": rms(pitch_errors),
        "mb_ttff_s": mb["time_to_first_fix_s"], "float_z_rms": rms(normalized),
    }


def main():
    binary, first, n, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    here = os.path.dirname(os.path.abspath(__file__))
    scenario = sys.argv[5] if len(sys.argv) > 5 else os.path.join(here, "sim_car_base.toml")
    results = [one(binary, s, out, scenario) for s in range(first, first + n)]
    ttff = lambda t: "none" if t is None else f"{t:.0f}"
    print("| seed | epochs | fixed | fix rate | wrong fixes | TTFF s | rover slips | "
          "float z RMS | compass fixed | heading RMS ° | max ° | σ RMS ° | pitch RMS ° |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['seed']} | {r['epochs']} | {r['fixed']} | {100 * r['fixed'] / r['epochs']:.1f} % "
              f"| {r['wrong']} | {ttff(r['ttff_s'])} | {r['rover_slips']} | {r['float_z_rms']:.2f} | "
              f"{100 * r['mb_fixed'] / r['mb_epochs']:.1f} % | {r['heading_rms_deg']:.3f} | "
              f"{r['heading_max_deg']:.2f} | {r['sigma_rms_deg']:.3f} | {r['pitch_rms_deg']:.3f} |")
    epochs = sum(r["epochs"] for r in results)
    fixed = sum(r["fixed"] for r in results)
    wrong = sum(r["wrong"] for r in results)
    print(f"\nAll {n} seeds: fix rate {100 * fixed / epochs:.1f} %, wrong fixes {wrong} of {fixed} "
          f"fixed epochs, compass fix rate "
          f"{100 * sum(r['mb_fixed'] for r in results) / sum(r['mb_epochs'] for r in results):.1f} %.")
    json.dump(results, open(os.path.join(out, "results.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
