#!/usr/bin/env python3
"""Cuts the nav_input test fixtures from the shared data and writes RTKLIB `.pos` variants.

Output: crates/sextant-io/tests/data/nav_input/
- gnss_ins_sim/: the first 20 IMU rows of dev_city_outage (time, gyro, accel, mag, ref_*) and
  GNSS rows 288.5–289.9 s and 351.8–352.4 s (the outage starts at 289.1 s and ends at 352.0 s).
- kf_gins/: the YAML of dev_city_outage and the first rows of imu.txt, gnss.txt, the .nav.
- walk.pos, walk_gnss.csv, walk_imu.csv: the first 20 epochs of the rtklibexplorer walk (.pos
  and its Sextant CSV conversion) and the first 20 IMU rows.
- walk_utc.pos (UTC calendar time = GPST − 18 s), walk_week.pos (GPS week and time of week),
  walk_dms.pos (degrees, minutes, seconds), walk_ecef.pos (x/y/z-ecef with the NED σ rotated
  into a full ECEF covariance, and ECEF velocity): the same epochs in RTKLIB's other output
  formats. ECEF conversions with pymap3d (geodetic2ecef, enu2uvw).
"""
import math
import os
from pathlib import Path

import numpy as np
import pymap3d

SHARED = Path(__file__).resolve().parent.parent.parent / "shared/data"
OUT = Path(__file__).resolve().parent.parent / "crates/sextant-io/tests/data/nav_input"


def head(src, dst, n):
    lines = Path(src).read_text().splitlines(keepends=True)[:n]
    Path(dst).write_text("".join(lines))


def cut_gnss_ins_sim():
    src = SHARED / "gnss-ins-sim/dev_city_outage"
    dst = OUT / "gnss_ins_sim"
    dst.mkdir(parents=True, exist_ok=True)
    for f in ["time.csv", "gyro-0.csv", "accel-0.csv", "mag-0.csv", "ref_pos.csv",
              "ref_vel.csv", "ref_att_euler.csv"]:
        head(src / f, dst / f, 21)
    for f in ["gps_time.csv", "gps-0.csv", "gps_visibility.csv"]:
        lines = (src / f).read_text().splitlines(keepends=True)
        # Row k (0-based data row) is at line k + 1; t = k / 10.
        keep = [lines[0]] + lines[1 + 2885:1 + 2900] + lines[1 + 3518:1 + 3525]
        (dst / f).write_text("".join(keep))


def cut_kf_gins():
    src = SHARED / "gnss-ins-sim/dev_city_outage/kf-gins"
    dst = OUT / "kf_gins"
    dst.mkdir(parents=True, exist_ok=True)
    (dst / "kf-gins.yaml").write_text((src / "kf-gins.yaml").read_text())
    head(src / "imu.txt", dst / "imu.txt", 20)
    head(src / "gnss.txt", dst / "gnss.txt", 10)
    head(src / "KF_GINS_Navresult.nav", dst / "KF_GINS_Navresult.nav", 10)


def dms(deg):
    sign = "-" if deg < 0 else ""
    a = abs(deg)
    d = math.floor(a)
    m = math.floor((a - d) * 60.0)
    s = (a - d - m / 60.0) * 3600.0
    return f"{sign}{d:d} {m:02d} {s:09.6f}"


