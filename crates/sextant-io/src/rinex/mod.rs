//! RINEX observation (2.10/2.11, 3.0x) and navigation (2, 3) files: streaming readers whose
//! errors name the file and line (IGS/RTCM RINEX 2.11 and 3.05 format descriptions).
//!
//! - [`obs`]: [`ObsReader`] reads the header, then one epoch at a time.
//! - [`nav`]: [`read_nav`] reads every broadcast ephemeris of a file (GPS, Galileo, BeiDou,
//!   QZSS, IRNSS Keplerian records, GLONASS state vectors; SBAS records are reported as
//!   skipped), plus the
//!   Klobuchar coefficients and leap seconds of the header.
//! - [`mod@write`]: RINEX 3.04 observation and navigation writers.
//! - [`carrier`]: per-carrier code, phase, Doppler and C/N₀ for carrier-phase positioning.
//!
//! Files may be gzip-compressed (detected from the magic bytes, any file name) and observation
//! files Hatanaka-compressed (Compact RINEX 1.0 / 3.0, detected from the first line; decoded
//! natively, see `hatanaka`), or both (`.crx.gz`, `.d.gz`).

pub mod carrier;
mod hatanaka;
pub mod measure;
pub mod nav;
pub mod obs;
pub mod write;

use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use crate::line::{read_line, too_long, LineError, LineTooLong};

pub use carrier::raw_observations;
pub use measure::{measurements, signal_cn0};
pub use nav::{read_nav, read_nav_from, NavData};
pub use obs::{ObsEpoch, ObsHeader, ObsReader, SatObs};
pub use write::{write_nav, write_obs_epoch, write_obs_header};

/// A RINEX error with its location: file (source name) and 1-based line (0: not line-bound).
#[derive(Debug)]
pub struct RinexError {
    /// The source name (usually the path).
    pub file: String,
    /// 1-based line number; 0 when the file could not be opened (no line read yet).
    pub line: u64,
    /// What went wrong.
    pub kind: RinexErrorKind,
}

impl fmt::Display for RinexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            0 => write!(f, "{}: {}", self.file, self.kind),
            line => write!(f, "{}:{line}: {}", self.file, self.kind),
        }
    }
}

/// The message already carries the I/O error's text, so it is not also reported as a source
/// (an error chain printed in full would repeat it).
impl std::error::Error for RinexError {}

/// What went wrong, without the location.
#[derive(Debug, thiserror::Error)]
pub enum RinexErrorKind {
    /// Reading failed.
    #[error("I/O error: {0}")]
    Io(std::io::Error),
    /// A line (of the file, or of its gzip or Hatanaka decoding) is longer than
    /// [`MAX_LINE_BYTES`](crate::line::MAX_LINE_BYTES).
    #[error(transparent)]
    LineTooLong(LineTooLong),
    /// The file is not the expected kind of RINEX (or an unsupported version or compression).
    #[error("{0}")]
    Unsupported(String),
    /// A header record is malformed.
    #[error("bad header record '{label}': {problem}")]
    Header {
        /// The header label (columns 61–80).
        label: String,
        /// What is wrong, with the offending text.
        problem: String,
    },
    /// A data record is malformed.
    #[error("{0}")]
    Record(String),
    /// A line or record ends early.
    #[error("truncated: {0}")]
    Truncated(String),
    /// An observation code the reader does not know.
    #[error("unknown observation code '{code}' for {system}: {problem}")]
    UnknownObsCode {
        /// The code as written.
        code: String,
        /// The constellation it was declared for.
        system: String,
        /// Why it was refused.
        problem: String,
    },
}

impl From<LineError> for RinexErrorKind {
    /// A too-long line inside the Hatanaka decoder arrives as an [`std::io::Error`].
    fn from(e: LineError) -> Self {
        match e {
            LineError::TooLong(t) => RinexErrorKind::LineTooLong(t),
            LineError::Io(e) => match too_long(&e) {
                Some(t) => RinexErrorKind::LineTooLong(t),
                None => RinexErrorKind::Io(e),
            },
        }
    }
}

/// A line-numbered text source over a possibly gzip-compressed file.
pub(crate) struct Lines {
    reader: Box<dyn BufRead>,
    pub(crate) file: String,
    pub(crate) line_no: u64,
    buf: Vec<u8>,
    text: String,
    peeked: bool,
    eof: bool,
}

