#!/usr/bin/env python3
"""Compares SPP solutions with the receiver's own fixes (UBX NAV-PVT) of the same log, epoch
by epoch (matched on the epoch rounded to 250 ms), and with each other.

    python3 bench/ubx/navpvt_compare.py LOG.ubx SOLUTION [SOLUTION…]

A SOLUTION is an `sextant spp` CSV or an RTKLIB `.pos` with latitude/longitude/height
(GPST). For each it prints the matched epochs, the mean north/east/up difference from
NAV-PVT, the RMS scatter about that mean, and NAV-PVT's hAcc/vAcc RMS; then, for each later
solution, the RMS and largest north/east/up difference from the first. Needs only the Python
standard library.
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


def read_solution(path):
    """Epoch (ms of week, rounded to 250 ms) → (lat_deg, lon_deg, height_m)."""
    out = {}
    if path.endswith(".csv"):
        with open(path) as f:
            for row in csv.DictReader(f):
                if row["fix"] in ("", "0", "0.0"):
                    continue
                key = round(float(row["t_gps_s"]) * 4) * 250
                out[key] = (float(row["lat_deg"]), float(row["lon_deg"]), float(row["alt_m"]))
        return out
    for line in open(path):
        if line.startswith("%") or not line.strip():
            continue
        f = line.split()
        if "/" in f[0]:  # calendar GPST: the log is inside one GPS week
            y, mo, d = (int(x) for x in f[0].split("/"))
            hh, mm, ss = f[1].split(":")
            days = (datetime_days(y, mo, d) - datetime_days(1980, 1, 6)) % 7
            sow = days * 86400 + int(hh) * 3600 + int(mm) * 60 + float(ss)
        else:
            sow = float(f[1])
        out[round(sow * 4) * 250] = (float(f[2]), float(f[3]), float(f[4]))
    return out


def datetime_days(y, m, d):
    import datetime
    return datetime.date(y, m, d).toordinal()


def stats(pairs):
    n = len(pairs)
    mean = [sum(p[k] for p in pairs) / n for k in range(3)]
    scatter = [math.sqrt(sum((p[k] - mean[k]) ** 2 for p in pairs) / n) for k in range(3)]
    rms = [math.sqrt(sum(p[k] ** 2 for p in pairs) / n) for k in range(3)]
    worst = [max(abs(p[k]) for p in pairs) for k in range(3)]
    return mean, scatter, rms, worst


def main():
    log, paths = sys.argv[1], sys.argv[2:]
    pvt = nav_pvt(log)
    sols = [read_solution(p) for p in paths]
    hacc = math.sqrt(sum(v[3] ** 2 for v in pvt.values()) / len(pvt))
    vacc = math.sqrt(sum(v[4] ** 2 for v in pvt.values()) / len(pvt))
    print(f"NAV-PVT: {len(pvt)} fixes, hAcc RMS {hacc:.3f} m, vAcc RMS {vacc:.3f} m")
    for path, sol in zip(paths, sols):
        pairs = [enu_diff(*sol[k], *pvt[k][:3]) for k in sol if k in pvt]
        mean, scatter, _, _ = stats(pairs)
        print(f"{path}: {len(pairs)} epochs; minus NAV-PVT: mean N {mean[0]:.2f} E {mean[1]:.2f} "
              f"U {mean[2]:.2f} m (horizontal {math.hypot(mean[0], mean[1]):.2f} m); scatter "
              f"N {scatter[0]:.2f} E {scatter[1]:.2f} U {scatter[2]:.2f} m")
    for path, sol in zip(paths[1:], sols[1:]):
        pairs = [enu_diff(*sol[k], *sols[0][k]) for k in sol if k in sols[0]]
        _, _, rms, worst = stats(pairs)
        print(f"{path} minus {paths[0]}: {len(pairs)} epochs; RMS N {rms[0]:.3f} E {rms[1]:.3f} "
              f"U {rms[2]:.3f} m; largest N {worst[0]:.3f} E {worst[1]:.3f} U {worst[2]:.3f} m")


if __name__ == "__main__":
    main()
