//! Receiver fixes of the live pipeline: what a GNSS receiver said about one epoch, kept as it
//! said it, so that a pass-through re-emits it unchanged and a filter adds only what it
//! computed.
//!
//! **NMEA epochs.** A receiver prints several sentences per epoch (RMC, VTG, GGA, GSA, GSV,
//! HDT, …) and a serial line delivers them in reads that cut anywhere, so [`NmeaEpochs`]
//! groups sentences by their UTC time field (the timed sentences GGA, RMC, GST, ZDA), never
//! by read: untimed sentences (VTG, GSA, GSV, HDT, THS, and sentences this crate does not
//! decode, such as GLL and TXT) join the open epoch. An epoch closes when a timed sentence with another time arrives, when its
//! sequence of sentence types repeats the previous epoch's (so a steady receiver's epoch is
//! emitted with its last sentence, not one epoch late), or at the end of the input. The
//! date comes from the epoch's RMC or ZDA (else the last one seen), so a GGA printed before
//! its RMC gets the receiver's date, not the host's.
//!
//! **UBX.** A NAV-PVT (u-blox interface description, UBX-NAV-PVT) is one epoch: its UTC time,
//! fix type and carrier solution (GGA quality 1, 2, 4 fixed, 5 float, 6 dead reckoning), the
//! satellite count, the height above mean sea level `hMSL` (so the geoid separation is
//! `height − hMSL`, the receiver's own), ground speed, heading of motion and accuracies.
//!
//! Heights: [`NavPoint::alt_m`] is ellipsoidal. For GGA it is the sea-level height plus the
//! sentence's own geoid separation; only when that field is empty is EGM96 used (the
//! receiver's geoid model is the one its sea-level height was made with).

use std::sync::Arc;

use sextant_io::export::time::{civil_from_unix, unix_from_civil, utc_to_gpst, Civil};
use sextant_io::nmea::{Date, Nmea, Sentence, UtcTime};
use sextant_io::ubx::NavPvt;

use crate::convert::NavPoint;

/// What the receiver reported for one epoch, unchanged (`None`: not reported).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Receiver {
    /// UTC date (RMC, ZDA, NAV-PVT), or the last date the receiver gave.
    pub date: Option<Date>,
    /// UTC time of the epoch.
    pub time: Option<UtcTime>,
    /// GGA fix quality (0 invalid, 1 GNSS, 2 DGNSS, 4 RTK fixed, 5 RTK float, 6 estimated).
    pub quality: Option<u8>,
    /// Satellites used.
    pub num_sats: Option<u8>,
    /// Horizontal dilution of precision (GGA, else GSA).
    pub hdop: Option<f64>,
    /// Height above mean sea level, m.
    pub alt_msl_m: Option<f64>,
    /// Geoid separation (ellipsoid − mean sea level), m.
    pub geoid_sep_m: Option<f64>,
    /// Speed over ground, m/s (RMC, else VTG; NAV-PVT gSpeed).
    pub speed_m_s: Option<f64>,
    /// Course over ground, degrees true.
    pub course_deg: Option<f64>,
    /// True heading (HDT), degrees.
    pub heading_deg: Option<f64>,
    /// RMC mode indicator (A, D, R, F, E, …).
    pub mode: Option<char>,
    /// 1-σ horizontal radius, vertical and speed accuracy (NAV-PVT hAcc, vAcc, sAcc), m, m, m/s.
    pub accuracy: Option<[f64; 3]>,
    /// The epoch's NMEA sentences as received, each ending in CR LF (empty for UBX).
    pub sentences: String,
}

/// A fix: the position in the pipeline's units and, for a receiver's fix, what the receiver
/// said (`None` for a solution a filter computed).
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    /// Time, position (ellipsoidal height), velocity, attitude.
    pub point: NavPoint,
    /// The receiver's own fields.
    pub receiver: Option<Arc<Receiver>>,
}

impl Fix {
    /// A computed solution (no receiver fields).
    pub fn computed(point: NavPoint) -> Self {
        Fix {
            point,
            receiver: None,
        }
    }
}