impl Lines {
    /// Opens `path`, transparently gunzipping it when it starts with the gzip magic bytes.
    pub(crate) fn open(path: &Path) -> Result<Self, RinexError> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(|e| RinexError {
            file: file.clone(),
            line: 0,
            kind: RinexErrorKind::Io(e),
        })?;
        Self::from_reader(BufReader::new(f), file)
    }

    /// Wraps a reader; `name` is used in errors.
    pub(crate) fn from_reader<R: BufRead + 'static>(
        mut reader: R,
        name: String,
    ) -> Result<Self, RinexError> {
        let magic = reader.fill_buf().map_err(|e| RinexError {
            file: name.clone(),
            line: 0,
            kind: RinexErrorKind::Io(e),
        })?;
        let gz = magic.len() >= 2 && magic[0] == 0x1f && magic[1] == 0x8b;
        let z = magic.len() >= 2 && magic[0] == 0x1f && magic[1] == 0x9d;
        if z {
            return Err(RinexError {
                file: name,
                line: 0,
                kind: RinexErrorKind::Unsupported(
                    "Unix-compress (.Z) files are not supported; decompress first or use gzip"
                        .into(),
                ),
            });
        }
        let mut reader: Box<dyn BufRead> = if gz {
            Box::new(BufReader::new(flate2::read::MultiGzDecoder::new(reader)))
        } else {
            Box::new(reader)
        };
        // Compact RINEX: decode on the fly; otherwise put the first line back.
        let line_err = |e: LineError| RinexError {
            file: name.clone(),
            line: 1,
            kind: e.into(),
        };
        let mut first = Vec::new();
        read_line(&mut reader, &mut first, &name, 1).map_err(line_err)?;
        let first_text = String::from_utf8_lossy(&first);
        let reader: Box<dyn BufRead> = if is_crinex_line(first_text.trim_end()) {
            let crx3 = first_text.trim_start().starts_with('3');
            let mut second = Vec::new();
            read_line(&mut reader, &mut second, &name, 2).map_err(line_err)?;
            Box::new(BufReader::new(hatanaka::CrxDecoder::new(
                reader, crx3, &name,
            )))
        } else {
            Box::new(BufReader::new(std::io::Cursor::new(first).chain(reader)))
        };
        Ok(Self {
            reader,
            file: name,
            line_no: 0,
            buf: Vec::with_capacity(128),
            text: String::with_capacity(128),
            peeked: false,
            eof: false,
        })
    }

    /// The next line without its line terminator, or `None` at the end of the file (lines
    /// follow [`crate::line`]'s policy).
    pub(crate) fn next_line(&mut self) -> Result<Option<&str>, RinexError> {
        if self.peeked {
            self.peeked = false;
            self.line_no += 1;
            return Ok(Some(&self.text));
        }
        if self.eof {
            return Ok(None);
        }
        let more = read_line(
            &mut self.reader,
            &mut self.buf,
            &self.file,
            self.line_no + 1,
        )
        .map_err(|e| RinexError {
            file: self.file.clone(),
            line: self.line_no + 1,
            kind: e.into(),
        })?;
        if !more {
            self.eof = true;
            return Ok(None);
        }
        self.line_no += 1;
        while matches!(self.buf.last(), Some(b'\n' | b'\r')) {
            self.buf.pop();
        }
        self.text.clear();
        match std::str::from_utf8(&self.buf) {
            Ok(s) => self.text.push_str(s),
            Err(_) => {
                return Err(self.err(RinexErrorKind::Record(
                    "the line is not valid ASCII/UTF-8 text".into(),
                )))
            }
        }
        Ok(Some(&self.text))
    }

    /// Pushes the last line back so the next [`Self::next_line`] returns it again.
    pub(crate) fn unread(&mut self) {
        self.peeked = true;
        self.line_no -= 1;
    }

    pub(crate) fn err(&self, kind: RinexErrorKind) -> RinexError {
        RinexError {
            file: self.file.clone(),
            line: self.line_no,
            kind,
        }
    }
}

/// Columns `start..start + len` of a line (shorter or empty past its end).
pub(crate) fn col(line: &str, start: usize, len: usize) -> &str {
    let end = (start + len).min(line.len());
    if start >= end {
        return "";
    }
    line.get(start..end).unwrap_or("")
}

/// The header label (columns 61–80), trimmed.
pub(crate) fn label(line: &str) -> &str {
    col(line, 60, 20).trim()
}

/// Parses a Fortran number (`D` or `d` exponent accepted); blank → `None`.
pub(crate) fn number(text: &str) -> Result<Option<f64>, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    let parsed = if t.contains(['D', 'd']) {
        t.replace(['D', 'd'], "E").parse::<f64>()
    } else {
        t.parse::<f64>()
    };
    match parsed {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(format!("'{t}' is not a number")),
    }
}

/// Parses an integer field; blank → `None`.
pub(crate) fn integer(text: &str) -> Result<Option<i64>, String> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    t.parse::<i64>()
        .map(Some)
        .map_err(|_| format!("'{t}' is not an integer"))
}

/// A count field (satellites of an epoch, observation types): an integer of 0 or more, or
/// `None` when blank. A negative count is an error, not a huge `usize`.
pub(crate) fn count(text: &str) -> Result<Option<usize>, String> {
    match integer(text)? {
        Some(n) => usize::try_from(n)
            .map(Some)
            .map_err(|_| format!("'{}' is not a count (0 or more)", text.trim())),
        None => Ok(None),
    }
}

/// Whether a first line marks a Hatanaka-compressed (CRINEX) file.
pub(crate) fn is_crinex_line(line: &str) -> bool {
    label(line).starts_with("CRINEX VERS")
}
