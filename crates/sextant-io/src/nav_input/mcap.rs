//! IMU samples and GNSS fixes from MCAP files and ROS 2 bag directories
//! ([`crate::export::mcap_read`]): every `sensor_msgs/msg/Imu` channel gives IMU records,
//! every `sensor_msgs/msg/NavSatFix` channel GNSS fixes.
//!
//! - Frames: ROS body vectors are FLU; records are FRD (y and z negated).
//! - Times: header stamps. A stamp after 1973 (≥ 1e8 s) is UTC since 1970 and becomes GPS time
//!   since 1970, as every other absolute time of the project; smaller stamps (simulation time)
//!   stay as they are. IMU and GNSS of one file get the same treatment, so they stay aligned.
//! - NavSatFix: fixes with status −1 (no fix) are skipped; the ENU covariance diagonal gives
//!   the 1-σ north, east and down (none when the covariance type is unknown); the quality is
//!   DGPS for a ground-based augmentation status, single otherwise.
//! - A record's `line` is the message's 1-based index in the file; IMU times must increase.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::error::{NavInputError, NavInputErrorKind};
use super::records::{GnssQuality, GnssRecord, ImuData, ImuRecord, RecordSource};
use crate::export::mcap_read::{McapReadError, McapRosReader, NavSatFixIn, RosMessage};
use crate::export::time::{utc_to_gpst, ABSOLUTE_T_S};

/// The MCAP files of `path`: the file itself, or for a ROS 2 bag directory (one holding
/// `metadata.yaml`) its `.mcap` files in name order (`<bag>_0.mcap`, `<bag>_1.mcap`, …).
pub fn mcap_files(path: &Path) -> Result<Vec<PathBuf>, NavInputError> {
    let name = path.display().to_string();
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let entries = std::fs::read_dir(path).map_err(|e| NavInputError::io(&name, 0, e))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(NavInputError::new(
            &name,
            0,
            None,
            NavInputErrorKind::Empty {
                expected: "a ROS 2 bag directory with .mcap files",
            },
        ));
    }
    Ok(files)
}

/// Whether `path` is a ROS 2 bag directory (it holds `metadata.yaml`).
pub fn is_ros2_bag(path: &Path) -> bool {
    path.is_dir() && path.join("metadata.yaml").is_file()
}

/// The messages of one or more MCAP files in turn.
struct Messages {
    files: std::vec::IntoIter<PathBuf>,
    current: Option<(String, McapRosReader<BufReader<File>>)>,
}

impl Messages {
    fn open(path: &Path) -> Result<Self, NavInputError> {
        Ok(Messages {
            files: mcap_files(path)?.into_iter(),
            current: None,
        })
    }

    /// The next message with its file name and 1-based index.
    fn next(&mut self) -> Result<Option<(RosMessage, &str, u64)>, NavInputError> {
        loop {
            if self.current.is_none() {
                let Some(p) = self.files.next() else {
                    return Ok(None);
                };
                let name = p.display().to_string();
                let f = File::open(&p).map_err(|e| NavInputError::io(&name, 0, e))?;
                self.current = Some((name, McapRosReader::new(BufReader::new(f))));
            }
            let (name, r) = self.current.as_mut().expect("opened above");
            let next = r.next_message().map_err(|e| {
                let index = r.message_index();
                match e {
                    McapReadError::Io(io) => NavInputError::io(name, index, io),
                    e => NavInputError::new(
                        name,
                        index,
                        None,
                        NavInputErrorKind::Syntax {
                            problem: e.to_string(),
                        },
                    ),
                }
            })?;
            match next {
                Some(m) => {
                    let index = r.message_index();
                    let (name, _) = self.current.as_ref().expect("opened above");
                    return Ok(Some((m, name.as_str(), index)));
                }
                None => self.current = None,
            }
        }
    }
}

/// A stamp in the project's time scale (see the module documentation).
fn stamp_s(t_s: f64) -> f64 {
    if t_s >= ABSOLUTE_T_S {
        utc_to_gpst(t_s)
    } else {
        t_s
    }
}

