//! ROS 2 messages of `convert`: IMU samples on `/imu` (`sensor_msgs/Imu`), and each position
//! twice: on `/odom` (`nav_msgs/Odometry`, ENU about the first position, FLU body axes) and on
//! `/fix` (`sensor_msgs/NavSatFix`, geodetic). Both carry the point's 1-σ as covariances where
//! the input gave them: position σ north, east, down as the ENU diagonal; attitude σ roll,
//! pitch, yaw on the rotation diagonal (about x, y, z: the usual reading for a vehicle near
//! level); velocity σ rotated into the body frame. Where the input gave none the covariance is
//! zero (Odometry's only way of saying unknown) and NavSatFix says `COVARIANCE_TYPE_UNKNOWN`.

use std::io::Write;

use anyhow::bail;
use nalgebra::Vector3;
use sextant_io::export::mcap::{
    McapWriter, NavSatFixMsg, COVARIANCE_TYPE_DIAGONAL_KNOWN, COVARIANCE_TYPE_UNKNOWN,
    NAV_SAT_STATUS_FIX, NAV_SAT_STATUS_GBAS_FIX,
};
use sextant_io::export::time::gpst_to_utc;
use sextant_io::sensor_csv::SensorSample;

use super::{point_utc, v3, NavPoint, ABSOLUTE_T_S};

/// Rotation FLU body → ENU from yaw, pitch, roll (3-2-1, NED/FRD), as (x, y, z, w).
fn ros_orientation(ypr_deg: [f64; 3]) -> ([f64; 4], nalgebra::Matrix3<f64>) {
    let [y, p, r] = ypr_deg.map(f64::to_radians);
    // nalgebra's from_euler_angles(roll, pitch, yaw) is Rz(yaw) Ry(pitch) Rx(roll) = C_nb.
    let c_nb = *nalgebra::UnitQuaternion::from_euler_angles(r, p, y)
        .to_rotation_matrix()
        .matrix();
    let m_enu_ned = nalgebra::Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0);
    let m_frd_flu = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    let c = m_enu_ned * c_nb * m_frd_flu;
    let q = nalgebra::UnitQuaternion::from_matrix(&c);
    ([q.i, q.j, q.k, q.w], c_nb)
}

/// `(x, y, z)` NED variances → the ENU diagonal of a row-major `D×D` covariance at `at`.
fn put_enu_diagonal<const D: usize>(cov: &mut [f64], at: usize, sigma_ned: [f64; 3]) {
    let [n, e, d] = sigma_ned.map(|s| s * s);
    for (k, v) in [e, n, d].into_iter().enumerate() {
        cov[(at + k) * D + at + k] = v;
    }
}

/// The Odometry covariances of `p` (pose over ENU position and rotation, twist over body FLU
/// velocity and rate); `c_nb` is the body → NED rotation.
fn odometry_covariances(p: &NavPoint, c_nb: &nalgebra::Matrix3<f64>) -> ([f64; 36], [f64; 36]) {
    let mut pose = [0.0; 36];
    let mut twist = [0.0; 36];
    if let Some(s) = p.sigma_ned_m {
        put_enu_diagonal::<6>(&mut pose, 0, s);
    }
    if let Some([yaw, pitch, roll]) = p.sigma_ypr_deg {
        for (k, s) in [roll, pitch, yaw].into_iter().enumerate() {
            pose[(3 + k) * 6 + 3 + k] = s.to_radians().powi(2);
        }
    }
    if let Some(s) = p.sigma_vel_ned_m_s {
        let p_ned = nalgebra::Matrix3::from_diagonal(&v3(s.map(|x| x * x)));
        let m_flu_frd = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
        let c = m_flu_frd * c_nb.transpose();
        let p_flu = c * p_ned * c.transpose();
        for i in 0..3 {
            for j in 0..3 {
                twist[i * 6 + j] = p_flu[(i, j)];
            }
        }
    }
    (pose, twist)
}

