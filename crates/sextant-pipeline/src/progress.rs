//! Progress of a long run, reported to whatever front end drives it.

/// Receives the progress of a long run: a front end draws a bar, logs, or ignores it.
///
/// Runners call [`Progress::start`] once with the amount of work (in the unit the runner
/// names), then [`Progress::advance`] as work is done (from any thread: parallel runners share
/// one `Progress`), and [`Progress::finish`] at the end.
pub trait Progress: Sync {
    /// The run has `total` units of work ahead, described by `what`.
    fn start(&self, what: &str, total: u64);
    /// `done` more units are finished.
    fn advance(&self, done: u64);
    /// The run is over.
    fn finish(&self);
}

/// Progress that goes nowhere.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _what: &str, _total: u64) {}
    fn advance(&self, _done: u64) {}
    fn finish(&self) {}
}
