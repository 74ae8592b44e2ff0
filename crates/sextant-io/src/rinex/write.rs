//! RINEX 3.04 writers (IGS/RTCM RINEX 3.04 format description): an observation file from an
//! [`ObsHeader`] and its [`ObsEpoch`]s, and a mixed navigation file of GPS, QZSS, Galileo and
//! BeiDou Keplerian ephemerides with the GPS Klobuchar coefficients and leap seconds.
//!
//! Values are written in the description's formats (F14.3 observations, D19.12 orbit
//! parameters with an `E` exponent); an observation too large for F14.3 is written blank. The
//! header's date of file creation is left blank so that a conversion is reproducible byte for
//! byte. Fields an ephemeris does not keep are written as RINEX allows for unknown values:
//! IODC = IODE, the transmission time = toe, the fit interval 0 (4 h).

use std::io::{self, Write};

use sextant::gnss::atmosphere::KlobucharParams;
use sextant::gnss::ephemeris::KeplerEphemeris;
use sextant::gnss::{CalendarTime, Constellation, GpsTime};

use super::obs::{ObsEpoch, ObsHeader};

/// A header line: `content` in columns 1–60, `label` in 61–80.
fn header_line(out: &mut impl Write, content: &str, label: &str) -> io::Result<()> {
    writeln!(out, "{content:<60.60}{label:<20}")
}

/// The calendar time of `t` rounded to 100 ns (so the seconds never print as 60).
fn calendar(t: &GpsTime) -> CalendarTime {
    let sow = (t.sow() * 1e7).round() / 1e7;
    GpsTime::new(t.week(), sow).unwrap_or(*t).to_calendar()
}

/// Writes the observation header; `first` is the time of the first epoch.
pub fn write_obs_header(
    out: &mut impl Write,
    header: &ObsHeader,
    first: &GpsTime,
    program: &str,
) -> io::Result<()> {
    header_line(
        out,
        &format!("{:9.2}{:11}{:<20}{:<20}", 3.04, "", "OBSERVATION DATA", "M"),
        "RINEX VERSION / TYPE",
    )?;
    header_line(out, &format!("{program:<20}"), "PGM / RUN BY / DATE")?;
    header_line(out, &header.marker_name, "MARKER NAME")?;
    header_line(out, "", "OBSERVER / AGENCY")?;
    header_line(out, "", "REC # / TYPE / VERS")?;
    header_line(out, "", "ANT # / TYPE")?;
    let p = header
        .approx_position
        .map_or([0.0; 3], |p| [p.x(), p.y(), p.z()]);
    header_line(
        out,
        &format!("{:14.4}{:14.4}{:14.4}", p[0], p[1], p[2]),
        "APPROX POSITION XYZ",
    )?;
    let d = header.antenna_delta_hen_m;
    header_line(
        out,
        &format!("{:14.4}{:14.4}{:14.4}", d[0], d[1], d[2]),
        "ANTENNA: DELTA H/E/N",
    )?;
    for (system, codes) in &header.codes {
        for (i, chunk) in codes.chunks(13).enumerate() {
            let mut line = if i == 0 {
                format!("{}  {:3}", system.letter(), codes.len())
            } else {
                " ".repeat(6)
            };
            for c in chunk {
                line.push_str(&format!(" {c}"));
            }
            header_line(out, &line, "SYS / # / OBS TYPES")?;
        }
    }
    if let Some(dt) = header.interval_s {
        header_line(out, &format!("{dt:10.3}"), "INTERVAL")?;
    }
    let c = calendar(first);
    header_line(
        out,
        &format!(
            "{:6}{:6}{:6}{:6}{:6}{:13.7}{:5}{:<3}",
            c.year, c.month, c.day, c.hour, c.minute, c.second, "", "GPS"
        ),
        "TIME OF FIRST OBS",
    )?;
    if !header.glonass_channels.is_empty() {
        let slots: Vec<_> = header.glonass_channels.iter().collect();
        for (i, chunk) in slots.chunks(8).enumerate() {
            let mut line = if i == 0 {
                format!("{:3} ", slots.len())
            } else {
                " ".repeat(4)
            };
            for (slot, ch) in chunk {
                line.push_str(&format!("R{slot:02} {ch:2} "));
            }
            header_line(out, &line, "GLONASS SLOT / FRQ #")?;
        }
        header_line(out, "", "GLONASS COD/PHS/BIS")?;
    }
    header_line(out, "", "END OF HEADER")
}

/// Writes one observation epoch in the header's code order.
pub fn write_obs_epoch(out: &mut impl Write, epoch: &ObsEpoch) -> io::Result<()> {
    let c = calendar(&epoch.time);
    write!(
        out,
        "> {:4} {:02} {:02} {:02} {:02}{:11.7}  {}{:3}",
        c.year,
        c.month,
        c.day,
        c.hour,
        c.minute,
        c.second,
        epoch.flag,
        epoch.sats.len()
    )?;
    match epoch.clock_offset_s {
        Some(dt) => writeln!(out, "{:6}{dt:15.12}", "")?,
        None => writeln!(out)?,
    }
    let mut line = String::with_capacity(256);
    for s in &epoch.sats {
        line.clear();
        line.push_str(&s.sat.to_string());
        for (i, v) in s.values.iter().enumerate() {
            match v {
                Some(v) if v.abs() < 1e10 => {
                    line.push_str(&format!("{v:14.3}"));
                    match s.lli.get(i) {
                        Some(&l) if l != 0 => line.push_str(&format!("{}", l % 10)),
                        _ => line.push(' '),
                    }
                    line.push(' ');
                }
                _ => line.push_str(&" ".repeat(16)),
            }
        }
        writeln!(out, "{}", line.trim_end())?;
    }
    Ok(())
}

