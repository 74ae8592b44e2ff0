#!/usr/bin/env python3
"""Tightly vs loosely coupled GNSS/INS on the real walk's raw GNSS (docs/gnss_ins.md, "Tight
coupling"), from the walk's own files only (../shared/data/real/rtklibexplorer-walk_0827/):

1. `sextant convert gnss_1730.ubx -o obs.rnx` turns the receiver's RXM-RAWX epochs and RXM-SFRBX
   ephemerides into RINEX 3 observation and navigation files, so that both couplings read the
   very same measurements.
2. Full sky: `sextant ins --obs obs.rnx --nav obs.nav` with `--coupling loose` (single-point
   fixes of the same epochs) and `--coupling tight`, scored over the navigation (from the
   alignment on).
3. Canyon windows, by rule and not by result: WINDOW s (default 15) starting LEAD s (default 5)
   after the full-sky run's alignment, then one every PERIOD s (default 20, so GNSS comes back
   for 5 s between two windows) while the window ends before the IMU record does. In each
   window every satellite but the 3 highest at the window's first epoch is removed from the
   RINEX observations (GPS and Galileo satellites with an ephemerides, the two constellations
   the filter uses; elevation from the broadcast orbit at the full-sky tight solution's
   position). The loosely coupled filter then has no fix in the windows and coasts; the tightly
   coupled one keeps updating on 3 pseudoranges and Dopplers.
4. The score is the horizontal error against the RTK *fixed* epochs of gnss_1730_sf.pos (Q = 1,
   about 1 cm; the receiver's own RTK solution, never given to the filters) inside each window:
   RMS per window and pooled over all windows, with the ratio tight / loose.

Both couplings run with the flags a user has: `--profile pedestrian`, the data README's
datasheet noise (`--gyro-noise 0.0038deg/s/rtHz --accel-noise 70ug/rtHz`) and the lever arm
(`--lever-arm-m=0,0,0`, antenna at the IMU). `--ins-arg ARG` adds an argument to every
`sextant ins` run.

Usage: python3 bench/tight/walk.py [--data DIR] [--sextant PATH] [--window 15] [--period 20]
                                   [--lead 5] [--ins-arg ARG ...] [--json OUT.json]

Python packages: bench/requirements.txt (numpy; python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import calendar
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gnss-ins"))
import score  # noqa: E402

SETUP = ["--profile", "pedestrian", "--gyro-noise", "0.0038deg/s/rtHz", "--accel-noise", "70ug/rtHz", "--lever-arm-m=0,0,0"]
ELEVATION_MASK_DEG = 10.0  # the raw GNSS input's default elevation mask
KEEP = 3
OMEGA_E = 7.2921151467e-5
MU = {"G": 3.986005e14, "E": 3.986004418e14}
GPS_EPOCH_UNIX_S = 315964800.0


def gpst_unix_s(fields):
    """GPST calendar date and time (y, mo, d, h, mi, s) as seconds since 1970-01-01."""
    y, mo, d, h, mi = (int(float(x)) for x in fields[:5])
    return calendar.timegm((y, mo, d, h, mi, 0)) + float(fields[5])


def read_pos(path):
    """RTKLIB .pos: time (GPST seconds since 1970), lat, lon (°) and Q of every epoch."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("%") or not line.strip():
                continue
            c = line.split()
            date, clock = c[0].split("/"), c[1].split(":")
            rows.append((gpst_unix_s(date + clock), float(c[2]), float(c[3]), float(c[4]), int(float(c[5]))))
    a = np.array(rows)
    return {"t_s": a[:, 0], "lat_deg": a[:, 1], "lon_deg": a[:, 2], "alt_m": a[:, 3], "q": a[:, 4]}


def read_ephemerides(path):
    """GPS and Galileo broadcast orbits of a RINEX 3 navigation file: {sat: [record, ...]}."""
    num = re.compile(r"[-+]?\d*\.\d+(?:[EeDd][-+]?\d+)?")
    out, lines = {}, open(path).read().splitlines()
    body = lines[next(i for i, s in enumerate(lines) if "END OF HEADER" in s) + 1 :]
    i = 0
    while i < len(body):
        sat = body[i][:3]
        if sat[0] not in MU:
            i += 1
            continue
        vals = [float(x.replace("D", "E")) for x in num.findall(body[i][23:] + " " + " ".join(body[i + 1 : i + 8]))]
        keys = ["af0", "af1", "af2", "iode", "crs", "dn", "m0", "cuc", "e", "cus", "sqrt_a", "toe", "cic", "omega0", "cis", "i0", "crc", "omega", "omega_dot", "idot"]
        out.setdefault(sat, []).append(dict(zip(keys, vals)))
        i += 8
    return out


