//! `--skip-bad-rows`, shared by the commands that read sensor CSVs.

use sextant_io::sensor_csv::BadRowPolicy;

/// The flag, flattened into each command's arguments.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct BadRowsArg {
    /// Skip and count the bad rows of a sensor CSV input (a non-numeric, empty, NaN or infinite
    /// time or sensor field, a wrong field count, time going backwards) instead of stopping at
    /// the first; a warning per file gives the count and the first line numbers.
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
