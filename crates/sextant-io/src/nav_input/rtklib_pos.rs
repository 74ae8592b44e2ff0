//! RTKLIB solution files (`.pos`, as written by RTKPOST/RNX2RTKP/RTKRCV) as GNSS fixes.
//!
//! The last `%` header line names the columns. Supported output options:
//! - time `GPST`, `UTC` or `JST` (the header's first column), as `yyyy/mm/dd hh:mm:ss.sss` or
//!   as `week tow`; UTC (and JST = UTC + 9 h) are converted to GPST with the leap-second table
//!   of [`sextant::gnss::time`];
//! - position as `latitude(deg) longitude(deg) height(m)`, as `latitude(d'")` … in degrees,
//!   minutes, seconds, or as `x-ecef(m) y-ecef(m) z-ecef(m)` (converted to latitude, longitude,
//!   ellipsoidal height; σ rotated into north, east, down with the full covariance);
//!   `e/n/u-baseline` solutions are refused (they need the base position);
//! - `Q` → [`GnssQuality`] (1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP), `ns` → satellites,
//!   `sdn sde sdu` (or `sdx …`) → σ (all three zero means not given);
//! - optional velocity `vn ve vu` (turned into north, east, down) or `vx vy vz` (ECEF, rotated
//!   into NED) with their σ.
//!
//! Heights are ellipsoidal (WGS84) unless the reader is told otherwise: RTKPOST writes
//! ellipsoidal heights by default, but a receiver's own solution (NAV-PVT's `hMSL`, written by
//! RTKLIB's converters) is above mean sea level. [`RtklibPosReader::heights`] with
//! [`PosHeight::AboveSeaLevel`] adds the geoid separation N (h = H + N): the receiver's own N
//! when the file's source states it, or EGM96 at each fix.
//!
//! Record time `t_s` is GPST in seconds since 1970-01-01 counted as calendar days of 86 400 s
//! (no leap seconds), i.e. Unix-like seconds on the GPS time scale, correctly rounded from the
//! decimal text: `2025/08/28 17:30:39.749` GPST is `1756402239.749`.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sextant::earth::geoid::ellipsoidal_height;
use sextant::earth::{c_ne, Ecef};
use sextant::gnss::time::{leap_seconds_at_utc, CalendarTime};

use super::error::{quote, NavInputError, NavInputErrorKind};
use super::records::{GnssQuality, GnssRecord, RecordSource};
use super::text::{blank_fields, check_time, count_u32, finite_f64, scan_decimal, LineReader};
use crate::export::time::{days_from_civil, GPS_EPOCH_UNIX_S, WEEK_S};

/// What the height column of an LLH `.pos` file is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PosHeight {
    /// WGS84 ellipsoidal height h (RTKPOST's default).
    #[default]
    Ellipsoidal,
    /// Height above mean sea level H; the reader adds the geoid separation N to give h = H + N.
    AboveSeaLevel(GeoidSeparation),
}

/// The geoid separation N (ellipsoid → geoid, metres) of a sea-level height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GeoidSeparation {
    /// EGM96 at each fix's latitude and longitude ([`sextant::earth::geoid`]).
    Egm96,
    /// One value for the whole file, e.g. the receiver's own model as its documentation states.
    ConstantM(f64),
}

/// The time scale of a `.pos` file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PosTimeScale {
    /// GPS time.
    Gpst,
    /// UTC.
    Utc,
    /// Japan standard time, UTC + 9 h.
    Jst,
}

/// The position format of a `.pos` file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PosFormat {
    /// Latitude, longitude in decimal degrees, height m.
    LlhDegrees,
    /// Latitude, longitude in degrees, minutes, seconds; height m.
    LlhDms,
    /// ECEF x, y, z, m.
    Ecef,
}

/// Most tokens a data line can have (time 2, d m s position 7, 9 more, velocity 9).
const MAX_TOKENS: usize = 48;