/// GPS time (s since 1970) of a UTC date and time, or the UTC seconds of day without a date.
pub fn nmea_time_s(date: Option<Date>, time: UtcTime) -> f64 {
    match date {
        Some(d) => utc_to_gpst(unix_from_civil(&Civil {
            year: i64::from(d.year),
            month: u32::from(d.month),
            day: u32::from(d.day),
            hour: u32::from(time.hour),
            minute: u32::from(time.minute),
            second: time.second,
        })),
        None => time.seconds_of_day(),
    }
}

/// The UTC time field of a timed sentence.
fn sentence_time(s: &Sentence) -> Option<UtcTime> {
    match s {
        Sentence::Gga(g) => g.time,
        Sentence::Rmc(r) => r.time,
        Sentence::Gst(g) => g.time,
        Sentence::Zda(z) => z.time,
        _ => None,
    }
}

/// A sentence's address field (talker and type, e.g. `GNGGA`).
type Address = [u8; 5];

fn address(raw: &[u8]) -> Address {
    let mut a = [0; 5];
    for (d, s) in a.iter_mut().zip(raw.iter().skip(1)) {
        *d = *s;
    }
    a
}

/// Appends sentence `raw` to the open epoch (opened if none is).
fn append<'a>(open: &'a mut Option<Epoch>, raw: &[u8], host_s: f64) -> &'a mut Epoch {
    let e = open.get_or_insert_with(Epoch::default);
    e.host_s = host_s;
    e.kinds.push(address(raw));
    let text = &mut e.receiver.sentences;
    text.push_str(&String::from_utf8_lossy(raw.trim_ascii_end()));
    text.push_str("\r\n");
    e
}

/// The sentences of one epoch being collected.
#[derive(Debug, Default)]
struct Epoch {
    /// Arrival (host time) of its last sentence, s.
    host_s: f64,
    time: Option<UtcTime>,
    kinds: Vec<Address>,
    receiver: Receiver,
    position: Option<(f64, f64)>,
    gsa_hdop: Option<f64>,
    vtg: Option<(Option<f64>, Option<f64>)>,
}

/// Groups a stream's NMEA sentences into epochs by their time (see the module documentation).
#[derive(Debug, Default)]
pub struct NmeaEpochs {
    open: Option<Epoch>,
    previous_kinds: Vec<Address>,
    date: Option<Date>,
    /// Epochs closed without a valid position (GGA quality 0, RMC status V).
    pub without_fix: u64,
}

impl NmeaEpochs {
    /// A grouper.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds sentence `n` (its bytes as received: `raw`, arrived at host time `host_s`);
    /// pushes the fixes of the epochs it closes onto `out`, each with the arrival time of its
    /// last sentence.
    pub fn push(&mut self, n: &Nmea, raw: &[u8], host_s: f64, out: &mut Vec<(f64, Fix)>) {
        let t = sentence_time(&n.sentence);
        if let (Some(t), Some(open)) = (t, &self.open) {
            if open.time.is_some_and(|o| o != t) {
                self.close(out);
            }
        }
        let e = append(&mut self.open, raw, host_s);
        if e.time.is_none() {
            e.time = t;
        }
        let r = &mut e.receiver;
        match &n.sentence {
            Sentence::Gga(g) => {
                r.quality = Some(g.quality);
                r.num_sats = g.num_sats;
                r.hdop = g.hdop;
                r.alt_msl_m = g.alt_msl_m;
                r.geoid_sep_m = g.geoid_sep_m;
                if let (true, Some(lat), Some(lon)) = (g.quality > 0, g.lat_deg, g.lon_deg) {
                    e.position = Some((lat, lon));
                }
            }
            Sentence::Rmc(m) => {
                if m.date.is_some() {
                    r.date = m.date;
                    self.date = m.date;
                }
                r.speed_m_s = m.speed_m_s;
                r.course_deg = m.course_deg;
                r.mode = m.mode;
                if let (true, Some(lat), Some(lon), None) =
                    (m.valid, m.lat_deg, m.lon_deg, e.position)
                {
                    e.position = Some((lat, lon));
                }
            }
            Sentence::Zda(z) if z.date.is_some() => {
                r.date = r.date.or(z.date);
                self.date = z.date;
            }
            Sentence::Vtg(v) => e.vtg = Some((v.speed_m_s, v.course_true_deg)),
            Sentence::Gsa(g) => e.gsa_hdop = e.gsa_hdop.or(g.hdop),
            Sentence::Hdt(h) => r.heading_deg = h.heading_deg,
            _ => {}
        }
        self.close_if_complete(out);
    }

