//! Optional calibration terms on synthetic static intervals with known values:
//! gyro g-sensitivity, gyro and accelerometer bias temperature polynomials, plus the errors
//! that name the missing motion.

use nalgebra::{Matrix3, Vector3};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, Normal};
use sextant::sensors::gyro_static::{fit_gyro_static, GyroStaticOptions};
use sextant::sensors::imu_calibration::{
    calibrate_accel, calibrate_accel_temperature, AccelModel, ImuCalError, StaticInterval,
};

const G: f64 = 9.80665;

/// 24 static directions of the specific force spread over the sphere (golden spiral).
fn directions(n: usize) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let az = k as f64 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            Vector3::new(r * az.cos(), r * az.sin(), z)
        })
        .collect()
}

fn true_g() -> Matrix3<f64> {
    // rad/s per m/s²: ~0.01–0.05 °/s/g diagonal, smaller cross terms.
    Matrix3::new(
        8e-5, -1.5e-5, 2e-5, //
        1e-5, 6e-5, -3e-5, //
        -2.5e-5, 4e-6, 9e-5,
    )
}

const B0: [f64; 3] = [1.2e-3, -8e-4, 4e-4];
const C1: [f64; 3] = [2e-5, -1e-5, 5e-6]; // rad/s per °C
const C2: [f64; 3] = [-3e-7, 2e-7, 1e-7]; // rad/s per °C²

/// Intervals of 50 samples every 100, temperature `temp(i)` (a per-sample array with NaN
/// between the intervals), gyro means from the model plus 2e-7 rad/s noise. Raw accelerometer
/// means = calibrated + bias (scale 1).
fn record(dirs: &[Vector3<f64>], temp: impl Fn(usize) -> f64) -> (Vec<StaticInterval>, Vec<f64>) {
    let mut rng = StdRng::seed_from_u64(7);
    let noise = Normal::new(0.0, 2e-7).unwrap();
    let acc_bias = Vector3::new(0.03, -0.02, 0.05);
    let mut temps = vec![f64::NAN; 100 * dirs.len()];
    let intervals = dirs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let f = d * G;
            let t = temp(i);
            temps[100 * i..100 * i + 50].iter_mut().for_each(|x| *x = t);
            let dt = t - 32.25; // the mean of the temperatures
            let w = Vector3::from(B0)
                + true_g() * f
                + Vector3::from(C1) * dt
                + Vector3::from(C2) * dt * dt
                + Vector3::from_fn(|_, _| noise.sample(&mut rng));
            StaticInterval {
                start: 100 * i,
                end: 100 * i + 50,
                mean_accel: f + acc_bias,
                mean_gyro: w,
            }
        })
        .collect();
    (intervals, temps)
}

#[test]
fn recovers_g_sensitivity_and_temperature_polynomial() {
    let dirs = directions(24);
    // Temperatures 15 … 49.5 °C in a shuffled order: a ramp would be collinear with f_z of
    // the spiral (which is linear in the index), a real confounding the fit would report.
    let (intervals, temps) = record(&dirs, |i| 15.0 + 1.5 * ((7 * i) % 24) as f64);
    let means: Vec<_> = intervals.iter().map(|iv| iv.mean_accel).collect();
    let accel = calibrate_accel(&means, G, AccelModel::ScaleBias).unwrap();
    let opts = GyroStaticOptions {
        g_sensitivity: true,
        temperature_order: 2,
    };
    let m = fit_gyro_static(&intervals, &accel, Some(&temps), opts).unwrap();
    let g = m.g_sensitivity.unwrap();
    let g_sigma = m.g_sensitivity_sigma.unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let err = (g[(i, j)] - true_g()[(i, j)]).abs();
            // 2e-7 rad/s noise over 24 intervals at 1 g: G to ~1e-8 rad/s per m/s².
            assert!(
                err < 1e-7,
                "G[{i},{j}] = {} vs {}",
                g[(i, j)],
                true_g()[(i, j)]
            );
            assert!(err < 5.0 * g_sigma[(i, j)] + 1e-12, "σ consistent");
        }
    }
    let tp = m.temperature.as_ref().unwrap();
    assert!((tp.reference_c - 32.25).abs() < 1e-12);
    for k in 0..3 {
        assert!((m.bias_rad_s[k] - B0[k]).abs() < 3e-7, "b0 {k}");
        assert!((tp.coefficients[0][k] - C1[k]).abs() < 5e-8, "c1 {k}");
        assert!((tp.coefficients[1][k] - C2[k]).abs() < 5e-9, "c2 {k}");
    }
    assert!(m.residual_rms_rad_s < 4e-7 && m.residual_rms_rad_s > 1e-7);
    // The modelled output reproduces an interval's mean to the noise level.
    let f0 = accel.apply(&intervals[3].mean_accel);
    let pred = m.bias_at(&f0, 15.0 + 1.5 * 21.0);
    assert!((pred - intervals[3].mean_gyro).norm() < 2e-6);
}

