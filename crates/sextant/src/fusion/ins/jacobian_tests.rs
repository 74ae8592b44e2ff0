//! Numerical Jacobian checks of every measurement model and of the process model `F`
//! (central differences of the nonlinear models through the injection ⊕).

use super::aiding::{AidingParams, AidingStates};
use super::gating::Linearized;
use super::history::Snapshot;
use super::measurement::gnss::GnssMeasurement;
use super::measurement::{airspeed, baro, dvl, gnss, heading, magnetometer, nhc, odometer, zupt};
use super::params::{InsParams, StateLayout, ATT, BG};
use super::process::{system_matrix, transition, IntervalSums};
use super::state::NominalState;
use crate::earth::{Lla, Radii};
use crate::ins::{Compensation, ImuIncrement, InsState, Mechanization};
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};

const N: usize = 33;

fn layout() -> StateLayout {
    StateLayout::from_params(&InsParams {
        estimate_scale_factors: true,
        estimate_lever_arm: true,
        estimate_mounting: true,
        aiding: AidingParams {
            estimate_states: true,
            ..AidingParams::default()
        },
        ..InsParams::default()
    })
}

fn nominal() -> NominalState {
    let mut s = NominalState::new(
        0.0,
        Lla::from_degrees(47.4, 8.5, 420.0).unwrap(),
        Vector3::new(12.0, -7.0, 0.8),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 2.2),
        layout(),
    );
    s.gyro_bias_rad_s = Vector3::new(1e-4, -2e-4, 5e-5);
    s.accel_bias_m_s2 = Vector3::new(0.01, -0.02, 0.03);
    s.gyro_scale = Vector3::new(1e-3, -2e-3, 5e-4);
    s.accel_scale = Vector3::new(-1e-3, 2e-3, 1e-3);
    s.lever_arm_b_m = Vector3::new(1.2, -0.4, -1.5);
    s.mounting_rad = Vector3::new(0.01, -0.02, 0.03);
    s.aiding = AidingStates::from_array(&[3e-3, -2e-3, 1e-3, 2.5, -4.0, 1.5]);
    s
}

/// Measured (uncompensated) body rate for the tests.
fn omega_meas() -> Vector3<f64> {
    Vector3::new(0.05, -0.1, 0.3)
}

/// The snapshot of a state (compensated rate from the fixed measured rate).
fn snap(s: &NominalState) -> Snapshot {
    Snapshot {
        t_s: 0.0,
        lla: s.lla,
        v: s.v_ned_m_s,
        q_nb: s.q_nb,
        omega_ib_b: (omega_meas() - s.gyro_bias_rad_s)
            .component_div(&(Vector3::repeat(1.0) + s.gyro_scale)),
    }
}

/// Step sizes per block of 3; the aiding block (scale factors, wind, baro bias) last.
fn steps(sizes: [f64; 9]) -> SVector<f64, N> {
    let mut e = SVector::<f64, N>::zeros();
    for (b, s) in sizes.iter().enumerate() {
        for i in 0..3 {
            e[3 * b + i] = *s;
        }
    }
    for (i, s) in [1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2].iter().enumerate() {
        e[27 + i] = *s;
    }
    e
}

/// Checks the model's rows against central differences of its innovation.
fn check<const M: usize>(name: &str, model: &dyn Fn(&NominalState) -> Linearized<N, M>, tol: f64) {
    let x0 = nominal();
    let lin = model(&x0);
    let eps = steps([1.0, 0.01, 1e-4, 1e-5, 1e-3, 1e-4, 1e-4, 1e-3, 1e-4]);
    for j in 0..N {
        let mut d = SVector::<f64, N>::zeros();
        d[j] = eps[j];
        let yp = model(&x0.inject(&d)).y;
        let ym = model(&x0.inject(&(-d))).y;
        for i in 0..M {
            let num = (ym[i] - yp[i]) / (2.0 * eps[j]);
            let ana = lin.h[i][j];
            let scale = lin.h[i].amax().max(1e-12);
            assert!(
                (num - ana).abs() <= tol * scale,
                "{name}: row {i} column {j}: numerical {num:.6e} vs model {ana:.6e}"
            );
        }
    }
}