def sat_ecef(eph, sys_letter, tow_s):
    """Satellite ECEF position (m) from broadcast Keplerian elements (IS-GPS-200 table 20-IV)."""
    a = eph["sqrt_a"] ** 2
    tk = (tow_s - eph["toe"] + 302400.0) % 604800.0 - 302400.0
    m = eph["m0"] + (math.sqrt(MU[sys_letter] / a**3) + eph["dn"]) * tk
    ecc = m
    for _ in range(10):
        ecc = m + eph["e"] * math.sin(ecc)
    nu = math.atan2(math.sqrt(1 - eph["e"] ** 2) * math.sin(ecc), math.cos(ecc) - eph["e"])
    phi = nu + eph["omega"]
    du = eph["cus"] * math.sin(2 * phi) + eph["cuc"] * math.cos(2 * phi)
    dr = eph["crs"] * math.sin(2 * phi) + eph["crc"] * math.cos(2 * phi)
    di = eph["cis"] * math.sin(2 * phi) + eph["cic"] * math.cos(2 * phi)
    u, r, inc = phi + du, a * (1 - eph["e"] * math.cos(ecc)) + dr, eph["i0"] + di + eph["idot"] * tk
    om = eph["omega0"] + (eph["omega_dot"] - OMEGA_E) * tk - OMEGA_E * eph["toe"]
    x, y = r * math.cos(u), r * math.sin(u)
    return np.array([x * math.cos(om) - y * math.cos(inc) * math.sin(om), x * math.sin(om) + y * math.cos(inc) * math.cos(om), y * math.sin(inc)])


def elevation_deg(sat_xyz, lat_deg, lon_deg, alt_m):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = score.A / math.sqrt(1 - score.E2 * math.sin(lat) ** 2)
    rx = np.array([(n + alt_m) * math.cos(lat) * math.cos(lon), (n + alt_m) * math.cos(lat) * math.sin(lon), (n * (1 - score.E2) + alt_m) * math.sin(lat)])
    d = sat_xyz - rx
    up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    return math.degrees(math.asin(np.dot(d, up) / np.linalg.norm(d)))


def read_obs(path):
    """RINEX 3 observations as (header lines, [(epoch time, epoch line, [satellite lines])])."""
    lines = open(path).read().splitlines()
    end = next(i for i, s in enumerate(lines) if "END OF HEADER" in s) + 1
    epochs = []
    for s in lines[end:]:
        if s.startswith(">"):
            epochs.append((gpst_unix_s(s[1:].split()[:6]), s, []))
        else:
            epochs[-1][2].append(s)
    return lines[:end], epochs


def highest(epoch_t_s, sats, ephs, pos):
    """The KEEP satellites of `sats` highest at `epoch_t_s` seen from `pos` (lat, lon, alt)."""
    tow = (epoch_t_s - GPS_EPOCH_UNIX_S) % 604800.0
    el = []
    for sat in sats:
        if sat not in ephs:
            continue
        eph = min(ephs[sat], key=lambda e: abs((tow - e["toe"] + 302400.0) % 604800.0 - 302400.0))
        e = elevation_deg(sat_ecef(eph, sat[0], tow), *pos)
        if e >= ELEVATION_MASK_DEG:
            el.append((e, sat))
    el.sort(reverse=True)
    return el[:KEEP]


def cut(header, epochs, windows, keep, dst):
    """Writes the observations with only `keep[k]` satellites inside windows[k]."""
    with open(dst, "w") as f:
        f.write("\n".join(header) + "\n")
        for t, line, sats in epochs:
            k = next((k for k, (a, b) in enumerate(windows) if a <= t < b), None)
            if k is not None:
                sats = [s for s in sats if s[:3] in keep[k]]
            f.write(f"{line[:32]}{len(sats):3d}{line[35:]}\n")
            for s in sats:
                f.write(s + "\n")