#[test]
fn bias_only_without_g_sensitivity_and_temperature() {
    let dirs = directions(12);
    let (intervals, _) = record(&dirs, |_| 32.25);
    let means: Vec<_> = intervals.iter().map(|iv| iv.mean_accel).collect();
    let accel = calibrate_accel(&means, G, AccelModel::ScaleBias).unwrap();
    let opts = GyroStaticOptions {
        g_sensitivity: false,
        temperature_order: 0,
    };
    let m = fit_gyro_static(&intervals, &accel, None, opts).unwrap();
    assert!(m.g_sensitivity.is_none() && m.temperature.is_none());
    // Without G in the model the bias absorbs the mean of G f over the orientations.
    let mean_gf: Vector3<f64> = intervals
        .iter()
        .map(|iv| true_g() * accel.apply(&iv.mean_accel))
        .sum::<Vector3<f64>>()
        / 12.0;
    assert!((m.bias_rad_s - Vector3::from(B0) - mean_gf).norm() < 3e-7);
}

#[test]
fn missing_motion_is_named() {
    // All specific-force directions on a cone about z (constant f_z): G's z column is
    // confounded with the bias.
    let cone: Vec<Vector3<f64>> = (0..12)
        .map(|k| {
            let az = k as f64 * std::f64::consts::PI / 6.0;
            Vector3::new(0.6 * az.cos(), 0.6 * az.sin(), 0.8)
        })
        .collect();
    let (intervals, temps) = record(&cone, |i| 15.0 + 1.5 * i as f64);
    let means: Vec<_> = directions(12).iter().map(|d| d * G).collect();
    let accel = calibrate_accel(&means, G, AccelModel::ScaleBias).unwrap();
    let with_g = GyroStaticOptions {
        g_sensitivity: true,
        temperature_order: 0,
    };
    let err = fit_gyro_static(&intervals, &accel, None, with_g).unwrap_err();
    assert!(matches!(err, ImuCalError::Undetermined(_)), "{err}");
    assert!(err.to_string().contains("span 3D"), "{err}");
    // Constant temperature: no polynomial.
    let dirs = directions(12);
    let (intervals, temps_const) = record(&dirs, |_| 25.0);
    let temp1 = GyroStaticOptions {
        g_sensitivity: false,
        temperature_order: 1,
    };
    let err = fit_gyro_static(&intervals, &accel, Some(&temps_const), temp1).unwrap_err();
    assert!(
        err.to_string().contains("temperatures do not vary"),
        "{err}"
    );
    // A polynomial needs temperatures; too few intervals for the unknowns.
    assert!(fit_gyro_static(&intervals, &accel, None, temp1).is_err());
    let full = GyroStaticOptions {
        g_sensitivity: true,
        temperature_order: 2,
    };
    let err = fit_gyro_static(&intervals[..6], &accel, Some(&temps), full).unwrap_err();
    assert!(
        matches!(err, ImuCalError::TooFewPositions { needed: 7, .. }),
        "{err}"
    );
}