/// The NavSatFix of `p` at stamp `t_s`: status from the receiver's fix quality (RTK and DGNSS
/// are ground-based augmentation; an unknown quality is a plain fix), service unknown (0).
fn nav_sat_fix(p: &NavPoint, t_s: f64) -> NavSatFixMsg {
    let status = match p.quality.and_then(|q| q.gga_quality) {
        Some(2 | 4 | 5) => NAV_SAT_STATUS_GBAS_FIX,
        _ => NAV_SAT_STATUS_FIX,
    };
    let mut cov = [0.0; 9];
    let cov_type = match p.sigma_ned_m {
        Some(s) => {
            put_enu_diagonal::<3>(&mut cov, 0, s);
            COVARIANCE_TYPE_DIAGONAL_KNOWN
        }
        None => COVARIANCE_TYPE_UNKNOWN,
    };
    NavSatFixMsg {
        t_s,
        status,
        service: 0,
        lat_deg: p.lat_deg,
        lon_deg: p.lon_deg,
        alt_m: p.alt_m,
        position_covariance_enu_m2: cov,
        position_covariance_type: cov_type,
    }
}

/// Writes the IMU samples on `/imu` and the positions on `/odom` (ENU about the first one) and
/// `/fix`.
/// With `epoch` (UTC Unix seconds of t = 0) relative times of both are stamped in UTC.
pub(crate) fn write_ros_messages<W: Write + std::io::Seek>(
    w: &mut McapWriter<W>,
    samples: &[SensorSample],
    points: &[NavPoint],
    epoch: Option<f64>,
) -> anyhow::Result<()> {
    use sextant_io::export::mcap::{frd_to_flu, ImuMsg, OdometryMsg};

    if samples.is_empty() && points.is_empty() {
        bail!("nothing to write to MCAP: no IMU samples and no positions");
    }
    for s in samples {
        // Sensor-clock times become UTC with the epoch, absolute (GPS) times UTC, as the
        // positions' times do.
        let t_s = match epoch {
            _ if s.t_s >= ABSOLUTE_T_S => gpst_to_utc(s.t_s),
            Some(e) => e + s.t_s,
            None => s.t_s,
        };
        w.write_imu(&ImuMsg {
            t_s,
            orientation_xyzw: None,
            angular_velocity_rad_s: frd_to_flu(s.gyr_rad_s.map_or([0.0; 3], Into::into)),
            linear_acceleration_m_s2: frd_to_flu(s.acc_m_s2.map_or([0.0; 3], Into::into)),
        })?;
    }
    if let Some(first) = points.first() {
        let origin = sextant::earth::Lla::from_degrees(first.lat_deg, first.lon_deg, first.alt_m)
            .map_err(|e| anyhow::anyhow!("MCAP origin: {e}"))?;
        let ltp = sextant::earth::LocalTangentPlane::new(origin);
        for p in points {
            let lla = sextant::earth::Lla::from_degrees(p.lat_deg, p.lon_deg, p.alt_m)
                .map_err(|e| anyhow::anyhow!("position: {e}"))?;
            let enu = ltp.lla_to_enu(&lla).0;
            let (q, c_nb) = ros_orientation(p.ypr_deg.unwrap_or([0.0; 3]));
            let v_b = c_nb.transpose() * v3(p.vel_ned_m_s.unwrap_or([0.0; 3]));
            let t = if p.t_s >= ABSOLUTE_T_S || epoch.is_some() {
                point_utc(p, epoch)?
            } else {
                p.t_s
            };
            let (pose_covariance, twist_covariance) = odometry_covariances(p, &c_nb);
            w.write_odometry(&OdometryMsg {
                t_s: t,
                position_enu_m: [enu.x, enu.y, enu.z],
                orientation_xyzw: q,
                linear_flu_m_s: frd_to_flu([v_b.x, v_b.y, v_b.z]),
                angular_flu_rad_s: [0.0; 3],
                pose_covariance,
                twist_covariance,
            })?;
            w.write_nav_sat_fix(&nav_sat_fix(p, t))?;
        }
    }
    Ok(())
}