def run_ins(sextant, imu, obs, nav, coupling, out, extra):
    cmd = [sextant, "ins", "--imu", imu, "--obs", obs, "--nav", nav, "--coupling", coupling] + SETUP + extra + ["-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
    return r.stdout + r.stderr


def horizontal_errors(nav_path, ref):
    e = score.errors(score.nav_csv(nav_path), ref)
    return e["t_s"], np.hypot(e["n_m"], e["e_m"])


def datum_shift(sextant, obs, nav, ref, before_s, tmp):
    """The reference moved by the mean north/east offset of the single-point fixes of the same
    raw epochs (`sextant spp`, the runs' constellations, mask and ionosphere) from it over the
    RTK fixed epochs before `before_s` (the static start, never inside a window). The receiver's
    RTK solution is relative to its base station's coordinates; an error there shifts every
    epoch alike, and the filters, aided by absolute pseudoranges, cannot share it."""
    out = os.path.join(tmp, "spp.csv")
    cmd = [sextant, "spp", "--obs", obs, "--nav", nav, "--constellations", "G,E", "--elevation-mask-deg", f"{ELEVATION_MASK_DEG}", "--iono", "off", "-o", out]
    subprocess.run(cmd, check=True, capture_output=True)
    s = score.read_table(out)
    e = score.errors({k: s[k] for k in ("t_s", "lat_deg", "lon_deg", "alt_m")}, ref)
    m = (e["t_s"] < before_s) & np.isfinite(e["n_m"])
    dn, de = float(np.mean(e["n_m"][m])), float(np.mean(e["e_m"][m]))
    mer, pv = score.radii(np.radians(ref["lat_deg"]))
    shifted = dict(ref)
    shifted["lat_deg"] = ref["lat_deg"] + np.degrees(dn / (mer + ref["alt_m"]))
    shifted["lon_deg"] = ref["lon_deg"] + np.degrees(de / ((pv + ref["alt_m"]) * np.cos(np.radians(ref["lat_deg"]))))
    return shifted, (dn, de, int(m.sum()))


def score_runs(outs, ref, t_align, windows):
    """Horizontal RMS / max / epochs of the full-sky runs from the alignment on, and of the
    canyon runs per window and pooled over the windows."""
    scores = {}
    for coupling in ("loose", "tight"):
        t, h = horizontal_errors(outs[coupling], ref)
        m = (t >= t_align) & np.isfinite(h)
        scores[f"full_{coupling}"] = (rms(h[m]), float(h[m].max()), int(m.sum()))
        t, h = horizontal_errors(outs[f"canyon_{coupling}"], ref)
        per, pooled = [], np.zeros_like(h, dtype=bool)
        for a, b in windows:
            m = (t >= a) & (t <= b) & np.isfinite(h)
            pooled |= m
            per.append((rms(h[m]), float(h[m].max()) if m.any() else float("nan"), int(m.sum())))
        scores[f"canyon_{coupling}"] = {"per_window": per, "pooled": (rms(h[pooled]), float(h[pooled].max()), int(pooled.sum()))}
    return scores


def rms(x):
    return float(np.sqrt(np.mean(x**2))) if len(x) else float("nan")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "real", "rtklibexplorer-walk_0827"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--window", type=float, default=15.0)
    ap.add_argument("--period", type=float, default=20.0)
    ap.add_argument("--lead", type=float, default=5.0)
    ap.add_argument("--ins-arg", action="append", default=[], metavar="ARG", help="pass an argument to every sextant ins run")
    ap.add_argument("--json")
    args = ap.parse_args()
    if not os.path.exists(args.sextant):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "sextant-cli"], cwd=root)
    imu = os.path.join(args.data, "sextant-csv", "imu.csv")
    pos = read_pos(os.path.join(args.data, "gnss_1730_sf.pos"))
    fixed = pos["q"] == 1
    ref = {k: pos[k][fixed] for k in ("t_s", "lat_deg", "lon_deg", "alt_m")}
    t_imu_end = score.read_table(imu)["t_s"][-1]
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        obs, nav = os.path.join(tmp, "obs.rnx"), os.path.join(tmp, "obs.nav")
        subprocess.run([args.sextant, "convert", os.path.join(args.data, "gnss_1730.ubx"), "-o", obs], check=True, capture_output=True)
        full = {}
        for coupling in ("loose", "tight"):
            out = os.path.join(tmp, f"full_{coupling}.csv")
            log = run_ins(args.sextant, imu, obs, nav, coupling, out, args.ins_arg)
            full[coupling] = out
            if coupling == "tight":
                t_align = float(re.search(r"aligned at t = ([0-9.]+) s", log).group(1))
                results["full_sky_tight_log"] = log
        windows, a = [], t_align + args.lead
        while a + args.window < t_imu_end:
            windows.append((a, a + args.window))
            a += args.period
        header, epochs = read_obs(obs)
        ephs = read_ephemerides(nav)
        tight_full = score.nav_csv(full["tight"])
        keep, chosen = [], []
        for a, b in windows:
            t, _, lines = next(e for e in epochs if e[0] >= a)
            i = int(np.argmin(np.abs(tight_full["t_s"] - t)))
            p = (tight_full["lat_deg"][i], tight_full["lon_deg"][i], tight_full["alt_m"][i])
            top = highest(t, [s[:3] for s in lines if s[0] in MU], ephs, p)
            keep.append({s for _, s in top})
            chosen.append([f"{s} {e:.0f}°" for e, s in top])
        canyon = os.path.join(tmp, "canyon.rnx")
        cut(header, epochs, windows, keep, canyon)
        shifted, shift = datum_shift(args.sextant, obs, nav, ref, t_align, tmp)
        outs = dict(full)
        for coupling in ("loose", "tight"):
            outs[f"canyon_{coupling}"] = os.path.join(tmp, f"canyon_{coupling}.csv")
            results[f"canyon_{coupling}_log"] = run_ins(args.sextant, imu, canyon, nav, coupling, outs[f"canyon_{coupling}"], args.ins_arg)
        scores = {name: score_runs(outs, r, t_align, windows) for name, r in (("recorded", ref), ("datum", shifted))}
    t0 = epochs[0][0]
    results.update(scores=scores, windows=[(a - t0, b - t0) for a, b in windows], kept=chosen, alignment_s=t_align - t0, datum_shift_ne_m=shift[:2])
    print(f"walk, raw GNSS of gnss_1730.ubx; aligned {t_align - t0:.1f} s after the first epoch; reference: RTK fixed epochs of gnss_1730_sf.pos")
    print(f"datum: the single-point fixes are {shift[0]:.2f} m north, {shift[1]:.2f} m east of the reference over its {shift[2]} fixed epochs before the alignment\n")
    for name, title in (("datum", "reference moved by that offset"), ("recorded", "reference as recorded")):
        sc = scores[name]
        fl, ft = sc["full_loose"], sc["full_tight"]
        print(f"{title}:\n\n| full sky, from the alignment on | loosely coupled | tightly coupled | ratio |\n|---|---|---|---|")
        print(f"| horizontal RMS / max, m ({fl[2]} fixed epochs) | {fl[0]:.2f} / {fl[1]:.2f} | {ft[0]:.2f} / {ft[1]:.2f} | {ft[0] / fl[0]:.2f} |\n")
        print("| window (s after the first epoch) | satellites kept (elevation) | RTK fixed epochs | loose RMS / max m | tight RMS / max m | ratio |\n|---|---|---|---|---|---|")
        cl, ct = sc["canyon_loose"], sc["canyon_tight"]
        for k, (a, b) in enumerate(windows):
            lo, ti = cl["per_window"][k], ct["per_window"][k]
            if lo[2] == 0:
                print(f"| {a - t0:.1f}–{b - t0:.1f} | {', '.join(chosen[k])} | 0 | – | – | – |")
                continue
            print(f"| {a - t0:.1f}–{b - t0:.1f} | {', '.join(chosen[k])} | {lo[2]} | {lo[0]:.2f} / {lo[1]:.2f} | {ti[0]:.2f} / {ti[1]:.2f} | {ti[0] / lo[0]:.2f} |")
        lo, ti = cl["pooled"], ct["pooled"]
        print(f"| pooled | | {lo[2]} | {lo[0]:.2f} / {lo[1]:.2f} | {ti[0]:.2f} / {ti[1]:.2f} | **{ti[0] / lo[0]:.2f}** |\n")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
