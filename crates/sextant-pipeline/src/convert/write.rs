//! The writers of `convert`: each output format through `sextant_io`, and the NMEA and
//! VectorNav lines of a navigation point (also written by the live pipeline).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use anyhow::bail;
use nalgebra::Vector3;
use sextant_io::export::mcap::{McapCompression, McapStats, McapWriter};
use sextant_io::export::ros2bag::Ros2BagWriter;
use sextant_io::export::time::{gpst_to_utc, utc_to_gpst, week_tow_from_gpst};
use sextant_io::export::{geojson, gpx, kml, TrackPoint};
use sextant_io::sensor_csv::{NumericCsvWriter, SensorCsvWriter, SensorLayout, SensorSample};
use sextant_io::vectornav::ascii::{Ins, Mar};
use sextant_io::vectornav::binary::{CommonGroup, ImuGroup};
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket, Checksum};

use super::ros::write_ros_messages;
use super::{
    Input, InputFormat, NavPoint, OutputFormat, ABSOLUTE_T_S, DEFAULT_TALKER, DEFAULT_TRACK_NAME,
    UT_PER_GAUSS,
};
use crate::atomic::{write_dir, write_file};

/// The columns of a written navigation CSV: time, position, velocity and attitude of the
/// navigation schema ([`crate::ins::output::COLUMNS`]).
const NAV_COLUMNS: [&str; 10] = {
    let c = crate::ins::output::COLUMNS;
    [c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9]]
};

/// Where and how `convert` writes.
#[derive(Debug, Clone)]
pub struct Output {
    /// Output file (a directory for a ROS 2 bag).
    pub path: PathBuf,
    /// Output format.
    pub format: OutputFormat,
    /// UTC Unix seconds of t_s = 0 for relative times.
    pub epoch_utc: Option<f64>,
    /// NMEA talker of written sentences ([`DEFAULT_TALKER`]).
    pub talker: String,
    /// Track name in GPX/KML/GeoJSON ([`DEFAULT_TRACK_NAME`]).
    pub name: String,
    /// Chunk compression of MCAP and ROS 2 bag outputs.
    pub mcap_compression: McapCompression,
}

impl Output {
    /// Writing `format` to `path`, relative times left relative, default talker and name.
    pub fn new(path: impl Into<PathBuf>, format: OutputFormat) -> Self {
        Output {
            path: path.into(),
            format,
            epoch_utc: None,
            talker: DEFAULT_TALKER.to_string(),
            name: DEFAULT_TRACK_NAME.to_string(),
            mcap_compression: McapCompression::default(),
        }
    }
}

/// What writing did besides the file.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct WriteReport {
    /// Samples not written to a sensor CSV (other sensors than the first, or going back in
    /// time).
    pub skipped: u64,
    /// Messages on `/imu` and `/odom` of a ROS 2 bag.
    pub ros2bag: Option<McapStats>,
}

/// The root-sum-square of three σ, 0 when absent.
fn rss(sigma: Option<[f64; 3]>) -> f64 {
    sigma.map_or(0.0, |[a, b, c]| (a * a + b * b + c * c).sqrt())
}

/// UTC Unix seconds of a point, using `epoch` for relative times.
pub fn point_utc(p: &NavPoint, epoch_utc: Option<f64>) -> anyhow::Result<f64> {
    if p.t_s >= ABSOLUTE_T_S {
        Ok(gpst_to_utc(p.t_s))
    } else if let Some(e) = epoch_utc {
        Ok(e + p.t_s)
    } else {
        bail!(
            "time {} s is relative: pass --epoch (UTC of t = 0) to write absolute times",
            p.t_s
        )
    }
}

/// Writes a point as NMEA GGA, RMC (+ VTG with a velocity, HDT with a yaw) at UTC `utc`, with
/// the live pipeline's writer ([`crate::live::Fix`]): the fix quality, satellites and HDOP
/// are the receiver's where the input carried them (NMEA GGA, NAV-PVT, RTKLIB `.pos`) and
/// empty otherwise, never invented.
pub fn write_nmea_point(
    out: &mut String,
    talker: &str,
    p: &NavPoint,
    utc: f64,
) -> anyhow::Result<()> {
    let receiver = p.quality.map(|q| {
        std::sync::Arc::new(crate::live::Receiver {
            quality: q.gga_quality,
            num_sats: q.num_sats,
            hdop: q.hdop,
            ..Default::default()
        })
    });
    let fix = crate::live::Fix {
        point: NavPoint {
            t_s: utc_to_gpst(utc),
            ..*p
        },
        receiver,
    };
    crate::live::write_fix(out, talker, &fix)
}

