#!/usr/bin/env python3
"""BROAD in 6-axis mode: `sextant ahrs --no-mag` (real time and offline) against VQF's 6D
output (real time `VQF.updateBatch(gyr, acc)["quat6D"]`, offline `offlineVQF(gyr, acc, None,
Ts)["quat6D"]`, `pip install vqf`, defaults).

Without a magnetometer the heading is relative to an arbitrary start, so only its drift is
scored. Per trial and filter, from the error quaternion q_d = q_est * q_ref^-1 (earth frame,
as bench/broad/run.py) over the movement samples with a reference:
  - inclination RMSE, 2 acos sqrt(w_d^2 + z_d^2) (unaffected by a heading offset);
  - heading drift RMSE: the heading error 2 atan2(z_d, w_d) (wrapped) minus its circular mean
    over the movement samples, RMS;
  - heading drift rate, degrees per minute: slope of a least-squares line through the
    unwrapped heading error against time.
Prints a per-trial table and the means over trials.

Usage: python3 bench/broad/six_axis.py [--data DIR] [--sextant PATH] [--config ahrs.toml]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""

import argparse
import glob
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import qmul, vqf  # noqa: E402  (run.py installs vqf on first use)


def drift_scores(q_est, q_ref, t_s, movement):
    """(inclination RMSE °, heading drift RMSE °, heading drift rate °/min)."""
    d = qmul(q_est, q_ref * np.array([1.0, -1.0, -1.0, -1.0]))
    d = d * np.sign(d[:, :1] + (d[:, :1] == 0))
    mask = (movement > 0.5) & np.all(np.isfinite(q_ref), axis=1) & np.all(np.isfinite(q_est), axis=1)
    d, t = d[mask], t_s[mask]
    incl = 2 * np.arccos(np.clip(np.sqrt(d[:, 0] ** 2 + d[:, 3] ** 2), 0, 1))
    heading = 2 * np.arctan2(d[:, 3], d[:, 0])
    offset = np.angle(np.mean(np.exp(1j * heading)))
    drift = np.angle(np.exp(1j * (heading - offset)))
    slope = np.polyfit(t, np.unwrap(heading), 1)[0]
    rms = lambda e: float(np.degrees(np.sqrt(np.mean(e ** 2))))
    return rms(incl), rms(drift), float(np.degrees(slope) * 60.0)


def run_sextant(exe, path, offline, config):
    fd, out = tempfile.mkstemp(suffix=".csv")
    os.close(fd)
    cmd = [exe, "ahrs", path, "-o", out, "--frame", "enu", "--no-mag", "--config", config]
    if offline:
        cmd.append("--offline")
    subprocess.run(cmd, check=True, capture_output=True)
    q = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(1, 2, 3, 4))
    os.unlink(out)
    return q


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(root, "..", "shared", "data", "broad"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--config", default=os.path.join(here, "broad.toml"))
    args = ap.parse_args()
    names = ["sextant 6D", "sextant 6D offline", "VQF 6D", "VQF 6D offline"]
    rows = []
    for path in sorted(glob.glob(os.path.join(args.data, "*.csv"))):
        d = np.genfromtxt(path, delimiter=",", names=True)
        gyr = np.ascontiguousarray(np.stack([d["gyr_x_rad_s"], d["gyr_y_rad_s"], d["gyr_z_rad_s"]], 1))
        acc = np.ascontiguousarray(np.stack([d["acc_x_m_s2"], d["acc_y_m_s2"], d["acc_z_m_s2"]], 1))
        q_ref = np.stack([d["ref_qw"], d["ref_qx"], d["ref_qy"], d["ref_qz"]], 1)
        ts = float(np.median(np.diff(d["t_s"])))
        est = {
            "sextant 6D": run_sextant(args.sextant, path, False, args.config),
            "sextant 6D offline": run_sextant(args.sextant, path, True, args.config),
            "VQF 6D": vqf.VQF(ts).updateBatch(gyr, acc)["quat6D"],
            "VQF 6D offline": vqf.offlineVQF(gyr, acc, None, ts)["quat6D"],
        }
        rows.append((os.path.basename(path)[:-4],
                     {n: drift_scores(est[n], q_ref, d["t_s"], d["movement"]) for n in names}))
    print("Per trial: inclination RMSE ° / heading drift RMSE ° / heading drift rate °/min")
    print(f"{'trial':46s}" + "".join(f"{n:>24s}" for n in names))
    for name, s in rows:
        print(f"{name[:46]:46s}" + "".join(f"{'%.2f / %.2f / %+.2f' % s[n]:>24s}" for n in names))
    print(f"{'MEAN (rate: mean |rate|)':46s}" + "".join(
        "%24s" % ("%.2f / %.2f / %.2f" % (
            np.mean([s[n][0] for _, s in rows]),
            np.mean([s[n][1] for _, s in rows]),
            np.mean([abs(s[n][2]) for _, s in rows])))
        for n in names))


if __name__ == "__main__":
    main()