#[test]
fn accelerometer_bias_temperature_polynomial_is_recovered() {
    // Lower-triangular T, bias b0 and a linear + quadratic bias drift with temperature over 24
    // static intervals at 15 … 49.5 °C (shuffled), 1e-5 m/s² noise on the interval means.
    let t_true = Matrix3::new(
        1.001, 0.0, 0.0, 0.8e-3, 0.9985, 0.0, -0.6e-3, 1.2e-3, 1.0012,
    );
    let b0 = Vector3::new(0.05, -0.03, 0.08);
    let c1 = Vector3::new(2e-4, -1e-4, 3e-4); // m/s² per °C
    let c2 = Vector3::new(-4e-6, 3e-6, 2e-6); // m/s² per °C²
    let mut rng = StdRng::seed_from_u64(11);
    let noise = Normal::new(0.0, 1e-5).unwrap();
    let t_inv = t_true.try_inverse().unwrap();
    let mut temps = vec![f64::NAN; 2400];
    let intervals: Vec<StaticInterval> = directions(24)
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let temp = 15.0 + 1.5 * ((7 * i) % 24) as f64;
            temps[100 * i..100 * i + 50]
                .iter_mut()
                .for_each(|x| *x = temp);
            let dt = temp - 32.25;
            let raw = t_inv * (d * G) + b0 + c1 * dt + c2 * dt * dt;
            StaticInterval {
                start: 100 * i,
                end: 100 * i + 50,
                mean_accel: raw + Vector3::from_fn(|_, _| noise.sample(&mut rng)),
                mean_gyro: Vector3::zeros(),
            }
        })
        .collect();
    let model = AccelModel::ScaleMisalignmentBias;
    let cal = calibrate_accel_temperature(&intervals, &temps, G, model, 2).unwrap();
    let tp = cal.temperature.as_ref().unwrap();
    assert!((tp.reference_c - 32.25).abs() < 1e-12);
    assert!((cal.bias_m_s2 - b0).abs().max() < 3e-5, "{}", cal.bias_m_s2);
    assert!(
        (tp.coefficients[0] - c1).abs().max() < 2e-6,
        "{}",
        tp.coefficients[0]
    );
    assert!(
        (tp.coefficients[1] - c2).abs().max() < 2e-7,
        "{}",
        tp.coefficients[1]
    );
    for k in 0..3 {
        let err_ppm = (cal.scale_factors[k] - t_true[(k, k)]).abs() * 1e6;
        assert!(err_ppm < 10.0, "scale {k}: {err_ppm} ppm");
        assert!((tp.coefficients[0][k] - c1[k]).abs() < 5.0 * tp.sigma[0][k] + 1e-12);
    }
    // Applied at each interval's temperature, every mean maps onto |f| = g.
    for (i, iv) in intervals.iter().enumerate() {
        let temp = 15.0 + 1.5 * ((7 * i) % 24) as f64;
        assert!((cal.apply_at(&iv.mean_accel, temp).norm() - G).abs() < 5e-5);
    }
    // Without the polynomial the same data fit far worse.
    let means: Vec<_> = intervals.iter().map(|iv| iv.mean_accel).collect();
    let plain = calibrate_accel(&means, G, model).unwrap();
    assert!(plain.residual_rms_m_s2 > 20.0 * cal.residual_rms_m_s2);
    // Constant temperature: the polynomial is undetermined, and the error says so.
    let flat = vec![25.0; 2400];
    let err = calibrate_accel_temperature(&intervals, &flat, G, model, 1).unwrap_err();
    assert!(
        err.to_string().contains("temperatures do not vary"),
        "{err}"
    );
    // Too few intervals for 9 + 3·2 unknowns.
    let err = calibrate_accel_temperature(&intervals[..14], &temps, G, model, 2).unwrap_err();
    assert!(
        matches!(err, ImuCalError::TooFewPositions { needed: 15, .. }),
        "{err}"
    );
}
