#!/usr/bin/env python3
"""Filter consistency: Monte Carlo NEES of `sextant ins` on simulated drives with correlated
GNSS errors.

For each scenario (default: the 90 s car of nees_car.toml and the 120 s walk of
nees_walk.toml), `sextant simulate SCENARIO --runs N` writes N seeded runs (seeds 1..N), and
each run is navigated twice: with the scenario's filter configuration as it is (GNSS errors
treated as white) and with the Gauss–Markov GNSS error states (`gnss_error_corr_time_s`,
`gnss_error_share` from the scenario's `# nees:` line), each by the forward filter and by the
RTS smoother (`--smooth`, the rows of the pass "smoother"; `--filter-only` leaves it out). At
1 Hz from 10 s after alignment on, the solution is compared with the simulator's truth:

    NEES = Σ_i (e_i / σ_i)²    over north/east/down, vn/ve/vd and roll/pitch/yaw

(the filter's output carries the three σ of each block, not the cross-covariances, so this
is the NEES of the diagonal). Over N runs, a consistent filter's average NEES lies with 95 %
probability inside [χ²(0.025; 3N), χ²(0.975; 3N)] / N (Bar-Shalom, Li & Kirubarajan 2001,
section 5.4.2). Prints, per scenario and model, the mean over the epochs of the average NEES
and the share of epochs inside the bounds, the mean NEES of each attitude axis alone (1
expected) and the horizontal RMS error.

Usage: python3 bench/gnss-ins/nees.py [--runs 20] [--sextant PATH] [--scenario S.toml ...]
                                      [--filter-only] [--json OUT.json]

Python packages: bench/requirements.txt (numpy, scipy).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.stats import chi2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import score  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BLOCKS = {
    "position": (("n_m", "sigma_n_m"), ("e_m", "sigma_e_m"), ("d_m", "sigma_d_m")),
    "velocity": (("vn_m_s", "sigma_vn_m_s"), ("ve_m_s", "sigma_ve_m_s"), ("vd_m_s", "sigma_vd_m_s")),
    "attitude": (("roll_deg", "sigma_roll_deg"), ("pitch_deg", "sigma_pitch_deg"), ("yaw_deg", "sigma_yaw_deg")),
}


def scenario_configs(path):
    """The filter configuration lines (`# ins: key = value`) and the Gauss–Markov keys
    (`# nees: key = value`) written in the scenario's comments."""
    ins, gm = [], []
    with open(path) as f:
        for line in f:
            m = re.match(r"#\s*(ins|nees):\s*(.+)", line)
            if m:
                (ins if m.group(1) == "ins" else gm).append(m.group(2).strip())
    return "\n".join(ins) + "\n", "\n".join(ins + gm) + "\n"


def run_errors(sextant, run_dir, config, tmp, name, smooth=False):
    """One run of one model, of the filter or (`smooth`) of the smoother, at 1 Hz from 10 s
    after alignment: the epochs, the errors against the truth (position m, velocity m/s,
    attitude °), the solution interpolated to them (its σ columns) and the run's `--json`
    summary (the mounting found)."""
    cfg = os.path.join(tmp, f"{name}.toml")
    with open(cfg, "w") as f:
        f.write(config)
    out = os.path.join(tmp, f"{name}.csv")
    cmd = [sextant, "ins", "--imu", os.path.join(run_dir, "imu.csv"), "--gnss", os.path.join(run_dir, "gnss.csv"), "--config", cfg, "-o", out, "--json"]
    if smooth:
        cmd.append("--smooth")
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
    summary = json.loads(r.stdout)
    nav = score.read_table(out)
    truth = score.read_table(os.path.join(run_dir, "truth.csv"))
    aligned = nav["t_s"][np.isfinite(nav["lat_deg"])]
    if aligned.size == 0:
        sys.exit(f"{run_dir}: the filter never aligned")
    t = np.arange(np.ceil(aligned[0]) + 10.0, min(nav["t_s"][-1], truth["t_s"][-1]) - 1.0, 1.0)
    ref = {k: np.interp(t, truth["t_s"], v) for k, v in truth.items() if k != "yaw_deg"}
    ref["yaw_deg"] = score.wrap_deg(np.degrees(np.interp(t, truth["t_s"], np.unwrap(np.radians(truth["yaw_deg"])))))
    ref["t_s"] = t
    e = score.errors(nav, ref)
    sol = score.interpolate(nav, t)
    for k in ("vn_m_s", "ve_m_s", "vd_m_s"):
        e[k] = sol[k] - ref[k]
    return t, e, sol, summary


