#!/usr/bin/env python3
"""AHRS heading error on the BROAD attached-magnet trials with and without a magnetometer
calibration fitted on the trial's own motion.

For trials 32 and 34 the magnet is attached to the sensor during part of the motion only.
`sextant calibrate mag --t-range-s` fits hard/soft iron on that window; the AHRS then runs with
the calibration applied (`hard_iron_ut`, `soft_iron` in its config) and without, and both are
scored with BROAD's metrics (the same scoring as bench/broad/run.py).

Run from the repository root after `cargo build --release -p sextant-cli`:
    python3 bench/broad/mag_calibration.py [--data DIR]

Python packages: bench/requirements.txt (python3 -m pip install -r bench/requirements.txt).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import run_sextant, score  # noqa: E402  (same scoring as the main BROAD bench)

TRIALS = {
    "32_disturbed_attached_magnet_1cm.csv": (42.0, 94.0),
    "34_disturbed_attached_magnet_3cm.csv": (50.0, 98.0),
}


def calibration_config(exe, path, window, workdir):
    """Fits the calibration on `window` and returns an AHRS config file applying it."""
    cal = os.path.join(workdir, "mag-cal.toml")
    subprocess.run(
        [exe, "calibrate", "mag", path, "--t-range-s", f"{window[0]},{window[1]}", "-o", cal],
        check=True, capture_output=True,
    )
    text = open(cal).read()
    hard = re.search(r"^hard_iron = (\[.*\])$", text, re.M).group(1)
    soft = re.search(r"^soft_iron = (\[.*\])$", text, re.M).group(1)
    config = os.path.join(workdir, "ahrs.toml")
    with open(config, "w") as f:
        f.write(f"hard_iron_ut = {hard}\nsoft_iron = {soft}\n")
    return config


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "broad"))
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    args = ap.parse_args()
    print("trial | calibration | total / heading / inclination RMSE (deg), real time AHRS")
    with tempfile.TemporaryDirectory() as workdir:
        for name, window in TRIALS.items():
            path = os.path.join(args.data, name)
            config = calibration_config(args.sextant, path, window, workdir)
            ref = np.genfromtxt(path, delimiter=",", names=True)
            q_ref = np.stack([ref["ref_qw"], ref["ref_qx"], ref["ref_qy"], ref["ref_qz"]], axis=1)
            movement = ref["movement"]
            in_window = movement * ((ref["t_s"] >= window[0]) & (ref["t_s"] <= window[1]))
            for label, cfg in (("none", None), (f"fitted on {window[0]:g}-{window[1]:g} s", config)):
                q, _ = run_sextant(args.sextant, path, False, cfg)
                whole = score(q, q_ref, movement)
                window_only = score(q, q_ref, in_window)
                print(
                    f"{name[:2]} | {label} | whole motion {whole[0]:.2f} / {whole[1]:.2f} / "
                    f"{whole[2]:.2f} | inside the window {window_only[0]:.2f} / "
                    f"{window_only[1]:.2f} / {window_only[2]:.2f}"
                )


if __name__ == "__main__":
    main()