/// Data-token indices of the columns.
#[derive(Debug, Clone)]
struct Layout {
    scale: PosTimeScale,
    format: PosFormat,
    pos: [usize; 3],
    q: usize,
    ns: Option<usize>,
    sd: Option<[usize; 6]>,
    vel: Option<[usize; 3]>,
    sdv: Option<[usize; 6]>,
    /// Header name of each data token, for errors.
    names: Vec<String>,
    min_tokens: usize,
}

/// Streams an RTKLIB `.pos` file as [`GnssRecord`]s; see the module documentation.
pub struct RtklibPosReader {
    lines: LineReader,
    layout: Layout,
    previous_t: Option<f64>,
    /// The first data line, read while looking for the header.
    pending: bool,
    height: PosHeight,
}

impl RtklibPosReader {
    /// Opens `path` and reads its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, NavInputError> {
        let mut lines = LineReader::open(path.as_ref())?;
        let mut header: Option<(String, u64)> = None;
        let mut pending = false;
        while lines.next_line()? {
            let text = lines.text()?;
            match text.strip_prefix('%') {
                Some(rest) => {
                    let lower = rest.to_ascii_lowercase();
                    if ["latitude(", "x-ecef(", "e-baseline("]
                        .iter()
                        .any(|k| lower.contains(k))
                    {
                        header = Some((rest.to_string(), lines.line_no()));
                    }
                }
                None => {
                    pending = true;
                    break;
                }
            }
        }
        let Some((header, header_line)) = header else {
            return Err(lines.error(
                None,
                NavInputErrorKind::MissingColumn {
                    expected: "a '%' header line naming the columns (GPST latitude(deg) \
                               longitude(deg) height(m) Q ns …) before the data"
                        .to_string(),
                },
            ));
        };
        let layout = Layout::parse(&header).map_err(|(field, kind)| {
            NavInputError::new(lines.file(), header_line, field.as_deref(), kind)
        })?;
        Ok(Self {
            lines,
            layout,
            previous_t: None,
            pending,
            height: PosHeight::Ellipsoidal,
        })
    }

    /// Tells the reader what its LLH heights are measured from (ECEF files are always
    /// ellipsoidal and ignore this).
    pub fn heights(mut self, height: PosHeight) -> Self {
        self.height = height;
        self
    }

    /// The time scale named in the header.
    pub fn time_scale(&self) -> PosTimeScale {
        self.layout.scale
    }

    /// The position format named in the header.
    pub fn position_format(&self) -> PosFormat {
        self.layout.format
    }

    /// Whether the file has velocity columns.
    pub fn has_velocity(&self) -> bool {
        self.layout.vel.is_some()
    }

    fn parse_line(&self) -> Result<GnssRecord, NavInputError> {
        let l = &self.layout;
        let mut tokens: [&[u8]; MAX_TOKENS] = [&[]; MAX_TOKENS];
        let mut n = 0;
        for t in blank_fields(self.lines.line()) {
            if n < MAX_TOKENS {
                tokens[n] = t;
            }
            n += 1;
        }
        if n < l.min_tokens || n > MAX_TOKENS {
            return Err(self.lines.error(
                None,
                NavInputErrorKind::FieldCount {
                    expected: l.min_tokens.to_string(),
                    found: n,
                },
            ));
        }
        let err = |i: usize, kind| self.lines.error(Some(&l.names[i]), kind);
        let num = |i: usize| finite_f64(tokens[i]).map_err(|k| err(i, k));
        let t_s = time_s(tokens[0], tokens[1], l.scale).map_err(|k| err(0, k))?;
        let quality = GnssQuality::from_code(count_u32(tokens[l.q]).map_err(|k| err(l.q, k))?);
        let n_sat = match l.ns {
            Some(i) => Some(count_u32(tokens[i]).map_err(|k| err(i, k))?),
            None => None,
        };
        let sigma = |idx: &Option<[usize; 6]>| -> Result<Option<[f64; 6]>, NavInputError> {
            let Some(idx) = idx else { return Ok(None) };
            let mut s = [0.0; 6];
            for (k, &i) in idx.iter().enumerate() {
                s[k] = num(i)?;
                if k < 3 && s[k] < 0.0 {
                    return Err(err(
                        i,
                        NavInputErrorKind::BadValue {
                            text: quote(tokens[i]),
                            expected: "a non-negative standard deviation".to_string(),
                        },
                    ));
                }
            }
            Ok((s[..3] != [0.0; 3]).then_some(s))
        };
        let sd = sigma(&l.sd)?;
        let sdv = sigma(&l.sdv)?;
        let vel = match l.vel {
            Some(i) => Some(Vector3::new(num(i[0])?, num(i[1])?, num(i[2])?)),
            None => None,
        };
        let (lat_deg, lon_deg, alt_m, v_ned, sigma_ned, sigma_v_ned) = match l.format {
            PosFormat::LlhDegrees | PosFormat::LlhDms => {
                let (lat, lon) = if l.format == PosFormat::LlhDegrees {
                    (num(l.pos[0])?, num(l.pos[1])?)
                } else {
                    let dms = |i: usize| -> Result<f64, NavInputError> {
                        let (d, m, s) = (num(i)?, num(i + 1)?, num(i + 2)?);
                        let negative = tokens[i].starts_with(b"-");
                        let v = d.abs() + m / 60.0 + s / 3600.0;
                        Ok(if negative { -v } else { v })
                    };
                    (dms(l.pos[0])?, dms(l.pos[1])?)
                };
                let enu_to_ned = |v: Vector3<f64>| Vector3::new(v.x, v.y, -v.z);
                let height_m = num(l.pos[2])?;
                let alt_m = match self.height {
                    PosHeight::Ellipsoidal => height_m,
                    PosHeight::AboveSeaLevel(GeoidSeparation::ConstantM(n_m)) => height_m + n_m,
                    PosHeight::AboveSeaLevel(GeoidSeparation::Egm96) => {
                        ellipsoidal_height(lat.to_radians(), lon.to_radians(), height_m).map_err(
                            |e| {
                                err(
                                    l.pos[0],
                                    NavInputErrorKind::BadValue {
                                        text: quote(tokens[l.pos[0]]),
                                        expected: e.to_string(),
                                    },
                                )
                            },
                        )?
                    }
                };
                (
                    lat,
                    lon,
                    alt_m,
                    vel.map(enu_to_ned),
                    sd.map(|s| Vector3::new(s[0], s[1], s[2])),
                    sdv.map(|s| Vector3::new(s[0], s[1], s[2])),
                )
            }
            PosFormat::Ecef => {
                let p = Ecef::new(num(l.pos[0])?, num(l.pos[1])?, num(l.pos[2])?);
                let lla = p.to_lla().map_err(|e| {
                    err(
                        l.pos[0],
                        NavInputErrorKind::BadValue {
                            text: quote(tokens[l.pos[0]]),
                            expected: e.to_string(),
                        },
                    )
                })?;
                let c = c_ne(&lla);
                (
                    lla.lat_deg(),
                    lla.lon_deg(),
                    lla.alt_m(),
                    vel.map(|v| c * v),
                    sd.map(|s| rotated_sigma(&c, &s)),
                    sdv.map(|s| rotated_sigma(&c, &s)),
                )
            }
        };
        if !(-90.0..=90.0).contains(&lat_deg) {
            return Err(err(
                l.pos[0],
                NavInputErrorKind::BadValue {
                    text: quote(tokens[l.pos[0]]),
                    expected: "a latitude within ±90°".to_string(),
                },
            ));
        }
        Ok(GnssRecord {
            t_s,
            lat_deg,
            lon_deg,
            alt_m,
            v_ned_m_s: v_ned,
            sigma_ned_m: sigma_ned,
            sigma_v_ned_m_s: sigma_v_ned,
            quality,
            n_sat,
            line: self.lines.line_no(),
        })
    }
}

