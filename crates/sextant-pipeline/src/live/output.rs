//! Output formats of the live pipeline: how a [`Solution`] is written as NMEA, VectorNav
//! ASCII, VectorNav binary or CSV to any byte sink.
//!
//! | format | position solution | attitude solution (AHRS) |
//! |---|---|---|
//! | `nmea` | a receiver's NMEA epoch as received (+ HDT of a computed heading); else GGA, RMC (+ VTG with a speed, HDT with a heading) from the receiver's fields (module `nmea`) | THS (mode A with magnetic heading, E relative) + HDT when the heading is magnetic |
//! | `vn-ascii` (= `vn-ypr`) | `$VNINS` | `$VNYPR` |
//! | `vn-qtn` | `$VNINS` | `$VNQTN` (scalar last) |
//! | `vn-binary` | binary, common group: GPS time, YPR, LLA, NED velocity | binary, common group: TimeStartup (the sample's sensor time), YPR, quaternion |
//! | `csv` | `host_s,t_s,t_valid_host_s,lat_deg,lon_deg,alt_m` (+ `vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg`, the GNSS/INS CSV names, when the first solution has velocity and attitude) | the AHRS estimate columns |
//!
//! VectorNav lines carry the 8-bit XOR checksum and the device's number formats. A CSV output
//! takes its columns from its first solution and skips solutions of the other kind.

use std::io::Write;

use sextant_io::export::time::GPS_EPOCH_UNIX_S;
use sextant_io::nmea;
use sextant_io::sensor_csv::NumericCsvWriter;
use sextant_io::vectornav::ascii::{Qtn, Ypr};
use sextant_io::vectornav::binary::CommonGroup;
use sextant_io::vectornav::{AsciiMessage, AsyncMessage, BinaryPacket, Checksum};

use super::filter::{AttitudeSolution, Solution};
use super::fix::Fix;
use super::nmea::{hdt, wrap_360, write_fix};
use crate::ahrs::{estimate_row, Frame, COLUMNS};
use crate::convert::{vn_ins_line, ABSOLUTE_T_S};

/// Output formats.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Format {
    /// NMEA 0183.
    Nmea,
    /// VectorNav ASCII, attitude as `$VNYPR`.
    VnYpr,
    /// VectorNav ASCII, attitude as `$VNQTN`.
    VnQtn,
    /// VectorNav binary packets (common group).
    VnBinary,
    /// CSV.
    Csv,
}

impl Format {
    /// The format named `name`: `nmea`, `vn-ascii` (= `vn-ypr`), `vn-qtn`, `vn-binary`, `csv`.
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "nmea" => Format::Nmea,
            "vn-ascii" | "vn-ypr" => Format::VnYpr,
            "vn-qtn" => Format::VnQtn,
            "vn-binary" => Format::VnBinary,
            "csv" => Format::Csv,
            _ => return None,
        })
    }
}

/// Columns of a position CSV: the live times, then the first columns of the GNSS/INS CSV
/// (`t_s`, position, NED velocity, roll/pitch/yaw: same names and units); the last six only
/// when the first solution has velocity and attitude (an INS).
pub const NAV_COLUMNS: [&str; 12] = {
    let ins = &crate::ins::output::COLUMNS;
    [
        "host_s",
        ins[0],
        "t_valid_host_s",
        ins[1],
        ins[2],
        ins[3],
        ins[4],
        ins[5],
        ins[6],
        ins[7],
        ins[8],
        ins[9],
    ]
};

/// Which rows a CSV output takes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum CsvRows {
    /// AHRS attitude (the `sextant ahrs` columns).
    Attitude,
    /// Positions: the first 6 [`NAV_COLUMNS`].
    Position,
    /// Positions with velocity and attitude: all [`NAV_COLUMNS`].
    Navigation,
}

/// A byte sink of an output: a file, stdout, a device or a socket.
pub type Sink = Box<dyn Write>;

enum State {
    Text(Sink),
    Csv(NumericCsvWriter<Sink>, CsvRows),
    /// Only while switching states.
    Empty,
}

/// One output: a format written to a sink.
pub struct Output {
    format: Format,
    state: State,
    text: String,
    /// Solutions written.
    pub written: u64,
}