/// A number in the D19.12 format (one digit before the point, `E` exponent of two digits).
fn d19(v: f64) -> String {
    let v = if v.is_finite() { v } else { 0.0 };
    let s = format!("{v:.12E}");
    let (mantissa, exp) = s.split_once('E').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let sign = if exp < 0 { '-' } else { '+' };
    format!("{mantissa:>15}E{sign}{:02}", exp.abs())
}

/// Writes a navigation file: header (GPS Klobuchar as IONOSPHERIC CORR, LEAP SECONDS) and
/// one record per ephemeris (GPS, QZSS, Galileo, BeiDou; others are skipped and counted).
/// Returns the number of records written and skipped.
pub fn write_nav(
    out: &mut impl Write,
    ephemerides: &[KeplerEphemeris],
    klobuchar: Option<&KlobucharParams>,
    leap_seconds: Option<i32>,
    program: &str,
) -> io::Result<(usize, usize)> {
    header_line(
        out,
        &format!(
            "{:9.2}{:11}{:<20}{:<20}",
            3.04, "", "N: GNSS NAV DATA", "M: Mixed"
        ),
        "RINEX VERSION / TYPE",
    )?;
    header_line(out, &format!("{program:<20}"), "PGM / RUN BY / DATE")?;
    if let Some(k) = klobuchar {
        for (name, v) in [("GPSA", k.alpha), ("GPSB", k.beta)] {
            let mut line = format!("{name} ");
            for x in v {
                line.push_str(&d12(x));
            }
            header_line(out, &line, "IONOSPHERIC CORR")?;
        }
    }
    if let Some(leap) = leap_seconds {
        header_line(out, &format!("{leap:6}"), "LEAP SECONDS")?;
    }
    header_line(out, "", "END OF HEADER")?;
    let (mut written, mut skipped) = (0, 0);
    for e in ephemerides {
        let system = e.sat.system;
        let (toc, toe_sow, week) = match system {
            Constellation::Gps | Constellation::Qzss | Constellation::Galileo => {
                (e.toc, e.toe.sow(), e.toe.week())
            }
            Constellation::Beidou => {
                let (bdt_week, bdt_sow) = e.toe.to_bdt();
                (e.toc.add_seconds(-14.0), bdt_sow, bdt_week)
            }
            _ => {
                skipped += 1;
                continue;
            }
        };
        let c = calendar(&toc);
        writeln!(
            out,
            "{} {:4} {:02} {:02} {:02} {:02} {:02}{}{}{}",
            e.sat,
            c.year,
            c.month,
            c.day,
            c.hour,
            c.minute,
            c.second.round() as u32,
            d19(e.af0_s),
            d19(e.af1_s_s),
            d19(e.af2_s_s2)
        )?;
        let iod = f64::from(e.iode);
        // Orbit 5's second field, orbit 6's last (GPS IODC) and orbit 7's second (BeiDou AODC).
        let (source, last_of_6, second_of_7) = match system {
            Constellation::Galileo => (f64::from(e.data_source), e.tgd_s[1], 0.0),
            Constellation::Beidou => (0.0, e.tgd_s[1], iod),
            _ => (0.0, iod, 0.0),
        };
        let orbits = [
            [iod, e.crs_m, e.delta_n_rad_s, e.m0_rad],
            [e.cuc_rad, e.e, e.cus_rad, e.sqrt_a],
            [toe_sow, e.cic_rad, e.omega0_rad, e.cis_rad],
            [e.i0_rad, e.crc_m, e.omega_rad, e.omega_dot_rad_s],
            [e.idot_rad_s, source, f64::from(week), 0.0],
            [e.accuracy_m, f64::from(e.health), e.tgd_s[0], last_of_6],
            [toe_sow, second_of_7, 0.0, 0.0],
        ];
        for row in orbits {
            writeln!(
                out,
                "    {}{}{}{}",
                d19(row[0]),
                d19(row[1]),
                d19(row[2]),
                d19(row[3])
            )?;
        }
        written += 1;
    }
    Ok((written, skipped))
}

/// A number in the D12.4 format of IONOSPHERIC CORR.
fn d12(v: f64) -> String {
    let s = format!("{v:.4E}");
    let (mantissa, exp) = s.split_once('E').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let sign = if exp < 0 { '-' } else { '+' };
    format!("{mantissa:>8}E{sign}{:02}", exp.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_take_the_fortran_widths() {
        assert_eq!(d19(-3.44484578818e-4), "-3.444845788180E-04");
        assert_eq!(d19(0.0).len(), 19);
        assert_eq!(d19(5153.64527702), " 5.153645277020E+03");
        assert_eq!(d12(1.0245e-8), "  1.0245E-08");
        assert_eq!(d12(-65536.0).len(), 12);
    }
}
