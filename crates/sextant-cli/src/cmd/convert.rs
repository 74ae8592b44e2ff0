//! `sextant convert IN -o OUT`: converts between raw device logs (VectorNav ASCII/binary, UBX,
//! NMEA, mixed on one stream), the sensor CSV schema, a navigation CSV, and track formats
//! (NMEA, VectorNav ASCII, GPX 1.1, KML 2.2 `gx:Track`, GeoJSON, MCAP and ROS 2 bag
//! directories with `sensor_msgs/Imu` and `nav_msgs/Odometry`).
//!
//! Formats come from the extensions (`.csv`, `.nmea`, `.vna`, `.vnb`, `.ubx`, `.gpx`, `.kml`,
//! `.geojson`, `.mcap`, a path ending in `/` for a ROS 2 bag directory; anything else is read
//! as a raw log) or `--from` / `--to`.
//!
//! **Navigation CSV**: `t_s` (or `t_ns`), `lat_deg`, `lon_deg`, `alt_m` (ellipsoidal), optional
//! `vel_n_m_s, vel_e_m_s, vel_d_m_s`, `yaw_deg, pitch_deg, roll_deg`, and optional `t_utc_s`.
//! A `t_s` ≥ 10⁸ is absolute: seconds since 1970-01-01 in GPS time; a `t_utc_s` column gives
//! UTC instead; otherwise `--epoch` (UTC ISO 8601 or Unix seconds) is added to `t_s`.
//!
//! **From raw logs**: IMU samples (VectorNav YMR/QMR/MAR/IMU/ACC/GYR/MAG, binary common and IMU
//! groups, UBX ESF-MEAS) become sensor CSV (rad/s, m/s², µT; times from the sensor clock —
//! VectorNav `TimeStartup`, UBX `timeTag` — or `--rate-hz` for untimed ASCII messages).
//! Positions (VectorNav INS/GPS/ISL, binary INS/GNSS/common, NMEA GGA (RMC if no GGA), UBX
//! NAV-PVT) become navigation points with GPS time.

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use nalgebra::Vector3;
use sextant_io::export::mcap::McapWriter;
use sextant_io::export::ros2bag::Ros2BagWriter;
use sextant_io::export::time::{
    gpst_from_week_tow, gpst_to_utc, parse_utc, unix_from_civil, utc_to_gpst, week_tow_from_gpst,
    Civil, GPS_EPOCH_UNIX_S,
};
use sextant_io::export::{geojson, gpx, kml, TrackPoint};
use sextant_io::nmea::{self, Sentence};
use sextant_io::sensor_csv::{
    NumericCsvWriter, SensorCsvReader, SensorCsvWriter, SensorLayout, SensorSample,
};
use sextant_io::stream::{decode, Counters, Message, Splitter};
use sextant_io::ubx::UbxMessage;
use sextant_io::vectornav::ascii::{Ins, Mar};
use sextant_io::vectornav::binary::{CommonGroup, ImuGroup};
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket, Checksum};

/// Gauss → µT.
const UT_PER_GAUSS: f64 = 100.0;
/// Times at or above this many seconds are absolute (since 1970).
pub const ABSOLUTE_T_S: f64 = 1e8;

/// Input formats.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum From {
    /// Raw device log (VectorNav, UBX, NMEA, mixed).
    Raw,
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
}

/// Output formats.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum To {
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
    /// NMEA 0183 (GGA, RMC, HDT).
    Nmea,
    /// VectorNav ASCII ($VNINS for navigation, $VNMAR for sensors).
    VnAscii,
    /// VectorNav binary (common group: time, rates, acceleration; IMU group: magnetic).
    VnBinary,
    /// GPX 1.1.
    Gpx,
    /// KML 2.2 with gx:Track.
    Kml,
    /// GeoJSON.
    Geojson,
    /// MCAP with ROS 2 sensor_msgs/Imu (/imu) and nav_msgs/Odometry (/odom).
    Mcap,
    /// ROS 2 bag directory (metadata.yaml + DIR_0.mcap, the MCAP of `mcap`).
    Ros2bag,
}

