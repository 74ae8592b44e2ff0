//! Input detection and the readers of `convert`: a raw log, a sensor CSV, and the
//! navigation inputs of [`super::read_nav`].

use std::fs::File;
use std::io::Read;
use std::path::Path;

use anyhow::{bail, Context};
use sextant_io::nav_input::{is_ros2_bag, PosHeight};
use sextant_io::sensor_csv::{BadRowPolicy, SensorCsvReader, SensorSample};

use super::read_mcap::read_mcap;
use super::read_nav::{read_nav_csv, read_pos, read_track, NavRead, Track};
use super::{ext, read_raw, Input, InputFormat, OutputFormat, RawStats};

/// How `convert` reads its input.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReadOptions {
    /// Sample rate of untimed VectorNav ASCII IMU messages, Hz (they are dropped without).
    pub rate_hz: Option<f64>,
    /// UTC Unix seconds of t = 0, to make a navigation CSV's relative times absolute.
    pub epoch_utc: Option<f64>,
    /// What the height column of an RTKLIB `.pos` is measured from.
    pub pos_heights: PosHeight,
    /// What to do with a bad row of a sensor CSV: stop (the default) or skip and count it;
    /// skipping is refused for the other formats.
    pub bad_rows: BadRowPolicy,
}

/// Reads `path` as `format`; see the module documentation of [`super`].
pub fn read_input(path: &Path, format: InputFormat, opts: &ReadOptions) -> anyhow::Result<Input> {
    let mut input = Input {
        path: path.to_path_buf(),
        format: Some(format),
        ..Default::default()
    };
    if opts.bad_rows == BadRowPolicy::Skip && format != InputFormat::SensorCsv {
        bail!(
            "{}: skipping bad rows applies to a sensor CSV input only",
            path.display()
        );
    }
    let nav = match format {
        InputFormat::Raw => {
            let raw = read_raw(path, opts.rate_hz)?;
            input.raw = Some(RawStats {
                counters: raw.counters,
                undecoded: raw.undecoded,
                untimed_dropped: raw.untimed_dropped,
            });
            input.samples = raw.samples;
            NavRead {
                points: raw.points,
                unsolved: 0,
            }
        }
        InputFormat::SensorCsv => {
            input.samples = read_sensor_csv(path, opts.bad_rows)?;
            NavRead::default()
        }
        InputFormat::NavCsv => read_nav_csv(path, opts.epoch_utc)?,
        InputFormat::Pos => read_pos(path, opts.pos_heights)?,
        InputFormat::Gpx => read_track(path, Track::Gpx)?,
        InputFormat::Kml => read_track(path, Track::Kml)?,
        InputFormat::Geojson => read_track(path, Track::Geojson)?,
        InputFormat::Mcap => {
            let (samples, nav) = read_mcap(path)?;
            input.samples = samples;
            nav
        }
    };
    input.points = nav.points;
    input.unsolved = nav.unsolved;
    Ok(input)
}

fn read_sensor_csv(path: &Path, bad_rows: BadRowPolicy) -> anyhow::Result<Vec<SensorSample>> {
    let mut r = SensorCsvReader::open(path)?;
    r.set_bad_row_policy(bad_rows);
    let mut out = vec![];
    let mut s = SensorSample::default();
    while r.read_sample(&mut s)? {
        out.push(SensorSample {
            extras: vec![],
            ..s.clone()
        });
    }
    Ok(out)
}

/// The input format of `path`: a `.csv` with a `lat_deg` column is a navigation CSV, another
/// `.csv` a sensor CSV; `.pos`, `.gpx`, `.kml`, `.geojson` (or `.json`), `.mcap` are what
/// they say, as is a ROS 2 bag directory; anything else (`.nmea`, `.ubx`, `.vna`, `.vnb`,
/// `.bin`, …) a raw log.
pub fn infer_input(path: &Path) -> anyhow::Result<InputFormat> {
    if is_ros2_bag(path) {
        return Ok(InputFormat::Mcap);
    }
    match ext(path).as_str() {
        "csv" => {}
        "pos" => return Ok(InputFormat::Pos),
        "gpx" => return Ok(InputFormat::Gpx),
        "kml" => return Ok(InputFormat::Kml),
        "geojson" | "json" => return Ok(InputFormat::Geojson),
        "mcap" => return Ok(InputFormat::Mcap),
        _ => return Ok(InputFormat::Raw),
    }
    let mut head = String::new();
    File::open(path)
        .with_context(|| format!("opening {}", path.display()))?
        .take(4096)
        .read_to_string(&mut head)
        .ok();
    let header = head.lines().next().unwrap_or("");
    Ok(if header.split(',').any(|c| c.trim() == "lat_deg") {
        InputFormat::NavCsv
    } else {
        InputFormat::SensorCsv
    })
}

/// The output format of `path` from its extension (a `.csv` is a sensor CSV when there are
/// `has_samples`, else a navigation CSV; a directory or a path ending in `/` a ROS 2 bag).
pub fn infer_output(path: &Path, has_samples: bool) -> anyhow::Result<OutputFormat> {
    if path.as_os_str().to_string_lossy().ends_with('/') || path.is_dir() {
        return Ok(OutputFormat::Ros2bag);
    }
    Ok(match ext(path).as_str() {
        "csv" if has_samples => OutputFormat::SensorCsv,
        "csv" => OutputFormat::NavCsv,
        "nmea" => OutputFormat::Nmea,
        "vna" | "vn" => OutputFormat::VnAscii,
        "vnb" => OutputFormat::VnBinary,
        "gpx" => OutputFormat::Gpx,
        "kml" => OutputFormat::Kml,
        "geojson" | "json" => OutputFormat::Geojson,
        "mcap" => OutputFormat::Mcap,
        e => bail!(
            "cannot infer the output format from extension `.{e}`: pass --to (a path ending in `/` is a ROS 2 bag directory)"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_format_from_the_extension() {
        let f = |p: &str, samples: bool| infer_output(Path::new(p), samples).unwrap();
        assert_eq!(f("a.csv", true), OutputFormat::SensorCsv);
        assert_eq!(f("a.csv", false), OutputFormat::NavCsv);
        assert_eq!(f("a.GPX", false), OutputFormat::Gpx);
        assert_eq!(f("a.json", false), OutputFormat::Geojson);
        assert_eq!(f("a.vn", false), OutputFormat::VnAscii);
        assert_eq!(f("bag/", false), OutputFormat::Ros2bag);
        assert!(infer_output(Path::new("a.xyz"), false).is_err());
    }

    #[test]
    fn input_format_from_the_extension() {
        let f = |p: &str| infer_input(Path::new(p)).unwrap();
        assert_eq!(f("missing.ubx"), InputFormat::Raw);
        assert_eq!(f("missing.nmea"), InputFormat::Raw);
        assert_eq!(f("missing.pos"), InputFormat::Pos);
        assert_eq!(f("missing.GPX"), InputFormat::Gpx);
        assert_eq!(f("missing.kml"), InputFormat::Kml);
        assert_eq!(f("missing.geojson"), InputFormat::Geojson);
    }
}
