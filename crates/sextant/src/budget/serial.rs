//! Serial-link budget (primer section 4.1.1, Table 4.1): UART framing, message sizes of the
//! project's output formats, utilization, time per message, the largest rate that fits,
//! which messages to drop or which baud rate is needed, and latency.
//!
//! # Framing
//!
//! A UART frame is one start bit, 5–9 data bits, an optional parity bit and 1, 1.5 or 2 stop
//! bits: 8-N-1 is 10 bits per byte, 8-E-1 11, 7-O-2 11. Time for `n` bytes = n × bits per
//! byte / baud (Table 4.1: 100 bytes at 9600 baud 8-N-1 take 104.2 ms). Binary messages need
//! 8 data bits; ASCII (NMEA, VectorNav ASCII) fits in 7.
//!
//! # Message sizes (bytes on the wire, including checksum and CR LF)
//!
//! * VectorNav ASCII: counted from real device lines (`$VNINS`, `$VNYMR`, public captures in
//!   the project's shared protocol vectors) and from the other lines of its mixed test stream
//!   (`$VNYPR` … `$VNGPS`), with the 8-bit checksum `*XX`; a CRC-16 (`*XXXX`) adds 2 bytes.
//!   The number formats are the device's fixed widths (e.g. `$VNINS`: time `224159.474991`,
//!   week `2048`, status `8085`, yaw/pitch/roll `+013.639`, latitude `+40.09623362`, longitude
//!   `-088.20139124`, altitude `+00204.179`, velocity `+000.023`, uncertainties `20.5`,
//!   `02.5`, `0.20`), so the length does not depend on the values.
//! * VectorNav binary: 1 sync byte, 1 groups byte, a 2-byte field mask per group, the payload
//!   (fields in bit order, no padding), a 2-byte CRC. Field sizes of group 1 (common) and
//!   group 3 (IMU) are from VectorNav's published binary output tables (VN-100/VN-200 user
//!   manuals) and agree with the two packets of the shared test stream (104 and 36 bytes).
//! * NMEA 0183: the typical sentence with the precision Sextant writes: time `hhmmss.ss`,
//!   latitude `ddmm.mmmmm` and longitude `dddmm.mmmmm` (5 decimals of a minute ≈ 2 cm),
//!   altitude and geoid separation to 1 mm, speed 3 decimals, course/heading 2 decimals, DOP 1
//!   decimal, talker `GP`, `*hh` checksum, CR LF. Variable-width fields (altitude digits) move
//!   the length by a byte or two.
//!
//! # Latency
//!
//! A sensor with a first-order response of bandwidth `f` (−3 dB) has a 10–90 % rise time
//! `ln 9 / (2π f) ≈ 0.35 / f`; a message then takes its transmission time on the wire.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{positive, BudgetError};
use crate::math::ln;

/// The standard baud rates of primer Table 4.1.
pub const STANDARD_BAUDS: [u32; 8] = [9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600];

/// UART parity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parity {
    /// No parity bit.
    None,
    /// Even parity.
    Even,
    /// Odd parity.
    Odd,
}

/// A UART frame configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Framing {
    /// Data bits, 5–9.
    pub data_bits: u8,
    /// Parity.
    pub parity: Parity,
    /// Stop bits: 1, 1.5 or 2.
    pub stop_bits: f64,
}

/// The accepted framing spellings, for error messages.
pub const FRAMING_FORMAT: &str = "data bits 5-9, parity N/E/O, stop bits 1/1.5/2, e.g. 8N1, \
    8-E-1, 7O2";

impl Framing {
    /// 8-N-1, the common default (10 bits per byte).
    pub const EIGHT_N_ONE: Framing = Framing {
        data_bits: 8,
        parity: Parity::None,
        stop_bits: 1.0,
    };

    /// Parses "8N1", "8-N-1", "7o2", "8N1.5".
    pub fn parse(text: &str) -> Result<Self, BudgetError> {
        let bad = BudgetError::UnknownName {
            what: "UART framing",
            accepted: FRAMING_FORMAT,
        };
        let s: String = text.chars().filter(|c| *c != '-' && *c != ' ').collect();
        let mut chars = s.chars();
        let data_bits = chars.next().and_then(|c| c.to_digit(10)).ok_or(bad)? as u8;
        let parity = match chars.next().map(|c| c.to_ascii_uppercase()) {
            Some('N') => Parity::None,
            Some('E') => Parity::Even,
            Some('O') => Parity::Odd,
            _ => return Err(bad),
        };
        let stop_bits = match chars.as_str() {
            "1" => 1.0,
            "1.5" => 1.5,
            "2" => 2.0,
            _ => return Err(bad),
        };
        if !(5..=9).contains(&data_bits) {
            return Err(bad);
        }
        Ok(Framing {
            data_bits,
            parity,
            stop_bits,
        })
    }

