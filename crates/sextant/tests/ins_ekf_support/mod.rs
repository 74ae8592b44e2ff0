//! Shared scenario machinery of the GNSS/INS filter tests: a truth trajectory from the
//! simulator (exact increments), a noisy IMU with constant biases, GNSS fixes, a magnetometer
//! in a fixed field, and the filter's error-state convention for comparing with the truth.
#![allow(dead_code)]

use nalgebra::{UnitQuaternion, Vector3};
use sextant::earth::{Lla, Radii};
use sextant::fusion::ins::{GnssIns15, GnssMeasurement, InsParams, Solution};
use sextant::ins::ImuIncrement;
use sextant::sim::rng::SimRng;
use sextant::sim::trajectory::segments::{Limits, Segment, SegmentProfile, SegmentStart, TurnRate};
use sextant::sim::truth::{TruthConfig, TruthGenerator};

/// One truth sample with the exact increments of the interval ending at it.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub t_s: f64,
    pub lla: Lla,
    pub v: Vector3<f64>,
    pub q_nb: UnitQuaternion<f64>,
    pub inc: ImuIncrement,
}

/// The truth at `rate_hz` for a segment list from `start`.
pub fn truth(start: SegmentStart, segments: &[Segment], rate_hz: f64) -> Vec<Sample> {
    let profile = SegmentProfile::new(start, segments, Limits::default()).unwrap();
    let mut gen = TruthGenerator::new(&profile, TruthConfig::at_rate(rate_hz)).unwrap();
    let s0 = *gen.current();
    let mut out = vec![Sample {
        t_s: s0.t_s,
        lla: s0.lla,
        v: s0.v_ned,
        q_nb: s0.q_nb,
        inc: ImuIncrement {
            dt_s: 1.0 / rate_hz,
            delta_theta_b_rad: Vector3::zeros(),
            delta_v_b_m_s: Vector3::zeros(),
        },
    }];
    while let Some(step) = gen.step().unwrap() {
        out.push(Sample {
            t_s: step.state.t_s,
            lla: step.state.lla,
            v: step.state.v_ned,
            q_nb: step.state.q_nb,
            inc: ImuIncrement {
                dt_s: step.dt_s,
                delta_theta_b_rad: step.delta_theta_b,
                delta_v_b_m_s: step.delta_v_b,
            },
        });
    }
    out
}

pub fn start(heading_deg: f64) -> SegmentStart {
    SegmentStart {
        position: Lla::from_degrees(47.4, 8.5, 420.0).unwrap(),
        heading_rad: heading_deg.to_radians(),
        speed_m_s: 0.0,
    }
}

/// A car drive: `hold_s` parked, then accelerations and turns, for about `drive_s` more.
pub fn drive_segments(hold_s: f64, drive_s: f64) -> Vec<Segment> {
    let mut s = vec![Segment::Hold { duration_s: hold_s }];
    let mut t = 0.0;
    let mut k = 0;
    while t < drive_s {
        let by = if k % 2 == 0 { 90f64 } else { -60f64 };
        s.push(Segment::Accelerate {
            speed_m_s: 8.0 + 4.0 * (k % 3) as f64,
            accel_m_s2: Some(1.5),
        });
        s.push(Segment::Hold { duration_s: 8.0 });
        s.push(Segment::Turn {
            by_rad: by.to_radians(),
            rate: TurnRate::Rate(10f64.to_radians()),
            coordinated: false,
        });
        s.push(Segment::Hold { duration_s: 6.0 });
        t += 30.0;
        k += 1;
    }
    s
}

/// IMU errors of a mid-grade MEMS (constant biases, white noise).
#[derive(Debug, Clone, Copy)]
pub struct ImuNoise {
    pub arw_deg_sqrt_hr: f64,
    pub vrw_m_s_sqrt_hr: f64,
    pub gyro_bias_rad_s: Vector3<f64>,
    pub accel_bias_m_s2: Vector3<f64>,
}

impl ImuNoise {
    pub fn mid_grade() -> Self {
        let d = std::f64::consts::PI / 180.0;
        Self {
            arw_deg_sqrt_hr: 0.25,
            vrw_m_s_sqrt_hr: 0.03,
            gyro_bias_rad_s: Vector3::new(3.0, -2.0, 4.0) * d / 3600.0,
            accel_bias_m_s2: Vector3::new(3e-4, -2e-4, 4e-4),
        }
    }

