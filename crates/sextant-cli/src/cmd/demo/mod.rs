//! `sextant demo`: the bundled main job. It needs no arguments, no data files and no network:
//!
//! 1. [`primer`]: the primer's worked examples (Appendix A.1–A.3) beside its printed values;
//! 2. [`car`]: a car drive through a 60 s tunnel (examples/scenarios/car_tunnel.toml, compiled in) is
//!    simulated, run through the GNSS/INS filter and the RTS smoother, and scored against the
//!    simulator's truth next to GNSS alone.
//!
//! The computations are [`sextant_pipeline::demo`]'s; this module prints them. It exits
//! non-zero if a primer value disagrees or if the navigation result is worse than its stated
//! bounds.

pub mod car;
pub mod primer;

/// Arguments of `sextant demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Keep the simulated data and the solutions in this folder (default: a temporary folder,
    /// removed afterwards).
    #[arg(long)]
    pub keep: Option<std::path::PathBuf>,
}

/// Runs `sextant demo`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    primer::run()?;
    println!();
    car::run(args.keep.as_deref())
}