/// FLU ↔ FRD.
fn flip_yz(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], -v[1], -v[2])
}

/// IMU records from the Imu channels of an MCAP file or ROS 2 bag.
pub struct McapImuReader {
    messages: Messages,
    last_t_s: f64,
}

impl McapImuReader {
    /// Opens `path` (an `.mcap` file or a bag directory).
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(McapImuReader {
            messages: Messages::open(path.as_ref())?,
            last_t_s: f64::NEG_INFINITY,
        })
    }
}

impl RecordSource for McapImuReader {
    type Item = ImuRecord;

    fn next_record(&mut self) -> Result<Option<ImuRecord>, NavInputError> {
        while let Some((m, name, index)) = self.messages.next()? {
            let RosMessage::Imu(m) = m else { continue };
            let t_s = stamp_s(m.t_s);
            let gyr = m.angular_velocity_rad_s;
            let acc = m.linear_acceleration_m_s2;
            if !(t_s.is_finite() && gyr.iter().chain(&acc).all(|v| v.is_finite())) {
                return Err(NavInputError::new(
                    name,
                    index,
                    Some("Imu"),
                    NavInputErrorKind::NotFinite {
                        text: format!("stamp {t_s}, rate {gyr:?}, acceleration {acc:?}"),
                    },
                ));
            }
            if t_s <= self.last_t_s {
                return Err(NavInputError::new(
                    name,
                    index,
                    Some("header.stamp"),
                    NavInputErrorKind::TimeBackwards {
                        previous: self.last_t_s,
                        current: t_s,
                        hint: "",
                    },
                ));
            }
            self.last_t_s = t_s;
            return Ok(Some(ImuRecord {
                t_s,
                data: ImuData::Rates {
                    gyr_rad_s: flip_yz(gyr),
                    acc_m_s2: flip_yz(acc),
                },
                mag_ut: None,
                line: index,
            }));
        }
        Ok(None)
    }
}

/// GNSS records from the NavSatFix channels of an MCAP file or ROS 2 bag.
pub struct McapGnssReader {
    messages: Messages,
}

impl McapGnssReader {
    /// Opens `path` (an `.mcap` file or a bag directory).
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        Ok(McapGnssReader {
            messages: Messages::open(path.as_ref())?,
        })
    }
}

/// The 1-σ north, east, down of a NavSatFix, when its covariance is given.
pub fn nav_sat_fix_sigma_ned_m(f: &NavSatFixIn) -> Option<Vector3<f64>> {
    let c = &f.position_covariance_enu_m2;
    (f.position_covariance_type != 0)
        .then(|| Vector3::new(c[4], c[0], c[8]).map(f64::sqrt))
        .filter(|s| s.iter().all(|v| v.is_finite() && *v > 0.0))
}

impl RecordSource for McapGnssReader {
    type Item = GnssRecord;

    fn next_record(&mut self) -> Result<Option<GnssRecord>, NavInputError> {
        while let Some((m, name, index)) = self.messages.next()? {
            let RosMessage::NavSatFix(f) = m else {
                continue;
            };
            if f.status < 0 {
                continue;
            }
            let t_s = stamp_s(f.t_s);
            if ![t_s, f.lat_deg, f.lon_deg, f.alt_m]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(NavInputError::new(
                    name,
                    index,
                    Some("NavSatFix"),
                    NavInputErrorKind::NotFinite {
                        text: format!(
                            "stamp {t_s}, position {} {} {}",
                            f.lat_deg, f.lon_deg, f.alt_m
                        ),
                    },
                ));
            }
            return Ok(Some(GnssRecord {
                t_s,
                lat_deg: f.lat_deg,
                lon_deg: f.lon_deg,
                alt_m: f.alt_m,
                v_ned_m_s: None,
                sigma_ned_m: nav_sat_fix_sigma_ned_m(&f),
                sigma_v_ned_m_s: None,
                quality: if f.status == 2 {
                    GnssQuality::Dgps
                } else {
                    GnssQuality::Single
                },
                n_sat: None,
                line: index,
            }));
        }
        Ok(None)
    }
}