    /// Adds a checksum-valid sentence this crate does not decode (GLL, TXT, proprietary
    /// `$P…`): passed through with the open epoch.
    pub fn push_undecoded(&mut self, raw: &[u8], host_s: f64, out: &mut Vec<(f64, Fix)>) {
        append(&mut self.open, raw, host_s);
        self.close_if_complete(out);
    }

    /// Closes the open epoch when its sentence sequence repeats the previous epoch's.
    fn close_if_complete(&mut self, out: &mut Vec<(f64, Fix)>) {
        if self.open.as_ref().is_some_and(|e| {
            e.time.is_some() && !self.previous_kinds.is_empty() && e.kinds == self.previous_kinds
        }) {
            self.close(out);
        }
    }

    /// Closes the open epoch (call at the end of the input).
    pub fn close(&mut self, out: &mut Vec<(f64, Fix)>) {
        let Some(mut e) = self.open.take() else {
            return;
        };
        self.previous_kinds = std::mem::take(&mut e.kinds);
        let r = &mut e.receiver;
        r.time = e.time;
        r.date = r.date.or(self.date);
        r.hdop = r.hdop.or(e.gsa_hdop);
        if let (None, Some((speed, course))) = (r.speed_m_s, e.vtg) {
            r.speed_m_s = speed;
            r.course_deg = r.course_deg.or(course);
        }
        let (Some((lat_deg, lon_deg)), Some(time)) = (e.position, e.time) else {
            self.without_fix += 1;
            return;
        };
        // Ellipsoidal height: the sentence's sea-level height plus its own geoid separation;
        // EGM96 only when the receiver left that field empty; unknown without a GGA height.
        let alt_m = match (r.alt_msl_m, r.geoid_sep_m) {
            (Some(h), Some(n)) => h + n,
            (Some(h), None) => {
                h + sextant::earth::geoid::undulation(lat_deg.to_radians(), lon_deg.to_radians())
                    .unwrap_or(f64::NAN)
            }
            (None, _) => f64::NAN,
        };
        let host_s = e.host_s;
        let fix = Fix {
            point: NavPoint {
                t_s: nmea_time_s(r.date, time),
                lat_deg,
                lon_deg,
                alt_m,
                vel_ned_m_s: None,
                ypr_deg: None,
                ..Default::default()
            },
            receiver: Some(Arc::new(e.receiver)),
        };
        out.push((host_s, fix));
    }
}

/// GGA quality of a NAV-PVT: fix type 1 (dead reckoning) → 6; with carrier solution fixed → 4,
/// float → 5; differential corrections applied → 2; other fixes → 1.
pub fn nav_pvt_quality(p: &NavPvt) -> u8 {
    let carrier = (p.flags >> 6) & 3;
    match (p.fix_type, carrier, p.flags & 2 != 0) {
        (0, _, _) | (5, _, _) => 0,
        (1, _, _) => 6,
        (_, 2, _) => 4,
        (_, 1, _) => 5,
        (_, _, true) => 2,
        _ => 1,
    }
}

