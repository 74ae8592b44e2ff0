//! Sextant's pipelines: everything a front end (the `sextant` command line, the Python package,
//! a report or a dashboard) needs to run a job, as plain functions and types.
//!
//! The layer sits between the algorithms (`sextant`) and the formats (`sextant-io`) on one
//! side and the front ends on the other. It owns run configurations (typed, with defaults and
//! TOML loading), the readers that turn files into typed series, the runners, and the results
//! as data. It never prints and never exits the process: progress goes through
//! [`progress::Progress`], and every failure is an error value naming its cause.

#![forbid(unsafe_code)]

pub mod ahrs;
pub mod allan;
pub mod atomic;
pub mod budget;
pub mod calc;
pub mod calibrate;
pub mod convert;
pub mod demo;
pub mod gnss_input;
pub mod ins;
pub mod live;
pub mod plot;
pub mod progress;
pub mod report;
pub mod rtk;
pub mod series;
pub mod simulate;
pub mod spp;
pub mod validate;