def variants():
    src = SHARED / "real/rtklibexplorer-walk_0827"
    lines = (src / "gnss_1730_sf.pos").read_text().splitlines()
    header, rows = lines[0], [l.split() for l in lines[1:21]]
    (OUT / "walk.pos").write_text("\n".join(lines[:21]) + "\n")
    head(src / "sextant-csv/gnss.csv", OUT / "walk_gnss.csv", 21)
    head(src / "sextant-csv/imu.csv", OUT / "walk_imu.csv", 21)
    rest = header.split("Q", 1)[1]
    utc, week, dms_lines, ecef = [], [], [], []
    for r in rows:
        date, time = r[0], r[1]
        y, mo, d = map(int, date.split("/"))
        hh, mm, ss = time.split(":")
        import datetime as dt
        t = dt.datetime(y, mo, d, int(hh), int(mm)) + dt.timedelta(seconds=float(ss))
        u = t - dt.timedelta(seconds=18)
        utc.append(" ".join([u.strftime("%Y/%m/%d %H:%M:%S.") + f"{u.microsecond // 1000:03d}"] + r[2:]))
        gps0 = dt.datetime(1980, 1, 6)
        since = (t - gps0).total_seconds()
        w = int(since // 604800)
        tow = since - w * 604800
        week.append(" ".join([f"{w:4d}", f"{tow:10.3f}"] + r[2:]))
        lat, lon, h = float(r[2]), float(r[3]), float(r[4])
        dms_lines.append(" ".join([date, time, dms(lat), dms(lon)] + r[4:]))
        x, yy, z = pymap3d.geodetic2ecef(lat, lon, h)
        # NED σ → ECEF covariance (diagonal in ENU: e, n, u).
        sdn, sde, sdu = float(r[7]), float(r[8]), float(r[9])
        cols = [pymap3d.enu2uvw(*e, lat, lon) for e in ([1, 0, 0], [0, 1, 0], [0, 0, 1])]
        c_ecef_enu = np.array(cols).T
        p = c_ecef_enu @ np.diag([sde**2, sdn**2, sdu**2]) @ c_ecef_enu.T
        ssqrt = lambda c: math.copysign(math.sqrt(abs(c)), c)
        vn, ve, vu = float(r[15]), float(r[16]), float(r[17])
        vx, vy, vz = pymap3d.enu2uvw(ve, vn, vu, lat, lon)
        sdvn, sdve, sdvu = float(r[18]), float(r[19]), float(r[20])
        pv = c_ecef_enu @ np.diag([sdve**2, sdvn**2, sdvu**2]) @ c_ecef_enu.T
        ecef.append(" ".join([date, time, f"{x:.4f}", f"{yy:.4f}", f"{z:.4f}", r[5], r[6],
                              f"{math.sqrt(p[0,0]):.7f}", f"{math.sqrt(p[1,1]):.7f}",
                              f"{math.sqrt(p[2,2]):.7f}", f"{ssqrt(p[0,1]):.7f}",
                              f"{ssqrt(p[1,2]):.7f}", f"{ssqrt(p[2,0]):.7f}", r[13], r[14],
                              f"{vx:.7f}", f"{vy:.7f}", f"{vz:.7f}",
                              f"{math.sqrt(pv[0,0]):.7f}", f"{math.sqrt(pv[1,1]):.7f}",
                              f"{math.sqrt(pv[2,2]):.7f}", f"{ssqrt(pv[0,1]):.7f}",
                              f"{ssqrt(pv[1,2]):.7f}", f"{ssqrt(pv[2,0]):.7f}"]))
    comment = "% program   : test fixture (tools/gen_nav_input_fixtures.py)\n"
    (OUT / "walk_utc.pos").write_text(comment + header.replace("GPST", "UTC ", 1) + "\n" + "\n".join(utc) + "\n")
    (OUT / "walk_week.pos").write_text(comment + header + "\n" + "\n".join(week) + "\n")
    (OUT / "walk_dms.pos").write_text(comment + header.replace("latitude(deg) longitude(deg)", "latitude(d'\") longitude(d'\")") + "\n" + "\n".join(dms_lines) + "\n")
    ecef_header = ("%  GPST                  x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio    vx(m/s)    vy(m/s)    vz(m/s)      sdvx     sdvy     sdvz    sdvxy    sdvyz    sdvzx")
    (OUT / "walk_ecef.pos").write_text(comment + ecef_header + "\n" + "\n".join(ecef) + "\n")


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    cut_gnss_ins_sim()
    cut_kf_gins()
    variants()