/// The fix of a NAV-PVT with a valid 2D/3D (or GNSS + dead reckoning) solution.
pub fn nav_pvt_fix(p: &NavPvt) -> Option<Fix> {
    if !(p.fix_ok() && (2..=4).contains(&p.fix_type)) {
        return None;
    }
    // The civil time is normalised through the Unix time (`nano` is signed), to the millisecond.
    let utc_valid = p.utc_valid();
    let c = civil_from_unix(p.utc_unix_s());
    let time = UtcTime {
        hour: c.hour as u8,
        minute: c.minute as u8,
        second: c.second,
    };
    let date = Date {
        year: c.year as u16,
        month: c.month as u8,
        day: c.day as u8,
    };
    let t_s = p.time_s();
    let height = p.height_m();
    let msl = f64::from(p.h_msl_mm) * 1e-3;
    let receiver = Receiver {
        date: utc_valid.then_some(date),
        time: utc_valid.then_some(time),
        quality: Some(nav_pvt_quality(p)),
        num_sats: Some(p.num_sv),
        hdop: None,
        alt_msl_m: Some(msl),
        geoid_sep_m: Some(height - msl),
        speed_m_s: Some(f64::from(p.g_speed_mm_s) * 1e-3),
        course_deg: Some(f64::from(p.head_mot_1e5_deg) * 1e-5),
        heading_deg: None,
        mode: Some(match nav_pvt_quality(p) {
            4 => 'R',
            5 => 'F',
            2 => 'D',
            _ => 'A',
        }),
        accuracy: Some([
            f64::from(p.h_acc_mm) * 1e-3,
            f64::from(p.v_acc_mm) * 1e-3,
            f64::from(p.s_acc_mm_s) * 1e-3,
        ]),
        sentences: String::new(),
    };
    Some(Fix {
        point: NavPoint {
            t_s,
            lat_deg: p.lat_deg(),
            lon_deg: p.lon_deg(),
            alt_m: height,
            vel_ned_m_s: Some(p.vel_ned_m_s()),
            ..Default::default()
        },
        receiver: Some(Arc::new(receiver)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(e: &mut NmeaEpochs, lines: &[&str]) -> Vec<Fix> {
        let mut out = vec![];
        for (k, l) in lines.iter().enumerate() {
            let n = sextant_io::nmea::parse(l.as_bytes()).unwrap();
            e.push(&n, l.as_bytes(), k as f64, &mut out);
        }
        out.into_iter().map(|(_, f)| f).collect()
    }

    const GGA1: &str =
        "$GNGGA,173001.00,4005.8014960,N,10508.8299900,W,4,12,0.6,1596.238,M,-21.387,M,1.0,0000*45";
    const RMC1: &str =
        "$GNRMC,173001.00,A,4005.8014960,N,10508.8299900,W,0.004,296.57,270824,,,R*7C";
    const GGA2: &str =
        "$GNGGA,173002.00,4005.8014960,N,10508.8299900,W,4,12,0.6,1596.238,M,-21.387,M,1.0,0000*46";

    fn with_checksum(body: &str) -> String {
        let ck = body.bytes().fold(0u8, |a, b| a ^ b);
        format!("${body}*{ck:02X}")
    }

    fn fixed(l: &str) -> String {
        with_checksum(&l[1..l.find('*').unwrap()])
    }

    #[test]
    fn a_gga_before_its_rmc_gets_the_rmc_date_and_keeps_its_fields() {
        let (g1, r1, g2) = (fixed(GGA1), fixed(RMC1), fixed(GGA2));
        let mut e = NmeaEpochs::new();
        let out = feed(&mut e, &[&g1, &r1]);
        assert!(out.is_empty(), "the first epoch closes with the next time");
        let out = feed(&mut e, &[&g2]);
        assert_eq!(out.len(), 1);
        let f = &out[0];
        let r = f.receiver.as_ref().unwrap();
        assert_eq!(r.sentences, format!("{g1}\r\n{r1}\r\n"));
        assert_eq!(r.quality, Some(4));
        assert_eq!(r.hdop, Some(0.6));
        assert_eq!(r.alt_msl_m, Some(1596.238));
        assert_eq!(r.geoid_sep_m, Some(-21.387));
        assert_eq!(f.point.alt_m, 1596.238 - 21.387);
        // 2024-08-27 17:30:01 UTC = GPS 18 s later.
        let utc = unix_from_civil(&Civil {
            year: 2024,
            month: 8,
            day: 27,
            hour: 17,
            minute: 30,
            second: 1.0,
        });
        assert_eq!(f.point.t_s, utc + 18.0);
        // The second epoch repeats the first's GGA, RMC: closed by the RMC.
        let r2 = fixed(&RMC1.replace("173001.00", "173002.00"));
        assert_eq!(feed(&mut e, &[&r2]).len(), 1);
    }
}
