//! `--skip-bad-rows`, shared by the commands that read sensor CSVs, and the `skipped_rows`
//! object of their `--json` summaries.

use sextant_io::sensor_csv::{BadRowPolicy, SkippedRows};

/// The flag, flattened into each command's arguments.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct BadRowsArg {
    /// Skip and count the bad rows of a sensor CSV input (a non-numeric, empty, NaN or infinite
    /// time or sensor field, a wrong field count, time going backwards) instead of stopping at
    /// the first; a warning per file gives the count and the first line numbers, and `--json`
    /// gives them in `skipped_rows`.
    #[arg(long)]
    pub skip_bad_rows: bool,
}

impl BadRowsArg {
    /// The readers' policy.
    pub fn policy(self) -> BadRowPolicy {
        if self.skip_bad_rows {
            BadRowPolicy::Skip
        } else {
            BadRowPolicy::Stop
        }
    }
}

/// The `skipped_rows` value of a `--json` summary: one object per input, under the input's
/// role (`input`, `imu`), always present (a count of 0 when no row was skipped). The schema
/// is in docs/reliability.md.
pub fn json<'a>(inputs: impl IntoIterator<Item = (&'a str, &'a SkippedRows)>) -> serde_json::Value {
    let object = |s: &SkippedRows| {
        serde_json::json!({
            "file": s.file,
            "count": s.count,
            "rows": s.first_rows.iter().map(|r| serde_json::json!({
                "line": r.line, "reason": r.reason.name(), "field": r.field,
            })).collect::<Vec<_>>(),
            "ranges": s.ranges.iter().map(|r| [r.first, r.last]).collect::<Vec<_>>(),
            "range_count": s.range_count,
            "first_problem": (s.count > 0).then_some(&s.first_problem),
        })
    };
    serde_json::Value::Object(
        inputs
            .into_iter()
            .map(|(role, s)| (role.to_string(), object(s)))
            .collect(),
    )
}
