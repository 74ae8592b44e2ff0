//! Errors of the sensor CSV reader and writers: where (file, line, column) and what.

use std::fmt;

use super::bad_rows::SkipReason;

/// A CSV error with its location: the file (source name), the 1-based line (the header is
/// line 1) and, where known, the column name.
#[derive(Debug)]
pub struct CsvError {
    /// The source or destination name given to the reader or writer (usually the path).
    pub file: String,
    /// 1-based line number (header = 1); 0 when no line was involved.
    pub line: u64,
    /// The column concerned, if any.
    pub column: Option<String>,
    /// What went wrong.
    pub kind: CsvErrorKind,
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: ", self.file, self.line)?;
        if let Some(column) = &self.column {
            write!(f, "column '{column}': ")?;
        }
        write!(f, "{}", self.kind)
    }
}

impl std::error::Error for CsvError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            CsvErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}

/// What went wrong, without the location.
#[derive(Debug, thiserror::Error)]
pub enum CsvErrorKind {
    /// Reading or writing failed.
    #[error("I/O error: {0}")]
    Io(std::io::Error),
    /// A line is longer than [`MAX_LINE_BYTES`](crate::line::MAX_LINE_BYTES).
    #[error(transparent)]
    LineTooLong(crate::line::LineTooLong),
    /// The input has no header row.
    #[error("the file is empty; expected a header row naming each column with its unit")]
    NoHeader,
    /// A line is not valid UTF-8.
    #[error("the line is not valid UTF-8 text")]
    InvalidUtf8,
    /// A header field is empty.
    #[error("empty column name in the header")]
    EmptyColumnName,
    /// A column name contains a character that cannot be written unquoted.
    #[error("column names must not contain ',', '\"', CR or LF")]
    BadColumnName,
    /// A sensor column has a unit suffix that is not accepted.
    #[error("unknown unit '{unit}' for the {sensor} column; accepted units: {accepted}")]
    UnknownUnit {
        /// The sensor ("gyroscope", "accelerometer", "magnetometer").
        sensor: &'static str,
        /// The suffix found.
        unit: String,
        /// The accepted suffixes.
        accepted: &'static str,
    },
    /// The same column name appears twice.
    #[error("duplicate column (first seen as column {first_index})")]
    DuplicateColumn {
        /// 1-based index of the first occurrence.
        first_index: usize,
    },
    /// One or two axes of a sensor are present but not all three.
    #[error("the {sensor} has columns for axes {present} but none for axis {missing}")]
    MissingAxis {
        /// The sensor.
        sensor: &'static str,
        /// The axes present, e.g. "x, y".
        present: String,
        /// The missing axis.
        missing: char,
    },
    /// The three axes of a sensor are in different units.
    #[error("the {sensor} axes use different units ('{first}' and '{second}'); use one unit")]
    MixedUnits {
        /// The sensor.
        sensor: &'static str,
        /// One suffix.
        first: String,
        /// A different suffix.
        second: String,
    },
    /// The header has no time column.
    #[error("no time column; expected 't_s' (seconds) or 't_ns' (integer nanoseconds)")]
    NoTimeColumn,
    /// The header has two time columns.
    #[error("second time column (the first is '{first}'); use only one of t_s and t_ns")]
    TwoTimeColumns {
        /// The first time column.
        first: String,
    },
    /// A line has a different number of fields than the header.
    #[error("expected {expected} fields as in the header, found {found}")]
    FieldCount {
        /// Number of header columns.
        expected: usize,
        /// Number of fields on the line.
        found: usize,
    },
    /// A field is not a number.
    #[error("non-numeric value \"{text}\"")]
    NonNumeric {
        /// The field (shortened if very long).
        text: String,
    },
    /// A time or sensor field is empty.
    #[error("empty field; time and sensor values are required (only extra columns may be empty)")]
    EmptyField,
    /// A time or sensor field is NaN or infinite.
    #[error("value \"{text}\" is not finite; NaN and infinity are allowed only in extra columns")]
    NotFinite {
        /// The field.
        text: String,
    },
    /// A `t_ns` field is not an integer.
    #[error("t_ns must be an integer number of nanoseconds, got \"{text}\"")]
    BadNanoseconds {
        /// The field.
        text: String,
    },
    /// Time decreased from one line to the next.
    #[error("time goes backwards: {current} s after {previous} s on the previous data line")]
    TimeBackwards {
        /// Time on the previous data line, s.
        previous: f64,
        /// Time on this line, s.
        current: f64,
    },
    /// A value handed to a writer does not fit the header.
    #[error("{problem}")]
    RowMismatch {
        /// What does not match.
        problem: String,
    },
}

impl CsvErrorKind {
    /// Why a data row with this error is skipped under [`BadRowPolicy::Skip`]
    /// (`None`: the error is not a row's, and stops the read under any policy).
    ///
    /// [`BadRowPolicy::Skip`]: super::BadRowPolicy::Skip
    pub fn skip_reason(&self) -> Option<SkipReason> {
        Some(match self {
            CsvErrorKind::NonNumeric { .. } | CsvErrorKind::BadNanoseconds { .. } => {
                SkipReason::NonNumeric
            }
            CsvErrorKind::EmptyField => SkipReason::EmptyField,
            CsvErrorKind::NotFinite { .. } => SkipReason::NotFinite,
            CsvErrorKind::FieldCount { .. } => SkipReason::FieldCount,
            CsvErrorKind::TimeBackwards { .. } => SkipReason::TimeBackwards,
            CsvErrorKind::Io(_)
            | CsvErrorKind::LineTooLong(_)
            | CsvErrorKind::NoHeader
            | CsvErrorKind::InvalidUtf8
            | CsvErrorKind::EmptyColumnName
            | CsvErrorKind::BadColumnName
            | CsvErrorKind::UnknownUnit { .. }
            | CsvErrorKind::DuplicateColumn { .. }
            | CsvErrorKind::MissingAxis { .. }
            | CsvErrorKind::MixedUnits { .. }
            | CsvErrorKind::NoTimeColumn
            | CsvErrorKind::TwoTimeColumns { .. }
            | CsvErrorKind::RowMismatch { .. } => return None,
        })
    }
}

/// Shortens a field for an error message.
pub(crate) fn quote(field: &[u8]) -> String {
    const MAX: usize = 40;
    let text = String::from_utf8_lossy(field);
    if text.chars().count() > MAX {
        let short: String = text.chars().take(MAX).collect();
        format!("{short}…")
    } else {
        text.into_owned()
    }
}
