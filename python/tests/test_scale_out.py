"""examples/python/montecarlo.py and fleet.py on a 2-worker LocalCluster give the numbers of a
sequential run in this process: the Monte Carlo on the default cluster (two threads in this
process), the fleet on two worker processes (``processes=True``), so both cluster shapes of
``cluster.connect`` run."""

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

import sextant

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "python"
sys.path.insert(0, str(EXAMPLES))

import fleet  # noqa: E402
import montecarlo  # noqa: E402


def test_montecarlo_cluster_equals_sequential():
    seeds = range(1, 7)
    parallel = montecarlo.run_all(seeds, workers=2)
    sequential = montecarlo.run_all(seeds, workers=0)
    assert parallel == sequential
    assert parallel["runs"] == 6 and len(parallel["t_s"]) > 30
    lo, hi = parallel["anees_bounds"]
    # The bounds of 6 runs (18 degrees of freedom), from the χ² quantiles.
    assert lo == pytest.approx(8.2307 / 6, rel=1e-4) and hi == pytest.approx(31.5264 / 6, rel=1e-4)
    assert all(np.isfinite(parallel["anees"])) and 0 < max(parallel["rms_horizontal_m"]) < 50


def test_fleet_cluster_equals_sequential(tmp_path, root):
    for seed in (1, 2, 3):
        sextant.simulate(root / "examples" / "python" / "montecarlo.toml", seed, out_dir=tmp_path / f"car_{seed}")
    broken = tmp_path / "car_9"
    broken.mkdir()
    (broken / "imu.csv").write_text("t_s,gyr_x_rad_s\n0,zero\n")
    (broken / "gnss.csv").write_text("")
    config = root / "examples" / "python" / "montecarlo_ins.toml"
    drop_time = lambda rows: [{k: v for k, v in r.items() if k != "run_time_s"} for r in rows]
    parallel = fleet.run_fleet(tmp_path, workers=2, config=config, processes=True)
    sequential = fleet.run_fleet(tmp_path, workers=0, config=config)
    assert drop_time(parallel) == drop_time(sequential)
    assert [r["log"] for r in parallel] == ["car_1", "car_2", "car_3", "car_9"]
    assert all(r["error"] == "" and 0 < r["horizontal_rms_m"] < 50 for r in parallel[:3])
    assert "car_9/gnss.csv" in parallel[3]["error"]
    # The script writes the table and exits 1 for the failed log.
    out = tmp_path / "summary.csv"
    assert fleet.main([str(tmp_path), "-o", str(out), "--workers", "0", "--config", str(config)]) == 1
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 4 and rows[3]["error"]
