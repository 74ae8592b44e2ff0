#!/usr/bin/env python3
"""Error metrics of a GNSS/INS solution against a reference trajectory.

Shared by `bench/gnss-ins/run.py` (gnss-ins-sim scenarios) and `bench/gnss-ins/walk.py` (real
data). A solution is a table of time, geodetic position and (optionally) NED velocity and 3-2-1
attitude; the reference is the same at its own epochs. The solution is interpolated linearly to
the reference epochs inside its span (yaw through its unwrapped angle); horizontal error is the
north/east distance on the WGS84 ellipsoid (meridian and prime-vertical radii at the reference
latitude), vertical the height difference, attitude errors are wrapped to (-180, 180] degrees.

Metrics: RMS, 95th percentile and maximum of the horizontal error, RMS of the vertical error,
RMS of roll, pitch and yaw errors, and for each window (GNSS outage) the peak horizontal error
inside it and the error at its end (the drift).

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import csv

import numpy as np

A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)


def radii(lat_rad):
    """Meridian (M) and prime-vertical (N) radii of curvature, m."""
    s2 = np.sin(lat_rad) ** 2
    n = A / np.sqrt(1.0 - E2 * s2)
    m = A * (1.0 - E2) / (1.0 - E2 * s2) ** 1.5
    return m, n


def read_table(path):
    """A CSV with a header row as a dict of float columns (empty or 'nan' fields → NaN)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        rows = [[float(x) if x.strip() not in ("", "nan", "NaN") else np.nan for x in r] for r in reader if r]
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    return {h: data[:, i] for i, h in enumerate(header)}


def nav_csv(path):
    """Sextant's nav CSV (`sextant ins -o`) or a truth CSV in the same schema."""
    t = read_table(path)
    return {k: t[k] for k in ("t_s", "lat_deg", "lon_deg", "alt_m", "roll_deg", "pitch_deg", "yaw_deg") if k in t} | {
        k: t[k] for k in ("vn_m_s", "ve_m_s", "vd_m_s") if k in t
    }


def kf_gins_nav(path, time_offset_s):
    """KF-GINS's `.nav` solution (week, sow, lat, lon, h, vN, vE, vD, roll, pitch, yaw)."""
    d = np.loadtxt(path)
    keys = ["week", "t_s", "lat_deg", "lon_deg", "alt_m", "vn_m_s", "ve_m_s", "vd_m_s", "roll_deg", "pitch_deg", "yaw_deg"]
    out = {k: d[:, i] for i, k in enumerate(keys)}
    out["t_s"] = out["t_s"] - time_offset_s
    return out


def gnss_ins_sim_truth(folder):
    """gnss-ins-sim's reference files (time.csv, ref_pos.csv, ref_vel.csv, ref_att_euler.csv)."""
    t = np.loadtxt(f"{folder}/time.csv", delimiter=",", skiprows=1)
    pos = np.loadtxt(f"{folder}/ref_pos.csv", delimiter=",", skiprows=1)
    vel = np.loadtxt(f"{folder}/ref_vel.csv", delimiter=",", skiprows=1)
    att = np.loadtxt(f"{folder}/ref_att_euler.csv", delimiter=",", skiprows=1)
    return {
        "t_s": t,
        "lat_deg": pos[:, 0],
        "lon_deg": pos[:, 1],
        "alt_m": pos[:, 2],
        "vn_m_s": vel[:, 0],
        "ve_m_s": vel[:, 1],
        "vd_m_s": vel[:, 2],
        "yaw_deg": att[:, 0],
        "pitch_deg": att[:, 1],
        "roll_deg": att[:, 2],
    }


def outage_windows(folder):
    """GNSS outage windows [start, end] s from gnss-ins-sim's gps_visibility.csv."""
    t = np.loadtxt(f"{folder}/gps_time.csv", delimiter=",", skiprows=1)
    vis = np.loadtxt(f"{folder}/gps_visibility.csv", delimiter=",", skiprows=1)
    windows, start = [], None
    for ti, v in zip(t, vis):
        if v < 0.5 and start is None:
            start = ti
        elif v >= 0.5 and start is not None:
            windows.append((start, ti))
            start = None
    if start is not None:
        windows.append((start, t[-1]))
    return windows


def wrap_deg(x):
    return (x + 180.0) % 360.0 - 180.0


def interpolate(sol, t):
    """The solution at times `t` (NaN outside its span)."""
    out = {}
    # Rows before the filter's alignment carry no solution (NaN): leave them out.
    ok = np.isfinite(sol["lat_deg"]) & np.isfinite(sol["lon_deg"])
    sol = {k: v[ok] for k, v in sol.items()}
    ts = sol["t_s"]
    for k, v in sol.items():
        if k == "t_s":
            continue
        if k == "yaw_deg":
            u = np.degrees(np.unwrap(np.radians(v)))
            out[k] = wrap_deg(np.interp(t, ts, u, left=np.nan, right=np.nan))
        else:
            out[k] = np.interp(t, ts, v, left=np.nan, right=np.nan)
    return out


def errors(sol, ref):
    """Per-reference-epoch errors: north, east, down (m) and roll, pitch, yaw (deg)."""
    t = ref["t_s"]
    s = interpolate(sol, t)
    lat = np.radians(ref["lat_deg"])
    m, n = radii(lat)
    h = ref["alt_m"]
    e = {
        "t_s": t,
        "n_m": np.radians(s["lat_deg"] - ref["lat_deg"]) * (m + h),
        "e_m": np.radians(s["lon_deg"] - ref["lon_deg"]) * (n + h) * np.cos(lat),
        "d_m": -(s["alt_m"] - h),
    }
    for k in ("roll_deg", "pitch_deg", "yaw_deg"):
        if k in s and k in ref:
            e[k] = wrap_deg(s[k] - ref[k])
    return e


def rms(x):
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x**2))) if x.size else float("nan")


def metrics(sol, ref, windows=()):
    """The error table of one solution as a dict."""
    e = errors(sol, ref)
    hor = np.hypot(e["n_m"], e["e_m"])
    ok = np.isfinite(hor)
    out = {
        "epochs": int(ok.sum()),
        "h_rms_m": rms(hor),
        "h_p95_m": float(np.percentile(hor[ok], 95)) if ok.any() else float("nan"),
        "h_max_m": float(np.max(hor[ok])) if ok.any() else float("nan"),
        "v_rms_m": rms(e["d_m"]),
    }
    for k in ("roll_deg", "pitch_deg", "yaw_deg"):
        if k in e:
            out[k.replace("_deg", "_rms_deg")] = rms(e[k])
    peaks, drifts = [], []
    for a, b in windows:
        inside = ok & (e["t_s"] >= a) & (e["t_s"] <= b)
        if inside.any():
            peaks.append(float(np.max(hor[inside])))
            drifts.append(float(hor[inside][-1]))
    out["outage_peak_m"] = max(peaks) if peaks else float("nan")
    out["outage_end_m"] = max(drifts) if drifts else float("nan")
    return out
