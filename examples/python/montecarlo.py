#!/usr/bin/env python3
"""Monte Carlo of a GNSS/INS filter design on Dask: N seeded simulate → ins runs.

Each task simulates the scenario with its own seed (``sextant.simulate``), navigates it with the
forward filter (``sextant.ins``) and scores the solution against the simulator's truth at 1 Hz:
the position error in the local NED frame of the truth, and the normalized estimation error
squared NEES = Σ (e_i / σ_i)² over north, east and down (the filter's output carries the three
σ, not the cross-covariances, so this is the NEES of the diagonal). Over N runs the average NEES
of a consistent filter lies, with 95 % probability, inside the two-sided χ² bounds
[χ²(0.025; 3N), χ²(0.975; 3N)] / N (Bar-Shalom, Li & Kirubarajan 2001, section 5.4.2).

The tasks run on any Dask cluster: ``--scheduler tcp://host:8786`` connects to one, without it
a ``LocalCluster`` of ``--workers`` threads in this process is started (the runs release the
GIL; ``--processes``: single-threaded worker processes; ``--workers 0`` runs the same runs in
this process, one after the other, without Dask). The seeds go to the
workers in about four tasks per worker. Runs are deterministic: the same seeds give the same
numbers on any cluster.

    python3 examples/python/montecarlo.py -n 200 --plot mc.png --json mc.json

Needs: the sextant package, numpy, dask[distributed]; matplotlib for --plot.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import sextant

import cluster

HERE = Path(__file__).resolve().parent
SCENARIO = HERE / "montecarlo.toml"
CONFIG = HERE / "montecarlo_ins.toml"


def ned_error_m(nav: dict, truth: dict, t_s: np.ndarray) -> np.ndarray:
    """Position error of the solution at the times ``t_s``, (len(t_s), 3) north/east/down in
    metres, in the NED frame at the true position (from the ECEF difference)."""
    idx_nav = np.searchsorted(nav["t_s"], t_s)
    idx_true = np.searchsorted(truth["t_s"], t_s)
    p = np.stack(sextant.lla2ecef(nav["lat_deg"][idx_nav], nav["lon_deg"][idx_nav], nav["alt_m"][idx_nav]), 1)
    lat_t, lon_t = np.radians(truth["lat_deg"][idx_true]), np.radians(truth["lon_deg"][idx_true])
    q = np.stack(sextant.lla2ecef(truth["lat_deg"][idx_true], truth["lon_deg"][idx_true], truth["alt_m"][idx_true]), 1)
    d = p - q
    sl, cl, so, co = np.sin(lat_t), np.cos(lat_t), np.sin(lon_t), np.cos(lon_t)
    north = -sl * co * d[:, 0] - sl * so * d[:, 1] + cl * d[:, 2]
    east = -so * d[:, 0] + co * d[:, 1]
    down = -cl * co * d[:, 0] - cl * so * d[:, 1] - sl * d[:, 2]
    return np.stack([north, east, down], 1)


def run_one(seed: int, scenario: str = str(SCENARIO), config: str = str(CONFIG)) -> dict:
    """One Monte Carlo run: simulate with ``seed``, navigate (forward filter), score at 1 Hz
    from alignment on. Returns plain arrays (cheap to ship between processes)."""
    with tempfile.TemporaryDirectory(prefix="sextant-mc-") as tmp:
        # The simulator's files go straight to the filter (no arrays written back to CSV).
        sim = sextant.simulate(scenario, seed, out_dir=tmp)
        nav = sextant.ins(Path(tmp) / "imu.csv", Path(tmp) / "gnss.csv", config=config, smooth=False)
    truth = sim["truth"]
    t0 = np.ceil(nav.report["aligned_s"])
    t_s = np.arange(t0, min(nav["t_s"][-1], truth["t_s"][-1]) - 1.0, 1.0)
    err = ned_error_m(nav, truth, t_s)
    idx = np.searchsorted(nav["t_s"], t_s)
    sigma = np.stack([nav["sigma_n_m"][idx], nav["sigma_e_m"][idx], nav["sigma_d_m"][idx]], 1)
    return {
        "seed": seed,
        "t_s": t_s,
        "err_ned_m": err,
        "nees": np.sum((err / sigma) ** 2, axis=1),
        "horizontal_rms_m": float(np.sqrt(np.mean(err[:, 0] ** 2 + err[:, 1] ** 2))),
    }


def aggregate(runs: list[dict]) -> dict:
    """RMS error over the runs at each time, the average NEES with its 95 % χ² bounds, and the
    share of epochs whose average NEES lies inside them."""
    n_t = min(len(r["t_s"]) for r in runs)
    t_s = runs[0]["t_s"][:n_t]
    err = np.stack([r["err_ned_m"][:n_t] for r in runs])  # (runs, time, 3)
    nees = np.stack([r["nees"][:n_t] for r in runs])
    n = len(runs)
    lo = sextant.chi2_quantile(0.025, 3 * n) / n
    hi = sextant.chi2_quantile(0.975, 3 * n) / n
    anees = nees.mean(axis=0)
    return {
        "runs": n,
        "seeds": [r["seed"] for r in runs],
        "t_s": t_s.tolist(),
        "rms_horizontal_m": np.sqrt(np.mean(err[:, :, 0] ** 2 + err[:, :, 1] ** 2, axis=0)).tolist(),
        "rms_down_m": np.sqrt(np.mean(err[:, :, 2] ** 2, axis=0)).tolist(),
        "anees": anees.tolist(),
        "anees_bounds": [lo, hi],
        "anees_inside_share": float(np.mean((anees >= lo) & (anees <= hi))),
        "horizontal_rms_per_run_m": [r["horizontal_rms_m"] for r in runs],
    }


def run_chunk(seeds: list[int], scenario: str = str(SCENARIO), config: str = str(CONFIG)) -> list[dict]:
    """Several runs in one task: :func:`run_one` for each seed, in order."""
    return [run_one(s, scenario, config) for s in seeds]


def chunks(seeds: list[int], workers: int) -> list[list[int]]:
    """The seeds in order, cut into about four tasks per worker: each task then carries many
    0.1 s runs, so the scheduler's per-task cost and the workers' idle ends stay small."""
    size = max(1, -(-len(seeds) // (4 * max(1, workers))))
    return [seeds[i : i + size] for i in range(0, len(seeds), size)]


def run_all(seeds, scheduler: str | None = None, workers: int = 2, scenario=SCENARIO, config=CONFIG,
            client=None, processes: bool = False) -> dict:
    """Every seed on the cluster (``workers`` = 0: in this process, in order), in tasks of
    several seeds (:func:`chunks`). Without ``scheduler`` a ``LocalCluster`` of ``workers``
    threads in this process runs them (``processes``: worker processes; ``cluster.connect``).
    ``client``: an existing ``dask.distributed.Client`` to use instead."""
    args = (str(scenario), str(config))
    seeds = list(seeds)
    if workers == 0 and scheduler is None and client is None:
        return aggregate(run_chunk(seeds, *args))
    if __name__ != "__main__":
        # Imported as a module: send its functions by value, so that workers on any host
        # need the sextant package only, not this file.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    if client is not None:
        return aggregate(_gather(client, seeds, args))
    with cluster.connect(scheduler, workers, processes) as c:
        return aggregate(_gather(c, seeds, args))


def _gather(client, seeds: list[int], args: tuple[str, str]) -> list[dict]:
    """The runs of every seed on ``client``'s workers, in seed order."""
    workers = max(1, sum(client.nthreads().values()))
    futures = client.map(run_chunk, chunks(seeds, workers), scenario=args[0], config=args[1], pure=False)
    return [run for chunk in client.gather(futures) for run in chunk]


