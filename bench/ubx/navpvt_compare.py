#!/usr/bin/env python3
"""Compares an `sextant spp` solution CSV with the receiver's own standalone fixes (UBX
NAV-PVT) of the same log, epoch by epoch (matched on GPS time of week to 1 ms).

    python3 bench/ubx/navpvt_compare.py LOG.ubx SPP.csv

Prints the number of matched epochs, the RMS and 95th percentile of the horizontal and
vertical differences, the RMS of NAV-PVT's hAcc/vAcc, and the fraction of epochs whose
horizontal (vertical) difference is within the combined 1-σ: sqrt(hAcc² + σ_N² + σ_E²)
(sqrt(vAcc² + σ_D²)). Needs only the Python standard library.
"""
import csv
import math
import struct
import sys


def nav_pvt(path):
    """iTOW (ms) → (lat_deg, lon_deg, height_m, hAcc_m, vAcc_m) of every NAV-PVT frame."""
    data = open(path, "rb").read()
    out, i = {}, 0
    while i + 8 <= len(data):
        if data[i] != 0xB5 or data[i + 1] != 0x62:
            i += 1
            continue
        cls, mid, n = data[i + 2], data[i + 3], struct.unpack_from("<H", data, i + 4)[0]
        if i + 8 + n > len(data):
            break
        a = b = 0
        for x in data[i + 2:i + 6 + n]:
            a = (a + x) & 0xFF
            b = (b + a) & 0xFF
        if (a, b) != (data[i + 6 + n], data[i + 7 + n]):
            i += 1
            continue
        if (cls, mid) == (0x01, 0x07) and n == 92:
            p = data[i + 6:i + 6 + n]
            itow = struct.unpack_from("<I", p, 0)[0]
            lon, lat, h = struct.unpack_from("<iii", p, 24)
            hacc, vacc = struct.unpack_from("<II", p, 40)
            if p[20] >= 3:  # 3D fix
                out[itow] = (lat * 1e-7, lon * 1e-7, h * 1e-3, hacc * 1e-3, vacc * 1e-3)
        i += 8 + n
    return out


def enu_diff(lat, lon, h, lat0, lon0, h0):
    """North, east, up differences (m) of two nearby geodetic points (WGS84 radii)."""
    a, e2 = 6378137.0, 6.69437999014e-3
    phi = math.radians(lat0)
    s = math.sin(phi)
    rn = a / math.sqrt(1 - e2 * s * s)
    rm = rn * (1 - e2) / (1 - e2 * s * s)
    dn = math.radians(lat - lat0) * (rm + h0)
    de = math.radians(lon - lon0) * (rn + h0) * math.cos(phi)
    return dn, de, h - h0


def main():
    log, spp = sys.argv[1], sys.argv[2]
    pvt = nav_pvt(log)
    dh, dv, within_h, within_v, hacc, vacc = [], [], 0, 0, [], []
    with open(spp) as f:
        for row in csv.DictReader(f):
            if row["fix"] in ("", "0", "0.0"):
                continue
            itow = round(float(row["t_gps_s"]) * 1000)
            ref = pvt.get(itow)
            if ref is None:
                # NAV-PVT is tagged on the receiver's rounded epoch; RAWX carries the clock offset.
                ref = pvt.get(round(float(row["t_gps_s"]) * 4) * 250)
            if ref is None:
                continue
            n, e, u = enu_diff(float(row["lat_deg"]), float(row["lon_deg"]),
                               float(row["alt_m"]), ref[0], ref[1], ref[2])
            sh = math.sqrt(ref[3] ** 2 + float(row["sigma_n_m"]) ** 2 + float(row["sigma_e_m"]) ** 2)
            sv = math.sqrt(ref[4] ** 2 + float(row["sigma_d_m"]) ** 2)
            dh.append(math.hypot(n, e))
            dv.append(abs(u))
            within_h += math.hypot(n, e) <= sh
            within_v += abs(u) <= sv
            hacc.append(ref[3])
            vacc.append(ref[4])
    if not dh:
        sys.exit("no matched epochs")
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
    p95 = lambda v: sorted(v)[int(0.95 * (len(v) - 1))]
    print(f"matched epochs {len(dh)}")
    print(f"horizontal difference RMS {rms(dh):.3f} m, 95% {p95(dh):.3f} m; NAV-PVT hAcc RMS {rms(hacc):.3f} m")
    print(f"vertical difference RMS {rms(dv):.3f} m, 95% {p95(dv):.3f} m; NAV-PVT vAcc RMS {rms(vacc):.3f} m")
    print(f"within combined 1-sigma: horizontal {within_h / len(dh):.3f}, vertical {within_v / len(dv):.3f}")


if __name__ == "__main__":
    main()