/// Arguments of `sextant convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input file.
    pub input: PathBuf,
    /// Output file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Input format (default: from the extension and content).
    #[arg(long, value_enum)]
    pub from: Option<From>,
    /// Output format (default: from the extension).
    #[arg(long, value_enum)]
    pub to: Option<To>,
    /// UTC time of t_s = 0 for relative times (ISO 8601 like 2024-08-27T17:30:00Z, or Unix s).
    #[arg(long)]
    pub epoch: Option<String>,
    /// Sample rate of untimed VectorNav ASCII IMU messages, Hz.
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// NMEA talker of written sentences (gpsd drops `HE`; use `GN`, `GP` or `IN`).
    #[arg(long, default_value = "GN")]
    pub talker: String,
    /// Track name in GPX/KML/GeoJSON.
    #[arg(long, default_value = "sextant")]
    pub name: String,
}

/// A navigation point: GPS time since 1970 (absolute) or relative seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NavPoint {
    /// Time, s (absolute GPST since 1970 when ≥ [`ABSOLUTE_T_S`]).
    pub t_s: f64,
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Ellipsoidal height, m.
    pub alt_m: f64,
    /// Velocity NED, m/s.
    pub vel_ned_m_s: Option<[f64; 3]>,
    /// Yaw, pitch, roll, deg.
    pub ypr_deg: Option<[f64; 3]>,
}

/// What a raw log yields.
#[derive(Debug, Default)]
pub struct RawContent {
    /// IMU samples.
    pub samples: Vec<SensorSample>,
    /// Navigation points.
    pub points: Vec<NavPoint>,
    /// Splitter counters.
    pub counters: Counters,
    /// Frames with a valid checksum that could not be decoded.
    pub undecoded: u64,
    /// Untimed IMU messages dropped for lack of `--rate-hz`.
    pub untimed_dropped: u64,
}

/// Position sources, best first: a log with several keeps only the best one present.
const SOURCES: usize = 6;
const SRC_INS: usize = 0;
const SRC_VN_GNSS: usize = 1;
const SRC_UBX: usize = 2;
const SRC_GGA: usize = 3;
const SRC_RMC: usize = 4;
/// VectorNav binary positions timed by `TimeStartup` only (no GPS time).
const SRC_VN_STARTUP: usize = 5;

/// Turns decoded messages into samples and navigation points (shared with `sextant live`).
#[derive(Debug, Default)]
pub struct Extractor {
    /// Rate of untimed ASCII IMU messages, Hz.
    pub rate_hz: Option<f64>,
    untimed: u64,
    nmea_date: Option<(i64, u32, u32)>,
    by_source: [Vec<NavPoint>; SOURCES],
    best_seen: Option<usize>,
}