/// 1-σ north, east, down from RTKLIB's ECEF σ (sdx, sdy, sdz, sdxy, sdyz, sdzx, where the
/// cross terms are signed square roots of the covariances): diag(C P Cᵀ)^½.
fn rotated_sigma(c_ne: &Matrix3<f64>, s: &[f64; 6]) -> Vector3<f64> {
    let cov = |v: f64| v * v.abs();
    let p = Matrix3::new(
        cov(s[0]),
        cov(s[3]),
        cov(s[5]),
        cov(s[3]),
        cov(s[1]),
        cov(s[4]),
        cov(s[5]),
        cov(s[4]),
        cov(s[2]),
    );
    let ned = c_ne * p * c_ne.transpose();
    Vector3::new(ned[(0, 0)], ned[(1, 1)], ned[(2, 2)]).map(|v| v.max(0.0).sqrt())
}

impl Layout {
    fn parse(header: &str) -> Result<Self, (Option<String>, NavInputErrorKind)> {
        let mut names = header.split_whitespace();
        let label = names.next().unwrap_or("");
        let scale = match label.to_ascii_uppercase().as_str() {
            "GPST" => PosTimeScale::Gpst,
            "UTC" => PosTimeScale::Utc,
            "JST" => PosTimeScale::Jst,
            _ => {
                return Err((
                    Some(label.to_string()),
                    NavInputErrorKind::UnknownUnit {
                        unit: label.to_string(),
                        accepted: "time scales GPST, UTC, JST",
                    },
                ))
            }
        };
        // Time takes two data tokens (date and time, or week and time of week).
        let mut token_names = vec![label.to_string(), label.to_string()];
        let mut columns: Vec<(String, usize)> = Vec::new();
        let mut format = None;
        for name in names {
            let lower = name.to_ascii_lowercase();
            let width = if lower.starts_with("latitude(d'") || lower.starts_with("longitude(d'") {
                format = Some(PosFormat::LlhDms);
                3
            } else {
                if lower == "latitude(deg)" {
                    format = Some(PosFormat::LlhDegrees);
                } else if lower == "x-ecef(m)" {
                    format = Some(PosFormat::Ecef);
                } else if lower.ends_with("-baseline(m)") {
                    return Err((
                        Some(name.to_string()),
                        NavInputErrorKind::UnknownUnit {
                            unit: name.to_string(),
                            accepted: "positions as latitude/longitude/height or x/y/z-ecef; \
                                       baseline (e/n/u) solutions need the base position: \
                                       output them as llh or xyz in RTKLIB",
                        },
                    ));
                }
                1
            };
            columns.push((lower, token_names.len()));
            token_names.extend(std::iter::repeat_n(name.to_string(), width));
        }
        let find = |n: &str| columns.iter().find(|(c, _)| c == n).map(|&(_, i)| i);
        let all = |ns: &[&str]| -> Option<Vec<usize>> { ns.iter().map(|n| find(n)).collect() };
        let missing = |what: &str| {
            (
                None,
                NavInputErrorKind::MissingColumn {
                    expected: what.to_string(),
                },
            )
        };
        let format =
            format.ok_or_else(|| missing("latitude(deg)/latitude(d'\")/x-ecef(m) columns"))?;
        let (pos, sd, vel, sdv) = match format {
            PosFormat::Ecef => (
                all(&["x-ecef(m)", "y-ecef(m)", "z-ecef(m)"]),
                all(&[
                    "sdx(m)", "sdy(m)", "sdz(m)", "sdxy(m)", "sdyz(m)", "sdzx(m)",
                ]),
                all(&["vx(m/s)", "vy(m/s)", "vz(m/s)"]),
                all(&["sdvx", "sdvy", "sdvz", "sdvxy", "sdvyz", "sdvzx"]),
            ),
            _ => {
                let (lat, lon) = if format == PosFormat::LlhDms {
                    ("latitude(d'\")", "longitude(d'\")")
                } else {
                    ("latitude(deg)", "longitude(deg)")
                };
                (
                    all(&[lat, lon, "height(m)"]),
                    all(&[
                        "sdn(m)", "sde(m)", "sdu(m)", "sdne(m)", "sdeu(m)", "sdun(m)",
                    ]),
                    all(&["vn(m/s)", "ve(m/s)", "vu(m/s)"]),
                    all(&["sdvn", "sdve", "sdvu", "sdvne", "sdveu", "sdvun"]),
                )
            }
        };
        let pos = pos.ok_or_else(|| missing("all three position columns"))?;
        let q = find("q").ok_or_else(|| missing("column Q (solution quality)"))?;
        let arr3 = |v: Vec<usize>| [v[0], v[1], v[2]];
        let arr6 = |v: Vec<usize>| [v[0], v[1], v[2], v[3], v[4], v[5]];
        Ok(Self {
            scale,
            format,
            pos: arr3(pos),
            q,
            ns: find("ns"),
            sd: sd.map(arr6),
            vel: vel.map(arr3),
            sdv: sdv.map(arr6),
            min_tokens: token_names.len(),
            names: token_names,
        })
    }
}

