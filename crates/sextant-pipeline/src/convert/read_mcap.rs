//! The MCAP reader of `convert`: an `.mcap` file or a ROS 2 bag directory, its
//! `sensor_msgs/Imu` messages as IMU samples (FRD) and its `sensor_msgs/NavSatFix` fixes as
//! navigation points with their σ ([`sextant_io::nav_input::McapImuReader`],
//! [`sextant_io::nav_input::McapGnssReader`]: absolute stamps in GPS time).

use std::path::Path;

use sextant_io::nav_input::{ImuData, McapGnssReader, McapImuReader, RecordSource};
use sextant_io::sensor_csv::SensorSample;

use super::read_nav::{fix_point, NavRead};

/// Reads the IMU samples and the fixes of `path`.
pub(crate) fn read_mcap(path: &Path) -> anyhow::Result<(Vec<SensorSample>, NavRead)> {
    let mut samples = vec![];
    let mut imu = McapImuReader::open(path)?;
    while let Some(r) = imu.next_record()? {
        let ImuData::Rates {
            gyr_rad_s,
            acc_m_s2,
        } = r.data
        else {
            unreachable!("MCAP IMU records are rates");
        };
        samples.push(SensorSample {
            t_s: r.t_s,
            gyr_rad_s: Some(gyr_rad_s),
            acc_m_s2: Some(acc_m_s2),
            mag_ut: None,
            extras: vec![],
        });
    }
    let mut nav = NavRead::default();
    let mut gnss = McapGnssReader::open(path)?;
    while let Some(f) = gnss.next_record()? {
        nav.points.push(fix_point(&f));
    }
    Ok((samples, nav))
}
