//! `sextant budget`: error budgets and system-design calculators (primer sections 1.4.2,
//! 1.8.2, 3.3–3.5, 4.1, 4.5, Appendix A.2), over `sextant_pipeline::budget`.
//!
//! Subcommands: `ins` (free-inertial drift), `gnss` (pseudorange budget, DOP, position
//! error), `heading` (GNSS compass, gyrocompass, magnetic), `serial` (UART link), `rf`
//! (antenna chain), `noise` (the unit conversions of `sextant noise`).

mod gnss;
mod heading;
mod ins;
mod rf;
mod serial;

use anyhow::Result;
use serde_json::Value;

pub use gnss::GnssArgs;
pub use heading::HeadingArgs;
pub use ins::InsArgs;
pub use rf::RfArgs;
pub use serial::SerialArgs;

const EXAMPLES: &str = "Examples:
  sextant budget ins --grade tactical --times 1,10,60,600,3600
  sextant budget ins --imu imu.toml --bias turn-on --json
  sextant budget ins --grade consumer --plot drift.svg
  sextant budget gnss --sbas --dop 1.8
  sextant budget gnss --lat-deg 45 --lon-deg 7 --mask-deg 10
  sextant budget gnss --sky 0:90,0:20,120:20,240:20
  sextant budget heading --baseline-m 1.0 --rel-pos-err-m 0.005
  sextant budget heading --gyro-bias-deg-hr 0.1 --lat-deg 45
  sextant budget heading --tilt-err-deg 0.5 --inclination-deg 60
  sextant budget serial --baud 115200 --framing 8N1 --messages VNINS@50,VNIMU@200
  sextant budget rf --lna-gain-db 28 --cable lmr240:10 --connectors sma,sma --splitter-outputs 2
  sextant budget noise --arw 0.03deg/rthr --time 100";

/// Arguments of `sextant budget`.
#[derive(clap::Args, Debug)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Which budget.
    #[command(subcommand)]
    pub command: Sub,
}

/// The budget calculators.
#[derive(clap::Subcommand, Debug)]
pub enum Sub {
    /// Free-inertial attitude, velocity and position error over time (eq. 3.2–3.17).
    Ins(InsArgs),
    /// Pseudorange error budget (Table 3.3), DOP and position error = UERE × DOP.
    Gnss(GnssArgs),
    /// Heading error: GNSS compass (eq. 1.5), gyrocompassing, magnetic tilt error.
    Heading(HeadingArgs),
    /// Serial link: utilization, time per message, what fits (Table 4.1).
    Serial(SerialArgs),
    /// GNSS antenna RF chain: splitter, cable and connector losses vs LNA gain.
    Rf(RfArgs),
    /// Noise unit conversions (Appendix A.2), the same as `sextant noise`.
    Noise(super::noise::Args),
}

/// Runs `sextant budget`.
pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Sub::Ins(a) => ins::run(a),
        Sub::Gnss(a) => gnss::run_gnss(a),
        Sub::Heading(a) => heading::run_heading(a),
        Sub::Serial(a) => serial::run_serial(a),
        Sub::Rf(a) => rf::run_rf(a),
        Sub::Noise(a) => super::noise::run(a),
    }
}

/// Prints `v` as pretty JSON on stdout.
fn print_json(v: &Value) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}
