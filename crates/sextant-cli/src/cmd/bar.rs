//! Progress bars on standard error for the long commands (`allan`, `calibrate`, `simulate`): an
//! indicatif bar implementing the pipeline's [`Progress`], drawn only when standard error is a
//! terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use sextant_pipeline::progress::Progress;

/// What a bar counts, for its template.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Bytes of a file (shown as sizes with an ETA).
    Bytes,
    /// Plain steps (shown as counts with the elapsed time).
    Steps,
    /// Samples of a long run (shown as a percentage with the elapsed time and an ETA).
    Percent,
}

/// A progress bar on standard error, hidden (hence silent) when standard error is piped or
/// redirected.
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar counting `unit`; its length and message come with [`Progress::start`].
    pub fn new(unit: Unit) -> Self {
        if !std::io::stderr().is_terminal() {
            return Self(ProgressBar::hidden());
        }
        let template = match unit {
            Unit::Bytes => "{msg} [{bar:30}] {bytes}/{total_bytes} ({eta})",
            Unit::Steps => "{msg} [{bar:30}] {pos}/{len} ({elapsed})",
            Unit::Percent => "{bar:40} {percent:>3}% {elapsed_precise} ETA {eta}",
        };
        let style =
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar());
        let style = match unit {
            Unit::Percent => style,
            Unit::Bytes | Unit::Steps => style.progress_chars("=> "),
        };
        Self(ProgressBar::new(0).with_style(style))
    }
}

impl Progress for Bar {
    fn start(&self, what: &str, total: u64) {
        self.0.set_length(total);
        self.0.set_position(0);
        self.0.set_message(what.to_string());
    }

    fn advance(&self, done: u64) {
        self.0.inc(done);
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }
}
