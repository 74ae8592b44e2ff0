#!/usr/bin/env python3
"""Speed of the Python package against its Python peers, in one process.

1. ``sextant.Ahrs.update_batch`` against ``vqf.VQF.updateBatch`` (VQF 2.1's C++ core) on every
   BROAD trial in ../shared/data/broad, same gyro/acc/mag arrays, a fresh filter per run. Each
   is timed by the calling thread's CPU time (``time.thread_time``: both run on it; a loaded
   machine inflates neither's count by waiting), best of ``--repeat`` interleaved rounds per
   trial, summed over trials. Sextant is timed twice: with the outputs VQF's batch call also
   returns (quaternion, bias, its σ, flags; ``euler=False``) and with its 3-2-1 Euler angles too.
2. ``sextant.allan`` against ``allantools.oadev`` on 10⁷ samples of white plus random-walk
   noise (octave τ grid), best of ``--repeat`` by the wall clock (sextant sweeps its τ values
   on every core; the calling thread's CPU time of one call of each and sextant's CPU time on
   all its threads are recorded too); the
   largest relative difference of the two curves is printed (the criterion is 1e-9).
3. A ``--mc-runs`` Monte Carlo (examples/python/montecarlo.py) sequentially in this process,
   on the 2-thread ``LocalCluster`` the script starts by default and on the 2-process one of
   its ``--processes``, ``--repeat`` interleaved rounds: wall time with the cluster's start and
   shutdown counted (and apart), the CPU time of this process, the ratios of the medians, and
   whether the aggregated numbers are identical.

The load average is printed before and after: the machine this runs on may be shared.

    python3 bench/python/speed.py [--data DIR] [--repeat 3] [--mc-runs 200] [--json out.json]

Needs: the sextant package (pip install .), numpy, vqf, allantools, dask[distributed].
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import sys
import time
from pathlib import Path

import allantools
import numpy as np
import vqf

import sextant

ROOT = Path(__file__).resolve().parents[2]


def best(fn, repeat, clock=time.thread_time):
    """The shortest of ``repeat`` calls of ``fn`` by ``clock`` (default: this thread's CPU time)."""
    shortest = float("inf")
    for _ in range(repeat):
        t0 = clock()
        fn()
        shortest = min(shortest, clock() - t0)
    return shortest


def ahrs(data: Path, repeat: int) -> dict:
    config = ROOT / "bench" / "broad" / "broad.toml"
    totals = {"vqf": 0.0, "sextant": 0.0, "sextant_euler": 0.0}
    samples = 0
    for path in sorted(glob.glob(str(data / "*.csv"))):
        d = np.genfromtxt(path, delimiter=",", names=True)
        tri = lambda p, u: np.ascontiguousarray(np.stack([d[f"{p}_{a}_{u}"] for a in "xyz"], 1))
        gyr, acc, mag = tri("gyr", "rad_s"), tri("acc", "m_s2"), tri("mag", "uT")
        ts = float(np.median(np.diff(d["t_s"])))
        samples += len(gyr)
        runs = {
            "vqf": lambda: vqf.VQF(ts).updateBatch(gyr, acc, mag),
            "sextant": lambda: sextant.Ahrs(ts, frame="enu", config=config).update_batch(gyr, acc, mag, euler=False),
            "sextant_euler": lambda: sextant.Ahrs(ts, frame="enu", config=config).update_batch(gyr, acc, mag),
        }
        shortest = {k: float("inf") for k in runs}
        for _ in range(repeat):  # interleaved, so load changes hit every filter alike
            for k, fn in runs.items():
                shortest[k] = min(shortest[k], best(fn, 1))
        for k in runs:
            totals[k] += shortest[k]
    return {
        "samples": samples,
        "samples_per_s": {k: samples / v for k, v in totals.items()},
        "ratio_vs_vqf": totals["vqf"] / totals["sextant"],
        "ratio_vs_vqf_with_euler": totals["vqf"] / totals["sextant_euler"],
    }


def allan(n: int, repeat: int) -> dict:
    rng = np.random.default_rng(1)
    x = rng.normal(0, 0.01, n) + np.cumsum(rng.normal(0, 1e-6, n))
    rate = 100.0
    ref_fn = lambda: allantools.oadev(x, rate=rate, data_type="freq", taus="octave")
    ours_fn = lambda: sextant.allan(x, rate, taus="octave")
    # sextant.allan sweeps its τ values on every core, so it is timed by the wall clock (the
    # calling thread's CPU time would miss the other threads); allantools runs on this thread.
    t_ref = best(ref_fn, repeat, time.perf_counter)
    t_ours = best(ours_fn, repeat, time.perf_counter)
    _, ref, _, _ = ref_fn()
    ours = ours_fn()["dev"]
    return {
        "samples": n,
        "allantools_s": t_ref,
        "sextant_s": t_ours,
        "allantools_thread_cpu_s": best(ref_fn, 1),
        "sextant_thread_cpu_s": best(ours_fn, 1),
        # All of this process's threads (the τ sweep's too): sextant's CPU time on any core.
        "sextant_process_cpu_s": best(ours_fn, repeat, time.process_time),
        "ratio": t_ref / t_ours,
        "max_rel_diff": float(np.max(np.abs(ours / ref - 1))),
    }


def montecarlo(runs: int, repeat: int) -> dict:
    sys.path.insert(0, str(ROOT / "examples" / "python"))
    import cluster
    import montecarlo as mc

    seeds = range(1, runs + 1)
    shapes = {"threads": False, "processes": True}
    wall = {k: [] for k in ["sequential", *shapes]}
    parts = {k: [] for k in shapes}  # (start, run, close) wall times
    cpu = {"sequential": [], "threads": []}  # CPU time of this process, all its threads
    identical = True
    for _ in range(repeat):  # interleaved, so load changes hit every shape alike
        c0, t0 = time.process_time(), time.perf_counter()
        sequential = mc.run_all(seeds, workers=0)
        wall["sequential"].append(time.perf_counter() - t0)
        cpu["sequential"].append(time.process_time() - c0)
        for name, processes in shapes.items():
            # The cluster as montecarlo.py starts it by default (threads) or with --processes;
            # its start (for processes: each importing Python, numpy, dask, sextant) is counted.
            c0, t0 = time.process_time(), time.perf_counter()
            with cluster.connect(workers=2, processes=processes) as client:
                t1 = time.perf_counter()
                parallel = mc.run_all(seeds, client=client)
                t2 = time.perf_counter()
            t3 = time.perf_counter()
            wall[name].append(t3 - t0)
            parts[name].append((t1 - t0, t2 - t1, t3 - t2))
            if name in cpu:
                cpu[name].append(time.process_time() - c0)
            identical = identical and parallel == sequential
    med = {k: float(np.median(v)) for k, v in wall.items()}
    return {"runs": runs, "repeat": repeat, "wall_s": wall, "cpu_s": cpu, "start_run_close_s": parts,
            "median_wall_s": med,
            "ratio_with_start_and_close": {k: med[k] / med["sequential"] for k in shapes},
            "identical": identical}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", type=Path, default=ROOT.parent / "shared" / "data" / "broad")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--allan-samples", type=int, default=10_000_000)
    ap.add_argument("--mc-runs", type=int, default=200)
    ap.add_argument("--skip", nargs="*", default=[], choices=["ahrs", "allan", "montecarlo"])
    ap.add_argument("--json")
    args = ap.parse_args()
    out = {"load_before": os.getloadavg(), "cpus": os.cpu_count()}
    print(f"load average {out['load_before'][0]:.1f} on {out['cpus']} CPUs")
    if "ahrs" not in args.skip:
        r = out["ahrs"] = ahrs(args.data, args.repeat)
        print(f"AHRS on {r['samples']} BROAD samples (thread CPU time, samples/s): "
              + ", ".join(f"{k} {v:,.0f}" for k, v in r["samples_per_s"].items()))
        print(f"  update_batch / VQF.updateBatch throughput: {r['ratio_vs_vqf']:.2f}x "
              f"({r['ratio_vs_vqf_with_euler']:.2f}x with Euler angles)")
    if "allan" not in args.skip:
        r = out["allan"] = allan(args.allan_samples, args.repeat)
        print(f"Allan deviation of {r['samples']:.0e} samples (wall clock): allantools.oadev "
              f"{r['allantools_s']:.2f} s, sextant.allan {r['sextant_s']:.3f} s ({r['ratio']:.1f}x); max "
              f"relative difference {r['max_rel_diff']:.1e}")
        print(f"  CPU time: allantools {r['allantools_thread_cpu_s']:.2f} s, sextant {r['sextant_process_cpu_s']:.3f} s "
              f"on all its threads ({r['allantools_thread_cpu_s'] / r['sextant_process_cpu_s']:.1f}x)")
    if "montecarlo" not in args.skip:
        r = out["montecarlo"] = montecarlo(args.mc_runs, args.repeat)
        med = r["median_wall_s"]
        print(f"Monte Carlo, {r['runs']} runs, median of {r['repeat']} interleaved rounds (wall, start and close "
              f"counted): sequential {med['sequential']:.1f} s, 2-thread LocalCluster {med['threads']:.1f} s "
              f"({r['ratio_with_start_and_close']['threads']:.2f}x), 2-process LocalCluster {med['processes']:.1f} s "
              f"({r['ratio_with_start_and_close']['processes']:.2f}x); identical numbers: {r['identical']}")
        for k in ("threads", "processes"):
            print(f"  {k}: start/run/close " + ", ".join("/".join(f"{x:.1f}" for x in p) for p in r["start_run_close_s"][k]))
        print("  CPU time of this process: " + ", ".join(f"{k} " + "/".join(f"{x:.1f}" for x in v)
                                                        for k, v in r["cpu_s"].items()))
    out["load_after"] = os.getloadavg()
    print(f"load average {out['load_after'][0]:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
