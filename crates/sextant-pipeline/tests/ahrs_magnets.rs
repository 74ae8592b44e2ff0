//! Magnets in `sextant simulate` against the AHRS with online hard iron: a magnet carried
//! with the sensor (switched on mid-run) becomes a calibration, a magnet lying beside the path
//! is rejected. The references are the same simulated runs without the magnet (same seed, so
//! the IMU and magnetometer noise are identical) and the simulator's truth.

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3};
use sextant::earth::{Lla, LocalTangentPlane, Ned};
use sextant::fusion::ahrs::{run_batch, AhrsEstimate, AhrsSample};
use sextant_pipeline::ahrs::{load_params, Params, WmmSite};
use sextant_pipeline::progress::Silent;
use sextant_pipeline::simulate::{self, Plan};

const LAT_DEG: f64 = 40.0;
const LON_DEG: f64 = -105.0;
const ALT_M: f64 = 1600.0;
/// The carried magnet: 49 µT in the sensor frame, attached at 60 s.
const MAGNET_UT: [f64; 3] = [30.0, -25.0, 30.0];
const MAGNET_ON_S: f64 = 60.0;

/// Four rotation blocks (heading turns at 30 °/s at three pitch and bank attitudes, ≈ 100 s),
/// then a walk north at 1 m/s for 50 s: `[[segment]]` type, key and value.
const SEGMENTS: [(&str, &str, f64); 16] = [
    ("turn", "by_deg", 360.0),
    ("pitch", "pitch_deg", 30.0),
    ("turn", "by_deg", -360.0),
    ("pitch", "pitch_deg", 0.0),
    ("bank", "roll_deg", 40.0),
    ("turn", "by_deg", 360.0),
    ("bank", "roll_deg", 0.0),
    ("pitch", "pitch_deg", -30.0),
    ("turn", "by_deg", -360.0),
    ("pitch", "pitch_deg", 0.0),
    ("turn", "by_deg", 360.0),
    ("bank", "roll_deg", -40.0),
    ("turn", "by_deg", -360.0),
    ("bank", "roll_deg", 0.0),
    ("accelerate", "speed_m_s", 1.0),
    ("hold", "duration_s", 50.0),
];

fn segments_toml() -> String {
    SEGMENTS
        .iter()
        .map(|(kind, key, value)| {
            let extra = match *kind {
                "turn" => "rate_deg_s = 30.0\n",
                "accelerate" => "accel_m_s2 = 0.5\n",
                _ => "",
            };
            format!("[[segment]]\ntype = \"{kind}\"\n{key} = {value:?}\n{extra}")
        })
        .collect()
}