/// A point as a `$VNINS` line (status 0x0002 = INS tracking). The uncertainties are the
/// root-sum-square of the point's 1-σ attitude, position and velocity, 0 where it has none.
pub fn vn_ins_line(p: &NavPoint) -> String {
    let (week, tow_s) = week_tow_from_gpst(p.t_s);
    AsciiMessage::Async(AsyncMessage::Ins(Ins {
        tow_s,
        week,
        status: 0x0002,
        ypr_deg: p.ypr_deg.unwrap_or([0.0; 3]),
        lat_deg: p.lat_deg,
        lon_deg: p.lon_deg,
        alt_m: p.alt_m,
        vel_ned_m_s: p.vel_ned_m_s.unwrap_or([0.0; 3]),
        att_u_deg: rss(p.sigma_ypr_deg),
        pos_u_m: rss(p.sigma_ned_m),
        vel_u_m_s: rss(p.sigma_vel_ned_m_s),
    }))
    .to_line(Checksum::Xor8)
}

fn track(points: &[NavPoint], epoch: Option<f64>) -> anyhow::Result<Vec<TrackPoint>> {
    points
        .iter()
        .map(|p| {
            let t = if p.t_s >= ABSOLUTE_T_S || epoch.is_some() {
                Some(utc_to_gpst(point_utc(p, epoch)?))
            } else {
                None
            };
            Ok(TrackPoint {
                t_gpst_s: t,
                lat_deg: p.lat_deg,
                lon_deg: p.lon_deg,
                alt_m: p.alt_m,
            })
        })
        .collect()
}

/// Why `input` has no position to write, naming the format it was read as.
fn no_positions(input: &Input, to: OutputFormat) -> anyhow::Error {
    let read_as = input.format.map_or("the input", InputFormat::describe);
    let why = match input.format {
        _ if input.unsolved > 0 => format!(
            "all {} rows lack a solution (empty or NaN t_s, lat_deg, lon_deg or alt_m, as `sextant ins` writes before alignment)",
            input.unsolved
        ),
        Some(InputFormat::Raw) => "it holds no position messages (NMEA GGA/RMC, UBX NAV-PVT, VectorNav INS/GPS/ISL or binary INS/GNSS); pass --from for another format".into(),
        Some(InputFormat::SensorCsv) => "a sensor CSV holds IMU samples only (a navigation CSV needs lat_deg, lon_deg, alt_m)".into(),
        _ => "it holds no points".into(),
    };
    anyhow::anyhow!(
        "{}: read as {read_as}: no navigation positions to write as {to:?}: {why}",
        input.path.display()
    )
}

