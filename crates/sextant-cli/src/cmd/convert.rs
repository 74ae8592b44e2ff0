//! `sextant convert IN -o OUT`: converts between raw device logs (VectorNav ASCII/binary, UBX,
//! NMEA, mixed on one stream), the sensor CSV schema, a navigation CSV, and track formats
//! (NMEA, VectorNav ASCII, GPX 1.1, KML 2.2 `gx:Track`, GeoJSON, MCAP and ROS 2 bag
//! directories), with [`sextant_pipeline::convert`] (which documents the formats); a raw GNSS
//! log to an output named `.rnx`, `.obs` or `.YYo` becomes RINEX 3.04 observation and
//! navigation files.
//!
//! Inputs also include RTKLIB `.pos` solutions and GPX, KML and GeoJSON tracks. Formats come
//! from the extensions or `--from` / `--to`; relative times of a navigation CSV are made
//! absolute by `--epoch`, untimed VectorNav ASCII IMU messages timed by `--rate-hz`; rows
//! without a solution are skipped and counted; outputs are replaced only when complete.

use std::path::PathBuf;

use anyhow::Context;
use sextant_io::export::mcap::McapCompression;
use sextant_io::export::time::parse_utc;
use sextant_pipeline::convert::{
    self as pipeline, GeoidSeparation, InputFormat, OutputFormat, PosHeight,
};

/// Input formats.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum From {
    /// Raw device log (VectorNav, UBX, NMEA, mixed).
    Raw,
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
    /// RTKLIB .pos solution.
    Pos,
    /// GPX track (heights above mean sea level).
    Gpx,
    /// KML track (heights above mean sea level).
    Kml,
    /// GeoJSON track (ellipsoidal heights).
    Geojson,
    /// MCAP or ROS 2 bag directory: sensor_msgs/Imu and sensor_msgs/NavSatFix topics.
    Mcap,
}

/// What the height column of an RTKLIB .pos is measured from.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PosHeights {
    /// The WGS84 ellipsoid (RTKPOST's default).
    Ellipsoidal,
    /// Mean sea level; the EGM96 geoid separation is added.
    Msl,
}

/// Output formats.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum To {
    /// Sensor CSV schema.
    SensorCsv,
    /// Navigation CSV.
    NavCsv,
    /// NMEA 0183 (GGA, RMC, HDT).
    Nmea,
    /// VectorNav ASCII ($VNINS for navigation, $VNMAR for sensors).
    VnAscii,
    /// VectorNav binary (common group: time, rates, acceleration; IMU group: magnetic).
    VnBinary,
    /// GPX 1.1.
    Gpx,
    /// KML 2.2 with gx:Track.
    Kml,
    /// GeoJSON.
    Geojson,
    /// MCAP with ROS 2 sensor_msgs/Imu (/imu), nav_msgs/Odometry (/odom) and
    /// sensor_msgs/NavSatFix (/fix).
    Mcap,
    /// ROS 2 bag directory (metadata.yaml + DIR_0.mcap, the MCAP of `mcap`).
    Ros2bag,
}

/// Arguments of `sextant convert`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input file.
    pub input: PathBuf,
    /// Output file (`.rnx`, `.obs` or `.YYo` from a raw GNSS log: RINEX 3.04 observations, and
    /// the log's ephemerides in the same name with `.nav`).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Input format (default: from the extension and content).
    #[arg(long, value_enum)]
    pub from: Option<From>,
    /// Output format (default: from the extension).
    #[arg(long, value_enum)]
    pub to: Option<To>,
    /// UTC time of t_s = 0 for relative times (ISO 8601 like 2024-08-27T17:30:00Z, or Unix s).
    #[arg(long)]
    pub epoch: Option<String>,
    /// Sample rate of untimed VectorNav ASCII IMU messages, Hz.
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// Height reference of an RTKLIB .pos input.
    #[arg(long, value_enum, default_value = "ellipsoidal")]
    pub pos_heights: PosHeights,
    /// Geoid separation N of `--pos-heights msl`, m, as the receiver states it (default: EGM96
    /// at each fix).
    #[arg(long, allow_negative_numbers = true)]
    pub geoid_separation_m: Option<f64>,
    /// NMEA talker of written sentences (gpsd drops `HE`; use `GN`, `GP` or `IN`).
    #[arg(long, default_value = pipeline::DEFAULT_TALKER)]
    pub talker: String,
    /// Track name in GPX/KML/GeoJSON.
    #[arg(long, default_value = pipeline::DEFAULT_TRACK_NAME)]
    pub name: String,
    /// Chunk compression of MCAP and ROS 2 bag outputs: zstd, lz4 or none.
    #[arg(long, default_value_t = McapCompression::default())]
    pub mcap_compression: McapCompression,
    /// Print the summary (what was read, skipped and written) as JSON on standard output
    /// instead of the lines on standard error.
    #[arg(long)]
    pub json: bool,
    /// Print no summary on standard error (warnings still are).
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub bad_rows: crate::cmd::bad_rows::BadRowsArg,
}

impl std::convert::From<From> for InputFormat {
    fn from(f: From) -> Self {
        match f {
            From::Raw => InputFormat::Raw,
            From::SensorCsv => InputFormat::SensorCsv,
            From::NavCsv => InputFormat::NavCsv,
            From::Pos => InputFormat::Pos,
            From::Gpx => InputFormat::Gpx,
            From::Kml => InputFormat::Kml,
            From::Geojson => InputFormat::Geojson,
            From::Mcap => InputFormat::Mcap,
        }
    }
}

