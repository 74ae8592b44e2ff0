//! ROS 2 messages of `convert`: IMU samples on `/imu` (`sensor_msgs/Imu`) and positions on
//! `/odom` (`nav_msgs/Odometry`, ENU about the first position, FLU body axes).

use std::io::Write;

use anyhow::bail;
use nalgebra::Vector3;
use sextant_io::export::mcap::McapWriter;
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

/// Writes the IMU samples on `/imu` and the positions on `/odom` (ENU about the first one).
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
        // Sensor-clock times become UTC with the epoch, as the positions' times do.
        let t_s = match epoch {
            Some(e) if s.t_s < ABSOLUTE_T_S => e + s.t_s,
            _ => s.t_s,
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
            w.write_odometry(&OdometryMsg {
                t_s: t,
                position_enu_m: [enu.x, enu.y, enu.z],
                orientation_xyzw: q,
                linear_flu_m_s: frd_to_flu([v_b.x, v_b.y, v_b.z]),
                angular_flu_rad_s: [0.0; 3],
            })?;
        }
    }
    Ok(())
}