    /// Bits on the wire per byte: start + data + parity + stop.
    pub fn bits_per_byte(&self) -> f64 {
        let parity = if self.parity == Parity::None {
            0.0
        } else {
            1.0
        };
        1.0 + f64::from(self.data_bits) + parity + self.stop_bits
    }

    /// Short name, e.g. "8N1".
    pub fn name(&self) -> String {
        let p = match self.parity {
            Parity::None => 'N',
            Parity::Even => 'E',
            Parity::Odd => 'O',
        };
        format!("{}{}{}", self.data_bits, p, self.stop_bits)
    }
}

/// Time to send `bytes` bytes at `baud` (> 0) with `framing`, s.
pub fn time_for_bytes_s(bytes: f64, baud: f64, framing: &Framing) -> Result<f64, BudgetError> {
    let baud = positive("baud rate", baud, "> 0 bit/s")?;
    Ok(bytes * framing.bits_per_byte() / baud)
}

/// A message's size and encoding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    /// Name, e.g. "VNINS" or "BIN[1=11F9]".
    pub name: String,
    /// Bytes on the wire, including checksum and line end.
    pub bytes: usize,
    /// Binary (needs 8 data bits) rather than 7-bit ASCII.
    pub binary: bool,
}

/// VectorNav ASCII messages and their sizes (see the module documentation).
pub const VECTORNAV_ASCII: [(&str, usize); 9] = [
    ("VNYMR", 122),
    ("VNYPR", 38),
    ("VNQTN", 51),
    ("VNQMR", 135),
    ("VNINS", 142),
    ("VNINE", 143),
    ("VNISL", 160),
    ("VNIMU", 110),
    ("VNGPS", 145),
];

/// Typical NMEA 0183 sentences as Sextant writes them, without checksum and line end.
pub const NMEA_SENTENCES: [(&str, &str); 7] = [
    (
        "GGA",
        "GPGGA,123519.00,4807.03812,N,01131.00000,E,1,08,0.9,545.400,M,46.900,M,,",
    ),
    (
        "RMC",
        "GPRMC,123519.00,A,4807.03812,N,01131.00000,E,0.022,84.40,230394,,,A",
    ),
    ("VTG", "GPVTG,84.40,T,,M,0.022,N,0.041,K,A"),
    ("GSA", "GPGSA,A,3,04,05,09,12,24,25,29,31,,,,,1.8,1.0,1.5"),
    (
        "GST",
        "GPGST,123519.00,1.2,0.900,0.700,45.30,0.900,0.800,1.500",
    ),
    ("HDT", "GPHDT,274.07,T"),
    ("ZDA", "GPZDA,123519.00,23,03,1994,00,00"),
];

/// The full NMEA sentence for a body (`$`, body, `*hh` XOR checksum, CR LF).
pub fn nmea_sentence(body: &str) -> String {
    let ck = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{ck:02X}\r\n")
}

/// Payload bytes of the VectorNav binary fields of group 1 (common), by mask bit.
const GROUP1_FIELD_BYTES: [usize; 15] = [8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8];
/// Payload bytes of the VectorNav binary fields of group 3 (IMU), by mask bit.
const GROUP3_FIELD_BYTES: [usize; 11] = [2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12];

/// The accepted message names, for error messages.
pub const MESSAGE_NAMES: &str = "VectorNav ASCII VNYMR, VNYPR, VNQTN, VNQMR, VNINS, VNINE, \
    VNISL, VNIMU, VNGPS (suffix -CRC for a CRC-16); VectorNav binary BIN[1=11F9;3=0030] (group \
    = hex field mask; groups 1 and 3); NMEA GGA, RMC, VTG, GSA, GST, HDT, ZDA (or GPGGA …)";

/// Size of a VectorNav binary packet with the given (group 1–7, field mask) pairs.
pub fn vectornav_binary_bytes(groups: &[(u8, u16)]) -> Result<usize, BudgetError> {
    let bad = BudgetError::UnknownName {
        what: "VectorNav binary group/field (only groups 1 and 3, fields 0-14 and 0-10)",
        accepted: MESSAGE_NAMES,
    };
    let mut seen = 0u8;
    let mut payload = 0usize;
    for &(group, mask) in groups {
        let table: &[usize] = match group {
            1 => &GROUP1_FIELD_BYTES,
            3 => &GROUP3_FIELD_BYTES,
            _ => return Err(bad),
        };
        let bit = 1u8 << (group - 1);
        if seen & bit != 0 || mask == 0 {
            return Err(bad);
        }
        seen |= bit;
        for b in 0..16 {
            if mask & (1 << b) != 0 {
                payload += *table.get(b).ok_or(bad)?;
            }
        }
    }
    if groups.is_empty() {
        return Err(bad);
    }
    Ok(1 + 1 + 2 * groups.len() + payload + 2)
}