/// Context of a solution: the chunk's host stamp and the mapped time of validity.
#[derive(Debug, Clone, Copy)]
pub struct Stamp {
    /// Host time of the chunk that produced the solution, s.
    pub host_s: f64,
    /// Sensor time mapped to host time (time of validity), s; NaN if not yet known.
    pub t_valid_host_s: f64,
}

impl Output {
    /// An output writing `format` to `sink`.
    pub fn new(format: Format, sink: Sink) -> Self {
        Output {
            format,
            state: State::Text(sink),
            text: String::new(),
            written: 0,
        }
    }

    /// Writes one solution.
    pub fn write(&mut self, sol: &Solution, stamp: Stamp, talker: &str) -> anyhow::Result<()> {
        self.text.clear();
        match (self.format, sol) {
            (Format::Csv, _) => return self.write_csv(sol, stamp),
            (Format::VnBinary, _) => return self.write_binary(sol),
            (Format::Nmea, Solution::Nav(f)) => write_fix(&mut self.text, talker, f)?,
            (Format::Nmea, Solution::Attitude(a)) => nmea_heading(&mut self.text, talker, a)?,
            (Format::VnYpr | Format::VnQtn, Solution::Nav(f)) => {
                self.text.push_str(&vn_ins_line(&f.point));
            }
            (Format::VnYpr, Solution::Attitude(a)) => {
                let (roll, pitch, yaw) = a.estimate.q_nb.euler_angles();
                AsciiMessage::Async(AsyncMessage::Ypr(Ypr {
                    ypr_deg: [yaw, pitch, roll].map(f64::to_degrees),
                }))
                .write(&mut self.text, Checksum::Xor8);
            }
            (Format::VnQtn, Solution::Attitude(a)) => {
                let q = a.estimate.q_nb.quaternion();
                AsciiMessage::Async(AsyncMessage::Qtn(Qtn {
                    quat_xyzw: [q.i, q.j, q.k, q.w],
                }))
                .write(&mut self.text, Checksum::Xor8);
            }
        }
        if let State::Text(sink) = &mut self.state {
            sink.write_all(self.text.as_bytes())?;
        }
        self.written += 1;
        Ok(())
    }

    fn write_binary(&mut self, sol: &Solution) -> anyhow::Result<()> {
        let f32s = |a: [f64; 3]| a.map(|v| v as f32);
        let common = match sol {
            Solution::Attitude(a) => {
                let (roll, pitch, yaw) = a.estimate.q_nb.euler_angles();
                let q = a.estimate.q_nb.quaternion();
                CommonGroup {
                    time_startup_ns: (a.t_s.is_finite() && a.t_s >= 0.0)
                        .then(|| (a.t_s * 1e9).round() as u64),
                    ypr_deg: Some(f32s([yaw, pitch, roll].map(f64::to_degrees))),
                    quat_xyzw: Some([q.i, q.j, q.k, q.w].map(|v| v as f32)),
                    ..Default::default()
                }
            }
            Solution::Nav(Fix { point: p, .. }) => CommonGroup {
                time_gps_ns: (p.t_s >= ABSOLUTE_T_S)
                    .then(|| ((p.t_s - GPS_EPOCH_UNIX_S) * 1e9).round() as u64),
                ypr_deg: p.ypr_deg.map(f32s),
                position_lla: Some([p.lat_deg, p.lon_deg, p.alt_m]),
                vel_ned_m_s: p.vel_ned_m_s.map(f32s),
                ..Default::default()
            },
        };
        let mut bytes = vec![];
        BinaryPacket {
            common,
            ..Default::default()
        }
        .write(&mut bytes)?;
        if let State::Text(sink) = &mut self.state {
            sink.write_all(&bytes)?;
        }
        self.written += 1;
        Ok(())
    }

