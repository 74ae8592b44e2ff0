#!/usr/bin/env python3
"""BROAD benchmark: `sextant ahrs` (real time and offline) against VQF (real time and offline).

Runs every trial CSV in the BROAD directory through `sextant ahrs --frame enu` (real time and
`--offline`) and through the `vqf` Python package (C++ core; `pip install vqf`) at its
defaults, scores all four with BROAD's metrics (Laidig et al., Data 2021): for estimate and
reference (sensor -> ENU), q_d = q_est * q_ref^-1; total = 2 acos|w_d|, heading =
2 atan|z_d/w_d|, inclination = 2 acos sqrt(w_d^2 + z_d^2); RMSE over movement samples with a
reference, then the mean over trials. It prints a per-trial table, the means, and the
throughput (samples/s) of each filter's compute (file I/O excluded; sextant's own timing is
printed by the CLI with --timing), the best of --repeat interleaved rounds per trial. In each
round every filter runs repeatedly for 0.3 s and is timed two ways: mean CPU time of the
computing thread per run (a loaded machine slows neither filter's count) and the fastest
wall-clock run. The CLI's whole-process wall time (CSV parse and format included) is printed
too.

Usage: python3 bench/broad/run.py [--data DIR] [--sextant PATH] [--config ahrs.toml]
                                  [--json OUT.json] [--repeat N]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

try:
    import vqf
except ImportError:  # the script installs its one dependency on first use
    subprocess.check_call([sys.executable, "-m", "pip", "install", "-q", "vqf"])
    import vqf


def qmul(a, b):
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=1,
    )


def score(q_est, q_ref, movement):
    q_inv = q_ref * np.array([1.0, -1.0, -1.0, -1.0])
    d = qmul(q_est, q_inv)
    w = np.abs(d[:, 0])
    z = d[:, 3] * np.sign(d[:, 0] + (d[:, 0] == 0))
    total = 2 * np.arccos(np.clip(w, 0, 1))
    heading = 2 * np.arctan(np.abs(z) / np.maximum(w, 1e-12))
    incl = 2 * np.arccos(np.clip(np.sqrt(d[:, 0] ** 2 + d[:, 3] ** 2), 0, 1))
    mask = (movement > 0.5) & np.all(np.isfinite(q_ref), axis=1) & np.all(np.isfinite(q_est), axis=1)
    rmse = lambda e: float(np.degrees(np.sqrt(np.mean(e[mask] ** 2))))
    return rmse(total), rmse(heading), rmse(incl)


def vqf_run(fn):
    """Runs `fn` repeatedly, like the CLI's --timing, until 0.3 s have passed: returns the
    result and (mean CPU time of this thread per run — VQF's C++ core runs on it, fastest
    wall time of one run)."""
    cpu0, total, fastest, runs = time.thread_time(), 0.0, float("inf"), 0
    while total < 0.3 and runs < 200:
        t0 = time.perf_counter()
        q = fn()
        dt = time.perf_counter() - t0
        total, fastest, runs = total + dt, min(fastest, dt), runs + 1
    return q, ((time.thread_time() - cpu0) / runs, fastest)


def process_wall(exe, path, offline, config):
    """Whole-process wall time of one `sextant ahrs` run without --timing (CSV parse and
    format included)."""
    with tempfile.NamedTemporaryFile(suffix=".csv", delete=False) as f:
        out = f.name
    cmd = [exe, "ahrs", path, "-o", out, "--frame", "enu"] + (["--offline"] if offline else [])
    if config:
        cmd += ["--config", config]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    seconds = time.perf_counter() - t0
    os.unlink(out)
    return seconds


def run_sextant(exe, path, offline, config):
    with tempfile.NamedTemporaryFile(suffix=".csv", delete=False) as f:
        out = f.name
    cmd = [exe, "ahrs", path, "-o", out, "--frame", "enu", "--timing"]
    if offline:
        cmd.append("--offline")
    if config:
        cmd += ["--config", config]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(res.stderr)
    err = res.stderr.strip()
    seconds = (float(err.split("filter_time_s=")[1].split()[0]),
               float(err.split("filter_wall_s=")[1].split()[0]))
    data = np.genfromtxt(out, delimiter=",", names=True)
    os.unlink(out)
    q = np.stack([data["q_w"], data["q_x"], data["q_y"], data["q_z"]], axis=1)
    return q, seconds


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "broad"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--config", default=os.path.join(here, "broad.toml"),
                    help="sextant ahrs parameters (default: bench/broad/broad.toml)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs per filter and trial; the fastest counts for throughput")
    args = ap.parse_args()

    files = sorted(glob.glob(os.path.join(args.data, "*.csv")))
    names = ["sextant", "sextant offline", "VQF", "VQF offline"]
    rows = []
    times = {n: 0.0 for n in names}
    walls = {n: 0.0 for n in names}
    process_s = {False: 0.0, True: 0.0}
    total_samples = 0
    for path in files:
        d = np.genfromtxt(path, delimiter=",", names=True)
        gyr = np.ascontiguousarray(np.stack([d["gyr_x_rad_s"], d["gyr_y_rad_s"], d["gyr_z_rad_s"]], 1))
        acc = np.ascontiguousarray(np.stack([d["acc_x_m_s2"], d["acc_y_m_s2"], d["acc_z_m_s2"]], 1))
        mag = np.ascontiguousarray(np.stack([d["mag_x_uT"], d["mag_y_uT"], d["mag_z_uT"]], 1))
        q_ref = np.stack([d["ref_qw"], d["ref_qx"], d["ref_qy"], d["ref_qz"]], 1)
        ts = float(np.median(np.diff(d["t_s"])))
        n = len(gyr)
        total_samples += n
        runners = {
            "sextant": lambda: run_sextant(args.sextant, path, False, args.config),
            "sextant offline": lambda: run_sextant(args.sextant, path, True, args.config),
            "VQF": lambda: vqf_run(lambda: vqf.VQF(ts).updateBatch(gyr, acc, mag)["quat9D"]),
            "VQF offline": lambda: vqf_run(lambda: vqf.offlineVQF(gyr, acc, mag, ts)["quat9D"]),
        }
        est = {}
        best = {k: (float("inf"), float("inf")) for k in names}
        # Interleave the filters so machine load affects all of them alike.
        for _ in range(max(1, args.repeat)):
            for k in names:
                est[k], dt = runners[k]()
                best[k] = (min(best[k][0], dt[0]), min(best[k][1], dt[1]))
        for k in names:
            times[k] += best[k][0]
            walls[k] += best[k][1]
        for off in (False, True):
            process_s[off] += min(process_wall(args.sextant, path, off, args.config)
                                  for _ in range(max(1, args.repeat)))
        rows.append((os.path.basename(path), {k: score(est[k], q_ref, d["movement"]) for k in names}))

    print("Per-trial RMSE, degrees: total / heading / inclination")
    print(f"{'trial':48s}" + "".join(f"{n:>24s}" for n in names))
    for name, s in rows:
        print(f"{name[:-4]:48s}" + "".join(f"{'%.2f / %.2f / %.2f' % s[n]:>24s}" for n in names))
    means = {n: tuple(float(np.mean([s[n][i] for _, s in rows])) for i in range(3)) for n in names}
    print(f"{'MEAN':48s}" + "".join(f"{'%.2f / %.2f / %.2f' % means[n]:>24s}" for n in names))
    print()
    print(f"Throughput (compute only, best of {args.repeat} interleaved rounds, samples/s):")
    print("  (mean thread CPU time per run | fastest wall-clock run)")
    for n in names:
        print(f"  {n:16s} {total_samples / times[n]:14,.0f} | {total_samples / walls[n]:14,.0f}")
    for label, a, b in (("real time", "VQF", "sextant"), ("offline", "VQF offline", "sextant offline")):
        print(f"  ratio sextant / VQF ({label}): CPU {times[a] / times[b]:.2f} | "
              f"wall {walls[a] / walls[b]:.2f}")
    for off in (False, True):
        wall = process_s[off]
        print(f"  sextant{' offline' if off else ''} whole process (wall, CSV read/write "
              f"included): {total_samples / wall:,.0f} samples/s")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"trials": rows, "means": means, "samples": total_samples, "cpu_seconds": times, "wall_seconds": walls}, f, indent=1)


if __name__ == "__main__":
    main()