impl Message {
    /// Looks a message up by name: a VectorNav ASCII name (`VNINS`, `VNINS-CRC`), a binary
    /// packet `BIN[1=11F9;3=0030]`, or an NMEA sentence (`GGA`, `GPGGA`). Case-insensitive.
    pub fn named(name: &str) -> Result<Self, BudgetError> {
        let unknown = BudgetError::UnknownName {
            what: "message",
            accepted: MESSAGE_NAMES,
        };
        let n = name.trim().to_ascii_uppercase();
        if let Some(inner) = n.strip_prefix("BIN[").and_then(|r| r.strip_suffix(']')) {
            let mut groups = Vec::new();
            for part in inner.split(';') {
                let (g, m) = part.split_once('=').ok_or(unknown)?;
                let g: u8 = g.trim().parse().map_err(|_| unknown)?;
                let m = m.trim().trim_start_matches("0X");
                let m = u16::from_str_radix(m, 16).map_err(|_| unknown)?;
                groups.push((g, m));
            }
            return Ok(Message {
                name: n.clone(),
                bytes: vectornav_binary_bytes(&groups)?,
                binary: true,
            });
        }
        let (base, crc) = match n.strip_suffix("-CRC") {
            Some(b) => (b, 2),
            None => (n.as_str(), 0),
        };
        if let Some((_, bytes)) = VECTORNAV_ASCII.iter().find(|(m, _)| *m == base) {
            return Ok(Message {
                name: n.clone(),
                bytes: bytes + crc,
                binary: false,
            });
        }
        let nmea = n.strip_prefix("GP").unwrap_or(&n);
        if let Some((_, body)) = NMEA_SENTENCES.iter().find(|(m, _)| *m == nmea) {
            return Ok(Message {
                name: n.clone(),
                bytes: nmea_sentence(body).len(),
                binary: false,
            });
        }
        Err(unknown)
    }

    /// A message of a given size (e.g. a custom format).
    pub fn custom(name: &str, bytes: usize, binary: bool) -> Self {
        Message {
            name: name.to_string(),
            bytes,
            binary,
        }
    }
}

/// A message sent periodically.
#[derive(Debug, Clone, PartialEq)]
pub struct Stream {
    /// The message.
    pub message: Message,
    /// Output rate, Hz (> 0).
    pub rate_hz: f64,
}

/// One stream's share of the link.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamLoad {
    /// Message name.
    pub name: String,
    /// Bytes per message.
    pub bytes: usize,
    /// Rate, Hz.
    pub rate_hz: f64,
    /// Bits per second on the wire.
    pub bits_per_s: f64,
    /// Share of the link capacity (1 = 100 %).
    pub utilization: f64,
    /// Time to send one message, s.
    pub time_per_message_s: f64,
    /// The largest rate of this message that fits beside the other streams at their rates
    /// (Hz; 0 if the others already fill the link).
    pub max_rate_hz: f64,
}

/// The link check.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkReport {
    /// Baud rate, bit/s.
    pub baud: f64,
    /// Framing.
    pub framing: Framing,
    /// Utilization limit the check used (1 = 100 %).
    pub max_utilization: f64,
    /// Per-stream loads.
    pub streams: Vec<StreamLoad>,
    /// Total utilization (1 = 100 %).
    pub utilization: f64,
    /// The smallest standard baud rate (Table 4.1) that carries the set within the limit,
    /// if any does.
    pub required_standard_baud: Option<u32>,
    /// The minimum baud rate that carries the set within the limit, bit/s.
    pub required_baud: f64,
    /// Messages to drop so that the rest fit at this baud rate (few, preferring small ones:
    /// see [`check_link`]); empty if everything fits.
    pub drop: Vec<String>,
}

impl LinkReport {
    /// Whether the set fits within the utilization limit.
    pub fn fits(&self) -> bool {
        self.utilization <= self.max_utilization
    }

    /// A one-line advice: fits, or what to drop / which baud rate is needed.
    pub fn advice(&self) -> String {
        if self.fits() {
            return format!(
                "fits: {:.1} % of {} baud {}",
                100.0 * self.utilization,
                self.baud,
                self.framing.name()
            );
        }
        let baud = match self.required_standard_baud {
            Some(b) => format!("use at least {b} baud"),
            None => format!(
                "even {} baud is too slow (needs {:.0} bit/s)",
                STANDARD_BAUDS[STANDARD_BAUDS.len() - 1],
                self.required_baud
            ),
        };
        format!(
            "does not fit: {:.1} % of {} baud {} (limit {:.0} %); {baud}, or drop {}",
            100.0 * self.utilization,
            self.baud,
            self.framing.name(),
            100.0 * self.max_utilization,
            self.drop.join(", ")
        )
    }
}

