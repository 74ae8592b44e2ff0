//! A [`Fix`] as NMEA 0183: a receiver's NMEA epoch is written as received (its sentences,
//! byte for byte), plus `$xxHDT` when a filter added a heading the receiver did not give.
//! Other fixes (UBX NAV-PVT, VectorNav, a computed INS solution) get GGA, RMC (+ VTG with a
//! speed, HDT with a heading) built from the receiver's own fields where it reported them
//! (time and date, quality, satellites, HDOP, sea-level height and geoid separation, speed,
//! course, mode); a field nobody reported stays empty, never invented. Without a receiver
//! geoid separation the height above sea level uses EGM96. The time is never the host's:
//! a relative time (no date known) is written as a time of day without a date.

use sextant_io::export::time::{civil_from_unix, gpst_to_utc};
use sextant_io::nmea::{self, Date, UtcTime};

use super::fix::Fix;
use crate::convert::ABSOLUTE_T_S;

/// `deg` in [0, 360) (`rem_euclid` can round up to exactly 360.0 for tiny negative angles).
pub(super) fn wrap_360(deg: f64) -> f64 {
    let d = deg.rem_euclid(360.0);
    if d >= 360.0 {
        0.0
    } else {
        d
    }
}

/// UTC date (when absolute) and time of `t_s` (GPS time since 1970, or a time of day).
fn utc_of(t_s: f64) -> (Option<Date>, Option<UtcTime>) {
    if !t_s.is_finite() {
        return (None, None);
    }
    let (date, c) = if t_s >= ABSOLUTE_T_S {
        let c = civil_from_unix(gpst_to_utc(t_s));
        let d = Date {
            year: c.year as u16,
            month: c.month as u8,
            day: c.day as u8,
        };
        (Some(d), c)
    } else {
        (None, civil_from_unix(t_s.rem_euclid(86_400.0)))
    };
    let time = UtcTime {
        hour: c.hour as u8,
        minute: c.minute as u8,
        second: c.second,
    };
    (date, Some(time))
}

/// Writes fix `f` as NMEA sentences to `out` (see the module documentation).
pub fn write_fix(out: &mut String, talker: &str, f: &Fix) -> anyhow::Result<()> {
    let p = &f.point;
    let r = f.receiver.as_deref();
    let computed_heading = p.ypr_deg.map(|ypr| wrap_360(ypr[0]));
    if let Some(r) = r.filter(|r| !r.sentences.is_empty()) {
        out.push_str(&r.sentences);
        if let (Some(h), None) = (computed_heading, r.heading_deg) {
            hdt(out, talker, h)?;
        }
        return Ok(());
    }
    let (date, time) = match r.and_then(|r| r.time) {
        Some(t) => (r.and_then(|r| r.date), Some(t)),
        None => utc_of(p.t_s),
    };
    let n = match r.and_then(|r| r.geoid_sep_m) {
        Some(n) => n,
        None => sextant::earth::geoid::undulation(p.lat_deg.to_radians(), p.lon_deg.to_radians())
            .map_err(|e| anyhow::anyhow!("geoid at {} {}: {e}", p.lat_deg, p.lon_deg))?,
    };
    let msl = r.and_then(|r| r.alt_msl_m).or_else(|| {
        let h = p.alt_m - n;
        h.is_finite().then_some(h)
    });
    nmea::write_gga(
        out,
        talker,
        &nmea::Gga {
            time,
            lat_deg: Some(p.lat_deg),
            lon_deg: Some(p.lon_deg),
            quality: r.and_then(|r| r.quality).unwrap_or(1),
            num_sats: r.and_then(|r| r.num_sats),
            hdop: r.and_then(|r| r.hdop),
            alt_msl_m: msl,
            geoid_sep_m: Some(n),
            ..Default::default()
        },
    )?;
    let from_velocity = p
        .vel_ned_m_s
        .map(|[vn, ve, _]| (vn.hypot(ve), wrap_360(ve.atan2(vn).to_degrees())));
    let speed = r.and_then(|r| r.speed_m_s).or(from_velocity.map(|v| v.0));
    let course = r.and_then(|r| r.course_deg).or(from_velocity.map(|v| v.1));
    let mode = r.and_then(|r| r.mode).unwrap_or('A');
    nmea::write_rmc(
        out,
        talker,
        &nmea::Rmc {
            time,
            valid: true,
            lat_deg: Some(p.lat_deg),
            lon_deg: Some(p.lon_deg),
            speed_m_s: speed,
            course_deg: course,
            date,
            mag_var_deg: None,
            mode: Some(mode),
        },
    )?;
    if speed.is_some() {
        nmea::write_vtg(
            out,
            talker,
            &nmea::Vtg {
                course_true_deg: course,
                course_mag_deg: None,
                speed_m_s: speed,
                mode: Some(mode),
            },
        )?;
    }
    if let Some(h) = computed_heading.or(r.and_then(|r| r.heading_deg)) {
        hdt(out, talker, h)?;
    }
    Ok(())
}

/// Appends `$xxHDT` with `heading_deg` (true).
pub(super) fn hdt(out: &mut String, talker: &str, heading_deg: f64) -> anyhow::Result<()> {
    nmea::write_hdt(
        out,
        talker,
        &nmea::Hdt {
            heading_deg: Some(heading_deg),
        },
    )?;
    Ok(())
}
