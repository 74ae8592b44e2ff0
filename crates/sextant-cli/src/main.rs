//! `sextant`: the command-line program of the Sextant inertial navigation toolkit.
//!
//! Every subcommand lives in its own module under `cmd/`; this file only wires them to clap.

use clap::{Parser, Subcommand};

mod cmd;

/// Sextant: inertial navigation toolkit.
///
/// Units are written into every option name or value: angles in degrees at the command line
/// (radians inside), lengths in metres, rates in Hz. Frames: NED navigation frame, body x
/// forward, y right, z down; quaternions are Hamilton, body → navigation, printed scalar-first
/// unless the output says otherwise. See CONVENTIONS.md.
#[derive(Parser, Debug)]
#[command(name = "sextant", version, about, long_about)]
struct Cli {
    /// Keep the output of a failed or interrupted run as `<output>.partial`. Without it a
    /// failed run writes nothing and leaves an existing output byte for byte as it was.
    #[arg(long, global = true)]
    keep_partial: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the bundled demonstration: the primer's worked examples and a simulated car drive
    /// through a tunnel navigated by GNSS alone, the GNSS/INS filter and the RTS smoother.
    Demo(cmd::demo::Args),
    /// Convert an attitude between Euler angles, DCM, quaternion and principal axis/angle.
    Attitude(cmd::attitude::Args),
    /// Geodetic calculators: LLA ↔ ECEF, local NED, radii, gravity, magnetic field (WMM), geoid.
    Geo(cmd::geo::Args),
    /// Convert sensor noise specifications between density, random walk and σ at a rate.
    Noise(cmd::noise::Args),
    /// Allan deviation of sensor columns with automatic noise identification.
    Allan(cmd::allan::Args),
    /// Error budgets and design calculators: INS drift, GNSS, heading, serial link, RF chain.
    Budget(cmd::budget::Args),
    /// Calibrate sensors: magnetometer hard/soft iron, IMU scale factor/misalignment/bias.
    Calibrate(cmd::calibrate::Args),
    /// Validate a sensor CSV file and summarize it (columns, units, rate, per-axis statistics).
    Inspect(cmd::inspect::Args),
    /// Simulate a trajectory: exact truth plus IMU and GNSS data (scenario TOML or motion def).
    Simulate(cmd::simulate::Args),
    /// GNSS single-point positioning / DGPS from RINEX observation and navigation files.
    Spp(cmd::spp::Args),
    /// Carrier-phase RTK / PPK of a rover against a base station (integer ambiguities).
    Rtk(cmd::rtk::Args),
    /// Attitude and heading (AHRS) from gyroscope, accelerometer and magnetometer CSV data.
    Ahrs(cmd::ahrs::Args),
    /// GNSS/INS: position, velocity and attitude from IMU and GNSS data (filter, RTS smoother).
    Ins(Box<cmd::ins::Args>),
    /// Convert raw device logs, sensor/navigation CSV, NMEA, VectorNav, GPX, KML, GeoJSON.
    Convert(cmd::convert::Args),
    /// Write the self-contained HTML report of a GNSS/INS run from its output files.
    Report(cmd::report::Args),
    /// Read devices in real time, decode, filter and re-emit (NMEA, VectorNav, CSV); record/replay.
    Live(cmd::live::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    sextant_pipeline::atomic::set_keep_partial(cli.keep_partial);
    if let Err(err) = sextant_pipeline::atomic::remove_on_signals() {
        eprintln!("warning: {err:#}: an interrupted run may leave temporary files");
    }
    // Readers' warnings (a cut last line dropped, …) go to stderr as they happen.
    sextant_io::warnings::set_handler(|w| eprintln!("warning: {w}"));
    let result = match &cli.command {
        Command::Demo(args) => cmd::demo::run(args),
        Command::Attitude(args) => cmd::attitude::run(args),
        Command::Geo(args) => cmd::geo::run(args),
        Command::Noise(args) => cmd::noise::run(args),
        Command::Inspect(args) => cmd::inspect::run(args),
        Command::Allan(args) => cmd::allan::run(args),
        Command::Budget(args) => cmd::budget::run(args),
        Command::Calibrate(args) => cmd::calibrate::run(args),
        Command::Simulate(args) => cmd::simulate::run(args),
        Command::Spp(args) => cmd::spp::run(args),
        Command::Rtk(args) => cmd::rtk::run(args),
        Command::Ahrs(args) => cmd::ahrs::run(args),
        Command::Ins(args) => cmd::ins::run(args),
        Command::Convert(args) => cmd::convert::run(args),
        Command::Live(args) => cmd::live::run(args),
        Command::Report(args) => cmd::report::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
