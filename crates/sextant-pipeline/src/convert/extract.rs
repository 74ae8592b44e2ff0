//! Samples and navigation points out of decoded device messages: the [`Extractor`] turns
//! VectorNav, NMEA and UBX messages into sensor samples and positions, keeping the positions of
//! the best source present, and [`read_raw`] runs a whole raw log through the stream splitter.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use anyhow::Context;
use nalgebra::Vector3;
use sextant_io::export::time::{
    gpst_from_week_tow, gpst_to_utc, unix_from_civil, utc_to_gpst, Civil, GPS_EPOCH_UNIX_S,
};
use sextant_io::nmea::{self, Sentence};
use sextant_io::sensor_csv::SensorSample;
use sextant_io::stream::{decode, Counters, Message, Splitter};
use sextant_io::ubx::UbxMessage;
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket};

use super::{v3, FixQuality, NavPoint, ABSOLUTE_T_S, UT_PER_GAUSS};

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
    /// Untimed IMU messages dropped for lack of a rate.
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

/// Turns decoded messages into samples and navigation points (of a whole log, or streaming).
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
    /// NMEA GGA fixes get the speed and course (and the date) of the RMC of the same time.
    pub fn finish(&mut self, out: &mut RawContent) {
        let (gga, rmc) = self.by_source.split_at_mut(SRC_RMC);
        merge_rmc(&mut gga[SRC_GGA], &rmc[0]);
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
                    ..Default::default()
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
                    ..Default::default()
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
                        ..Default::default()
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
                            quality: Some(FixQuality {
                                gga_quality: Some(q),
                                num_sats: g.num_sats,
                                hdop: g.hdop,
                            }),
                            ..Default::default()
                        });
                    }
                }
            }
            _ => {}
        }
    }
}

/// Gives each GGA fix the horizontal velocity of the RMC sentence with the same UTC time of
/// day (within 1 ms; both lists in log order) and, for a GGA seen before any date (its time
/// is UTC seconds of day), the RMC's absolute time. RMC has no vertical speed: down velocity
/// is 0.
fn merge_rmc(gga: &mut [NavPoint], rmc: &[NavPoint]) {
    let day = |t: f64| {
        let utc = if t >= ABSOLUTE_T_S { gpst_to_utc(t) } else { t };
        utc.rem_euclid(86_400.0)
    };
    let mut j = 0;
    for g in gga {
        let found = (j..rmc.len().min(j + 4)).find(|&k| {
            let d = (day(rmc[k].t_s) - day(g.t_s)).abs();
            !(1e-3..=86_400.0 - 1e-3).contains(&d)
        });
        let Some(k) = found else { continue };
        j = k + 1;
        let r = &rmc[k];
        if g.vel_ned_m_s.is_none() {
            g.vel_ned_m_s = r.vel_ned_m_s;
        }
        if g.t_s < ABSOLUTE_T_S && r.t_s >= ABSOLUTE_T_S {
            g.t_s = r.t_s;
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
            ..Default::default()
        });
    }
}

fn ubx(m: &UbxMessage, out: &mut RawContent, by_source: &mut [Vec<NavPoint>; SOURCES]) {
    match m {
        UbxMessage::NavPvt(p) if p.fix_ok() && (2..=4).contains(&p.fix_type) => {
            let t = p.time_s();
            // 1-σ per axis as the ROS u-blox driver reads hAcc and vAcc.
            let (h_acc, v_acc, s_acc) = (
                f64::from(p.h_acc_mm) * 1e-3,
                f64::from(p.v_acc_mm) * 1e-3,
                f64::from(p.s_acc_mm_s) * 1e-3,
            );
            by_source[SRC_UBX].push(NavPoint {
                t_s: t,
                lat_deg: p.lat_deg(),
                lon_deg: p.lon_deg(),
                alt_m: p.height_m(),
                vel_ned_m_s: Some(p.vel_ned_m_s()),
                sigma_ned_m: Some([h_acc, h_acc, v_acc]),
                sigma_vel_ned_m_s: Some([s_acc; 3]),
                quality: Some(FixQuality {
                    gga_quality: Some(crate::live::nav_pvt_quality(p)),
                    num_sats: Some(p.num_sv),
                    hdop: None,
                }),
                ..Default::default()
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
