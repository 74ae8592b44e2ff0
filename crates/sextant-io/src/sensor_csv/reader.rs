//! Streaming reader: one reused line buffer, no allocation per sample.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use nalgebra::Vector3;

use super::bad_rows::{BadRowPolicy, SkippedRows};
use super::error::{quote, CsvError, CsvErrorKind};
use super::schema::{SensorSchema, SensorUnit, Target, TimeUnit};
use super::SensorSample;
use crate::decimal::{comma_field, parse_f64, trim_spaces};
use crate::line::{read_line, LineError};

/// Reads sensor samples from CSV text in the schema of [`super`](crate::sensor_csv), one line at
/// a time, in constant memory.
///
/// ```
/// use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};
/// let text = "t_s,gyr_x_deg_s,gyr_y_deg_s,gyr_z_deg_s,temp_c\n0.0,180,0,0,21.5\n";
/// let mut reader = SensorCsvReader::new(text.as_bytes(), "example.csv").unwrap();
/// let mut sample = SensorSample::default();
/// assert!(reader.read_sample(&mut sample).unwrap());
/// assert_eq!(sample.gyr_rad_s.unwrap().x, std::f64::consts::PI);
/// assert_eq!(sample.extras[reader.schema().extra_index("temp_c").unwrap()], 21.5);
/// assert!(!reader.read_sample(&mut sample).unwrap());
/// ```
#[derive(Debug)]
pub struct SensorCsvReader<R> {
    reader: R,
    file: String,
    schema: SensorSchema,
    targets: Vec<Target>,
    line: Vec<u8>,
    line_no: u64,
    previous_t: Option<f64>,
    /// The rows skipped so far, when bad rows are skipped ([`BadRowPolicy::Skip`]).
    skipped: Option<SkippedRows>,
    /// Whether the summary of skipped rows went to the warning channel (once, at the end).
    skipped_reported: bool,
}

impl SensorCsvReader<BufReader<File>> {
    /// Opens a file and reads its header; the path is the source name in errors.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, CsvError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let file = File::open(path).map_err(|e| CsvError {
            file: name.clone(),
            line: 0,
            column: None,
            kind: CsvErrorKind::Io(e),
        })?;
        Self::new(BufReader::with_capacity(1 << 16, file), name)
    }
}

impl<R: BufRead> SensorCsvReader<R> {
    /// Reads the header from `reader`; `source_name` names the input in error messages.
    pub fn new(mut reader: R, source_name: impl Into<String>) -> Result<Self, CsvError> {
        let file = source_name.into();
        let mut line = Vec::with_capacity(256);
        let mut line_no = 0;
        let header_len = loop {
            let more =
                read_line(&mut reader, &mut line, &file, line_no + 1).map_err(|e| CsvError {
                    file: file.clone(),
                    line: line_no + 1,
                    column: None,
                    kind: e.into(),
                })?;
            if !more {
                return Err(CsvError {
                    file,
                    line: line_no,
                    column: None,
                    kind: CsvErrorKind::NoHeader,
                });
            }
            line_no += 1;
            let len = trimmed_len(&line);
            if len > 0 {
                break len;
            }
        };
        let bytes = line[..header_len]
            .strip_prefix(b"\xEF\xBB\xBF")
            .unwrap_or(&line[..header_len]);
        let text = std::str::from_utf8(bytes).map_err(|_| CsvError {
            file: file.clone(),
            line: line_no,
            column: None,
            kind: CsvErrorKind::InvalidUtf8,
        })?;
        let names: Vec<&str> = text.split(',').collect();
        let schema = SensorSchema::from_header(&names, &file).map_err(|mut err| {
            err.line = line_no;
            err
        })?;
        let targets = schema.targets();
        Ok(Self {
            reader,
            file,
            schema,
            targets,
            line,
            line_no,
            previous_t: None,
            skipped: None,
            skipped_reported: false,
        })
    }

    /// The schema read from the header.
    pub fn schema(&self) -> &SensorSchema {
        &self.schema
    }

    /// Sets what [`read_sample`](Self::read_sample) does with a bad data row (see
    /// [`BadRowPolicy`]); the default stops with the row's error. With
    /// [`BadRowPolicy::Skip`] the summary ([`skipped_rows`](Self::skipped_rows)) is also
    /// sent to the warning channel when the end of the input is reached, if any row was
    /// skipped.
    pub fn set_bad_row_policy(&mut self, policy: BadRowPolicy) {
        self.skipped = match policy {
            BadRowPolicy::Stop => None,
            BadRowPolicy::Skip => Some(SkippedRows::new(self.file.clone())),
        };
    }