fn gnss_meas() -> GnssMeasurement {
    GnssMeasurement {
        t_s: 0.0,
        lat_rad: 47.4f64.to_radians() + 5e-7,
        lon_rad: 8.5f64.to_radians() - 4e-7,
        alt_m: 419.0,
        sigma_ned_m: Vector3::repeat(1.0),
        v_ned_m_s: Some(Vector3::new(11.5, -7.2, 0.7)),
        sigma_v_ned_m_s: Vector3::repeat(0.1),
    }
}

#[test]
fn measurement_jacobians_match_central_differences() {
    let l = layout();
    let m = gnss_meas();
    check::<3>(
        "gnss position",
        &|x| gnss::position(&l, &snap(x), &x.lever_arm_b_m, &m),
        1e-5,
    );
    let v = m.v_ned_m_s.unwrap();
    // The model neglects the (1 + s_g)⁻¹ factor of the bias compensation: 3e-3 relative.
    check::<3>(
        "gnss velocity",
        &|x| gnss::velocity(&l, &snap(x), &x.lever_arm_b_m, &v, &m.sigma_v_ned_m_s),
        3e-3,
    );
    let b = Vector3::new(0.4, 1.1, -0.2);
    check::<1>(
        "heading",
        &|x| heading::heading(&snap(x), &b, 1.0, 0.01),
        1e-5,
    );
    check::<1>("pitch", &|x| heading::pitch(&snap(x), &b, 0.1, 0.01), 1e-5);
    let mag = Vector3::new(20.0, -5.0, 40.0);
    // The magnetometer row is the field's azimuth model with the tilt columns dropped
    // (heading-only update): check the full model, then that only ψ_N, ψ_E differ.
    check::<1>(
        "magnetometer field azimuth",
        &|x| heading::heading(&snap(x), &mag, 0.05, 0.05),
        1e-5,
    );
    let full = heading::heading::<N>(&snap(&nominal()), &mag, 0.05, 0.05);
    let mag_row = magnetometer::mag_heading::<N>(&snap(&nominal()), &mag, 0.05, 0.05);
    assert_eq!(mag_row.y, full.y);
    for j in 0..N {
        let expected = if j == ATT || j == ATT + 1 {
            0.0
        } else {
            full.h[0][j]
        };
        assert_eq!(mag_row.h[0][j], expected, "magnetometer column {j}");
    }
    check::<2>(
        "nhc",
        &|x| nhc::nhc(&l, &snap(x), &x.mounting_rad, 0.1),
        2e-3,
    );
    check::<1>(
        "baro",
        &|x| baro::baro(&l, &snap(x), &x.aiding, 430.0, 1.0),
        1e-6,
    );
    let arm = Vector3::new(-1.0, 0.3, 0.6);
    check::<1>(
        "odometer",
        &|x| {
            let k = x.aiding.odometer_scale;
            odometer::odometer(&l, &snap(x), &x.mounting_rad, k, &arm, 14.0, 0.05)
        },
        2e-3,
    );
    check::<1>(
        "airspeed",
        &|x| airspeed::airspeed(&l, &snap(x), &x.aiding, 15.0, 0.3, 3.0).unwrap(),
        1e-5,
    );
    let c_db = *crate::attitude::Euler321::from_deg(2.0, -1.0, 0.5)
        .unwrap()
        .to_dcm()
        .matrix();
    let v_d = Vector3::new(13.0, -6.0, 1.0);
    check::<3>(
        "dvl",
        &|x| dvl::dvl(&l, &snap(x), &c_db, x.aiding.dvl_scale, &arm, &v_d, 0.02),
        3e-3,
    );
    check::<3>("zupt", &|x| zupt::zupt(&snap(x), 0.01), 1e-6);
    check::<3>(
        "zaru",
        &|x| zupt::zaru(&l, &snap(x), &snap(x).omega_ib_b, 1e-4),
        3e-3,
    );
}

