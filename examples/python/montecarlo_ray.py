#!/usr/bin/env python3
"""The Monte Carlo of montecarlo.py on Ray, through Ray's Dask scheduler (``ray.util.dask``).

The seeds are cut into tasks as on Dask (``montecarlo.chunks``), each task is a
``dask.delayed(montecarlo.run_chunk)`` call, and ``dask.compute(..., scheduler=ray_dask_get)``
runs them as Ray tasks; the runs come back in seed order and ``montecarlo.aggregate`` gives
the numbers of a Dask or sequential run. ``--address`` connects to a running Ray cluster
(``auto``: the one ``ray start`` made on this machine); without it ``ray.init`` starts a local
one with ``--cpus`` CPUs. ``--check`` also runs the seeds sequentially in this process and
exits 1 unless the aggregated numbers are identical.

    python3 examples/python/montecarlo_ray.py -n 200 --cpus 2 --check --json mc.json

Needs: the sextant package, numpy, dask and ray (``pip install "ray[default]" dask``; not in
CI: docs/scale-out.md).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import dask
import ray
from ray.util.dask import ray_dask_get

import montecarlo


def run_on_ray(seeds, cpus: int, scenario: str, config: str) -> dict:
    """Every seed as part of a Ray task (about four per CPU), aggregated in seed order."""
    tasks = [dask.delayed(montecarlo.run_chunk)(chunk, scenario, config)
             for chunk in montecarlo.chunks(list(seeds), cpus)]
    chunks = dask.compute(*tasks, scheduler=ray_dask_get)
    return montecarlo.aggregate([run for chunk in chunks for run in chunk])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", "--runs", type=int, default=20, help="number of runs (seeds 1..N)")
    ap.add_argument("--address", help="a running Ray cluster (default: start a local one)")
    ap.add_argument("--cpus", type=int, default=2, help="CPUs of the local Ray cluster, and the task split")
    ap.add_argument("--scenario", default=str(montecarlo.SCENARIO))
    ap.add_argument("--config", default=str(montecarlo.CONFIG))
    ap.add_argument("--check", action="store_true", help="compare with a sequential run in this process")
    ap.add_argument("--json", help="write the aggregated results here")
    args = ap.parse_args(argv)
    seeds = range(1, args.runs + 1)
    start = time.perf_counter()
    if args.address:
        ray.init(address=args.address)
    else:
        ray.init(num_cpus=args.cpus, include_dashboard=False)
    started = time.perf_counter()
    result = run_on_ray(seeds, args.cpus, args.scenario, args.config)
    done = time.perf_counter()
    ray.shutdown()
    print(f"{result['runs']} runs on Ray in {done - started:.1f} s (its start {started - start:.1f} s)")
    if args.json:
        Path(args.json).write_text(json.dumps(result))
    if args.check:
        t0 = time.perf_counter()
        sequential = montecarlo.run_all(seeds, workers=0, scenario=args.scenario, config=args.config)
        same = sequential == result
        print(f"sequential in this process {time.perf_counter() - t0:.1f} s; identical numbers: {same}")
        return 0 if same else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
