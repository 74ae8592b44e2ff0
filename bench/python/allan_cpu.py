#!/usr/bin/env python3
"""CPU time of ``sextant.allan`` alone (all its threads), the measure that a loaded machine
disturbs least: 10⁷ samples of white plus random-walk noise (the record of speed.py), octave
τ grid, ``--calls`` calls (default 8), minimum and median of the process CPU time per call and
the shortest wall time. To compare two builds, run it alternately with each on the path:

    for i in 1 2 3; do PYTHONPATH=OLD python3 bench/python/allan_cpu.py --label before
                       python3 bench/python/allan_cpu.py --label now; done

Needs: the sextant package, numpy.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import sextant


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--label", default="sextant")
    ap.add_argument("--calls", type=int, default=8)
    ap.add_argument("--samples", type=int, default=10_000_000)
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    x = rng.normal(0, 0.01, args.samples) + np.cumsum(rng.normal(0, 1e-6, args.samples))
    cpu, wall = [], []
    for _ in range(args.calls):
        t0, c0 = time.perf_counter(), time.process_time()
        sextant.allan(x, 100.0, taus="octave")
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
    print(f"{args.label}: CPU time per call min {min(cpu):.3f} s, median {np.median(cpu):.3f} s; "
          f"shortest wall {min(wall):.3f} s; load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
