//! Filter inputs from sensor samples and estimate rows: the quaternion (in NED or ENU), the
//! primer's 3-2-1 Euler angles (section 2.3.2, always NED), the gyroscope bias and its σ, the
//! status flags of each update, then the online hard iron and its σ and the flag of its reset.

use anyhow::bail;
use nalgebra::UnitQuaternion;
use sextant::fusion::ahrs::{AhrsEstimate, AhrsSample, Status};
use sextant_io::sensor_csv::SensorSample;

/// Navigation frame of the output quaternion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Frame {
    /// North-east-down (the library's frame).
    #[default]
    Ned,
    /// East-north-up (BROAD's reference frame): q_enu_s = q_enu_ned ⊗ q_ned_s.
    Enu,
}

/// The estimate columns (of `sextant ahrs` and of the AHRS CSV of `sextant live`).
pub const COLUMNS: [&str; 26] = [
    "t_s",
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    "yaw_deg",
    "pitch_deg",
    "roll_deg",
    "gyr_bias_x_deg_s",
    "gyr_bias_y_deg_s",
    "gyr_bias_z_deg_s",
    "gyr_bias_sigma_x_deg_s",
    "gyr_bias_sigma_y_deg_s",
    "gyr_bias_sigma_z_deg_s",
    "rest",
    "acc_rejected",
    "mag_disturbed",
    "skipped",
    "time_jump",
    "mag_bias_x_ut",
    "mag_bias_y_ut",
    "mag_bias_z_ut",
    "mag_bias_sigma_x_ut",
    "mag_bias_sigma_y_ut",
    "mag_bias_sigma_z_ut",
    "mag_bias_reset",
];

fn q_enu_ned() -> UnitQuaternion<f64> {
    // 180° about (1, 1, 0)/√2: swaps north and east and flips down to up.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, h, h, 0.0))
}

impl Frame {
    /// The sensor → NED quaternion `q_nb` expressed in this frame (sensor → this frame).
    pub fn express(self, q_nb: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        match self {
            Frame::Ned => *q_nb,
            Frame::Enu => q_enu_ned() * q_nb,
        }
    }
}

/// One output row ([`COLUMNS`]) for the estimate `e` at time `t_s`, quaternion in `frame`.
pub fn estimate_row(t_s: f64, e: &AhrsEstimate, frame: Frame) -> [f64; 26] {
    let q_out = frame.express(&e.q_nb);
    let (roll, pitch, yaw) = e.q_nb.euler_angles();
    let q = q_out.quaternion();
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let b = e.gyr_bias_rad_s.map(f64::to_degrees);
    let s = e.gyr_bias_sigma_rad_s.map(f64::to_degrees);
    let st: Status = e.status;
    [
        t_s,
        q.w,
        q.i,
        q.j,
        q.k,
        yaw.to_degrees(),
        pitch.to_degrees(),
        roll.to_degrees(),
        b.x,
        b.y,
        b.z,
        s.x,
        s.y,
        s.z,
        flag(st.rest),
        flag(st.acc_rejected),
        flag(st.mag_disturbed),
        flag(st.skipped),
        flag(st.time_jump),
        e.mag_bias_ut.x,
        e.mag_bias_ut.y,
        e.mag_bias_ut.z,
        e.mag_bias_sigma_ut.x,
        e.mag_bias_sigma_ut.y,
        e.mag_bias_sigma_ut.z,
        flag(st.mag_bias_reset),
    ]
}

/// The filter input for sample `s`, `dt_s` from the previous sample time (0 for the first).
pub fn to_input(s: &SensorSample, previous_t: Option<f64>) -> anyhow::Result<AhrsSample> {
    let Some(gyr) = s.gyr_rad_s else {
        bail!("the input has no gyroscope columns (gyr_x_rad_s, …)");
    };
    Ok(AhrsSample {
        gyr_rad_s: gyr,
        acc_m_s2: s.acc_m_s2,
        mag_ut: s.mag_ut,
        dt_s: previous_t.map_or(0.0, |p| s.t_s - p),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn to_input_time_step_from_previous_sample() {
        let s = SensorSample {
            t_s: 1.25,
            gyr_rad_s: Some(Vector3::new(0.1, 0.0, 0.0)),
            ..Default::default()
        };
        assert_eq!(to_input(&s, None).unwrap().dt_s, 0.0);
        assert_eq!(to_input(&s, Some(1.0)).unwrap().dt_s, 0.25);
        let no_gyro = SensorSample::default();
        assert!(to_input(&no_gyro, None).is_err());
    }

    #[test]
    fn enu_quaternion_of_the_level_north_attitude() {
        let e = AhrsEstimate {
            q_nb: UnitQuaternion::identity(),
            gyr_bias_rad_s: Vector3::zeros(),
            gyr_bias_sigma_rad_s: Vector3::zeros(),
            attitude_cov: nalgebra::Matrix3::zeros(),
            mag_bias_ut: Vector3::zeros(),
            mag_bias_sigma_ut: Vector3::zeros(),
            status: Status::default(),
        };
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let ned = estimate_row(2.0, &e, Frame::Ned);
        assert_eq!(&ned[..5], &[2.0, 1.0, 0.0, 0.0, 0.0]);
        let enu = estimate_row(2.0, &e, Frame::Enu);
        assert_eq!(&enu[1..5], &[0.0, h, h, 0.0]);
        // Euler angles stay NED whatever the quaternion's frame.
        assert_eq!(&enu[5..8], &[0.0, 0.0, 0.0]);
        assert_eq!(ned.len(), COLUMNS.len());
    }
}