/// GPST seconds since 1970 (calendar count) from the two time tokens.
fn time_s(first: &[u8], second: &[u8], scale: PosTimeScale) -> Result<f64, NavInputErrorKind> {
    let bad = |expected: &str| NavInputErrorKind::BadValue {
        text: format!("{} {}", quote(first), quote(second)),
        expected: expected.to_string(),
    };
    let (whole_s, seconds_field, calendar) = if first.contains(&b'/') {
        let calendar = "a time yyyy/mm/dd hh:mm:ss.sss";
        let date = ints::<3>(first, b'/').ok_or_else(|| bad(calendar))?;
        let (hm, sec) = split_last(second, b':', 2).ok_or_else(|| bad(calendar))?;
        let hm = ints::<2>(hm, b':').ok_or_else(|| bad(calendar))?;
        let [y, mo, d] = date;
        let valid = (1900..=2999).contains(&y)
            && (1..=12).contains(&mo)
            && (1..=31).contains(&d)
            && (0..24).contains(&hm[0])
            && (0..60).contains(&hm[1]);
        if !valid {
            return Err(bad(calendar));
        }
        let days = days_from_civil(y, mo as u32, d as u32);
        (days * 86_400 + hm[0] * 3600 + hm[1] * 60, sec, true)
    } else {
        let week = ints::<1>(first, b'/')
            .map(|[w]| w)
            .filter(|w| (0..=100_000).contains(w))
            .ok_or_else(|| bad("a GPS week (0–100000) and time of week"))?;
        (
            GPS_EPOCH_UNIX_S as i64 + week * WEEK_S as i64,
            second,
            false,
        )
    };
    let seconds = scan_decimal(seconds_field)
        .filter(|d| !d.negative && d.exp10 <= 0)
        .ok_or_else(|| bad("seconds as a non-negative decimal number"))?;
    let frac_digits = seconds.exp10.unsigned_abs();
    let sec_value = seconds.digits as f64 / 10f64.powi(frac_digits as i32);
    if calendar && sec_value >= 61.0 {
        return Err(bad("seconds below 61"));
    }
    let mut whole = whole_s;
    match scale {
        PosTimeScale::Gpst => {}
        PosTimeScale::Utc | PosTimeScale::Jst => {
            let jst = if scale == PosTimeScale::Jst {
                9 * 3600
            } else {
                0
            };
            let utc = whole - jst;
            let civil = crate::export::time::civil_from_unix(utc as f64);
            let c = CalendarTime::new(
                civil.year as i32,
                civil.month,
                civil.day,
                civil.hour,
                civil.minute,
                civil.second,
            )
            .map_err(|e| bad(&e.to_string()))?;
            whole = utc + i64::from(leap_seconds_at_utc(&c));
        }
    }
    // whole + digits·10^-k, correctly rounded when (whole·10^k + digits) < 2^53.
    let scaled = 10u64
        .checked_pow(frac_digits)
        .and_then(|p| u64::try_from(whole).ok()?.checked_mul(p))
        .and_then(|w| w.checked_add(seconds.digits))
        .filter(|&m| m <= 1 << 53 && frac_digits <= 22);
    Ok(match scaled {
        Some(m) => m as f64 / 10f64.powi(frac_digits as i32),
        None => whole as f64 + sec_value,
    })
}

