//! GNSS/INS runs over recorded data: the loosely coupled filter ([`sextant::fusion::ins`]) with
//! an optional Rauch–Tung–Striebel smoother pass.
//!
//! - [`config`]: the run configuration (every filter tunable as a TOML key, plus the run's own
//!   settings), with its defaults.
//! - [`sources`]: the inputs (project CSV, gnss-ins-sim folders, KF-GINS configurations,
//!   RTKLIB `.pos`) as time-ordered record streams, the IMU parsed on its own thread.
//! - [`mod@run`]: what a run is asked to do ([`Job`]), the runner ([`run()`]) and what it did
//!   ([`Report`]).
//! - `forward`, `smoother`: the forward pass (one filter step per IMU sample, measurements at
//!   their time of validity) and the smoother's backward and output passes.
//! - [`aiding`]: the odometer, airspeed, DVL and barometer records of `--aiding`, their
//!   `[aiding]` configuration and counts.
//! - [`output`]: the navigation CSV rows and the thread that formats and writes them;
//!   [`track`]: the KML track.
//! - [`errors`], [`truth`]: the error table against a reference trajectory.
//! - [`time_offset`]: the IMU–GNSS time offset of the inputs, estimated before the run.

/// Evaluates `$body` with the const `$n` bound to the filter's error-state dimension `$dim`
/// (15, plus 3 per enabled optional block and 6 for the aiding block:
/// [`sextant::fusion::ins::StateLayout`]), so that
/// `GnssIns::<$n>` can be named; an unknown dimension is an error (`anyhow`).
#[macro_export]
macro_rules! with_state_dimension {
    ($dim:expr, $n:ident => $body:expr) => {
        match $dim {
            15 => {
                const $n: usize = 15;
                $body
            }
            18 => {
                const $n: usize = 18;
                $body
            }
            21 => {
                const $n: usize = 21;
                $body
            }
            24 => {
                const $n: usize = 24;
                $body
            }
            27 => {
                const $n: usize = 27;
                $body
            }
            30 => {
                const $n: usize = 30;
                $body
            }
            33 => {
                const $n: usize = 33;
                $body
            }
            other => anyhow::bail!("internal: unsupported error-state dimension {other}"),
        }
    };
}

pub mod aiding;
mod batch_pool;
pub mod config;
pub mod datasheet;
pub mod errors;
pub mod estimates;
mod forward;
pub mod innovations;
pub mod output;
pub mod plot;
pub mod profile;
pub mod raw;
pub mod run;
mod sample_store;
mod smoother;
pub mod sources;
mod span_store;
pub mod time_offset;
pub mod track;
pub mod truth;

pub use config::{
    Config, InitialState, IntegrityPolicy, OutputPoint, Overrides, Settings, SmootherStore,
};
pub use datasheet::Datasheet;
pub use errors::{ErrorTable, Pose, TrajectoryErrors};
pub use profile::Profile;
pub use run::{
    gnss_measurement, initial_state, run, ChiSquareGates, Counts, Event, EventKind, GnssUpdate,
    Job, PartCounts, Report, RowCounts, Window, MIN_SOLUTION_SHARE,
};
pub use sextant::fusion::ins::{Mounting, TimeOffset};
pub use sources::{Source, Truth};
