#!/usr/bin/env python3
"""Times allantools' oadev (octave τ, data_type="freq") against sextant on 1e7 samples and
checks that the curves agree, against each other and against an extended-precision reference.

Reports
- allantools `oadev` time (computation only, samples already in memory);
- the library alone (integration + octave curve on samples in memory: the example
  `crates/sextant/examples/allan_big.rs` reading the same samples as raw f64);
- `sextant allan --per-decade 0` wall time (end to end: parsing the CSV included), against
  allantools alone and against pandas.read_csv + allantools (the same work in Python);
- the ratios, and the maximum relative differences: sextant vs allantools, and each of them
  vs a reference computed in numpy's 80-bit `longdouble` (64-bit mantissa), which tells whose
  rounding a disagreement comes from; and sextant vs allantools fed that extended-precision
  phase (`data_type="phase"`), i.e. the two estimators without allantools' float64 cumsum.

`--big` adds a 1e8-sample run of the library (samples synthesized in memory by the example,
integrated in place), with time and peak memory from `/usr/bin/time -v`.

Needs numpy, pandas, allantools and cargo (release builds of the CLI and the example are made
or refreshed here).
Run from the repository root: python3 bench/allan/run.py [N] [--big]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import allantools
import numpy as np
import pandas as pd

ROOT = pathlib.Path(__file__).resolve().parents[2]
RATE = 100.0
EXE = ROOT / "target/release/sextant"
EXAMPLE = ROOT / "target/release/examples/allan_big"


def build():
    # Up-to-date builds are a no-op for cargo.
    subprocess.run(["cargo", "build", "--release", "-p", "sextant-cli"], cwd=ROOT, check=True)
    subprocess.run(["cargo", "build", "--release", "-p", "sextant", "--example", "allan_big"],
                   cwd=ROOT, check=True)


def longdouble_oadev(data, ms):
    """Overlapping Allan deviation (NIST SP 1065 eq. 11) with the phase in 80-bit floats;
    returns the deviations and the phase."""
    ld = data.astype(np.longdouble)
    s = np.concatenate([[np.longdouble(0)], np.cumsum(ld - ld.sum() / len(ld))])
    out = []
    for m in ms:
        n = len(s) - 2 * m
        d = (s[2 * m:2 * m + n] - s[m:m + n]) - (s[m:m + n] - s[:n])
        out.append(np.sqrt((d * d).sum() / (2 * n * m * m)))
    return np.array(out, dtype=np.longdouble), s


def max_rel(a, b):
    return float(np.max(np.abs((np.asarray(a, np.longdouble) - b) / b)))


def compare(n):
    rng = np.random.default_rng(1)
    data = (1e-3 * rng.standard_normal(n) + np.cumsum(1e-6 * rng.standard_normal(n))).astype(
        np.float32).astype(np.float64)
    t0 = time.perf_counter()
    taus, dev, _e, _n = allantools.oadev(data, rate=RATE, data_type="freq", taus="octave")
    t_allantools = time.perf_counter() - t0
    ms = [int(round(t * RATE)) for t in taus]
    ref, phase = longdouble_oadev(data, ms)
    # allantools' estimator on the phase integrated in extended precision (rounded to f64):
    # separates its arithmetic from the rounding of its float64 cumulative sum.
    _t, dev_phase, _e, _n = allantools.oadev((phase / RATE).astype(np.float64), rate=RATE,
                                             data_type="phase", taus=taus)

    with tempfile.TemporaryDirectory() as tmp:
        raw = pathlib.Path(tmp) / "in.f64"
        data.tofile(raw)
        lib = json.loads(subprocess.run([str(EXAMPLE), "file", str(raw), str(RATE)], check=True,
                                        capture_output=True, text=True).stdout)
        raw.unlink()
        csv = pathlib.Path(tmp) / "in.csv"
        out = pathlib.Path(tmp) / "allan.csv"
        with open(csv, "w") as f:
            f.write("t_s,rate_rad_s\n")
            np.savetxt(f, np.column_stack([np.arange(n) / RATE, data]),
                       fmt=["%.2f", "%.17g"], delimiter=",")
        t0 = time.perf_counter()
        pandas_data = pd.read_csv(csv)["rate_rad_s"].to_numpy()
        allantools.oadev(pandas_data, rate=RATE, data_type="freq", taus="octave")
        t_allantools_csv = time.perf_counter() - t0
        del pandas_data
        t0 = time.perf_counter()
        subprocess.run([str(EXE), "allan", str(csv), "--columns", "rate_rad_s", "--rate-hz",
                        str(RATE), "--per-decade", "0", "-o", str(out)], check=True)
        t_cli = time.perf_counter() - t0
        rows = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
    cli = rows[:, 1]
    assert len(cli) == len(dev) == len(lib["dev"]), "different tau grids"
    t_lib = lib["t_library_s"]
    print(f"N = {n}, {len(dev)} octave taus")
    print(f"  allantools oadev           {t_allantools:7.3f} s")
    print(f"  sextant library            {t_lib:7.3f} s  (integrate {lib['t_integrate_s']:.3f} s, "
          f"curve {lib['t_curve_s']:.3f} s)  ratio {t_allantools / t_lib:5.2f}x")
    print(f"  allantools + pandas CSV    {t_allantools_csv:7.3f} s")
    print(f"  sextant allan (CLI, CSV)   {t_cli:7.3f} s  ratio {t_allantools / t_cli:5.2f}x vs "
          f"allantools alone, {t_allantools_csv / t_cli:5.2f}x vs allantools + pandas")
    print(f"  max rel diff sextant vs allantools     {max_rel(cli, np.asarray(dev, np.longdouble)):.2e}")
    print(f"  max rel diff sextant vs longdouble     {max_rel(cli, ref):.2e} (CLI), "
          f"{max_rel(lib['dev'], ref):.2e} (library)")
    print(f"  max rel diff allantools vs longdouble  {max_rel(dev, ref):.2e}")
    print(f"  max rel diff sextant vs allantools on the extended-precision phase "
          f"{max_rel(cli, np.asarray(dev_phase, np.longdouble)):.2e}")


def big(n=100_000_000):
    proc = subprocess.run(["/usr/bin/time", "-v", str(EXAMPLE), "generate", str(n), str(RATE)],
                          check=True, capture_output=True, text=True)
    lib = json.loads(proc.stdout)
    peak_kib = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", proc.stderr)[1])
    wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", proc.stderr)[1]
    print(f"N = {n} (synthesized in memory, integrated in place), {len(lib['dev'])} octave taus")
    print(f"  generate {lib['t_load_s']:.2f} s, integrate {lib['t_integrate_s']:.2f} s, "
          f"curve {lib['t_curve_s']:.2f} s; wall {wall}; peak RSS {peak_kib / 1024**2:.2f} GiB "
          f"(samples alone: {8 * (n + 1) / 1024**3:.2f} GiB)")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    build()
    compare(int(args[0]) if args else 10_000_000)
    if "--big" in sys.argv:
        big()


if __name__ == "__main__":
    main()
