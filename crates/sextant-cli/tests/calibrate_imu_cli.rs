//! `sextant calibrate imu --json` end to end: a synthetic 12-position tumble, written as a
//! sensor CSV with known accelerometer scale-factor errors and biases (the reference values
//! below, put into the raw samples as `raw = T⁻¹ f + b`, primer eq. 3.1), is calibrated by the
//! binary. The JSON summary names the 12 static intervals, skips no rows, gives back the put-in
//! scale-factor errors and biases, and its `calibration` is the TOML file it wrote.

mod common;

use common::{arg as s, json_of};

/// Standard gravity used by the command's default `--gravity-m-s2`, m/s².
const G_M_S2: f64 = 9.80665;
/// Sample rate of the tumble, Hz.
const RATE_HZ: f64 = 200.0;
/// The scale-factor errors put in, ppm (the diagonal of T − I, no misalignment).
const SCALE_ERROR_PPM: [f64; 3] = [500.0, -300.0, 200.0];
/// The accelerometer biases put in, m/s².
const ACCEL_BIAS_M_S2: [f64; 3] = [0.05, -0.03, 0.08];
/// The gyro bias put in, rad/s.
const GYRO_BIAS_RAD_S: [f64; 3] = [2e-3, -1e-3, 5e-4];

/// Twelve orientations of gravity in the sensor frame: the six axes both ways and six
/// diagonals, in an order where no two neighbours are opposite (the rotation between them
/// passes through neither zero nor an undefined axis).
fn directions() -> Vec<[f64; 3]> {
    let r = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, -1.0],
        [r, r, 0.0],
        [r, 0.0, r],
        [0.0, r, r],
        [-r, r, 0.0],
        [-r, 0.0, r],
        [0.0, -r, r],
    ]
}

/// A deterministic noise sample of about `sigma` (a hash of the sample and axis mapped to
/// ±√3 σ, uniform): repeatable without a random-number crate.
fn noise(k: u64, axis: u64, sigma: f64) -> f64 {
    let mut x = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ axis.wrapping_mul(0xD1B5_4A32_D192_ED03);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 29;
    let u = (x >> 11) as f64 / (1u64 << 53) as f64;
    (2.0 * u - 1.0) * 3f64.sqrt() * sigma
}

/// The tumble as a sensor CSV: 10 s static in each orientation, 2 s of rotation between them.
fn tumble_csv() -> String {
    let mut out =
        String::from("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n");
    let dirs = directions();
    let mut k = 0u64;
    let mut push = |f: [f64; 3], w: [f64; 3], out: &mut String| {
        let t = k as f64 / RATE_HZ;
        let gyr: Vec<f64> = (0..3)
            .map(|i| w[i] + GYRO_BIAS_RAD_S[i] + noise(k, i as u64, 1e-3))
            .collect();
        let acc: Vec<f64> = (0..3)
            .map(|i| {
                f[i] / (1.0 + SCALE_ERROR_PPM[i] * 1e-6)
                    + ACCEL_BIAS_M_S2[i]
                    + noise(k, 3 + i as u64, 1e-3)
            })
            .collect();
        out.push_str(&format!(
            "{t:.3},{:.7},{:.7},{:.7},{:.7},{:.7},{:.7}\n",
            gyr[0], gyr[1], gyr[2], acc[0], acc[1], acc[2]
        ));
        k += 1;
    };
    let (still, turn) = ((10.0 * RATE_HZ) as usize, (2.0 * RATE_HZ) as usize);
    for (i, d) in dirs.iter().enumerate() {
        for _ in 0..still {
            push(d.map(|x| x * G_M_S2), [0.0; 3], &mut out);
        }
        let Some(next) = dirs.get(i + 1) else { break };
        for j in 0..turn {
            let s = j as f64 / turn as f64;
            let mix: Vec<f64> = (0..3).map(|a| d[a] * (1.0 - s) + next[a] * s).collect();
            let n = mix.iter().map(|x| x * x).sum::<f64>().sqrt();
            push(
                [0, 1, 2].map(|a| mix[a] / n * G_M_S2),
                [0.8, 0.0, 0.0],
                &mut out,
            );
        }
    }
    out
}

#[test]
fn calibrate_imu_json_gives_back_the_tumbles_scale_factors_and_biases() {
    let dir = common::scratch("calibrate_imu_cli", "json");
    let (input, toml) = (dir.join("tumble.csv"), dir.join("imu-cal.toml"));
    std::fs::write(&input, tumble_csv()).unwrap();
    let v = json_of(&["calibrate", "imu", s(&input), "-o", s(&toml), "--json"]);
    assert_eq!(v["static_intervals"], 12, "{v:#}");
    assert_eq!(v["output"], s(&toml));
    assert_eq!(v["skipped_rows"]["input"]["count"], 0, "{v:#}");
    let accel = &v["calibration"]["accel"];
    assert_eq!(accel["n_orientations"], 12, "{v:#}");
    for axis in 0..3 {
        let ppm = accel["scale_factor_error_ppm"][axis].as_f64().unwrap();
        assert!(
            (ppm - SCALE_ERROR_PPM[axis]).abs() < 20.0,
            "axis {axis}: {ppm} ppm, put in {}",
            SCALE_ERROR_PPM[axis]
        );
        let bias = accel["bias_m_s2"][axis].as_f64().unwrap();
        assert!(
            (bias - ACCEL_BIAS_M_S2[axis]).abs() < 1e-3,
            "axis {axis}: bias {bias} m/s², put in {}",
            ACCEL_BIAS_M_S2[axis]
        );
        let gyro = v["calibration"]["gyro"]["bias_rad_s"][axis]
            .as_f64()
            .unwrap();
        assert!(
            (gyro - GYRO_BIAS_RAD_S[axis]).abs() < 1e-4,
            "axis {axis}: gyro bias {gyro} rad/s, put in {}",
            GYRO_BIAS_RAD_S[axis]
        );
    }
    // The JSON's calibration is the file written, value for value.
    let written: serde_json::Value =
        toml::from_str(&std::fs::read_to_string(&toml).unwrap()).expect("the written TOML");
    assert_eq!(written, v["calibration"]);
}
