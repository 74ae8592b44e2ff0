//! Time scales at the edges: seconds since 1970-01-01 in GPS time (GPST, no leap seconds) ↔
//! UTC, GPS week/time of week, and ISO 8601 UTC text. GPST − UTC is taken from the leap second
//! table of `sextant::gnss::time` (IERS Bulletin C; 18 s since 2017-01-01).

use sextant::gnss::time::leap_seconds_at_unix_utc_s;

/// 1980-01-06 00:00:00 UTC (the GPS epoch) in Unix seconds.
pub const GPS_EPOCH_UNIX_S: f64 = 315_964_800.0;
/// Seconds in a GPS week.
pub const WEEK_S: f64 = 604_800.0;
/// Times at or above this many seconds (1973-03-03) are absolute, since 1970; smaller ones
/// are relative (a sensor clock, simulation time).
pub const ABSOLUTE_T_S: f64 = 1e8;

/// GPST − UTC (s) at UTC Unix time `utc_s`, from the core's leap-second table.
pub fn leap_seconds_at_utc(utc_s: f64) -> f64 {
    f64::from(leap_seconds_at_unix_utc_s(utc_s))
}

/// UTC Unix seconds → GPST seconds since 1970.
pub fn utc_to_gpst(utc_s: f64) -> f64 {
    utc_s + leap_seconds_at_utc(utc_s)
}

/// GPST seconds since 1970 → UTC Unix seconds.
pub fn gpst_to_utc(gpst_s: f64) -> f64 {
    let guess = gpst_s - leap_seconds_at_utc(gpst_s);
    gpst_s - leap_seconds_at_utc(guess)
}

/// GPS week and time of week → GPST seconds since 1970.
pub fn gpst_from_week_tow(week: u16, tow_s: f64) -> f64 {
    GPS_EPOCH_UNIX_S + f64::from(week) * WEEK_S + tow_s
}

/// GPST seconds since 1970 → (week, time of week, s).
pub fn week_tow_from_gpst(gpst_s: f64) -> (u16, f64) {
    let since = gpst_s - GPS_EPOCH_UNIX_S;
    let week = (since / WEEK_S).floor();
    (
        week.clamp(0.0, f64::from(u16::MAX)) as u16,
        since - week * WEEK_S,
    )
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's `days_from_civil`).
pub fn days_from_civil(year: i64, month: u32, day: u32) -> i64 {
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(month);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// (year, month, day) of a day count since 1970-01-01 (inverse of [`days_from_civil`]).
pub fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// A broken-down UTC time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Civil {
    /// Year.
    pub year: i64,
    /// Month, 1–12.
    pub month: u32,
    /// Day, 1–31.
    pub day: u32,
    /// Hour.
    pub hour: u32,
    /// Minute.
    pub minute: u32,
    /// Seconds with fraction.
    pub second: f64,
}

/// UTC Unix seconds → broken-down time (milliseconds rounded first so 59.9996 s carries).
pub fn civil_from_unix(utc_s: f64) -> Civil {
    let ms = (utc_s * 1000.0).round() as i64;
    let days = ms.div_euclid(86_400_000);
    let rem = ms.rem_euclid(86_400_000);
    let (year, month, day) = civil_from_days(days);
    Civil {
        year,
        month,
        day,
        hour: (rem / 3_600_000) as u32,
        minute: (rem / 60_000 % 60) as u32,
        second: (rem % 60_000) as f64 / 1000.0,
    }
}

/// Broken-down UTC → Unix seconds.
pub fn unix_from_civil(c: &Civil) -> f64 {
    days_from_civil(c.year, c.month, c.day) as f64 * 86_400.0
        + f64::from(c.hour * 3600 + c.minute * 60)
        + c.second
}

/// ISO 8601 UTC text with milliseconds: `2024-08-27T17:30:00.250Z`.
pub fn iso8601_utc(utc_s: f64) -> String {
    let c = civil_from_unix(utc_s);
    format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:06.3}Z",
        c.year, c.month, c.day, c.hour, c.minute, c.second
    )
}

/// Years [`parse_utc`] accepts: the four-digit years of ISO 8601's basic calendar form. Beyond
/// them the day count of [`days_from_civil`] would overflow (a year near 10¹⁴ or more) long
/// before a time means anything to a navigation record.
pub const UTC_YEARS: core::ops::RangeInclusive<i64> = 0..=9999;

/// Parses an ISO 8601 / xsd:dateTime time, `YYYY-MM-DDTHH:MM:SS[.fff]` followed by `Z`, a UTC
/// offset (`+hh:mm`, `-hh:mm`, `+hhmm` or `+hh`: the local time minus the offset is UTC) or
/// nothing (taken as UTC), or a plain number of Unix seconds, as UTC Unix seconds.
/// `None` for anything else: a year outside [`UTC_YEARS`], a month, day, hour or minute out of
/// range, seconds that are not a finite number in [0, 61) (60.x is a leap second), or an offset
/// beyond ±14:00 (the widest in use; xsd:dateTime's limit).
pub fn parse_utc(text: &str) -> Option<f64> {
    if let Ok(v) = text.parse::<f64>() {
        return v.is_finite().then_some(v);
    }
    let t = text.strip_suffix('Z').unwrap_or(text);
    let (date, clock) = t.split_once(['T', ' ']).unwrap_or((t, "00:00:00"));
    let (clock, offset_s) = split_utc_offset(clock)?;
    let mut d = date.split('-');
    let year: i64 = d.next()?.parse().ok()?;
    let month: u32 = d.next()?.parse().ok()?;
    let day: u32 = d.next()?.parse().ok()?;
    let mut c = clock.split(':');
    let hour: u32 = c.next()?.parse().ok()?;
    let minute: u32 = c.next().unwrap_or("0").parse().ok()?;
    let second: f64 = c.next().unwrap_or("0").parse().ok()?;
    if !UTC_YEARS.contains(&year)
        || !(1..=12).contains(&month)
        || !(1..=31).contains(&day)
        || hour > 23
        || minute > 59
        || !(0.0..61.0).contains(&second)
    {
        return None;
    }
    Some(
        unix_from_civil(&Civil {
            year,
            month,
            day,
            hour,
            minute,
            second,
        }) - offset_s,
    )
}

