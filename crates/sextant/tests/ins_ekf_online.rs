//! Online estimation of the optional states on a simulated drive: the GNSS antenna lever arm
//! (horizontal components from GNSS position and velocity through turns; the vertical one is
//! indistinguishable from a height offset on level roads and must stay uncertain) and the IMU-to-vehicle mounting angles
//! (pitch and yaw, through the non-holonomic constraint; roll about the direction of travel
//! is not observable that way).

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{UnitQuaternion, Vector3};
use sextant::earth::Radii;
use sextant::fusion::ins::GnssIns;
use sextant::ins::ImuIncrement;
use sextant::sim::rng::SimRng;

const RATE_HZ: f64 = 50.0;

#[test]
fn the_gnss_lever_arm_is_estimated_online() {
    let truth = truth(start(25.0), &drive_segments(10.0, 150.0), RATE_HZ);
    let lever = Vector3::new(1.0, -0.5, -1.2);
    let mut p = params();
    p.estimate_lever_arm = true;
    p.lever_arm_sigma_m = 1.0;
    let mut f = GnssIns::<18>::new(p).unwrap();
    let noise = ImuNoise::mid_grade();
    let mut rng = SimRng::stream(21, 1);
    for (k, s) in truth.iter().enumerate().skip(1) {
        f.imu(s.t_s, &noise.corrupt(&s.inc, &mut rng)).unwrap();
        f.magnetometer(s.t_s, &mag(s, &mut rng));
        if k % 10 != 0 {
            continue;
        }
        // The antenna: r + C_nb l, v + C_nb (ω × l).
        let mut m = fix(s, &Vector3::new(0.5, 0.5, 0.8), 0.02, &mut rng);
        let d = s.q_nb * lever;
        let r = Radii::at(&s.lla);
        let h = s.lla.alt_m();
        m.lat_rad += d.x / (r.meridian_m + h);
        m.lon_rad += d.y / ((r.transverse_m + h) * s.lla.lat_rad().cos());
        m.alt_m -= d.z;
        let w = s.inc.delta_theta_b_rad / s.inc.dt_s;
        m.v_ned_m_s = m.v_ned_m_s.map(|v| v + s.q_nb * w.cross(&lever));
        f.gnss(&m);
    }
    let est = f.solution().state.lever_arm_b_m;
    let l = f.layout().lever_arm.unwrap();
    let sigma_z = f.covariance()[(l + 2, l + 2)].sqrt();
    println!("lever arm estimate {est:?} (truth {lever:?}), σ_z {sigma_z:.2} m");
    assert!(
        (est.x - lever.x).abs() < 0.15 && (est.y - lever.y).abs() < 0.15,
        "{est:?}"
    );
    assert!(
        sigma_z > 0.5,
        "the vertical lever arm is not observable here: σ {sigma_z}"
    );
    assert!((est.z - lever.z).abs() < 3.0 * sigma_z);
}

#[test]
fn the_mounting_pitch_and_yaw_are_estimated_through_the_nhc() {
    let truth = truth(start(-40.0), &drive_segments(10.0, 150.0), RATE_HZ);
    // The IMU sits rotated by a in the vehicle: sensor = R vehicle, R = exp([a×]).
    let a = Vector3::new(0.0, 1.5f64.to_radians(), -2.5f64.to_radians());
    let r = UnitQuaternion::from_scaled_axis(a)
        .to_rotation_matrix()
        .into_inner();
    let mut p = params();
    p.estimate_mounting = true;
    p.nhc_enabled = true;
    p.mounting_sigma_deg = 5.0;
    let mut f = GnssIns::<18>::new(p).unwrap();
    let noise = ImuNoise::mid_grade();
    let mut rng = SimRng::stream(22, 1);
    for (k, s) in truth.iter().enumerate().skip(1) {
        let inc = noise.corrupt(&s.inc, &mut rng);
        let inc = ImuIncrement {
            dt_s: inc.dt_s,
            delta_theta_b_rad: r * inc.delta_theta_b_rad,
            delta_v_b_m_s: r * inc.delta_v_b_m_s,
        };
        f.imu(s.t_s, &inc).unwrap();
        f.magnetometer(s.t_s, &(r * mag(s, &mut rng)));
        if k % 10 == 0 {
            f.gnss(&fix(s, &Vector3::new(2.0, 2.0, 3.0), 0.05, &mut rng));
        }
    }
    // The filter folds the estimated residual into its mounting rotation (the body frame it
    // navigates is the vehicle's): the mounting it reports is R as roll, pitch, yaw, which for
    // these small angles is −a (`R1 R2 R3 ≈ I − [(φ, θ, ψ)×]`, R ≈ I + [a×]).
    let m = f.mounting();
    println!(
        "mounting estimate {:?}° (truth {:?}°)",
        m.rpy_deg,
        a.map(f64::to_degrees)
    );
    let want = -a.map(f64::to_degrees);
    assert!((m.rpy_deg[1] - want.y).abs() < 0.3, "pitch {m:?}");
    assert!((m.rpy_deg[2] - want.z).abs() < 0.3, "yaw {m:?}");
}