fn f3(a: [f32; 3]) -> [f64; 3] {
    a.map(f64::from)
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

impl Extractor {
    /// An extractor; `rate_hz` times untimed VectorNav ASCII IMU messages.
    pub fn new(rate_hz: Option<f64>) -> Self {
        Extractor {
            rate_hz,
            ..Default::default()
        }
    }

    /// Adds what `msg` carries to `out`.
    pub fn add(&mut self, msg: &Message, out: &mut RawContent) -> anyhow::Result<()> {
        match msg {
            Message::VnAscii(AsciiMessage::Async(m)) => self.vn_ascii(m, out)?,
            Message::VnAscii(_) => {}
            Message::VnBinary(p) => vn_binary(p, out, &mut self.by_source),
            Message::Nmea(n) => self.nmea(&n.sentence),
            Message::Ubx(u) => ubx(u, out, &mut self.by_source),
        }
        Ok(())
    }

    /// Call at the end: moves the positions of the best source present (INS, VectorNav GNSS,
    /// UBX NAV-PVT, NMEA GGA, NMEA RMC, VectorNav binary timed by startup time only) into `out`.
    pub fn finish(&mut self, out: &mut RawContent) {
        if let Some(best) = self.by_source.iter_mut().find(|v| !v.is_empty()) {
            out.points.append(best);
        }
    }

    /// For streaming use: moves the new positions of the best source seen so far into `out`
    /// and drops those of worse sources (so a log with NAV-PVT and GGA emits NAV-PVT only).
    pub fn drain_live(&mut self, out: &mut RawContent) {
        if let Some(i) = self.by_source.iter().position(|v| !v.is_empty()) {
            self.best_seen = Some(self.best_seen.map_or(i, |b| b.min(i)));
        }
        if let Some(b) = self.best_seen {
            out.points.append(&mut self.by_source[b]);
        }
        self.by_source.iter_mut().for_each(Vec::clear);
    }

    fn untimed_t(&mut self) -> Option<f64> {
        let rate = self.rate_hz.filter(|r| r.is_finite() && *r > 0.0)?;
        let t = self.untimed as f64 / rate;
        self.untimed += 1;
        Some(t)
    }

    fn vn_ascii(&mut self, m: &AsyncMessage, out: &mut RawContent) -> anyhow::Result<()> {
        let imu = |gyr: Option<[f64; 3]>, acc: Option<[f64; 3]>, mag: Option<[f64; 3]>| {
            (gyr.map(v3), acc.map(v3), mag.map(|m| v3(m) * UT_PER_GAUSS))
        };
        let sensors = match m {
            AsyncMessage::Ymr(m) => Some(imu(
                Some(m.gyro_rad_s),
                Some(m.accel_m_s2),
                Some(m.mag_gauss),
            )),
            AsyncMessage::Qmr(m) => Some(imu(
                Some(m.gyro_rad_s),
                Some(m.accel_m_s2),
                Some(m.mag_gauss),
            )),
            AsyncMessage::Mar(m) => Some(imu(
                Some(m.gyro_rad_s),
                Some(m.accel_m_s2),
                Some(m.mag_gauss),
            )),
            AsyncMessage::Imu(m) => Some(imu(
                Some(m.gyro_uncomp_rad_s),
                Some(m.accel_uncomp_m_s2),
                Some(m.mag_uncomp_gauss),
            )),
            AsyncMessage::Acc(m) => Some(imu(None, Some(m.accel_m_s2), None)),
            AsyncMessage::Gyr(m) => Some(imu(Some(m.gyro_rad_s), None, None)),
            AsyncMessage::Mag(m) => Some(imu(None, None, Some(m.mag_gauss))),
            _ => None,
        };
        if let Some((gyr_rad_s, acc_m_s2, mag_ut)) = sensors {
            match self.untimed_t() {
                Some(t_s) => out.samples.push(SensorSample {
                    t_s,
                    gyr_rad_s,
                    acc_m_s2,
                    mag_ut,
                    extras: vec![],
                }),
                None => out.untimed_dropped += 1,
            }
        }
        let point = match m {
            AsyncMessage::Ins(m) => Some((
                SRC_INS,
                NavPoint {
                    t_s: gpst_from_week_tow(m.week, m.tow_s),
                    lat_deg: m.lat_deg,
                    lon_deg: m.lon_deg,
                    alt_m: m.alt_m,
                    vel_ned_m_s: Some(m.vel_ned_m_s),
                    ypr_deg: Some(m.ypr_deg),
                },
            )),
            AsyncMessage::Gps(m) if m.fix >= 2 => Some((
                SRC_VN_GNSS,
                NavPoint {
                    t_s: gpst_from_week_tow(m.week, m.tow_s),
                    lat_deg: m.lat_deg,
                    lon_deg: m.lon_deg,
                    alt_m: m.alt_m,
                    vel_ned_m_s: Some(m.vel_ned_m_s),
                    ypr_deg: None,
                },
            )),
            _ => None,
        };
        if let Some((src, p)) = point {
            self.by_source[src].push(p);
        }
        Ok(())
    }

    fn nmea(&mut self, s: &Sentence) {
        let utc = |date: Option<(i64, u32, u32)>, t: Option<nmea::UtcTime>| -> f64 {
            match (date, t) {
                (Some((year, month, day)), Some(t)) => utc_to_gpst(unix_from_civil(&Civil {
                    year,
                    month,
                    day,
                    hour: u32::from(t.hour),
                    minute: u32::from(t.minute),
                    second: t.second,
                })),
                (None, Some(t)) => t.seconds_of_day(),
                _ => f64::NAN,
            }
        };
        match s {
            Sentence::Rmc(r) => {
                if let Some(d) = r.date {
                    self.nmea_date =
                        Some((i64::from(d.year), u32::from(d.month), u32::from(d.day)));
                }
                if let (true, Some(lat), Some(lon)) = (r.valid, r.lat_deg, r.lon_deg) {
                    let vel = match (r.speed_m_s, r.course_deg) {
                        (Some(v), Some(c)) => {
                            let c = c.to_radians();
                            Some([v * c.cos(), v * c.sin(), 0.0])
                        }
                        _ => None,
                    };
                    self.by_source[SRC_RMC].push(NavPoint {
                        t_s: utc(self.nmea_date, r.time),
                        lat_deg: lat,
                        lon_deg: lon,
                        alt_m: 0.0,
                        vel_ned_m_s: vel,
                        ypr_deg: None,
                    });
                }
            }
            Sentence::Zda(z) => {
                if let Some(d) = z.date {
                    self.nmea_date =
                        Some((i64::from(d.year), u32::from(d.month), u32::from(d.day)));
                }
            }
            Sentence::Gga(g) => {
                if let (q, Some(lat), Some(lon)) = (g.quality, g.lat_deg, g.lon_deg) {
                    if q > 0 {
                        self.by_source[SRC_GGA].push(NavPoint {
                            t_s: utc(self.nmea_date, g.time),
                            lat_deg: lat,
                            lon_deg: lon,
                            alt_m: g.alt_msl_m.unwrap_or(0.0) + g.geoid_sep_m.unwrap_or(0.0),
                            vel_ned_m_s: None,
                            ypr_deg: None,
                        });
                    }
                }
            }
            _ => {}
        }
    }
}

fn vn_binary(p: &BinaryPacket, out: &mut RawContent, by_source: &mut [Vec<NavPoint>; SOURCES]) {
    let c = &p.common;
    let t_startup = c
        .time_startup_ns
        .or(p.time.time_startup_ns)
        .map(|ns| ns as f64 * 1e-9);
    let gyr = c
        .angular_rate_rad_s
        .or(p.imu.angular_rate_rad_s)
        .map(|a| v3(f3(a)));
    let acc = c.accel_m_s2.or(p.imu.accel_m_s2).map(|a| v3(f3(a)));
    let mag = c
        .mag_pres
        .map(|m| [m[0], m[1], m[2]])
        .or(p.imu.mag_gauss)
        .map(|a| v3(f3(a)) * UT_PER_GAUSS);
    if let (Some(t_s), true) = (t_startup, gyr.is_some() || acc.is_some() || mag.is_some()) {
        out.samples.push(SensorSample {
            t_s,
            gyr_rad_s: gyr,
            acc_m_s2: acc,
            mag_ut: mag,
            extras: vec![],
        });
    }
    let gps_ns = c.time_gps_ns.or(p.time.time_gps_ns);
    let t_gps = gps_ns
        .map(|ns| GPS_EPOCH_UNIX_S + ns as f64 * 1e-9)
        .or_else(|| match (p.gnss.week, p.gnss.tow_ns) {
            (Some(w), Some(tow)) => Some(gpst_from_week_tow(w, tow as f64 * 1e-9)),
            _ => None,
        });
    let (src, lla) = match (c.position_lla.or(p.ins.pos_lla), p.gnss.pos_lla) {
        (Some(l), _) => (SRC_INS, Some(l)),
        (None, l) => (SRC_VN_GNSS, l),
    };
    let src = if t_gps.is_some() { src } else { SRC_VN_STARTUP };
    if let Some(lla) = lla {
        by_source[src].push(NavPoint {
            t_s: t_gps.or(t_startup).unwrap_or(f64::NAN),
            lat_deg: lla[0],
            lon_deg: lla[1],
            alt_m: lla[2],
            vel_ned_m_s: c
                .vel_ned_m_s
                .or(p.ins.vel_ned_m_s)
                .or(p.gnss.vel_ned_m_s)
                .map(f3),
            ypr_deg: c.ypr_deg.or(p.attitude.ypr_deg).map(f3),
        });
    }
}

fn ubx(m: &UbxMessage, out: &mut RawContent, by_source: &mut [Vec<NavPoint>; SOURCES]) {
    match m {
        UbxMessage::NavPvt(p) if p.fix_ok() && (2..=4).contains(&p.fix_type) => {
            // valid bits 0 and 1: UTC date and time valid.
            let t = if p.valid & 3 == 3 {
                utc_to_gpst(unix_from_civil(&Civil {
                    year: i64::from(p.year),
                    month: u32::from(p.month),
                    day: u32::from(p.day),
                    hour: u32::from(p.hour),
                    minute: u32::from(p.min),
                    second: f64::from(p.sec) + f64::from(p.nano_ns) * 1e-9,
                }))
            } else {
                f64::from(p.i_tow_ms) * 1e-3
            };
            by_source[SRC_UBX].push(NavPoint {
                t_s: t,
                lat_deg: p.lat_deg(),
                lon_deg: p.lon_deg(),
                alt_m: p.height_m(),
                vel_ned_m_s: Some(p.vel_ned_m_s()),
                ypr_deg: None,
            });
        }
        UbxMessage::EsfMeas(e) => {
            let mut gyr = [None; 3];
            let mut acc = [None; 3];
            for d in &e.data {
                let v = d.si_value();
                match d.data_type {
                    14 => gyr[0] = v,
                    13 => gyr[1] = v,
                    5 => gyr[2] = v,
                    16 => acc[0] = v,
                    17 => acc[1] = v,
                    18 => acc[2] = v,
                    _ => {}
                }
            }
            let tri = |a: [Option<f64>; 3]| Some(Vector3::new(a[0]?, a[1]?, a[2]?));
            let (g, a) = (tri(gyr), tri(acc));
            if g.is_some() || a.is_some() {
                out.samples.push(SensorSample {
                    t_s: f64::from(e.calib_ttag_ms.unwrap_or(e.time_tag)) * 1e-3,
                    gyr_rad_s: g,
                    acc_m_s2: a,
                    mag_ut: None,
                    extras: vec![],
                });
            }
        }
        _ => {}
    }
}

/// Reads and decodes a whole raw log.
pub fn read_raw(path: &Path, rate_hz: Option<f64>) -> anyhow::Result<RawContent> {
    let mut file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut out = RawContent::default();
    let mut ex = Extractor::new(rate_hz);
    let mut splitter = Splitter::new();
    let mut buf = vec![0u8; 1 << 16];
    let mut eof = false;
    while !eof {
        let n = file
            .read(&mut buf)
            .with_context(|| format!("reading {}", path.display()))?;
        if n == 0 {
            splitter.finish();
            eof = true;
        } else {
            splitter.push(&buf[..n]);
        }
        while let Some(frame) = splitter.next_frame() {
            match decode(&frame) {
                Ok(msg) => ex.add(&msg, &mut out)?,
                Err(_) => out.undecoded += 1,
            }
        }
    }
    ex.finish(&mut out);
    out.counters = *splitter.counters();
    Ok(out)
}

fn read_nav_csv(path: &Path, epoch_utc: Option<f64>) -> anyhow::Result<Vec<NavPoint>> {
    let mut r = SensorCsvReader::open(path)?;
    let s = r.schema();
    let col = |n: &str| s.extra_index(n);
    let (Some(lat), Some(lon), Some(alt)) = (col("lat_deg"), col("lon_deg"), col("alt_m")) else {
        bail!(
            "{}: a navigation CSV needs columns lat_deg, lon_deg and alt_m",
            path.display()
        );
    };
    let vel = [col("vel_n_m_s"), col("vel_e_m_s"), col("vel_d_m_s")];
    let ypr = [col("yaw_deg"), col("pitch_deg"), col("roll_deg")];
    let t_utc = col("t_utc_s");
    let mut points = vec![];
    let mut sample = SensorSample::default();
    while r.read_sample(&mut sample)? {
        let e = &sample.extras;
        let three = |c: [Option<usize>; 3]| -> Option<[f64; 3]> {
            let v = [e[c[0]?], e[c[1]?], e[c[2]?]];
            v.iter().all(|x| x.is_finite()).then_some(v)
        };
        let t_s = match (t_utc, epoch_utc) {
            (Some(i), _) => utc_to_gpst(e[i]),
            (None, _) if sample.t_s >= ABSOLUTE_T_S => sample.t_s,
            (None, Some(ep)) => utc_to_gpst(ep + sample.t_s),
            (None, None) => sample.t_s,
        };
        points.push(NavPoint {
            t_s,
            lat_deg: e[lat],
            lon_deg: e[lon],
            alt_m: e[alt],
            vel_ned_m_s: three(vel),
            ypr_deg: three(ypr),
        });
    }
    Ok(points)
}

fn read_sensor_csv(path: &Path) -> anyhow::Result<Vec<SensorSample>> {
    let mut r = SensorCsvReader::open(path)?;
    let mut out = vec![];
    let mut s = SensorSample::default();
    while r.read_sample(&mut s)? {
        out.push(SensorSample {
            extras: vec![],
            ..s.clone()
        });
    }
    Ok(out)
}

fn ext(p: &Path) -> String {
    p.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn infer_from(path: &Path) -> anyhow::Result<From> {
    if ext(path) != "csv" {
        return Ok(From::Raw);
    }
    let mut head = String::new();
    File::open(path)
        .with_context(|| format!("opening {}", path.display()))?
        .take(4096)
        .read_to_string(&mut head)
        .ok();
    let header = head.lines().next().unwrap_or("");
    Ok(if header.split(',').any(|c| c.trim() == "lat_deg") {
        From::NavCsv
    } else {
        From::SensorCsv
    })
}

fn infer_to(path: &Path, has_samples: bool) -> anyhow::Result<To> {
    if path.as_os_str().to_string_lossy().ends_with('/') || path.is_dir() {
        return Ok(To::Ros2bag);
    }
    Ok(match ext(path).as_str() {
        "csv" if has_samples => To::SensorCsv,
        "csv" => To::NavCsv,
        "nmea" => To::Nmea,
        "vna" | "vn" => To::VnAscii,
        "vnb" => To::VnBinary,
        "gpx" => To::Gpx,
        "kml" => To::Kml,
        "geojson" | "json" => To::Geojson,
        "mcap" => To::Mcap,
        e => bail!(
            "cannot infer the output format from extension `.{e}`: pass --to (a path ending in `/` is a ROS 2 bag directory)"
        ),
    })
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

/// Writes a point as NMEA GGA + RMC (+ HDT with a yaw).
pub fn write_nmea_point(
    out: &mut String,
    talker: &str,
    p: &NavPoint,
    utc: f64,
) -> anyhow::Result<()> {
    let c = sextant_io::export::time::civil_from_unix(utc);
    let time = Some(nmea::UtcTime {
        hour: c.hour as u8,
        minute: c.minute as u8,
        second: c.second,
    });
    let n = sextant::earth::geoid::undulation(p.lat_deg.to_radians(), p.lon_deg.to_radians())
        .map_err(|e| anyhow::anyhow!("geoid at {} {}: {e}", p.lat_deg, p.lon_deg))?;
    let gga = nmea::Gga {
        time,
        lat_deg: Some(p.lat_deg),
        lon_deg: Some(p.lon_deg),
        quality: 1,
        num_sats: Some(12),
        hdop: Some(1.0),
        alt_msl_m: Some(p.alt_m - n),
        geoid_sep_m: Some(n),
        ..Default::default()
    };
    nmea::write_gga(out, talker, &gga)?;
    let (speed, course) = match p.vel_ned_m_s {
        Some([vn, ve, _]) => {
            let c = ve.atan2(vn).to_degrees();
            (
                Some(vn.hypot(ve)),
                Some(if c < 0.0 { c + 360.0 } else { c }),
            )
        }
        None => (None, None),
    };
    let rmc = nmea::Rmc {
        time,
        valid: true,
        lat_deg: Some(p.lat_deg),
        lon_deg: Some(p.lon_deg),
        speed_m_s: speed,
        course_deg: course,
        date: Some(nmea::Date {
            year: c.year as u16,
            month: c.month as u8,
            day: c.day as u8,
        }),
        mag_var_deg: None,
        mode: Some('A'),
    };
    nmea::write_rmc(out, talker, &rmc)?;
    if let Some(ypr) = p.ypr_deg {
        let h = ypr[0].rem_euclid(360.0);
        nmea::write_hdt(
            out,
            talker,
            &nmea::Hdt {
                heading_deg: Some(h),
            },
        )?;
    }
    Ok(())
}

/// A point as a `$VNINS` line (status 0x0002 = INS tracking, uncertainties 0).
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
        att_u_deg: 0.0,
        pos_u_m: 0.0,
        vel_u_m_s: 0.0,
    }))
    .to_line(Checksum::Xor8)
}

