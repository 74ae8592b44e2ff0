//! AHRS runs over a sensor record (gyroscope, accelerometer, optional magnetometer) with
//! `sextant::fusion::ahrs`: the real-time filter sample by sample, or the offline
//! forward-backward smoother over the whole record. One estimate row ([`COLUMNS`]) per input
//! sample. The record is read into memory first so that a timed run measures the filter alone.

mod config;
pub mod plot;
mod rows;
mod run;

pub use config::{load_params, WmmSite};
pub use rows::{estimate_row, to_input, Frame, COLUMNS};
pub use run::{
    estimate, run, run_observed, thread_cpu_time_s, Mode, Record, Run, RunReport, Timing,
};
pub use sextant::fusion::ahrs::{AhrsEstimate, AhrsSample, Params, Status};