    /// The rows skipped so far (`None` unless bad rows are skipped).
    pub fn skipped_rows(&self) -> Option<&SkippedRows> {
        self.skipped.as_ref()
    }

    /// Counts the current line as skipped when bad rows are skipped; returns whether it was
    /// (otherwise the caller stops with `problem`). For readers built on this one that check
    /// more of a row (the IMU reader's increments).
    pub(crate) fn skip_row(&mut self, problem: &dyn std::fmt::Display) -> bool {
        match &mut self.skipped {
            Some(skipped) => {
                skipped.skip(self.line_no, problem);
                true
            }
            None => false,
        }
    }

    /// At the end of the input: the summary of skipped rows goes to the warning channel, once.
    fn end_of_input(&mut self) -> Result<bool, CsvError> {
        if let Some(skipped) = &self.skipped {
            if skipped.count > 0 && !self.skipped_reported {
                crate::warnings::warn(skipped.to_string());
                self.skipped_reported = true;
            }
        }
        Ok(false)
    }

    /// The source name used in errors.
    pub fn source_name(&self) -> &str {
        &self.file
    }

    /// 1-based number of the last line read (the header is line 1).
    pub fn line_number(&self) -> u64 {
        self.line_no
    }

    /// Reads the next sample into `sample` (reusing its `extras` buffer). Returns `Ok(false)` at
    /// the end of the input. Blank lines are skipped, and so are bad data rows under
    /// [`BadRowPolicy::Skip`]. A line that lies whole in the reader's
    /// buffer is parsed where it is; one that crosses the buffer's end is copied first, under
    /// [`crate::line`]'s policy (a length limit, a last line without a line end dropped with
    /// a warning).
    pub fn read_sample(&mut self, sample: &mut SensorSample) -> Result<bool, CsvError> {
        loop {
            let io_error = |e, line_no: u64| CsvError {
                file: self.file.clone(),
                line: line_no + 1,
                column: None,
                kind: CsvErrorKind::Io(e),
            };
            let newline = {
                let buffered = self
                    .reader
                    .fill_buf()
                    .map_err(|e| io_error(e, self.line_no))?;
                if buffered.is_empty() {
                    return self.end_of_input();
                }
                memchr::memchr(b'\n', buffered)
            };
            let (line, consumed): (&[u8], usize) = match newline {
                Some(k) => {
                    // The same buffer again (nothing was consumed): no read.
                    let buffered = self
                        .reader
                        .fill_buf()
                        .map_err(|e| io_error(e, self.line_no))?;
                    (&buffered[..k], k + 1)
                }
                None => {
                    // The line continues past the buffer (or is a last line without a line
                    // end): read it whole under the line policy.
                    let more = read_line(
                        &mut self.reader,
                        &mut self.line,
                        &self.file,
                        self.line_no + 1,
                    )
                    .map_err(|e| CsvError {
                        file: self.file.clone(),
                        line: self.line_no + 1,
                        column: None,
                        kind: e.into(),
                    })?;
                    if !more {
                        return self.end_of_input();
                    }
                    (&self.line[..], 0)
                }
            };
            self.line_no += 1;
            let len = trimmed_len(line);
            if len == 0 {
                self.reader.consume(consumed);
                continue;
            }
            sample.extras.resize(self.schema.extras.len(), f64::NAN);
            let mut values = [0.0; 9];
            let parsed = parse_line(&line[..len], &self.targets, &mut values, &mut sample.extras);
            self.reader.consume(consumed);
            let t = match parsed {
                Ok(t) => t,
                Err((column, kind)) => {
                    let err = self.error(column, kind);
                    if self.skip_row(&err) {
                        continue;
                    }
                    return Err(err);
                }
            };
            if let Some(previous) = self.previous_t {
                if t < previous {
                    let err = self.error(
                        Some(self.schema.time.0),
                        CsvErrorKind::TimeBackwards {
                            previous,
                            current: t,
                        },
                    );
                    if self.skip_row(&err) {
                        continue;
                    }
                    return Err(err);
                }
            }
            self.previous_t = Some(t);
            sample.t_s = t;
            sample.gyr_rad_s = self.schema.gyr.map(|t| triad(t.unit, &values[0..3]));
            sample.acc_m_s2 = self.schema.acc.map(|t| triad(t.unit, &values[3..6]));
            sample.mag_ut = self.schema.mag.map(|t| triad(t.unit, &values[6..9]));
            return Ok(true);
        }
    }

    fn error(&self, column: Option<usize>, kind: CsvErrorKind) -> CsvError {
        CsvError {
            file: self.file.clone(),
            line: self.line_no,
            column: column.and_then(|c| self.schema.columns.get(c).cloned()),
            kind,
        }
    }
}