    fn write_csv(&mut self, sol: &Solution, stamp: Stamp) -> anyhow::Result<()> {
        let rows = match sol {
            Solution::Attitude(_) => CsvRows::Attitude,
            Solution::Nav(Fix { point: p, .. })
                if p.vel_ned_m_s.is_some() && p.ypr_deg.is_some() =>
            {
                CsvRows::Navigation
            }
            Solution::Nav(_) => CsvRows::Position,
        };
        self.state = match std::mem::replace(&mut self.state, State::Empty) {
            State::Text(sink) => {
                let columns: &[&str] = match rows {
                    CsvRows::Attitude => &COLUMNS,
                    CsvRows::Position => &NAV_COLUMNS[..6],
                    CsvRows::Navigation => &NAV_COLUMNS,
                };
                State::Csv(
                    NumericCsvWriter::new(sink, "live CSV output", columns)?,
                    rows,
                )
            }
            other => other,
        };
        let State::Csv(w, kind) = &mut self.state else {
            return Ok(());
        };
        match (sol, *kind) {
            (Solution::Nav(Fix { point: p, .. }), CsvRows::Position | CsvRows::Navigation) => {
                let [vn, ve, vd] = p.vel_ned_m_s.unwrap_or([f64::NAN; 3]);
                let [yaw, pitch, roll] = p.ypr_deg.unwrap_or([f64::NAN; 3]);
                let row = [
                    stamp.host_s,
                    p.t_s,
                    stamp.t_valid_host_s,
                    p.lat_deg,
                    p.lon_deg,
                    p.alt_m,
                    vn,
                    ve,
                    vd,
                    roll,
                    pitch,
                    yaw,
                ];
                w.write_row(if *kind == CsvRows::Navigation {
                    &row
                } else {
                    &row[..6]
                })?
            }
            (Solution::Attitude(a), CsvRows::Attitude) => {
                w.write_row(&estimate_row(a.t_s, &a.estimate, Frame::Ned))?
            }
            _ => return Ok(()),
        }
        self.written += 1;
        Ok(())
    }

    /// Flushes buffered file output.
    pub fn flush(&mut self) -> anyhow::Result<()> {
        match &mut self.state {
            State::Text(s) => s.flush()?,
            State::Csv(w, _) => w.flush()?,
            State::Empty => {}
        }
        Ok(())
    }
}

/// `$xxTHS` (and `$xxHDT` when the heading is magnetic, i.e. true after the declination).
fn nmea_heading(out: &mut String, talker: &str, a: &AttitudeSolution) -> anyhow::Result<()> {
    let (_, _, yaw) = a.estimate.q_nb.euler_angles();
    let heading_deg = wrap_360(yaw.to_degrees());
    if a.heading_referenced {
        hdt(out, talker, heading_deg)?;
    }
    nmea::write_ths(
        out,
        talker,
        &nmea::Ths {
            heading_deg: Some(heading_deg),
            mode: Some(if a.heading_referenced { 'A' } else { 'E' }),
        },
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::NavPoint;

    #[test]
    fn format_names() {
        assert_eq!(Format::from_name("vn-ascii"), Some(Format::VnYpr));
        assert_eq!(Format::from_name("vn-ypr"), Some(Format::VnYpr));
        assert_eq!(Format::from_name("csv"), Some(Format::Csv));
        assert_eq!(Format::from_name("kml"), None);
    }

    #[test]
    fn wrap_360_stays_below_360() {
        assert_eq!(wrap_360(-1e-15), 0.0);
        assert_eq!(wrap_360(-90.0), 270.0);
        assert_eq!(wrap_360(360.0), 0.0);
    }

    /// A sink whose bytes the test reads back.
    #[derive(Clone, Default)]
    struct Shared(std::rc::Rc<std::cell::RefCell<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.borrow_mut().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn position_csv_takes_its_columns_from_the_first_solution() {
        let bytes = Shared::default();
        let mut out = Output::new(Format::Csv, Box::new(bytes.clone()));
        let p = NavPoint {
            t_s: 5.0,
            lat_deg: 45.0,
            lon_deg: 7.0,
            alt_m: 100.0,
            ..Default::default()
        };
        let stamp = Stamp {
            host_s: 10.0,
            t_valid_host_s: 9.5,
        };
        out.write(&Solution::Nav(Fix::computed(p)), stamp, "GN")
            .unwrap();
        // A position with velocity and attitude after a plain one keeps the 6 columns.
        let full = NavPoint {
            vel_ned_m_s: Some([1.0, 0.0, 0.0]),
            ypr_deg: Some([90.0, 0.0, 0.0]),
            ..p
        };
        out.write(&Solution::Nav(Fix::computed(full)), stamp, "GN")
            .unwrap();
        out.flush().unwrap();
        assert_eq!(out.written, 2);
        let text = String::from_utf8(bytes.0.borrow().clone()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(NAV_COLUMNS[..6].join(",").as_str()));
        assert!(lines.all(|l| l.split(',').count() == 6));
    }
}