def run_nees(sextant, run_dir, config, tmp, name, smooth):
    """Per-epoch NEES of each block (and of each attitude axis) and the horizontal error of one
    run, one model and one pass."""
    t, e, sol, _ = run_errors(sextant, run_dir, config, tmp, name, smooth)
    nees = {b: sum((e[k] / sol[s]) ** 2 for k, s in comps) for b, comps in BLOCKS.items()}
    for k, s in BLOCKS["attitude"]:
        nees[k] = (e[k] / sol[s]) ** 2
    return t, nees, np.hypot(e["n_m"], e["e_m"])


def main():
    root = os.path.normpath(os.path.join(HERE, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--sextant", default=os.path.join(root, "target", "release", "sextant"))
    ap.add_argument("--scenario", nargs="*", default=[os.path.join(HERE, "nees_car.toml"), os.path.join(HERE, "nees_walk.toml")])
    ap.add_argument("--filter-only", action="store_true", help="score the forward filter only, not the smoother")
    ap.add_argument("--json")
    args = ap.parse_args()
    if not os.path.exists(args.sextant):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "sextant-cli"], cwd=root)
    n = args.runs
    lo, hi = chi2.ppf(0.025, 3 * n) / n, chi2.ppf(0.975, 3 * n) / n
    results = {"runs": n, "bounds": [lo, hi], "scenarios": {}}
    print(f"{n} runs per scenario; 95 % bounds of the average NEES [{lo:.2f}, {hi:.2f}] (3 expected)\n")
    passes = (("filter", False),) if args.filter_only else (("filter", False), ("smoother", True))
    print("| scenario | GNSS error model | pass | position NEES (inside) | velocity NEES (inside) | attitude NEES (inside) | roll / pitch / yaw NEES | horizontal RMS m |")
    print("|---|---|---|---|---|---|---|---|")
    for scenario in args.scenario:
        white_cfg, gm_cfg = scenario_configs(scenario)
        with tempfile.TemporaryDirectory(prefix="sextant-nees-") as tmp:
            sim = os.path.join(tmp, "sim")
            subprocess.check_call([args.sextant, "simulate", scenario, "-o", sim, "--seed", "1", "--runs", str(n)], stdout=subprocess.DEVNULL)
            name = os.path.splitext(os.path.basename(scenario))[0]
            results["scenarios"][name] = {}
            for (model, cfg), (pass_name, smooth) in ((m, p) for m in (("white", white_cfg), ("Gauss–Markov", gm_cfg)) for p in passes):
                per_run = [run_nees(args.sextant, os.path.join(sim, f"run_{k:03d}"), cfg, tmp, model, smooth) for k in range(n)]
                m = min(len(r[0]) for r in per_run)
                row = {}
                for b in BLOCKS:
                    avg = np.mean([r[1][b][:m] for r in per_run], axis=0)
                    row[b] = {"mean": float(np.nanmean(avg)), "inside": float(np.mean((avg >= lo) & (avg <= hi)))}
                row["attitude_axes"] = {k: float(np.nanmean([r[1][k][:m] for r in per_run])) for k, _ in BLOCKS["attitude"]}
                hor = np.concatenate([r[2][:m] for r in per_run])
                row["horizontal_rms_m"] = float(np.sqrt(np.nanmean(hor**2)))
                results["scenarios"][name].setdefault(model, {})[pass_name] = row
                cells = " | ".join(f"{row[b]['mean']:.2f} ({100 * row[b]['inside']:.0f} %)" for b in BLOCKS)
                axes = " / ".join(f"{v:.2f}" for v in row["attitude_axes"].values())
                print(f"| {name} | {model} | {pass_name} | {cells} | {axes} | {row['horizontal_rms_m']:.2f} |", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
