//! What a reader does with a data row it cannot read: stop with a located error (the default),
//! or skip the row and count it ([`BadRowPolicy::Skip`]). A reader keeps one [`SkippedRows`]
//! per file — how many rows, the first few with their reason, the runs of consecutive lines —
//! and, when it reaches the file's end, reports it once on the readers' warning channel
//! ([`crate::warnings`]), so no skipped row passes silently. The same record goes into the
//! runs' results, for their JSON summaries and reports.

use std::fmt;

/// How many skipped rows a summary keeps with their line and reason (the count covers all).
pub const SKIPPED_LINES_KEPT: usize = 5;

/// How many runs of consecutive skipped lines a summary keeps (the run count covers all).
pub const SKIPPED_RANGES_KEPT: usize = 20;

/// What to do with a data row that is not a valid sample (a non-numeric, empty or non-finite
/// time or sensor field, a wrong field count, time going backwards). Problems of the file
/// rather than of a row (I/O errors, a line over the length limit, a bad header) always stop
/// the read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum BadRowPolicy {
    /// Stop with an error naming the file, line and column.
    #[default]
    Stop,
    /// Skip the row, count it and report the count and the first line numbers at the end.
    Skip,
}

/// Why a row was skipped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkipReason {
    /// A time or sensor field that is not a number (or a `t_ns` that is not an integer).
    NonNumeric,
    /// An empty time or sensor field.
    EmptyField,
    /// NaN or infinity in a time or sensor field (or in an IMU increment).
    NotFinite,
    /// Not as many fields as the header has columns.
    FieldCount,
    /// A time earlier than the previous row's.
    TimeBackwards,
    /// A time equal to the previous row's where times must increase (an IMU's).
    TimeRepeated,
}

impl SkipReason {
    /// The reason's name in JSON summaries and reports (`non_numeric`, `empty_field`,
    /// `not_finite`, `field_count`, `time_backwards`, `time_repeated`).
    pub fn name(self) -> &'static str {
        match self {
            SkipReason::NonNumeric => "non_numeric",
            SkipReason::EmptyField => "empty_field",
            SkipReason::NotFinite => "not_finite",
            SkipReason::FieldCount => "field_count",
            SkipReason::TimeBackwards => "time_backwards",
            SkipReason::TimeRepeated => "time_repeated",
        }
    }
}

/// One skipped row: where and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedRow {
    /// The 1-based line number (the header is line 1).
    pub line: u64,
    /// Why it was skipped.
    pub reason: SkipReason,
    /// The column at fault, when one is (not for a wrong field count).
    pub field: Option<String>,
}

/// A run of consecutive skipped lines, `first..=last` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LineRange {
    /// The run's first line.
    pub first: u64,
    /// The run's last line.
    pub last: u64,
}

/// The rows a reader skipped in one file: how many, the first few with their reason, the runs
/// of consecutive lines they sit in and the first problem in full. Its size is bounded
/// ([`SKIPPED_LINES_KEPT`] rows, [`SKIPPED_RANGES_KEPT`] runs) however many rows are skipped.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SkippedRows {
    /// The source name of the file.
    pub file: String,
    /// Rows skipped.
    pub count: u64,
    /// The first [`SKIPPED_LINES_KEPT`] skipped rows.
    pub first_rows: Vec<SkippedRow>,
    /// The first [`SKIPPED_RANGES_KEPT`] runs of consecutive skipped lines.
    pub ranges: Vec<LineRange>,
    /// Runs of consecutive skipped lines in all (kept or not).
    pub range_count: u64,
    /// The first skipped row's error, as the reader would have stopped with it.
    pub first_problem: String,
    /// The last line skipped (0 before the first).
    last_line: u64,
}