/// Checks a set of streams against a link; `max_utilization` in (0, 1] (1 = the full link).
///
/// A binary message on a framing with fewer than 8 data bits is an error. The drop
/// suggestion: while the set does not fit, drop the smallest message whose removal makes the
/// rest fit, or else the largest one.
pub fn check_link(
    baud: f64,
    framing: Framing,
    streams: &[Stream],
    max_utilization: f64,
) -> Result<LinkReport, BudgetError> {
    let baud = positive("baud rate", baud, "> 0 bit/s")?;
    let limit = positive("utilization limit", max_utilization, "in (0, 1]")?;
    if limit > 1.0 {
        return Err(BudgetError::OutOfRange {
            quantity: "utilization limit",
            value: limit,
            expected: "in (0, 1]",
        });
    }
    let bpb = framing.bits_per_byte();
    let mut loads = Vec::with_capacity(streams.len());
    for s in streams {
        positive("message rate (Hz)", s.rate_hz, "> 0 Hz")?;
        if s.message.binary && framing.data_bits < 8 {
            return Err(BudgetError::OutOfRange {
                quantity: "data bits for a binary message",
                value: f64::from(framing.data_bits),
                expected: "8 or 9 (binary messages need 8-bit bytes)",
            });
        }
        let bits = s.message.bytes as f64 * bpb;
        loads.push(StreamLoad {
            name: s.message.name.clone(),
            bytes: s.message.bytes,
            rate_hz: s.rate_hz,
            bits_per_s: bits * s.rate_hz,
            utilization: bits * s.rate_hz / baud,
            time_per_message_s: bits / baud,
            max_rate_hz: 0.0,
        });
    }
    let total_bits: f64 = loads.iter().map(|l| l.bits_per_s).sum();
    for l in &mut loads {
        let room = limit * baud - (total_bits - l.bits_per_s);
        let bits_per_message = l.bytes as f64 * bpb;
        // Whole messages per second are what a device can be set to; keep the exact figure.
        l.max_rate_hz = if room > 0.0 {
            room / bits_per_message
        } else {
            0.0
        };
    }
    let utilization = total_bits / baud;
    let required_baud = total_bits / limit;
    let required_standard_baud = STANDARD_BAUDS
        .iter()
        .copied()
        .find(|b| f64::from(*b) >= required_baud);
    // Drop as few messages as the heuristic finds: if removing one remaining message makes
    // the rest fit, drop the smallest such one; otherwise drop the largest and repeat.
    let capacity = limit * baud;
    let mut drop = Vec::new();
    let mut kept: Vec<&StreamLoad> = loads.iter().collect();
    let mut remaining = total_bits;
    while remaining > capacity && !kept.is_empty() {
        let enough = kept
            .iter()
            .enumerate()
            .filter(|(_, l)| remaining - l.bits_per_s <= capacity)
            .min_by(|a, b| a.1.bits_per_s.total_cmp(&b.1.bits_per_s))
            .map(|(i, _)| i);
        let pick = enough.unwrap_or_else(|| {
            kept.iter()
                .enumerate()
                .max_by(|a, b| a.1.bits_per_s.total_cmp(&b.1.bits_per_s))
                .map_or(0, |(i, _)| i)
        });
        let l = kept.remove(pick);
        drop.push(format!("{}@{}Hz", l.name, l.rate_hz));
        remaining -= l.bits_per_s;
    }
    Ok(LinkReport {
        baud,
        framing,
        max_utilization: limit,
        streams: loads,
        utilization,
        required_standard_baud,
        required_baud,
        drop,
    })
}

/// Rise time (10–90 %) of a first-order response of −3 dB bandwidth `bandwidth_hz` (> 0):
/// `ln 9 / (2π f)`, s.
pub fn rise_time_s(bandwidth_hz: f64) -> Result<f64, BudgetError> {
    let f = positive("sensor bandwidth (Hz)", bandwidth_hz, "> 0 Hz")?;
    Ok(ln(9.0) / (2.0 * core::f64::consts::PI * f))
}

/// Latency contributions: sensor rise time and transmission of one message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Latency {
    /// Sensor rise time, s.
    pub rise_time_s: f64,
    /// Transmission time of one message, s.
    pub transmission_s: f64,
    /// Their sum, s.
    pub total_s: f64,
}

/// Latency of one message of `bytes` bytes behind a sensor of bandwidth `bandwidth_hz`.
pub fn latency(
    bandwidth_hz: f64,
    bytes: usize,
    baud: f64,
    framing: &Framing,
) -> Result<Latency, BudgetError> {
    let rise = rise_time_s(bandwidth_hz)?;
    let tx = time_for_bytes_s(bytes as f64, baud, framing)?;
    Ok(Latency {
        rise_time_s: rise,
        transmission_s: tx,
        total_s: rise + tx,
    })
}