    /// The noisy increment for a truth increment.
    pub fn corrupt(&self, inc: &ImuIncrement, rng: &mut SimRng) -> ImuIncrement {
        let dt = inc.dt_s;
        let sg = self.arw_deg_sqrt_hr.to_radians() / 60.0 * dt.sqrt();
        let sa = self.vrw_m_s_sqrt_hr / 60.0 * dt.sqrt();
        ImuIncrement {
            dt_s: dt,
            delta_theta_b_rad: inc.delta_theta_b_rad
                + self.gyro_bias_rad_s * dt
                + rng.normal3(&Vector3::repeat(sg)),
            delta_v_b_m_s: inc.delta_v_b_m_s
                + self.accel_bias_m_s2 * dt
                + rng.normal3(&Vector3::repeat(sa)),
        }
    }
}

/// Filter parameters matching [`ImuNoise::mid_grade`] (bias as slow Gauss–Markov).
pub fn params() -> InsParams {
    InsParams {
        gyro_arw_deg_per_sqrt_hr: 0.25,
        accel_vrw_m_s_per_sqrt_hr: 0.03,
        gyro_bias_instability_deg_per_hr: 1.0,
        gyro_bias_corr_time_s: 1000.0,
        accel_bias_instability_mg: 0.02,
        accel_bias_corr_time_s: 1000.0,
        gyro_bias_init_deg_per_hr: 5.0,
        accel_bias_init_mg: 0.05,
        compensation: sextant::ins::Compensation::Precompensated,
        magnetic_declination_deg: Some(MAG_FIELD_NED_UT.y.atan2(MAG_FIELD_NED_UT.x).to_degrees()),
        ..InsParams::default()
    }
}

/// The magnetic field of the tests, NED, µT.
pub const MAG_FIELD_NED_UT: Vector3<f64> = Vector3::new(21.0, 1.5, 43.0);

/// A magnetometer reading at the truth attitude.
pub fn mag(s: &Sample, rng: &mut SimRng) -> Vector3<f64> {
    s.q_nb.inverse() * MAG_FIELD_NED_UT + rng.normal3(&Vector3::repeat(0.05))
}

/// A GNSS fix at the truth with white noise.
pub fn fix(s: &Sample, sigma: &Vector3<f64>, sigma_v: f64, rng: &mut SimRng) -> GnssMeasurement {
    let n = rng.normal3(sigma);
    let r = Radii::at(&s.lla);
    let h = s.lla.alt_m();
    GnssMeasurement {
        t_s: s.t_s,
        lat_rad: s.lla.lat_rad() + n.x / (r.meridian_m + h),
        lon_rad: s.lla.lon_rad() + n.y / ((r.transverse_m + h) * s.lla.lat_rad().cos()),
        alt_m: h - n.z,
        sigma_ned_m: *sigma,
        v_ned_m_s: Some(s.v + rng.normal3(&Vector3::repeat(sigma_v))),
        sigma_v_ned_m_s: Vector3::repeat(sigma_v),
    }
}

/// Error state (true − estimate) of a solution: NED position (m), velocity, attitude ψ.
pub fn error(sol: &Solution, s: &Sample) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let e = &sol.state;
    let r = Radii::at(&e.lla);
    let h = e.lla.alt_m();
    let dr = Vector3::new(
        (s.lla.lat_rad() - e.lla.lat_rad()) * (r.meridian_m + h),
        (s.lla.lon_rad() - e.lla.lon_rad()) * (r.transverse_m + h) * e.lla.lat_rad().cos(),
        -(s.lla.alt_m() - h),
    );
    let psi = (s.q_nb * e.q_nb.inverse()).scaled_axis();
    (dr, s.v - e.v_ned_m_s, psi)
}

/// Runs a filter over `truth` with a noisy IMU, the magnetometer at every sample and a GNSS
/// fix every `gnss_every` samples (when `gnss_on(t)`), calling `each` after every sample.
pub fn run(
    filter: &mut GnssIns15,
    truth: &[Sample],
    seed: u64,
    gnss_every: usize,
    gnss_on: &dyn Fn(f64) -> bool,
    each: &mut dyn FnMut(&mut GnssIns15, &Sample, Option<GnssMeasurement>),
) {
    let noise = ImuNoise::mid_grade();
    let mut rng = SimRng::stream(seed, 1);
    for (k, s) in truth.iter().enumerate().skip(1) {
        filter.imu(s.t_s, &noise.corrupt(&s.inc, &mut rng)).unwrap();
        filter.magnetometer(s.t_s, &mag(s, &mut rng));
        let m = (k % gnss_every == 0 && gnss_on(s.t_s))
            .then(|| fix(s, &Vector3::new(2.0, 2.0, 3.0), 0.05, &mut rng));
        each(filter, s, m);
    }
}
