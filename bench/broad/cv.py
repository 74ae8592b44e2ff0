#!/usr/bin/env python3
"""Cross-validation helper for the BROAD benchmark: scores `sextant ahrs` (real time and
offline) with parameter overrides on the two halves of the trial list (A = 1st, 3rd, 5th …
trial in sorted order, B = the others), so a parameter chosen on one half can be checked on
the other.

Usage: python3 bench/broad/cv.py [--sextant PATH] [--data DIR] [KEY=VALUE ...]
  KEY=VALUE are config keys of `sextant ahrs --config` (docs/ahrs.md), e.g.
  acc_noise_deg_sqrt_s=0.3. Several comma-separated values sweep that key:
  acc_lp_tau_s=1,2,3 (one row per value). Prints, per setting, the mean total / heading /
  inclination RMSE (degrees) on A, on B and on all trials, for real time and offline.

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import concurrent.futures as cf
import glob
import itertools
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import score  # noqa: E402


def load_refs(files):
    refs = []
    for path in files:
        cache = os.path.join(tempfile.gettempdir(), "broad_ref_" + os.path.basename(path) + ".npy")
        if os.path.exists(cache):
            refs.append(np.load(cache))
            continue
        d = np.genfromtxt(path, delimiter=",", names=True)
        arr = np.stack([d["ref_qw"], d["ref_qx"], d["ref_qy"], d["ref_qz"], d["movement"]], 1)
        np.save(cache, arr)
        refs.append(arr)
    return refs


def run_one(exe, path, offline, config):
    fd, out = tempfile.mkstemp(suffix=".csv")
    os.close(fd)
    cmd = [exe, "ahrs", path, "-o", out, "--frame", "enu"]
    if offline:
        cmd.append("--offline")
    if config:
        cmd += ["--config", config]
    subprocess.run(cmd, check=True, capture_output=True)
    q = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(1, 2, 3, 4))
    os.unlink(out)
    return q


def base_config():
    """The benchmark's parameter set, bench/broad/broad.toml (flat `key = value` lines)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "broad.toml")
    with open(path) as f:
        pairs = (line.split("#")[0].split("=", 1) for line in f)
        return {k.strip(): v.strip() for k, v in (p for p in pairs if len(p) == 2)}


def evaluate(exe, files, refs, overrides, jobs=2):
    fd, cfg = tempfile.mkstemp(suffix=".toml")
    with os.fdopen(fd, "w") as f:
        for k, v in {**base_config(), **overrides}.items():
            f.write(f"{k} = {v}\n")
    res = {}
    with cf.ThreadPoolExecutor(jobs) as ex:
        futs = {}
        for i, path in enumerate(files):
            for off in (False, True):
                futs[ex.submit(run_one, exe, path, off, cfg)] = (i, off)
        for fut in cf.as_completed(futs):
            i, off = futs[fut]
            r = refs[i]
            res[(i, off)] = score(fut.result(), r[:, :4], r[:, 4])
    os.unlink(cfg)
    return res


def summary(res, n):
    halves = {"A": range(0, n, 2), "B": range(1, n, 2), "all": range(n)}
    out = {}
    for off in (False, True):
        for h, idx in halves.items():
            out[(off, h)] = np.mean([res[(i, off)] for i in idx], axis=0)
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "broad"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--per-trial", action="store_true")
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args()
    files = sorted(glob.glob(os.path.join(args.data, "*.csv")))
    refs = load_refs(files)
    keys, values = [], []
    for o in args.overrides:
        k, v = o.split("=", 1)
        keys.append(k)
        values.append(v.split(","))
    print(f"{'setting':40s} {'RT A':>17s} {'RT B':>17s} {'RT all':>17s} "
          f"{'off A':>17s} {'off B':>17s} {'off all':>17s}")
    for combo in itertools.product(*values) if keys else [()]:
        ov = dict(zip(keys, combo))
        res = evaluate(args.sextant, files, refs, ov)
        s = summary(res, len(files))
        label = " ".join(f"{k}={v}" for k, v in ov.items()) or "defaults"
        cells = [s[(off, h)] for off in (False, True) for h in ("A", "B", "all")]
        print(f"{label[:40]:40s} " + " ".join("%5.2f/%5.2f/%4.2f" % tuple(c) for c in cells),
              flush=True)
        if args.per_trial:
            for i, f in enumerate(files):
                print("   %-44s RT %5.2f/%5.2f/%4.2f  off %5.2f/%5.2f/%4.2f" % (
                    (os.path.basename(f)[:-4],) + tuple(res[(i, False)]) + tuple(res[(i, True)])))


if __name__ == "__main__":
    main()
