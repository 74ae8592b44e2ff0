#!/usr/bin/env python3
"""A fleet of vehicle logs through GNSS/INS on Dask, one task per log, one summary table.

Each log is a folder inside DIR: either the project's files (``imu.csv`` and ``gnss.csv``, as
``sextant simulate`` or ``sextant convert`` write them, with an optional ``truth.csv``) or a
gnss-ins-sim output folder (``gps-0.csv`` …, scored against its own reference). Every log is
navigated with ``sextant.ins`` (filter and RTS smoother) on a Dask worker; the table has one row
per log: samples, GNSS fixes used and rejected, alignment time, run time and, where there is a
truth, the smoother's horizontal RMS, 95 % and maximum error. A log that fails (unreadable
file, never aligned) gets its error message in the table and makes the script exit 1.

    python3 examples/python/fleet.py DIR -o summary.csv [--scheduler tcp://host:8786]
        [--workers 2] [--processes] [--config ins.toml] [--profile car]

Without ``--scheduler`` a ``LocalCluster`` of ``--workers`` threads in this process runs the
tasks (``sextant.ins`` releases the GIL; ``--processes``: single-threaded worker processes;
``--workers 0``: in this process, without Dask).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import sextant

import cluster

COLUMNS = [
    "log", "imu_samples", "gnss_used", "gnss_rejected", "aligned_s", "run_time_s",
    "horizontal_rms_m", "horizontal_p95_m", "horizontal_max_m", "error",
]


def logs_in(directory: Path) -> list[Path]:
    """The log folders of ``directory``, sorted by name."""
    found = [p for p in sorted(directory.iterdir())
             if p.is_dir() and ((p / "imu.csv").is_file() or (p / "gps-0.csv").is_file())]
    if not found:
        raise SystemExit(f"{directory}: no log folders (imu.csv + gnss.csv, or gnss-ins-sim output)")
    return found


def run_log(log: str, config: str | None = None, profile: str | None = None) -> dict:
    """Navigates one log; the summary row (errors become the row's ``error``)."""
    path = Path(log)
    row = {c: "" for c in COLUMNS}
    row["log"] = path.name
    try:
        if (path / "gps-0.csv").is_file():
            nav = sextant.ins(path, config=config, profile=profile, truth="gnss-ins-sim")
        else:
            truth = path / "truth.csv"
            nav = sextant.ins(path / "imu.csv", path / "gnss.csv", config=config, profile=profile,
                              truth=truth if truth.is_file() else None)
    except sextant.SextantError as e:
        row["error"] = str(e)
        return row
    r = nav.report
    row.update(imu_samples=r["imu_samples"], gnss_used=r["gnss"]["used"],
               gnss_rejected=r["gnss"]["rejected"], aligned_s=r["aligned_s"],
               run_time_s=round(r["run_time_s"], 3))
    table = r["tables"].get("smoother")
    if table:
        row.update(horizontal_rms_m=table["horizontal_rms_m"], horizontal_p95_m=table["horizontal_p95_m"],
                   horizontal_max_m=table["horizontal_max_m"])
    return row


def run_fleet(directory, scheduler: str | None = None, workers: int = 2, config=None, profile=None,
              processes: bool = False) -> list[dict]:
    """Every log of ``directory`` as one task; the rows in log order. Without ``scheduler`` a
    ``LocalCluster`` of ``workers`` threads in this process runs them (``processes``: worker
    processes; ``cluster.connect``)."""
    logs = [str(p) for p in logs_in(Path(directory))]
    config = None if config is None else str(config)
    if workers == 0 and scheduler is None:
        return [run_log(p, config, profile) for p in logs]
    if __name__ != "__main__":
        # Imported as a module: send its functions by value, so that workers on any host
        # need the sextant package only, not this file.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with cluster.connect(scheduler, workers, processes) as client:
        return client.gather(client.map(run_log, logs, config=config, profile=profile, pure=False))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", type=Path, help="folder of log folders")
    ap.add_argument("-o", "--output", type=Path, required=True, help="summary CSV")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker threads (0: no Dask)")
    ap.add_argument("--processes", action="store_true",
                    help="LocalCluster of --workers single-threaded processes instead of threads")
    ap.add_argument("--config", help="INS configuration TOML for every log")
    ap.add_argument("--profile", help="vehicle profile for every log (car, pedestrian, uav, boat, static)")
    args = ap.parse_args(argv)
    rows = run_fleet(args.dir, args.scheduler, args.workers, args.config, args.profile, args.processes)
    with open(args.output, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    failed = [r for r in rows if r["error"]]
    print(f"{len(rows)} logs, {len(failed)} failed → {args.output}")
    for r in failed:
        print(f"  {r['log']}: {r['error']}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