/// Writes the scenario with the extra magnetometer tables `magnets`, simulates it and returns
/// the AHRS inputs (IMU and magnetometer at 100 Hz) and the truth.
fn simulate(name: &str, magnets: &str) -> Run {
    let dir = std::env::temp_dir().join(format!(
        "sextant_ahrs_magnets_{}_{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("scenario.toml");
    let text = format!(
        "seed = 5\n[trajectory]\nstart_lat_deg = {LAT_DEG}\nstart_lon_deg = {LON_DEG}\n\
         start_alt_m = {ALT_M}\n[limits]\nmax_yaw_rate_deg_s = 30.0\nmax_yaw_accel_deg_s2 = 30.0\n\
         max_pitch_rate_deg_s = 20.0\nmax_pitch_accel_deg_s2 = 20.0\nmax_roll_rate_deg_s = 20.0\n\
         max_roll_accel_deg_s2 = 20.0\n[imu]\ngrade = \"industrial\"\nrate_hz = 100.0\n\
         [gnss]\nenabled = false\n[magnetometer]\nrate_hz = 100.0\nnoise_ut = 0.2\n{magnets}\n{}",
        segments_toml()
    );
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    let plan = Plan::load(&simulate::Config {
        scenario: Some(scenario),
        ..Default::default()
    })
    .unwrap();
    simulate::run(&plan, 1, &out, &Silent).unwrap();
    let read = |file: &str| -> Vec<Vec<f64>> {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (imu, mag, truth) = (read("imu.csv"), read("mag.csv"), read("truth.csv"));
    std::fs::remove_dir_all(&dir).unwrap();
    // The magnetometer (and truth) may have a row at t = 0 before the first IMU sample.
    let offset = mag
        .iter()
        .position(|r| (r[0] - imu[0][0]).abs() < 1e-9)
        .unwrap();
    let mag = &mag[offset..];
    assert_eq!(imu.len(), mag.len());
    let mut samples = Vec::new();
    let mut times = Vec::new();
    for (k, (i, m)) in imu.iter().zip(mag).enumerate() {
        assert!(
            (i[0] - m[0]).abs() < 1e-9,
            "row {k}: IMU at {} s, magnetometer at {} s",
            i[0],
            m[0]
        );
        samples.push(AhrsSample {
            gyr_rad_s: Vector3::new(i[1], i[2], i[3]),
            acc_m_s2: Some(Vector3::new(i[4], i[5], i[6])),
            mag_ut: Some(Vector3::new(m[1], m[2], m[3])),
            dt_s: if k == 0 { 0.0 } else { i[0] - imu[k - 1][0] },
        });
        times.push(i[0]);
    }
    // truth.csv rows at the IMU sample times.
    let first = truth
        .iter()
        .position(|r| (r[0] - times[0]).abs() < 1e-9)
        .unwrap();
    let speed_m_s = truth[first..]
        .iter()
        .take(times.len())
        .map(|r| Vector3::new(r[4], r[5], r[6]).norm())
        .collect();
    let truth: Vec<UnitQuaternion<f64>> = truth[first..]
        .iter()
        .zip(&times)
        .map(|(r, t)| {
            assert!((r[0] - t).abs() < 1e-9, "truth at {} s, IMU at {t} s", r[0]);
            UnitQuaternion::from_euler_angles(
                r[7].to_radians(),
                r[8].to_radians(),
                r[9].to_radians(),
            )
        })
        .collect();
    assert_eq!(truth.len(), samples.len());
    Run {
        times,
        samples,
        truth,
        speed_m_s,
    }
}

/// A simulated run as the AHRS sees it, with its truth.
struct Run {
    times: Vec<f64>,
    samples: Vec<AhrsSample>,
    truth: Vec<UnitQuaternion<f64>>,
    speed_m_s: Vec<f64>,
}

fn params() -> Params {
    let site = WmmSite {
        lat_deg: LAT_DEG,
        lon_deg: LON_DEG,
        height_m: ALT_M,
        year: 2026.0,
    };
    Params {
        mag_bias_sigma_init_ut: 150.0,
        ..load_params(None::<&Path>, None, Some(site)).unwrap()
    }
}

fn heading_error_deg(e: &AhrsEstimate, truth: &UnitQuaternion<f64>) -> f64 {
    (e.q_nb * truth.inverse())
        .euler_angles()
        .2
        .to_degrees()
        .abs()
}

/// RMS and maximum heading error over the samples from `from_s` on.
fn heading_errors(
    times: &[f64],
    est: &[AhrsEstimate],
    truth: &[UnitQuaternion<f64>],
    from_s: f64,
) -> (f64, f64) {
    let errors: Vec<f64> = (0..est.len())
        .filter(|&k| times[k] >= from_s)
        .map(|k| heading_error_deg(&est[k], &truth[k]))
        .collect();
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    (rms, errors.iter().cloned().fold(0.0, f64::max))
}

#[test]
fn carried_magnet_becomes_a_calibration_and_a_passed_magnet_is_rejected() {
    let clean = simulate("clean", "");
    let (times, truth) = (&clean.times, &clean.truth);
    let attached = format!(
        "[[magnetometer.attached]]\nstart_s = {MAGNET_ON_S}\nhard_iron_ut = [{}, {}, {}]\n",
        MAGNET_UT[0], MAGNET_UT[1], MAGNET_UT[2]
    );
    let carried = simulate("carried", &attached);
    // A 20 A·m² magnet (vertical moment) 0.5 m east of the walk, 25 m north of the start:
    // about 16 µT at the closest approach, above 5 µT for 1.6 s.
    let point = LocalTangentPlane::new(Lla::from_degrees(LAT_DEG, LON_DEG, ALT_M).unwrap())
        .ned_to_lla(&Ned(Vector3::new(25.0, 0.5, 0.0)))
        .unwrap();
    let dipole = format!(
        "[[magnetometer.dipole]]\nlat_deg = {:.12}\nlon_deg = {:.12}\nalt_m = {ALT_M}\nmoment_ned_a_m2 = [0.0, 0.0, 20.0]\n",
        point.lat_deg(),
        point.lon_deg()
    );
    let passed = simulate("passed", &dipole);

    let p = params();
    let without = run_batch(p, true, &clean.samples).unwrap();
    let with = run_batch(p, true, &carried.samples).unwrap();
    let beside = run_batch(p, true, &passed.samples).unwrap();
    let walk = clean.speed_m_s.iter().position(|&v| v > 0.5).unwrap();
    let walk_s = times[walk];
    let converged = with
        .iter()
        .zip(times)
        .position(|(e, &t)| t > MAGNET_ON_S + 6.0 && e.mag_bias_sigma_ut.max() < 2.0)
        .unwrap();
    let converged_s = times[converged];
    eprintln!("walk from {walk_s} s, hard iron σ < 2 µT from {converged_s} s");

    // The carried magnet: converged within 2 µT, and the heading after convergence (from
    // 120 s) within 1.5× of the run without it.
    let magnet = Vector3::from(MAGNET_UT);
    let last = with.last().unwrap();
    let err_ut = (last.mag_bias_ut - magnet).norm();
    assert!(
        err_ut < 2.0,
        "hard iron {:?} against {magnet:?}",
        last.mag_bias_ut
    );
    assert!(with.iter().any(|e| e.status.mag_bias_reset));
    let (rms_with, _) = heading_errors(times, &with, truth, converged_s);
    let (rms_without, _) = heading_errors(times, &without, truth, converged_s);
    assert!(
        rms_with <= 1.5 * rms_without,
        "heading RMS {rms_with:.3}° with the magnet, {rms_without:.3}° without"
    );

    // The passed magnet (during the walk): rejected, not learned.
    let before = beside[walk].mag_bias_ut;
    let moved_ut = beside[walk..]
        .iter()
        .map(|e| (e.mag_bias_ut - before).norm())
        .fold(0.0, f64::max);
    assert!(
        moved_ut < 3.0,
        "the hard-iron estimate moved by {moved_ut} µT"
    );
    assert!(!beside.iter().any(|e| e.status.mag_bias_reset));
    assert!(beside[walk..].iter().any(|e| e.status.mag_disturbed));
    let (_, max_beside) = heading_errors(times, &beside, truth, walk_s);
    let (_, max_without) = heading_errors(times, &without, truth, walk_s);
    assert!(
        max_beside <= max_without + 1.0,
        "heading error up to {max_beside:.2}° beside the magnet, {max_without:.2}° without"
    );
    eprintln!(
        "carried: hard iron error {err_ut:.3} µT, heading RMS {rms_with:.3}° (without {rms_without:.3}°); \
         passed: estimate moved {moved_ut:.3} µT, max heading error {max_beside:.3}° (without {max_without:.3}°)"
    );
}
