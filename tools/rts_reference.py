#!/usr/bin/env python3
"""Reference vectors for the RTS smoother test (crates/sextant/tests/rts_filterpy.rs).

Outside implementation used: filterpy 2.0, `kalman.KalmanFilter.batch_filter` (predict, then
Joseph-form update; a `None` measurement skips the update) and `KalmanFilter.rts_smoother`
(the classic Rauch–Tung–Striebel backward pass).

Model: 2-D constant velocity, state (x, vx, y, vy), dt = 0.5 s, white-acceleration process
noise, position measurements with correlated noise; 200 steps with a measurement gap at steps
90..=129 (no update there), so the smoother has something to bridge. The truth and the
measurements come from a seeded simulation, so the file is reproducible:

    python3 tools/rts_reference.py

Writes crates/sextant/tests/data/rts/filterpy_cv4.json with the model, the measurements
(null inside the gap), filterpy's filtered means/covariances and priors, and its smoothed means
and covariances x_s, P_s. Floats are written with Python's repr, which round-trips exactly.
"""
import json
import pathlib

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter

OUT = pathlib.Path(__file__).resolve().parent.parent / "crates/sextant/tests/data/rts"
STEPS = 200
GAP = range(90, 130)
DT = 0.5


def mat(a):
    return np.atleast_2d(np.asarray(a, dtype=float)).tolist()


def vec(a):
    return np.asarray(a, dtype=float).reshape(-1).tolist()


def main():
    rng = np.random.default_rng(20261213)
    f1 = np.array([[1.0, DT], [0.0, 1.0]])
    f = np.kron(np.eye(2), f1)
    q1 = Q_discrete_white_noise(dim=2, dt=DT, var=0.04)
    q = np.kron(np.diag([1.0, 0.5]), q1)
    h = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    r = np.array([[4.0, 0.8], [0.8, 2.25]])

    truth = np.array([0.0, 3.0, 10.0, -1.0])
    zs = []
    for k in range(STEPS):
        truth = f @ truth + rng.multivariate_normal(np.zeros(4), q)
        z = h @ truth + rng.multivariate_normal(np.zeros(2), r)
        zs.append(None if k in GAP else z)

    x0 = np.array([1.0, 2.5, 9.0, -0.5])
    p0 = np.diag([9.0, 4.0, 9.0, 4.0])
    kf = KalmanFilter(dim_x=4, dim_z=2)
    kf.x, kf.P, kf.F, kf.Q, kf.H, kf.R = x0.copy(), p0.copy(), f, q, h, r
    means, covs, means_p, covs_p = kf.batch_filter(zs)
    x_s, p_s, _, _ = kf.rts_smoother(means, covs)

    OUT.mkdir(parents=True, exist_ok=True)
    out = OUT / "filterpy_cv4.json"
    out.write_text(json.dumps({
        "dt": DT, "f": mat(f), "q": mat(q), "h": mat(h), "r": mat(r),
        "x0": vec(x0), "p0": mat(p0),
        "z": [None if z is None else vec(z) for z in zs],
        "x_prior": [vec(x) for x in means_p], "p_prior": [mat(p) for p in covs_p],
        "x_filtered": [vec(x) for x in means], "p_filtered": [mat(p) for p in covs],
        "x_smoothed": [vec(x) for x in x_s], "p_smoothed": [mat(p) for p in p_s],
    }) + "\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
