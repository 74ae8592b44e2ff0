//! The "Skipped rows" table of a report: for every input that had rows skipped under
//! `--skip-bad-rows` ([`SkippedRows`]), how many, the runs of lines they were on and the first
//! rows with their reason and column. A report shows it only when a row was skipped.

use sextant_io::sensor_csv::SkippedRows;

use super::{Document, Panel, Table};

impl Document {
    /// The document with the table of `inputs`' skipped rows (see the module) after the summary
    /// table that opens it (first when it opens with a chart); unchanged when no row was
    /// skipped.
    pub fn with_skipped_rows<'a>(
        mut self,
        inputs: impl IntoIterator<Item = &'a SkippedRows>,
    ) -> Self {
        if let Some(p) = panel(inputs) {
            let at = usize::from(matches!(self.panels.first(), Some(Panel::Table(_))));
            self.panels.insert(at, p);
        }
        self
    }
}

/// The table of `inputs`' skipped rows, or `None` when none was skipped.
pub fn panel<'a>(inputs: impl IntoIterator<Item = &'a SkippedRows>) -> Option<Panel> {
    let rows: Vec<Vec<String>> = inputs
        .into_iter()
        .filter(|s| s.count > 0)
        .map(|s| vec![s.file.clone(), s.count.to_string(), lines(s), first_rows(s)])
        .collect();
    if rows.is_empty() {
        return None;
    }
    Some(
        Table {
            title: "Skipped rows".into(),
            columns: vec![
                "input".into(),
                "rows skipped".into(),
                "lines".into(),
                "first rows: line, reason (column)".into(),
            ],
            rows,
        }
        .panel(),
    )
}

/// The runs of lines: `10, 51–53, …` with the number of runs when not all are kept.
fn lines(s: &SkippedRows) -> String {
    let mut text: Vec<String> = s
        .ranges
        .iter()
        .map(|r| {
            if r.first == r.last {
                r.first.to_string()
            } else {
                format!("{}–{}", r.first, r.last)
            }
        })
        .collect();
    if s.range_count > s.ranges.len() as u64 {
        text.push(format!("… ({} runs of lines in all)", s.range_count));
    }
    text.join(", ")
}

/// The first rows kept: `10 not_finite (gyr_x_rad_s); 51 field_count`.
fn first_rows(s: &SkippedRows) -> String {
    s.first_rows
        .iter()
        .map(|r| match &r.field {
            Some(field) => format!("{} {} ({field})", r.line, r.reason.name()),
            None => format!("{} {}", r.line, r.reason.name()),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use sextant_io::sensor_csv::SkipReason;

    #[test]
    fn the_table_lists_the_inputs_with_skipped_rows_only() {
        let none = SkippedRows::new("clean.csv");
        assert!(panel([&none]).is_none());
        let mut bad = SkippedRows::new("bad.csv");
        bad.skip(10, SkipReason::NotFinite, Some("gyr_x_rad_s"), &"x");
        for line in 51..=53 {
            bad.skip(line, SkipReason::FieldCount, None, &"x");
        }
        let Some(Panel::Table(t)) = panel([&none, &bad]) else {
            panic!("a table");
        };
        assert_eq!(t.title, "Skipped rows");
        assert_eq!(
            t.rows,
            [[
                "bad.csv",
                "4",
                "10, 51–53",
                "10 not_finite (gyr_x_rad_s); 51 field_count; 52 field_count; 53 field_count"
            ]]
        );
    }
}