impl std::convert::From<To> for OutputFormat {
    fn from(t: To) -> Self {
        match t {
            To::SensorCsv => OutputFormat::SensorCsv,
            To::NavCsv => OutputFormat::NavCsv,
            To::Nmea => OutputFormat::Nmea,
            To::VnAscii => OutputFormat::VnAscii,
            To::VnBinary => OutputFormat::VnBinary,
            To::Gpx => OutputFormat::Gpx,
            To::Kml => OutputFormat::Kml,
            To::Geojson => OutputFormat::Geojson,
            To::Mcap => OutputFormat::Mcap,
            To::Ros2bag => OutputFormat::Ros2bag,
        }
    }
}

/// Runs `sextant convert`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.geoid_separation_m.is_some() && args.pos_heights != PosHeights::Msl {
        anyhow::bail!("--geoid-separation-m applies to --pos-heights msl only");
    }
    let epoch = match &args.epoch {
        Some(e) => Some(parse_utc(e).with_context(|| {
            format!("--epoch `{e}`: expected UTC like 2024-08-27T17:30:00Z or Unix seconds")
        })?),
        None => None,
    };
    if pipeline::is_rinex_output(&args.output) && args.to.is_none() {
        let r = pipeline::to_rinex(&args.input, &args.output)?;
        let nav = r.nav_path.as_ref().map(|p| p.display().to_string());
        if args.json {
            let json = serde_json::json!({"input": args.input.display().to_string(),
                "output": r.obs_path.display().to_string(), "epochs": r.epochs,
                "nav_output": nav, "ephemerides": r.ephemerides});
            println!("{}", serde_json::to_string_pretty(&json)?);
        } else if !args.quiet {
            let nav = nav.as_deref().unwrap_or("no navigation file");
            eprintln!(
                "wrote {} ({} epochs) and {nav} ({} ephemerides)",
                r.obs_path.display(),
                r.epochs,
                r.ephemerides
            );
        }
        return Ok(());
    }
    let from = match args.from {
        Some(f) => f.into(),
        None => pipeline::infer_input(&args.input)?,
    };
    let opts = pipeline::ReadOptions {
        rate_hz: args.rate_hz,
        epoch_utc: epoch,
        pos_heights: match args.pos_heights {
            PosHeights::Ellipsoidal => PosHeight::Ellipsoidal,
            PosHeights::Msl => PosHeight::AboveSeaLevel(
                args.geoid_separation_m
                    .map_or(GeoidSeparation::Egm96, GeoidSeparation::ConstantM),
            ),
        },
        bad_rows: args.bad_rows.policy(),
    };
    let input = pipeline::read_input(&args.input, from, &opts)?;
    let summary = !(args.quiet || args.json);
    if input.unsolved > 0 && summary {
        eprintln!(
            "{}: skipped {} rows without a solution (empty or NaN time or position)",
            args.input.display(),
            input.unsolved
        );
    }
    if let Some(raw) = input.raw.as_ref().filter(|_| summary) {
        let c = raw.counters;
        eprintln!(
            "{}: {} bytes; frames VN ASCII {}, VN binary {}, NMEA {}, UBX {}; rejected {} (checksum {}, malformed {}); undecoded {}; skipped bytes {}",
            args.input.display(), c.bytes_in, c.accepted[0], c.accepted[1], c.accepted[2], c.accepted[3],
            c.rejected(), c.rejected_checksum, c.rejected_malformed, raw.undecoded, c.skipped_bytes
        );
    }
    if let Some(raw) = input.raw.as_ref().filter(|r| r.untimed_dropped > 0) {
        eprintln!(
            "dropped {} untimed VectorNav ASCII IMU messages: pass --rate-hz to keep them",
            raw.untimed_dropped
        );
    }
    let format = match args.to {
        Some(t) => t.into(),
        None => pipeline::infer_output(&args.output, !input.samples.is_empty())?,
    };
    let report = pipeline::write_output(
        &input,
        &pipeline::Output {
            path: args.output.clone(),
            format,
            epoch_utc: epoch,
            talker: args.talker.clone(),
            name: args.name.clone(),
            mcap_compression: args.mcap_compression,
        },
    )?;
    if args.json {
        let json = serde_json::json!({
            "input": args.input.display().to_string(),
            "output": args.output.display().to_string(),
            "samples": input.samples.len(),
            "positions": input.points.len(),
            "rows_without_solution": input.unsolved,
            "samples_skipped": report.skipped,
            "raw": input.raw.as_ref().map(|raw| {
                let c = raw.counters;
                serde_json::json!({
                    "bytes": c.bytes_in,
                    "frames": {
                        "vn_ascii": c.accepted[0],
                        "vn_binary": c.accepted[1],
                        "nmea": c.accepted[2],
                        "ubx": c.accepted[3],
                    },
                    "rejected_checksum": c.rejected_checksum,
                    "rejected_malformed": c.rejected_malformed,
                    "undecoded": raw.undecoded,
                    "skipped_bytes": c.skipped_bytes,
                    "untimed_dropped": raw.untimed_dropped,
                })
            }),
            "ros2bag": report.ros2bag.map(|stats| serde_json::json!({
                "imu": stats.imu.count,
                "odom": stats.odom.count,
                "fix": stats.fix.count,
            })),
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    if args.quiet {
        return Ok(());
    }
    if report.skipped > 0 {
        eprintln!(
            "skipped {} samples with other sensors than the first or going back in time",
            report.skipped
        );
    }
    if let Some(stats) = report.ros2bag {
        eprintln!(
            "ROS 2 bag {}: {} /imu, {} /odom, {} /fix messages",
            args.output.display(),
            stats.imu.count,
            stats.odom.count,
            stats.fix.count
        );
    }
    eprintln!(
        "wrote {} ({} samples, {} positions read)",
        args.output.display(),
        input.samples.len(),
        input.points.len()
    );
    Ok(())
}
