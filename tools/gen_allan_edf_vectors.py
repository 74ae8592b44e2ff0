#!/usr/bin/env python3
"""Reference values of Greenhall & Riley's EDF for the overlapping Allan variance, from
allantools `edf_greenhall(alpha, d=2, m, N, overlapping=True, modified=False)`.

Writes crates/sextant/tests/data/calib/allan_edf_greenhall.json: rows [N_phase, m, alpha, edf]
covering every branch of the algorithm (basic sum with F = m and F = ∞, the Table 2 and
Table 3 asymptotes, the J_max truncation, and the white-phase closed form).

Run: python3 tools/gen_allan_edf_vectors.py   (needs allantools)
"""
import json
import pathlib

import allantools

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/sextant/tests/data/calib"


def main():
    rows = []
    for n in (101, 1001, 100_001, 10_000_001):
        for m in (1, 2, 5, 10, 33, 34, 100, 1000, 10_000, 100_000, 1_000_000, 4_000_000):
            if n - 2 * m < 3:
                continue
            for alpha in (2, 1, 0, -1, -2):
                try:
                    edf = allantools.edf_greenhall(alpha=alpha, d=2, m=m, N=n, overlapping=True,
                                                   modified=False)
                except NotImplementedError:
                    continue
                if edf is None:
                    continue
                rows.append([n, m, alpha, float(edf)])
    ref = {"generator": "tools/gen_allan_edf_vectors.py",
           "allantools_version": allantools.__version__, "edf_greenhall": rows}
    (OUT / "allan_edf_greenhall.json").write_text(json.dumps(ref, indent=0) + "\n")
    print(len(rows), "rows")


if __name__ == "__main__":
    main()