/// `N` integers separated by `sep`.
fn ints<const N: usize>(field: &[u8], sep: u8) -> Option<[i64; N]> {
    let mut out = [0i64; N];
    let mut parts = field.split(|&b| b == sep);
    for o in out.iter_mut() {
        *o = std::str::from_utf8(parts.next()?).ok()?.parse().ok()?;
    }
    parts.next().is_none().then_some(out)
}

/// Splits `field` at its `n`-th `sep` into the part before and the rest.
fn split_last(field: &[u8], sep: u8, n: usize) -> Option<(&[u8], &[u8])> {
    let pos = field
        .iter()
        .enumerate()
        .filter(|(_, &b)| b == sep)
        .nth(n - 1)?
        .0;
    Some((&field[..pos], &field[pos + 1..]))
}

impl RecordSource for RtklibPosReader {
    type Item = GnssRecord;

    fn next_record(&mut self) -> Result<Option<GnssRecord>, NavInputError> {
        loop {
            if self.pending {
                self.pending = false;
            } else if !self.lines.next_line()? {
                return Ok(None);
            }
            if self.lines.line().starts_with(b"%") {
                continue;
            }
            let r = self.parse_line()?;
            check_time(&mut self.previous_t, r.t_s, false)
                .map_err(|k| self.lines.error(Some(&self.layout.names[0]), k))?;
            return Ok(Some(r));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sextant::earth::Lla;

    #[test]
    fn ecef_sigma_rotates_into_ned() {
        let at = Lla::from_degrees(40.1, -105.1, 1600.0).unwrap();
        let c = c_ne(&at);
        let p_ned = Matrix3::from_diagonal(&Vector3::new(1.0, 4.0, 9.0));
        let p = c.transpose() * p_ned * c;
        let signed = |v: f64| v.signum() * v.abs().sqrt();
        let s = [
            signed(p[(0, 0)]),
            signed(p[(1, 1)]),
            signed(p[(2, 2)]),
            signed(p[(0, 1)]),
            signed(p[(1, 2)]),
            signed(p[(2, 0)]),
        ];
        let sigma = rotated_sigma(&c, &s);
        assert!(
            (sigma - Vector3::new(1.0, 2.0, 3.0)).amax() < 1e-12,
            "{sigma}"
        );
    }

    #[test]
    fn times_are_correctly_rounded_gpst_seconds() {
        let t = |a: &str, b: &str, s| time_s(a.as_bytes(), b.as_bytes(), s).unwrap();
        assert_eq!(
            t("2025/08/28", "17:30:39.749", PosTimeScale::Gpst),
            1756402239.749
        );
        assert_eq!(
            t("2025/08/28", "17:30:21.749", PosTimeScale::Utc),
            1756402239.749
        );
        assert_eq!(
            t("2025/08/29", "02:30:21.749", PosTimeScale::Jst),
            1756402239.749
        );
        assert_eq!(t("2381", "408639.749", PosTimeScale::Gpst), 1756402239.749);
        // Before 1981-07-01 GPST − UTC was 0.
        assert_eq!(t("1980/01/06", "00:00:00", PosTimeScale::Utc), 315964800.0);
        assert!(time_s(b"2025/08/28", b"24:00:00", PosTimeScale::Gpst).is_err());
        assert!(time_s(b"2025/08/28", b"12:00:-1", PosTimeScale::Gpst).is_err());
        assert!(time_s(b"999999999999999/01/01", b"00:00:00", PosTimeScale::Gpst).is_err());
        assert!(time_s(b"99999999999999", b"0.0", PosTimeScale::Gpst).is_err());
        assert!(time_s(b"2025/08/28", b"-1:00:00", PosTimeScale::Gpst).is_err());
    }
}