def plot(result: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.asarray(result["t_s"])
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax1.plot(t, result["rms_horizontal_m"], label="horizontal")
    ax1.plot(t, result["rms_down_m"], label="down")
    ax1.set_ylabel("RMS position error, m")
    ax1.legend()
    ax1.set_title(f"{result['runs']} Monte Carlo runs")
    lo, hi = result["anees_bounds"]
    ax2.plot(t, result["anees"], label="average NEES (position)")
    ax2.axhline(lo, color="k", ls="--", label="95 % χ² bounds")
    ax2.axhline(hi, color="k", ls="--")
    ax2.set_yscale("log")
    ax2.set_xlabel("t, s")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", "--runs", type=int, default=20, help="number of runs (seeds 1..N)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker threads (0: no Dask)")
    ap.add_argument("--processes", action="store_true",
                    help="LocalCluster of --workers single-threaded processes instead of threads")
    ap.add_argument("--scenario", default=str(SCENARIO))
    ap.add_argument("--config", default=str(CONFIG))
    ap.add_argument("--plot", help="write the RMS and NEES plot here (PNG)")
    ap.add_argument("--json", help="write the aggregated results here")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    result = run_all(range(1, args.runs + 1), args.scheduler, args.workers, args.scenario, args.config,
                     processes=args.processes)
    elapsed = time.perf_counter() - start
    lo, hi = result["anees_bounds"]
    print(f"{result['runs']} runs in {elapsed:.1f} s; horizontal RMS over runs and time "
          f"{np.sqrt(np.mean(np.square(result['rms_horizontal_m']))):.2f} m; average NEES inside "
          f"[{lo:.2f}, {hi:.2f}] at {100 * result['anees_inside_share']:.0f} % of the epochs")
    if args.json:
        Path(args.json).write_text(json.dumps(result))
    if args.plot:
        plot(result, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
