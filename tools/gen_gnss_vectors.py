#!/usr/bin/env python3
"""Reference satellite positions and clocks for crates/sextant-io/tests/rinex_nav.rs.

The navigation file is parsed by `georinex` (an outside RINEX reader, `pip install georinex`);
positions and clocks are computed here with an independent numpy implementation of the
IS-GPS-200 user algorithm (Table 20-IV, relativistic clock term F·e·√A·sin E), at the
transmission time t = 518400 + k·600 s (GPS week 1316) minus 0.07 s, for every record whose
|t − toe| ≤ 2 h. Output: crates/sextant-io/tests/data/gnss_sat_positions.json.

Usage: python3 tools/gen_gnss_vectors.py ../shared/data/gnss/gsi-0759-3040-2005/07590920.05n
"""
import json
import sys

import georinex as gr
import numpy as np

MU = 3.986005e14
OMEGA_E = 7.2921151467e-5
C = 299792458.0
F = -2.0 * np.sqrt(MU) / C**2


def sat_state(e, t):
    """Position (ECEF, m) and clock (s) at GPS seconds of week t of one ephemeris record."""
    a = e["sqrtA"] ** 2
    n = np.sqrt(MU / a**3) + e["DeltaN"]
    tk = t - e["Toe"]
    m = e["M0"] + n * tk
    ecc = m
    for _ in range(50):
        ecc = ecc - (ecc - e["Eccentricity"] * np.sin(ecc) - m) / (1 - e["Eccentricity"] * np.cos(ecc))
    nu = np.arctan2(np.sqrt(1 - e["Eccentricity"] ** 2) * np.sin(ecc), np.cos(ecc) - e["Eccentricity"])
    phi = nu + e["omega"]
    du = e["Cus"] * np.sin(2 * phi) + e["Cuc"] * np.cos(2 * phi)
    dr = e["Crs"] * np.sin(2 * phi) + e["Crc"] * np.cos(2 * phi)
    di = e["Cis"] * np.sin(2 * phi) + e["Cic"] * np.cos(2 * phi)
    u = phi + du
    r = a * (1 - e["Eccentricity"] * np.cos(ecc)) + dr
    i = e["Io"] + e["IDOT"] * tk + di
    xp, yp = r * np.cos(u), r * np.sin(u)
    om = e["Omega0"] + (e["OmegaDot"] - OMEGA_E) * tk - OMEGA_E * e["Toe"]
    x = xp * np.cos(om) - yp * np.cos(i) * np.sin(om)
    y = xp * np.sin(om) + yp * np.cos(i) * np.cos(om)
    z = yp * np.sin(i)
    dtc = t - e["toc_sow"]
    clk = e["SVclockBias"] + e["SVclockDrift"] * dtc + e["SVclockDriftRate"] * dtc**2
    clk += F * e["Eccentricity"] * e["sqrtA"] * np.sin(ecc)
    return [float(x), float(y), float(z)], float(clk)


def main(path):
    nav = gr.load(path)
    out = []
    for sv in nav.sv.values:
        for ti, t in enumerate(nav.time.values):
            rec = nav.sel(sv=sv, time=t)
            if np.isnan(rec["sqrtA"].values):
                continue
            e = {k: float(rec[k].values) for k in rec.data_vars}
            # Clock epoch as GPS seconds of week (the data span one GPS week, 1316).
            ts = (t - np.datetime64("2005-03-27T00:00:00")) / np.timedelta64(1, "s")
            e["toc_sow"] = float(ts)
            for k in range(7):
                tt = 518400.0 + 600.0 * k - 0.07
                if abs(tt - e["Toe"]) > 7200.0:
                    continue
                pos, clk = sat_state(e, tt)
                out.append({"sat": str(sv), "toe_sow": e["Toe"], "iode": e["IODE"],
                            "t_sow": tt, "pos_m": pos, "clock_s": clk})
    with open("crates/sextant-io/tests/data/gnss_sat_positions.json", "w") as f:
        json.dump({"source": "tools/gen_gnss_vectors.py (georinex + numpy IS-GPS-200)",
                   "nav_file": path.split("/")[-1], "gps_week": 1316, "states": out}, f, indent=1)
    print(len(out), "states")


if __name__ == "__main__":
    main(sys.argv[1])
