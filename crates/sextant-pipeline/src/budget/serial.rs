//! The serial (UART) link budget: bytes per message on a framing, link utilization, time per
//! message and what fits (primer Table 4.1), the largest rate of each message, and the latency
//! from the sensor's bandwidth to the end of the transmission.

use anyhow::{anyhow, bail, Context, Result};
use sextant::budget::serial::{check_link, latency, Framing, Message, Stream};

pub use sextant::budget::serial::{Latency, LinkReport, StreamLoad};

/// Baud rate used unless another is given, bit/s.
pub const DEFAULT_BAUD: f64 = 115200.0;
/// UART framing used unless another is given.
pub const DEFAULT_FRAMING: &str = "8N1";
/// Utilization limit used unless another is given, percent of the link.
pub const DEFAULT_MAX_UTIL_PCT: f64 = 100.0;

/// A serial link run.
#[derive(Debug, Clone, PartialEq)]
pub struct SerialConfig {
    /// Baud rate, bit/s.
    pub baud: f64,
    /// UART framing, e.g. 8N1, 8-E-1, 7O2.
    pub framing: String,
    /// Messages with rates, `NAME@HZ` comma-separated (`VNINS@50,VNIMU@200,GGA@5,
    /// BIN[1=11F9;3=0030]@100`).
    pub messages: String,
    /// Utilization limit, percent of the link.
    pub max_util_pct: f64,
    /// Sensor bandwidth for the latency estimate, Hz.
    pub bandwidth_hz: Option<f64>,
}

impl SerialConfig {
    /// The defaults for `messages`: [`DEFAULT_BAUD`], [`DEFAULT_FRAMING`],
    /// [`DEFAULT_MAX_UTIL_PCT`], no latency estimate.
    pub fn new(messages: &str) -> Self {
        Self {
            baud: DEFAULT_BAUD,
            framing: DEFAULT_FRAMING.into(),
            messages: messages.into(),
            max_util_pct: DEFAULT_MAX_UTIL_PCT,
            bandwidth_hz: None,
        }
    }
}

/// The evaluated link.
#[derive(Debug, Clone, PartialEq)]
pub struct SerialReport {
    /// Loads, utilization, what fits.
    pub link: LinkReport,
    /// Per stream (in `link.streams` order), with a bandwidth.
    pub latency: Option<Vec<Latency>>,
}

/// Splits `a,b[x;y],c` at commas outside brackets.
fn split_messages(text: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0i32, 0usize);
    for (i, c) in text.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&text[start..]);
    out.into_iter()
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect()
}

fn parse_streams(text: &str) -> Result<Vec<Stream>> {
    let items = split_messages(text);
    if items.is_empty() {
        bail!("--messages: give NAME@HZ items, e.g. VNINS@50,VNIMU@200");
    }
    items
        .into_iter()
        .map(|item| {
            let (name, rate) = item
                .rsplit_once('@')
                .ok_or_else(|| anyhow!("--messages '{item}': expected NAME@HZ, e.g. VNINS@50"))?;
            let rate_hz: f64 = rate
                .trim()
                .trim_end_matches("Hz")
                .parse()
                .map_err(|_| anyhow!("--messages '{item}': '{rate}' is not a rate in Hz"))?;
            let message = Message::named(name).with_context(|| format!("--messages '{item}'"))?;
            Ok(Stream { message, rate_hz })
        })
        .collect()
}

/// Checks the messages against the link and, with a bandwidth, estimates each latency.
pub fn serial_budget(config: &SerialConfig) -> Result<SerialReport> {
    let framing = Framing::parse(&config.framing)
        .with_context(|| format!("--framing '{}'", config.framing))?;
    let streams = parse_streams(&config.messages)?;
    let link = check_link(config.baud, framing, &streams, config.max_util_pct / 100.0)?;
    let latency = config
        .bandwidth_hz
        .map(|bw| {
            link.streams
                .iter()
                .map(|s| latency(bw, s.bytes, link.baud, &link.framing))
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
    Ok(SerialReport { link, latency })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(messages: &str) -> SerialConfig {
        SerialConfig {
            bandwidth_hz: Some(100.0),
            ..SerialConfig::new(messages)
        }
    }

    #[test]
    fn links() {
        let r = serial_budget(&config("VNINS@50,VNIMU@200")).unwrap().link;
        assert!(!r.fits());
        assert!(r.advice().contains("460800"));
        let r = serial_budget(&config("BIN[1=11F9;3=0030]@50, GGA@5")).unwrap();
        assert_eq!(r.link.streams[0].bytes, 1 + 1 + 4 + 98 + 8 + 2);
        assert!(r.link.fits());
        assert!(r.latency.unwrap()[0].total_s > 3.4e-3);
        let msg = format!("{:#}", serial_budget(&config("VNINS")).unwrap_err());
        assert!(msg.contains("NAME@HZ"), "{msg}");
        let msg = format!("{:#}", serial_budget(&config("FOO@5")).unwrap_err());
        assert!(
            msg.contains("--messages 'FOO@5'") && msg.contains("VNINS"),
            "{msg}"
        );
        assert_eq!(
            split_messages("A@1, BIN[1=1;3=2]@2,"),
            vec!["A@1", "BIN[1=1;3=2]@2"]
        );
    }
}