impl SkippedRows {
    /// No row skipped yet in `file`.
    pub fn new(file: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            ..Self::default()
        }
    }

    /// Counts the row on `line` (lines come in increasing order), skipped for `reason` in
    /// `field`, whose error is `problem`.
    pub fn skip(
        &mut self,
        line: u64,
        reason: SkipReason,
        field: Option<&str>,
        problem: &dyn fmt::Display,
    ) {
        if self.count == 0 {
            self.first_problem = problem.to_string();
        }
        let continues = self.count > 0 && self.last_line + 1 == line;
        if continues {
            // The run is the last one kept only while every run so far is kept.
            if self.range_count == self.ranges.len() as u64 {
                if let Some(r) = self.ranges.last_mut() {
                    r.last = line;
                }
            }
        } else {
            self.range_count += 1;
            if self.ranges.len() < SKIPPED_RANGES_KEPT {
                self.ranges.push(LineRange {
                    first: line,
                    last: line,
                });
            }
        }
        self.count += 1;
        self.last_line = line;
        if self.first_rows.len() < SKIPPED_LINES_KEPT {
            self.first_rows.push(SkippedRow {
                line,
                reason,
                field: field.map(str::to_string),
            });
        }
    }

    /// The line numbers of the rows in [`first_rows`](Self::first_rows).
    pub fn first_lines(&self) -> impl Iterator<Item = u64> + '_ {
        self.first_rows.iter().map(|r| r.line)
    }
}

impl fmt::Display for SkippedRows {
    /// `FILE: 3 bad rows skipped, at lines 5, 9, 12; the first: FILE:5: column …`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rows = if self.count == 1 { "row" } else { "rows" };
        write!(
            f,
            "{}: {} bad {rows} skipped, at line",
            self.file, self.count
        )?;
        if self.first_rows.len() > 1 {
            write!(f, "s")?;
        }
        for (k, line) in self.first_lines().enumerate() {
            write!(f, "{}{line}", if k == 0 { " " } else { ", " })?;
        }
        if self.count > self.first_rows.len() as u64 {
            write!(f, ", …")?;
        }
        write!(f, "; the first: {}", self.first_problem)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_counts_every_row_and_names_the_first_lines() {
        let mut skipped = SkippedRows::new("imu.csv");
        for line in [4, 9, 10, 11, 12, 13, 40] {
            let field = Some("gyr_x_rad_s");
            skipped.skip(
                line,
                SkipReason::NotFinite,
                field,
                &format_args!("imu.csv:{line}: bad"),
            );
        }
        assert_eq!(skipped.count, 7);
        assert_eq!(
            skipped.first_lines().collect::<Vec<_>>(),
            [4, 9, 10, 11, 12]
        );
        assert_eq!(
            skipped.first_rows[0],
            SkippedRow {
                line: 4,
                reason: SkipReason::NotFinite,
                field: Some("gyr_x_rad_s".into())
            }
        );
        let range = |first, last| LineRange { first, last };
        assert_eq!(skipped.ranges, [range(4, 4), range(9, 13), range(40, 40)]);
        assert_eq!(skipped.range_count, 3);
        assert_eq!(
            skipped.to_string(),
            "imu.csv: 7 bad rows skipped, at lines 4, 9, 10, 11, 12, …; the first: imu.csv:4: bad"
        );
        let mut one = SkippedRows::new("a.csv");
        one.skip(3, SkipReason::FieldCount, None, &"a.csv:3: bad");
        assert_eq!(
            one.to_string(),
            "a.csv: 1 bad row skipped, at line 3; the first: a.csv:3: bad"
        );
    }

    #[test]
    fn the_runs_kept_are_bounded_and_the_last_kept_one_stops_growing_when_full() {
        let mut skipped = SkippedRows::new("b.csv");
        // Runs of two lines at 10, 20, …; the kept ones end where they ended.
        for k in 1..=(SKIPPED_RANGES_KEPT as u64 + 5) {
            for line in [10 * k, 10 * k + 1] {
                skipped.skip(line, SkipReason::NonNumeric, Some("t_s"), &"bad");
            }
        }
        assert_eq!(skipped.count, 2 * (SKIPPED_RANGES_KEPT as u64 + 5));
        assert_eq!(skipped.ranges.len(), SKIPPED_RANGES_KEPT);
        assert_eq!(skipped.range_count, SKIPPED_RANGES_KEPT as u64 + 5);
        let last = skipped.ranges[SKIPPED_RANGES_KEPT - 1];
        let n = SKIPPED_RANGES_KEPT as u64;
        assert_eq!((last.first, last.last), (10 * n, 10 * n + 1));
        assert_eq!(skipped.first_rows.len(), SKIPPED_LINES_KEPT);
    }
}