/// Splits a trailing UTC offset (`+hh:mm`, `-hh:mm`, `+hhmm`, `+hh`) off the clock part of an
/// ISO 8601 time: the clock without it and the offset in seconds (0 when there is none).
/// `None` when the offset is malformed or beyond ±14:00.
fn split_utc_offset(clock: &str) -> Option<(&str, f64)> {
    let Some(p) = clock.rfind(['+', '-']) else {
        return Some((clock, 0.0));
    };
    let sign = if clock.as_bytes()[p] == b'-' {
        -1.0
    } else {
        1.0
    };
    let zone = &clock[p + 1..];
    // Digits only below: anything else (a multi-byte character, where a byte split would
    // panic) is malformed.
    if !zone.is_ascii() {
        return None;
    }
    let (hh, mm) = match zone.split_once(':') {
        Some((h, m)) => (h, m),
        None if zone.len() == 4 => zone.split_at(2),
        None => (zone, "0"),
    };
    let all_digits =
        |s: &str| !s.is_empty() && s.len() <= 2 && s.bytes().all(|b| b.is_ascii_digit());
    if !all_digits(hh) || !all_digits(mm) {
        return None;
    }
    let (hh, mm): (u32, u32) = (hh.parse().ok()?, mm.parse().ok()?);
    if mm > 59 || hh * 60 + mm > 14 * 60 {
        return None;
    }
    Some((&clock[..p], sign * f64::from(hh * 3600 + mm * 60)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A four-byte offset that is not four characters (found by the `track` fuzz target: a
    /// split inside a multi-byte character panicked; input kept as
    /// `fuzz/corpus/track/found_multibyte_utc_offset`) is malformed, not a panic.
    #[test]
    fn a_multibyte_offset_is_malformed() {
        assert_eq!(parse_utc("2024-01-01T00:00:00+0\u{fffd}"), None);
        assert_eq!(parse_utc("2024-01-01T00:00:00-\u{e9}12"), None);
        assert_eq!(parse_utc("2024-01-01T00:00:00+0100"), Some(1_704_063_600.0));
    }

    #[test]
    fn calendar_and_leaps() {
        assert_eq!(
            days_from_civil(1980, 1, 6) * 86_400,
            GPS_EPOCH_UNIX_S as i64
        );
        assert_eq!(civil_from_days(days_from_civil(2024, 2, 29)), (2024, 2, 29));
        assert_eq!(iso8601_utc(1_724_779_800.25), "2024-08-27T17:30:00.250Z");
        assert_eq!(parse_utc("2024-08-27T17:30:00.25Z"), Some(1_724_779_800.25));
        assert_eq!(parse_utc("9999-12-31T23:59:60.5Z"), Some(253_402_300_800.5));
        assert_eq!(leap_seconds_at_utc(1_724_779_800.0), 18.0);
        assert_eq!(leap_seconds_at_utc(GPS_EPOCH_UNIX_S), 0.0);
        let g = utc_to_gpst(1_724_779_800.0);
        assert_eq!(gpst_to_utc(g), 1_724_779_800.0);
        let (w, tow) = week_tow_from_gpst(gpst_from_week_tow(2329, 345_600.5));
        assert_eq!((w, tow), (2329, 345_600.5));
    }

    /// xsd:dateTime allows a UTC offset (GPX from phones and fitness apps carry local time with
    /// one): 19:30:01+02:00 is 17:30:01Z. The expected Unix time 1 724 779 801 is that of
    /// 2024-08-27T17:30:01Z (`date -u -d 2024-08-27T17:30:01Z +%s`).
    #[test]
    fn utc_offsets_are_applied() {
        let utc = Some(1_724_779_801.0);
        for text in [
            "2024-08-27T17:30:01Z",
            "2024-08-27T17:30:01",
            "2024-08-27T19:30:01+02:00",
            "2024-08-27T19:30:01+0200",
            "2024-08-27T19:30:01+02",
            "2024-08-27T12:00:01-05:30",
            "2024-08-27T17:30:01+00:00",
        ] {
            assert_eq!(parse_utc(text), utc, "{text}");
        }
        assert_eq!(
            parse_utc("2024-08-27T19:30:01.25+02:00"),
            Some(1_724_779_801.25)
        );
        for text in [
            "2024-08-27T19:30:01+15:00",
            "2024-08-27T19:30:01+02:60",
            "2024-08-27T19:30:01+",
            "2024-08-27T19:30:01+2:3:4",
            "2024-08-27T19:30:01+ab:00",
        ] {
            assert_eq!(parse_utc(text), None, "{text}");
        }
    }

    /// A year of 19 digits used to overflow the day count (found by fuzzing `convert_read`);
    /// non-finite or negative seconds used to pass as a time.
    #[test]
    fn absurd_years_and_seconds_are_not_times() {
        for text in [
            "9223372036854775807-01-01T00:00:00Z",
            "100000000000000-01-01T00:00:00Z",
            "10000-01-01T00:00:00Z",
            "2024-08-27T17:30:infZ",
            "2024-08-27T17:30:NaNZ",
            "2024-08-27T17:30:-1Z",
            "2024-08-27T17:30:61Z",
        ] {
            assert_eq!(parse_utc(text), None, "{text}");
        }
    }
}