impl From<LineError> for CsvErrorKind {
    fn from(e: LineError) -> Self {
        match e {
            LineError::Io(e) => CsvErrorKind::Io(e),
            LineError::TooLong(t) => CsvErrorKind::LineTooLong(t),
        }
    }
}

fn triad<U: SensorUnit>(unit: U, v: &[f64]) -> Vector3<f64> {
    Vector3::new(
        unit.to_library(v[0]),
        unit.to_library(v[1]),
        unit.to_library(v[2]),
    )
}

/// Length of `line` without its trailing CR/LF.
fn trimmed_len(line: &[u8]) -> usize {
    let mut len = line.len();
    while len > 0 && matches!(line[len - 1], b'\n' | b'\r') {
        len -= 1;
    }
    len
}

/// Parses one data line. Returns the time in s; sensor values (in file units) go to `values`
/// by slot, extras to `extras`. Errors carry the 0-based column index.
fn parse_line(
    line: &[u8],
    targets: &[Target],
    values: &mut [f64; 9],
    extras: &mut [f64],
) -> Result<f64, (Option<usize>, CsvErrorKind)> {
    let mut t = 0.0;
    let mut count = 0;
    let mut pos = 0;
    loop {
        let (fast, raw, end) = comma_field(line, pos);
        let i = count;
        count += 1;
        if let Some(&target) = targets.get(i) {
            // Trimmed only off the fast path: a field the scanner converted has no blanks.
            let field = || trim_spaces(raw);
            let err = |kind| (Some(i), kind);
            match (target, fast) {
                (Target::Time(TimeUnit::Seconds), Some(v)) => t = v,
                (Target::Sensor(slot), Some(v)) => values[slot] = v,
                (Target::Extra(k), Some(v)) => extras[k] = v,
                (Target::Extra(k), None) => {
                    let field = field();
                    extras[k] = if field.is_empty() {
                        f64::NAN
                    } else {
                        parse_f64(field)
                            .ok_or_else(|| err(CsvErrorKind::NonNumeric { text: quote(field) }))?
                    };
                }
                (Target::Time(TimeUnit::Nanoseconds), _) => {
                    let field = field();
                    if field.is_empty() {
                        return Err(err(CsvErrorKind::EmptyField));
                    }
                    let ns: i64 = std::str::from_utf8(field)
                        .ok()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| err(CsvErrorKind::BadNanoseconds { text: quote(field) }))?;
                    t = ns_to_s(ns);
                }
                (Target::Time(TimeUnit::Seconds), None) => {
                    t = required_f64(field()).map_err(err)?
                }
                (Target::Sensor(slot), None) => {
                    values[slot] = required_f64(field()).map_err(err)?;
                }
            }
        }
        if end >= line.len() {
            break;
        }
        pos = end + 1;
    }
    if count != targets.len() {
        return Err((
            None,
            CsvErrorKind::FieldCount {
                expected: targets.len(),
                found: count,
            },
        ));
    }
    Ok(t)
}

fn required_f64(field: &[u8]) -> Result<f64, CsvErrorKind> {
    if field.is_empty() {
        return Err(CsvErrorKind::EmptyField);
    }
    let v = parse_f64(field).ok_or_else(|| CsvErrorKind::NonNumeric { text: quote(field) })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CsvErrorKind::NotFinite { text: quote(field) })
    }
}

/// Integer nanoseconds to seconds: correctly rounded while |ns| ≤ 2⁵³ (about 104 days),
/// within one ulp beyond (whole seconds and the remainder are converted separately).
pub(crate) fn ns_to_s(ns: i64) -> f64 {
    const EXACT: u64 = 1 << 53;
    if ns.unsigned_abs() <= EXACT {
        ns as f64 / 1e9
    } else {
        (ns / 1_000_000_000) as f64 + (ns % 1_000_000_000) as f64 / 1e9
    }
}

#[cfg(test)]
mod tests {
    use super::ns_to_s;

    #[test]
    fn nanoseconds_convert_exactly_when_representable() {
        assert_eq!(ns_to_s(3_500_000), 0.0035);
        assert_eq!(ns_to_s(-1_000_000_001), -1.000000001);
        // Beyond 2^53 ns: the nearest f64 to the decimal value (what parsing gives).
        let nearest = |text: &str| text.parse::<f64>().unwrap();
        assert_eq!(
            ns_to_s(1_700_000_000_123_456_789),
            nearest("1700000000.123456789")
        );
        assert_eq!(ns_to_s(i64::MIN), nearest("-9223372036.854775808"));
    }
}
