"""sextant.Ahrs against the CLI (`sextant ahrs`, same parameters, same trial) and against VQF
2.1 (`pip install vqf`) on BROAD trials scored with BROAD's metric."""

import numpy as np
import pytest
import vqf

import sextant
from conftest import broad_total_rmse_deg, broad_trial

TRIAL = "01_undisturbed_slow_rotation_A.csv"


def test_batch_matches_the_cli(shared, root, cli, tmp_path):
    gyr, acc, mag, ts, _, _ = broad_trial(shared / "broad" / TRIAL)
    config = root / "bench" / "broad" / "broad.toml"
    for offline in (False, True):
        out = tmp_path / "att.csv"
        cli("ahrs", shared / "broad" / TRIAL, "-o", out, "--frame", "enu", "--config", config,
            *(["--offline"] if offline else []))
        ref = sextant.read_csv(out)
        ahrs = sextant.Ahrs(ts, frame="enu", config=config)
        r = ahrs.offline(gyr, acc, mag) if offline else ahrs.update_batch(gyr, acc, mag)
        q_cli = np.stack([ref["q_w"], ref["q_x"], ref["q_y"], ref["q_z"]], 1)
        # The CLI steps by each timestamp difference, the class by the fixed period: the
        # trial's timestamps jitter in their last digits, so agreement is to 1e-6, not bitwise.
        np.testing.assert_allclose(r["quat"], q_cli, atol=1e-6)
        np.testing.assert_allclose(np.degrees(r["bias"]), np.stack(
            [ref[f"gyr_bias_{a}_deg_s"] for a in "xyz"], 1), atol=1e-6)
        # Rest is declared after a duration, so the step sizes can move it by a sample.
        assert np.count_nonzero(r["rest"] != (ref["rest"] > 0.5)) <= 5
        assert r["rest"].any() and not r["skipped"].any()


def test_update_equals_update_batch(shared):
    gyr, acc, mag, ts, _, _ = broad_trial(shared / "broad" / TRIAL)
    n = 2000
    batch = sextant.Ahrs(ts).update_batch(gyr[:n], acc[:n], mag[:n])
    one = sextant.Ahrs(ts)
    for k in range(n):
        one.update(gyr[k], acc[k], mag[k])
    np.testing.assert_array_equal(one.quat, batch["quat"][-1])
    np.testing.assert_array_equal(one.bias, batch["bias"][-1])
    np.testing.assert_allclose(one.ypr_deg, batch["ypr_deg"][-1], atol=1e-12)
    # A batch continues the state: two halves give the same result as one call.
    halves = sextant.Ahrs(ts)
    halves.update_batch(gyr[: n // 2], acc[: n // 2], mag[: n // 2])
    second = halves.update_batch(gyr[n // 2 : n], acc[n // 2 : n], mag[n // 2 : n])
    np.testing.assert_array_equal(second["quat"], batch["quat"][n // 2 :])


@pytest.mark.parametrize("trial", [TRIAL, "24_disturbed_tapping_A.csv"])
def test_more_accurate_than_vqf(shared, root, trial):
    """README's BROAD table: Sextant's real-time and offline errors are below VQF's."""
    gyr, acc, mag, ts, q_ref, movement = broad_trial(shared / "broad" / trial)
    config = root / "bench" / "broad" / "broad.toml"
    ahrs = sextant.Ahrs(ts, frame="enu", config=config)
    ours = broad_total_rmse_deg(ahrs.update_batch(gyr, acc, mag)["quat"], q_ref, movement)
    ours_off = broad_total_rmse_deg(ahrs.offline(gyr, acc, mag)["quat"], q_ref, movement)
    theirs = broad_total_rmse_deg(vqf.VQF(ts).updateBatch(gyr, acc, mag)["quat9D"], q_ref, movement)
    theirs_off = broad_total_rmse_deg(vqf.offlineVQF(gyr, acc, mag, ts)["quat9D"], q_ref, movement)
    assert ours < theirs and ours_off < theirs_off, (ours, theirs, ours_off, theirs_off)
    assert ours < 5.0


def test_parameters_and_errors():
    a = sextant.Ahrs(0.01, gyr_noise_rad_s_sqrt_hz=0.01, hard_iron_ut=[1, 2, 3])
    assert a.params["gyr_noise_rad_s_sqrt_hz"] == 0.01
    assert a.params["hard_iron_ut"] == [1.0, 2.0, 3.0]
    with pytest.raises(sextant.SextantError, match="unknown AHRS parameter `gyro_noise`"):
        sextant.Ahrs(0.01, gyro_noise=1.0)
    with pytest.raises(sextant.SextantError, match="dt = 0"):
        sextant.Ahrs(0.0)
    with pytest.raises(sextant.SextantError, match="gyr_noise_rad_s_sqrt_hz"):
        sextant.Ahrs(0.01, gyr_noise_rad_s_sqrt_hz=-1.0)
    with pytest.raises(sextant.SextantError, match=r"`acc` has 2 rows, `gyr` has 3"):
        a.update_batch(np.zeros((3, 3)), np.zeros((2, 3)))
    with pytest.raises(sextant.SextantError, match=r"expected an \(N, 3\)"):
        a.update_batch(np.zeros((3, 4)), np.zeros((3, 4)))
    # Integer and Fortran-ordered inputs are converted, not refused.
    r = a.update_batch(np.zeros((5, 3), dtype=int), np.asfortranarray(np.tile([0.0, 0.0, -9.81], (5, 1))))
    assert r["quat"].shape == (5, 4) and r["ypr_deg"].shape == (5, 3)


def test_batch_euler_equals_the_core_conversion(shared):
    """update_batch's vectorized Euler pass against the core's per-sample conversion
    (`quat2ypr`, Euler321::from_quat) on the NED quaternions of a whole trial, and near ±90°
    pitch (the nose straight up or down), where the core's gimbal-lock branch takes over."""
    gyr, acc, mag, ts, _, _ = broad_trial(shared / "broad" / TRIAL)
    r = sextant.Ahrs(ts).update_batch(gyr, acc, mag)
    ref = sextant.quat2ypr(r["quat"])
    diff = r["ypr_deg"] - ref
    diff[:, [0, 2]] = (diff[:, [0, 2]] + 180.0) % 360.0 - 180.0  # ±180° is one angle
    assert np.max(np.abs(diff)) < 1e-11 and np.ptp(ref[:, 0]) > 300
    n = 500
    t = np.arange(n) * 0.01
    for g in (9.81, -9.81):
        # The x axis along gravity while the sensor turns about it (about the vertical).
        gyr = np.tile([0.5, 0.0, 0.0], (n, 1))
        acc = np.tile([-g, 0.0, 0.0], (n, 1)) + 1e-3 * np.stack([0 * t, np.sin(3 * t), np.cos(2 * t)], 1)
        r = sextant.Ahrs(0.01, use_mag=False).update_batch(gyr, acc)
        ref = sextant.quat2ypr(r["quat"])
        assert np.all(np.abs(ref[50:, 1]) > 89.0) and np.mean(np.abs(ref[:, 1]) > 89.9) > 0.5
        same = np.all(np.abs(r["ypr_deg"] - ref) < 1e-9, axis=1)
        assert same.all(), r["ypr_deg"][~same][:3]