/// Writes `input` as `to` says, atomically: to a temporary file in the target's folder, renamed
/// onto the target when complete ([`crate::atomic`]). A target that is the input file is
/// refused.
pub fn write_output(input: &Input, to: &Output) -> anyhow::Result<WriteReport> {
    crate::atomic::refuse_overwriting(&[&input.path], &[&to.path])?;
    let mut report = WriteReport::default();
    let name = to.path.display().to_string();
    let need_points = matches!(
        to.format,
        OutputFormat::NavCsv
            | OutputFormat::Nmea
            | OutputFormat::Gpx
            | OutputFormat::Kml
            | OutputFormat::Geojson
    );
    if need_points && input.points.is_empty() {
        return Err(no_positions(input, to.format));
    }
    match to.format {
        OutputFormat::SensorCsv => {
            report.skipped =
                write_file(&to.path, |out| write_sensor_csv(out, &name, &input.samples))?
        }
        OutputFormat::NavCsv => write_file(&to.path, |out| {
            let mut w = NumericCsvWriter::new(out, name.as_str(), &NAV_COLUMNS)?;
            for p in &input.points {
                let v = p.vel_ned_m_s.unwrap_or([f64::NAN; 3]);
                let a = p.ypr_deg.unwrap_or([f64::NAN; 3]);
                w.write_row(&[
                    p.t_s, p.lat_deg, p.lon_deg, p.alt_m, v[0], v[1], v[2], a[2], a[1], a[0],
                ])?;
            }
            Ok(w.flush()?)
        })?,
        OutputFormat::Nmea => write_file(&to.path, |mut out| {
            let mut s = String::new();
            for p in &input.points {
                s.clear();
                write_nmea_point(&mut s, &to.talker, p, point_utc(p, to.epoch_utc)?)?;
                out.write_all(s.as_bytes())?;
            }
            Ok(out.flush()?)
        })?,
        OutputFormat::VnAscii => write_file(&to.path, |mut out| {
            if input.points.is_empty() {
                for s in &input.samples {
                    let line = AsciiMessage::Async(AsyncMessage::Mar(Mar {
                        mag_gauss: s.mag_ut.map_or([0.0; 3], |m| (m / UT_PER_GAUSS).into()),
                        accel_m_s2: s.acc_m_s2.map_or([0.0; 3], Into::into),
                        gyro_rad_s: s.gyr_rad_s.map_or([0.0; 3], Into::into),
                    }))
                    .to_line(Checksum::Xor8);
                    out.write_all(line.as_bytes())?;
                }
            } else {
                for p in &input.points {
                    let t = utc_to_gpst(point_utc(p, to.epoch_utc)?);
                    out.write_all(vn_ins_line(&NavPoint { t_s: t, ..*p }).as_bytes())?;
                }
            }
            Ok(out.flush()?)
        })?,
        OutputFormat::VnBinary => write_file(&to.path, |out| write_vn_binary(out, &input.samples))?,
        OutputFormat::Mcap => write_file(&to.path, |out| {
            let mut w = McapWriter::new(out, to.mcap_compression)?;
            write_ros_messages(&mut w, &input.samples, &input.points, to.epoch_utc)?;
            w.finish()?; // writes the footer and flushes
            Ok(())
        })?,
        OutputFormat::Ros2bag => {
            let stats = write_dir(&to.path, |dir| {
                let mut bag = Ros2BagWriter::create(dir, to.mcap_compression)?;
                write_ros_messages(bag.mcap(), &input.samples, &input.points, to.epoch_utc)?;
                Ok(bag.finish()?)
            })?;
            report.ros2bag = Some(stats);
        }
        OutputFormat::Gpx | OutputFormat::Kml | OutputFormat::Geojson => {
            let t = track(&input.points, to.epoch_utc)?;
            write_file(&to.path, |mut out| {
                match to.format {
                    OutputFormat::Gpx => gpx::write_gpx(&mut out, &to.name, &t)?,
                    OutputFormat::Kml => kml::write_kml(&mut out, &to.name, &t)?,
                    _ => geojson::write_geojson(&mut out, &to.name, &t)?,
                }
                Ok(out.flush()?)
            })?
        }
    }
    Ok(report)
}

/// Writes the samples as VectorNav binary packets (common group: TimeStartup, rates,
/// acceleration; IMU group: magnetic field).
fn write_vn_binary(mut out: BufWriter<File>, samples: &[SensorSample]) -> anyhow::Result<()> {
    let mut buf = vec![];
    for s in samples {
        if !(s.t_s.is_finite() && s.t_s >= 0.0) {
            bail!(
                "time {} s cannot be a VectorNav TimeStartup (needs t ≥ 0)",
                s.t_s
            );
        }
        let to32 = |v: Vector3<f64>| [v.x as f32, v.y as f32, v.z as f32];
        let p = BinaryPacket {
            common: CommonGroup {
                time_startup_ns: Some((s.t_s * 1e9).round() as u64),
                angular_rate_rad_s: s.gyr_rad_s.map(to32),
                accel_m_s2: s.acc_m_s2.map(to32),
                ..Default::default()
            },
            imu: ImuGroup {
                mag_gauss: s.mag_ut.map(|m| to32(m / UT_PER_GAUSS)),
                ..Default::default()
            },
            ..Default::default()
        };
        buf.clear();
        p.write(&mut buf)?;
        out.write_all(&buf)?;
    }
    Ok(out.flush()?)
}

/// Writes the samples with the sensors of the first one, in time order; returns how many
/// were skipped (other sensors than the first, or going back in time).
fn write_sensor_csv(
    out: BufWriter<File>,
    name: &str,
    samples: &[SensorSample],
) -> anyhow::Result<u64> {
    let Some(first) = samples.first() else {
        bail!("no IMU samples to write as sensor CSV (try --to nav-csv)");
    };
    let layout = SensorLayout {
        gyr: first.gyr_rad_s.map(|_| Default::default()),
        acc: first.acc_m_s2.map(|_| Default::default()),
        mag: first.mag_ut.map(|_| Default::default()),
        extras: vec![],
    };
    let mut w = SensorCsvWriter::new(out, name, layout)?;
    let mut skipped = 0u64;
    let mut last_t = f64::NEG_INFINITY;
    for s in samples {
        let same_sensors = s.gyr_rad_s.is_some() == first.gyr_rad_s.is_some()
            && s.acc_m_s2.is_some() == first.acc_m_s2.is_some()
            && s.mag_ut.is_some() == first.mag_ut.is_some();
        if !same_sensors || s.t_s < last_t {
            skipped += 1;
            continue;
        }
        last_t = s.t_s;
        w.write_sample(s)?;
    }
    w.flush()?;
    Ok(skipped)
}
