//! What a reader does with a data row it cannot read: stop with a located error (the default),
//! or skip the row and count it ([`BadRowPolicy::Skip`]). A reader that skips keeps one
//! [`SkippedRows`] per file and, when it reaches the file's end, reports it once on the
//! readers' warning channel ([`crate::warnings`]), so no skipped row passes silently.

use std::fmt;

/// How many line numbers of skipped rows a summary keeps (the count covers all of them).
pub const SKIPPED_LINES_KEPT: usize = 5;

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

/// The rows a reader skipped in one file: how many, the first few line numbers and the first
/// problem in full.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SkippedRows {
    /// The source name of the file.
    pub file: String,
    /// Rows skipped.
    pub count: u64,
    /// The 1-based line numbers of the first [`SKIPPED_LINES_KEPT`] skipped rows.
    pub first_lines: Vec<u64>,
    /// The first skipped row's error, as the reader would have stopped with it.
    pub first_problem: String,
}

impl SkippedRows {
    /// No row skipped yet in `file`.
    pub fn new(file: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            ..Self::default()
        }
    }

    /// Counts the row on `line`, whose error is `problem`.
    pub fn skip(&mut self, line: u64, problem: &dyn fmt::Display) {
        if self.count == 0 {
            self.first_problem = problem.to_string();
        }
        self.count += 1;
        if self.first_lines.len() < SKIPPED_LINES_KEPT {
            self.first_lines.push(line);
        }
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
        if self.first_lines.len() > 1 {
            write!(f, "s")?;
        }
        for (k, line) in self.first_lines.iter().enumerate() {
            write!(f, "{}{line}", if k == 0 { " " } else { ", " })?;
        }
        if self.count > self.first_lines.len() as u64 {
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
            skipped.skip(line, &format_args!("imu.csv:{line}: bad"));
        }
        assert_eq!(skipped.count, 7);
        assert_eq!(skipped.first_lines, [4, 9, 10, 11, 12]);
        assert_eq!(
            skipped.to_string(),
            "imu.csv: 7 bad rows skipped, at lines 4, 9, 10, 11, 12, …; the first: imu.csv:4: bad"
        );
        let mut one = SkippedRows::new("a.csv");
        one.skip(3, &"a.csv:3: bad");
        assert_eq!(
            one.to_string(),
            "a.csv: 1 bad row skipped, at line 3; the first: a.csv:3: bad"
        );
    }
}
