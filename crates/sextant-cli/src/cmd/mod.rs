//! One module per subcommand: each exposes `Args` (clap) and `run`.

pub mod ahrs;
pub mod allan;
pub mod attitude;
pub mod budget;
pub mod calibrate;
pub mod columns;
pub mod convert;
pub mod demo;
pub mod geo;
pub mod geo_world;
pub mod ins;
pub mod inspect;
pub mod live;
pub mod noise;
pub mod plot;
pub mod simulate;
pub mod spp;
