#!/usr/bin/env python3
"""Reference vector for `sextant allan` in the columns' own units (deg/s and g), from allantools.

Writes, under crates/sextant-pipeline/tests/data/:
  allan_deg_g.csv       a seeded static record shaped like an ADIS16405 log: 12 000 samples at
                        100 Hz, gyro in deg/s quantized to the 0.05 deg/s LSB, accelerometer in
                        g quantized to the 3.33 mg LSB (white noise, a rate random walk and a
                        constant bias per axis; z reads -1 g)
  allan_deg_g_ref.json  allantools `oadev` (data_type="freq") of each of the six columns as
                        read back from that CSV, on the default `sextant allan` grid (10 points
                        per decade, m = round(10^(i/10))), in the columns' units.

Run: python3 tools/gen_allan_units_vectors.py   (needs numpy and allantools)
"""
import json
import pathlib

import allantools
import numpy as np

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/sextant-pipeline/tests/data"
RATE_HZ = 100.0
N = 12_000
GYRO_LSB_DEG_S = 0.05
ACCEL_LSB_G = 0.00333
GYRO = ["gyr_x_deg_s", "gyr_y_deg_s", "gyr_z_deg_s"]
ACCEL = ["acc_x_g", "acc_y_g", "acc_z_g"]


def counts(rng, white, rrw, bias, lsb):
    x = bias + white * rng.standard_normal(N) + np.cumsum(rrw * rng.standard_normal(N))
    return np.round(x / lsb).astype(np.int64)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(16405)
    gyro = [counts(rng, 0.5, 2e-4, b, GYRO_LSB_DEG_S) for b in (0.12, -0.3, 0.05)]
    accel = [counts(rng, 0.009, 2e-6, b, ACCEL_LSB_G) for b in (0.004, -0.011, -1.0)]
    lines = ["t_s," + ",".join(GYRO + ACCEL)]
    for k in range(N):
        g = ",".join(f"{c[k] * GYRO_LSB_DEG_S:.2f}" for c in gyro)
        a = ",".join(f"{c[k] * ACCEL_LSB_G:.5f}" for c in accel)
        lines.append(f"{k / RATE_HZ:.2f},{g},{a}")
    csv = OUT / "allan_deg_g.csv"
    csv.write_text("\n".join(lines) + "\n")

    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    ms = sorted({int(round(10 ** (i / 10))) for i in range(0, 60)})
    ms = [m for m in ms if N + 1 - 2 * m >= 2]
    ref = {"generator": "tools/gen_allan_units_vectors.py",
           "allantools_version": allantools.__version__, "rate_hz": RATE_HZ, "n": N,
           "columns": {}}
    for j, name in enumerate(GYRO + ACCEL):
        taus = np.array(ms) / RATE_HZ
        t, dev, _err, _n = allantools.oadev(table[:, j + 1], rate=RATE_HZ, data_type="freq",
                                           taus=taus)
        ref["columns"][name] = {"tau_s": t.tolist(), "adev": dev.tolist()}
    (OUT / "allan_deg_g_ref.json").write_text(json.dumps(ref, indent=1) + "\n")


if __name__ == "__main__":
    main()