fn create(path: &Path) -> anyhow::Result<BufWriter<File>> {
    Ok(BufWriter::new(
        File::create(path).with_context(|| format!("creating {}", path.display()))?,
    ))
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

/// Runs `sextant convert`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let epoch = match &args.epoch {
        Some(e) => Some(parse_utc(e).with_context(|| {
            format!("--epoch `{e}`: expected UTC like 2024-08-27T17:30:00Z or Unix seconds")
        })?),
        None => None,
    };
    let from = match args.from {
        Some(f) => f,
        None => infer_from(&args.input)?,
    };
    let (samples, points) = match from {
        From::Raw => {
            let raw = read_raw(&args.input, args.rate_hz)?;
            let c = raw.counters;
            eprintln!(
                "{}: {} bytes; frames VN ASCII {}, VN binary {}, NMEA {}, UBX {}; rejected {} (checksum {}, malformed {}); undecoded {}; skipped bytes {}",
                args.input.display(), c.bytes_in, c.accepted[0], c.accepted[1], c.accepted[2], c.accepted[3],
                c.rejected(), c.rejected_checksum, c.rejected_malformed, raw.undecoded, c.skipped_bytes
            );
            if raw.untimed_dropped > 0 {
                eprintln!(
                    "dropped {} untimed VectorNav ASCII IMU messages: pass --rate-hz to keep them",
                    raw.untimed_dropped
                );
            }
            (raw.samples, raw.points)
        }
        From::SensorCsv => (read_sensor_csv(&args.input)?, vec![]),
        From::NavCsv => (vec![], read_nav_csv(&args.input, epoch)?),
    };
    let to = match args.to {
        Some(t) => t,
        None => infer_to(&args.output, !samples.is_empty())?,
    };
    let need_points = || -> anyhow::Result<()> {
        if points.is_empty() {
            bail!(
                "{}: no navigation positions to write as {to:?}",
                args.input.display()
            );
        }
        Ok(())
    };
    match to {
        To::SensorCsv => write_sensor_csv(&args.output, &samples)?,
        To::NavCsv => {
            need_points()?;
            let cols = [
                "t_s",
                "lat_deg",
                "lon_deg",
                "alt_m",
                "vel_n_m_s",
                "vel_e_m_s",
                "vel_d_m_s",
                "yaw_deg",
                "pitch_deg",
                "roll_deg",
            ];
            let mut w = NumericCsvWriter::create(&args.output, &cols)?;
            for p in &points {
                let v = p.vel_ned_m_s.unwrap_or([f64::NAN; 3]);
                let a = p.ypr_deg.unwrap_or([f64::NAN; 3]);
                w.write_row(&[
                    p.t_s, p.lat_deg, p.lon_deg, p.alt_m, v[0], v[1], v[2], a[0], a[1], a[2],
                ])?;
            }
            w.flush()?;
        }
        To::Nmea => {
            need_points()?;
            let mut out = create(&args.output)?;
            let mut s = String::new();
            for p in &points {
                s.clear();
                write_nmea_point(&mut s, &args.talker, p, point_utc(p, epoch)?)?;
                out.write_all(s.as_bytes())?;
            }
            out.flush()?;
        }
        To::VnAscii => {
            let mut out = create(&args.output)?;
            if points.is_empty() {
                for s in &samples {
                    let line = AsciiMessage::Async(AsyncMessage::Mar(Mar {
                        mag_gauss: s.mag_ut.map_or([0.0; 3], |m| (m / UT_PER_GAUSS).into()),
                        accel_m_s2: s.acc_m_s2.map_or([0.0; 3], Into::into),
                        gyro_rad_s: s.gyr_rad_s.map_or([0.0; 3], Into::into),
                    }))
                    .to_line(Checksum::Xor8);
                    out.write_all(line.as_bytes())?;
                }
            } else {
                for p in &points {
                    let t = utc_to_gpst(point_utc(p, epoch)?);
                    out.write_all(vn_ins_line(&NavPoint { t_s: t, ..*p }).as_bytes())?;
                }
            }
            out.flush()?;
        }
        To::VnBinary => {
            let mut out = create(&args.output)?;
            let mut buf = vec![];
            for s in &samples {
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
            out.flush()?;
        }
        To::Mcap => {
            let mut w = McapWriter::new(create(&args.output)?)?;
            write_ros_messages(&mut w, &samples, &points, epoch)?;
            w.finish()?;
        }
        To::Ros2bag => {
            let mut bag = Ros2BagWriter::create(&args.output)?;
            write_ros_messages(bag.mcap(), &samples, &points, epoch)?;
            let stats = bag.finish()?;
            eprintln!(
                "ROS 2 bag {}: {} /imu, {} /odom messages",
                args.output.display(),
                stats.imu.count,
                stats.odom.count
            );
        }
        To::Gpx | To::Kml | To::Geojson => {
            need_points()?;
            let t = track(&points, epoch)?;
            let mut out = create(&args.output)?;
            match to {
                To::Gpx => gpx::write_gpx(&mut out, &args.name, &t)?,
                To::Kml => kml::write_kml(&mut out, &args.name, &t)?,
                _ => geojson::write_geojson(&mut out, &args.name, &t)?,
            }
            out.flush()?;
        }
    }
    eprintln!(
        "wrote {} ({} samples, {} positions read)",
        args.output.display(),
        samples.len(),
        points.len()
    );
    Ok(())
}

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
fn write_ros_messages<W: Write + std::io::Seek>(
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
        w.write_imu(&ImuMsg {
            t_s: s.t_s,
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

fn write_sensor_csv(path: &Path, samples: &[SensorSample]) -> anyhow::Result<()> {
    let Some(first) = samples.first() else {
        bail!("no IMU samples to write as sensor CSV (try --to nav-csv)");
    };
    let layout = SensorLayout {
        gyr: first.gyr_rad_s.map(|_| Default::default()),
        acc: first.acc_m_s2.map(|_| Default::default()),
        mag: first.mag_ut.map(|_| Default::default()),
        extras: vec![],
    };
    let mut w = SensorCsvWriter::create(path, layout)?;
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
    if skipped > 0 {
        eprintln!(
            "skipped {skipped} samples with other sensors than the first or going back in time"
        );
    }
    Ok(())
}