/// Propagates a state with the mechanization over `k` steps of fixed raw IMU data (slow
/// rotation: `F` is averaged over the interval, exact only while `C_nb` changes little),
/// compensating with the state's own sensor errors; returns the end state and the interval
/// sums of the compensated increments.
fn fly(x: &NominalState, k: usize, dt: f64) -> (NominalState, IntervalSums) {
    let mut mech = Mechanization::new(Compensation::Precompensated);
    let mut ins = InsState {
        lla: x.lla,
        v_ned_m_s: x.v_ned_m_s,
        q_nb: x.q_nb,
    };
    let mut sums = IntervalSums::zero();
    let f_meas = Vector3::new(1.5, 0.8, -9.6);
    for _ in 0..k {
        let one = Vector3::repeat(1.0);
        let dth = (Vector3::new(0.005, -0.01, 0.02) * dt - x.gyro_bias_rad_s * dt)
            .component_div(&(one + x.gyro_scale));
        let dv = (f_meas * dt - x.accel_bias_m_s2 * dt).component_div(&(one + x.accel_scale));
        let c = ins.q_nb.to_rotation_matrix().into_inner();
        sums.add(&c, &dth, &dv, dt, true);
        mech.step(
            &mut ins,
            &ImuIncrement {
                dt_s: dt,
                delta_theta_b_rad: dth,
                delta_v_b_m_s: dv,
            },
        )
        .unwrap();
    }
    let mut out = *x;
    out.lla = ins.lla;
    out.v_ned_m_s = ins.v_ned_m_s;
    out.q_nb = ins.q_nb;
    (out, sums)
}

/// `a ⊖ b` for the navigation blocks (position NED m, velocity, ψ).
fn nav_diff(a: &NominalState, b: &NominalState) -> SVector<f64, 9> {
    let r = Radii::at(&b.lla);
    let h = b.lla.alt_m();
    let dr = Vector3::new(
        (a.lla.lat_rad() - b.lla.lat_rad()) * (r.meridian_m + h),
        (a.lla.lon_rad() - b.lla.lon_rad()) * (r.transverse_m + h) * b.lla.lat_rad().cos(),
        -(a.lla.alt_m() - h),
    );
    let dv = a.v_ned_m_s - b.v_ned_m_s;
    let psi = (a.q_nb * b.q_nb.inverse()).scaled_axis();
    SVector::<f64, 9>::from_iterator(dr.iter().chain(dv.iter()).chain(psi.iter()).copied())
}

#[test]
fn transition_matrix_matches_the_mechanization() {
    let l = layout();
    let x0 = nominal();
    // Fine steps: the mechanization's velocity update uses the attitude at the start of each
    // step, a lag of dt/T relative to the continuous-time F.
    let (k, dt) = (2000, 1e-4);
    let (x1, sums) = fly(&x0, k, dt);
    let f: SMatrix<f64, N, N> =
        system_matrix(&l, (300.0, 300.0, 3600.0), &x1.lla, &x1.v_ned_m_s, &sums);
    // Φ = exp(FT) (many small second-order steps): checks F, not the truncation of the
    // filter's single-step Φ ≈ I + FT + ½(FT)².
    let m = 64;
    let phi_m = transition(&f, k as f64 * dt / m as f64);
    let mut phi = SMatrix::<f64, N, N>::identity();
    for _ in 0..m {
        phi = phi_m * phi;
    }
    // Large enough steps for the sensor errors that the position differences are well above
    // the rounding of latitude and longitude (1e-16 rad ≈ 1e-9 m).
    let eps = steps([1.0, 0.01, 1e-4, 1e-3, 1e-2, 1e-2, 1e-2, 1e-3, 1e-4]);
    for j in 0..N {
        let mut d = SVector::<f64, N>::zeros();
        d[j] = eps[j];
        let (xp, _) = fly(&x0.inject(&d), k, dt);
        let (xm, _) = fly(&x0.inject(&(-d)), k, dt);
        let num = (nav_diff(&xp, &x1) - nav_diff(&xm, &x1)) / (2.0 * eps[j]);
        let model = phi.fixed_view::<9, 1>(0, j).into_owned();
        let err = (num - model).norm();
        let scale = model.norm().max(if j >= BG { 1e-9 } else { 1e-6 });
        // 3e-3: F neglects the (1 + s)⁻¹ factor of the bias compensation (s ≈ 2e-3 here).
        assert!(
            err <= 3e-3 * scale,
            "column {j}: numerical {num:?} vs Φ {model:?}"
        );
    }
}
