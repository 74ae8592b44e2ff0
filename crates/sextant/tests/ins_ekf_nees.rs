//! Filter consistency: over 50 Monte Carlo runs of a short simulated drive (noisy IMU with
//! random turn-on biases drawn from the filter's prior, GNSS position and velocity, random
//! initial error drawn from P0), the average normalized estimation error squared of position,
//! velocity and attitude stays inside its two-sided 95 % χ² bounds (Bar-Shalom, Li &
//! Kirubarajan 2001, section 5.4).

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use sextant::fusion::ins::{GnssIns15, MagnetometerUse, NominalState, StateLayout, ATT, POS, VEL};
use sextant::sim::rng::SimRng;
use sextant::stats::chi_square_quantile;

const RUNS: usize = 50;
const RATE_HZ: f64 = 25.0;
const GNSS_EVERY: usize = 5;

fn block_nees(p: &nalgebra::SMatrix<f64, 15, 15>, i: usize, e: &Vector3<f64>) -> f64 {
    let b: Matrix3<f64> = p.fixed_view::<3, 3>(i, i).into_owned();
    e.dot(&b.cholesky().unwrap().solve(e))
}

#[test]
fn nees_of_position_velocity_and_attitude_is_inside_the_95_percent_bounds() {
    let truth = truth(start(20.0), &drive_segments(0.0, 20.0)[1..], RATE_HZ);
    let mut p = params();
    p.magnetometer = MagnetometerUse::Off;
    p.initial_pos_sigma_m = 2.0;
    p.initial_vel_sigma_m_s = 0.1;
    p.initial_tilt_sigma_deg = 0.2;
    p.initial_yaw_sigma_deg = 1.0;
    p.covariance_interval_s = 0.2;
    let layout = StateLayout::from_params(&p);
    let s0 = truth[0];
    // Sample times (every GNSS epoch after 5 s) and the summed NEES of each block there.
    let mut sums: Vec<[f64; 3]> = vec![];
    for run in 0..RUNS {
        let mut rng = SimRng::stream(1000 + run as u64, 2);
        let dr = rng.normal3(&Vector3::repeat(p.initial_pos_sigma_m));
        let dv = rng.normal3(&Vector3::repeat(p.initial_vel_sigma_m_s));
        let t = p.initial_tilt_sigma_deg.to_radians();
        let psi = rng.normal3(&Vector3::new(t, t, p.initial_yaw_sigma_deg.to_radians()));
        // The filter starts at truth ⊖ error: NED displacement −dr, velocity −dv, attitude exp(−ψ) q.
        let mut init = NominalState::new(
            0.0,
            s0.lla,
            s0.v - dv,
            UnitQuaternion::from_scaled_axis(-psi) * s0.q_nb,
            layout,
        );
        init = init.inject(&{
            let mut d = nalgebra::SVector::<f64, 15>::zeros();
            d.fixed_rows_mut::<3>(POS).copy_from(&(-dr));
            d
        });
        let mut pr = p;
        pr.initial_state = Some(init);
        let mut f = GnssIns15::new(pr).unwrap();
        let mut noise = ImuNoise::mid_grade();
        noise.gyro_bias_rad_s = rng.normal3(&Vector3::repeat(
            p.gyro_bias_init_deg_per_hr.to_radians() / 3600.0,
        ));
        noise.accel_bias_m_s2 = rng.normal3(&Vector3::repeat(p.accel_bias_init_mg * 9.80665e-3));
        let mut k_sample = 0;
        for (k, s) in truth.iter().enumerate() {
            f.imu(s.t_s.max(1e-3), &noise.corrupt(&s.inc, &mut rng))
                .unwrap();
            if k % GNSS_EVERY != 0 || k == 0 {
                continue;
            }
            f.gnss(&fix(s, &Vector3::new(2.0, 2.0, 3.0), 0.05, &mut rng));
            if s.t_s < 5.0 {
                continue;
            }
            let sol = f.solution();
            let (er, ev, ea) = error(&sol, s);
            let cov = f.covariance();
            let n = [
                block_nees(cov, POS, &er),
                block_nees(cov, VEL, &ev),
                block_nees(cov, ATT, &ea),
            ];
            if run == 0 {
                sums.push(n);
            } else {
                for b in 0..3 {
                    sums[k_sample][b] += n[b];
                }
            }
            k_sample += 1;
        }
    }
    let dof = 3.0 * RUNS as f64;
    let lo = chi_square_quantile(0.025, dof).unwrap() / RUNS as f64;
    let hi = chi_square_quantile(0.975, dof).unwrap() / RUNS as f64;
    for (b, name) in ["position", "velocity", "attitude"].iter().enumerate() {
        let avg: Vec<f64> = sums.iter().map(|s| s[b] / RUNS as f64).collect();
        let inside =
            avg.iter().filter(|a| (lo..=hi).contains(*a)).count() as f64 / avg.len() as f64;
        let mean = avg.iter().sum::<f64>() / avg.len() as f64;
        println!("{name}: mean NEES {mean:.2} (3 expected), {:.0} % of {} epochs inside [{lo:.2}, {hi:.2}]", inside * 100.0, avg.len());
        assert!(inside >= 0.85, "{name}: only {inside} inside");
        assert!((lo..=hi).contains(&mean), "{name}: mean {mean}");
    }
}
