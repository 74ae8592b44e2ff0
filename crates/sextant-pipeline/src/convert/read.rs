//! Input detection and the readers of `convert`: a raw log, a sensor CSV, a navigation CSV.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use anyhow::{bail, Context};
use sextant_io::export::time::utc_to_gpst;
use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};

use super::{ext, read_raw, Input, InputFormat, NavPoint, OutputFormat, RawStats, ABSOLUTE_T_S};

/// Reads `path` as `format`: a raw log (untimed VectorNav ASCII IMU messages timed at
/// `rate_hz`), a sensor CSV, or a navigation CSV (relative times made absolute by
/// `epoch_utc`, UTC Unix seconds of t = 0, when given).
pub fn read_input(
    path: &Path,
    format: InputFormat,
    rate_hz: Option<f64>,
    epoch_utc: Option<f64>,
) -> anyhow::Result<Input> {
    let (samples, points, raw) = match format {
        InputFormat::Raw => {
            let raw = read_raw(path, rate_hz)?;
            let stats = RawStats {
                counters: raw.counters,
                undecoded: raw.undecoded,
                untimed_dropped: raw.untimed_dropped,
            };
            (raw.samples, raw.points, Some(stats))
        }
        InputFormat::SensorCsv => (read_sensor_csv(path)?, vec![], None),
        InputFormat::NavCsv => (vec![], read_nav_csv(path, epoch_utc)?, None),
    };
    Ok(Input {
        path: path.to_path_buf(),
        samples,
        points,
        raw,
    })
}

fn read_nav_csv(path: &Path, epoch_utc: Option<f64>) -> anyhow::Result<Vec<NavPoint>> {
    let mut r = SensorCsvReader::open(path)?;
    let s = r.schema();
    let col = |n: &str| s.extra_index(n);
    let (Some(lat), Some(lon), Some(alt)) = (col("lat_deg"), col("lon_deg"), col("alt_m")) else {
        bail!(
            "{}: a navigation CSV needs columns lat_deg, lon_deg and alt_m",
            path.display()
        );
    };
    let vel = [col("vel_n_m_s"), col("vel_e_m_s"), col("vel_d_m_s")];
    let ypr = [col("yaw_deg"), col("pitch_deg"), col("roll_deg")];
    let t_utc = col("t_utc_s");
    let mut points = vec![];
    let mut sample = SensorSample::default();
    while r.read_sample(&mut sample)? {
        let e = &sample.extras;
        let three = |c: [Option<usize>; 3]| -> Option<[f64; 3]> {
            let v = [e[c[0]?], e[c[1]?], e[c[2]?]];
            v.iter().all(|x| x.is_finite()).then_some(v)
        };
        let t_s = match (t_utc, epoch_utc) {
            (Some(i), _) => utc_to_gpst(e[i]),
            (None, _) if sample.t_s >= ABSOLUTE_T_S => sample.t_s,
            (None, Some(ep)) => utc_to_gpst(ep + sample.t_s),
            (None, None) => sample.t_s,
        };
        points.push(NavPoint {
            t_s,
            lat_deg: e[lat],
            lon_deg: e[lon],
            alt_m: e[alt],
            vel_ned_m_s: three(vel),
            ypr_deg: three(ypr),
        });
    }
    Ok(points)
}

fn read_sensor_csv(path: &Path) -> anyhow::Result<Vec<SensorSample>> {
    let mut r = SensorCsvReader::open(path)?;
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
/// `.csv` a sensor CSV, anything else a raw log.
pub fn infer_input(path: &Path) -> anyhow::Result<InputFormat> {
    if ext(path) != "csv" {
        return Ok(InputFormat::Raw);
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
    fn non_csv_inputs_are_raw_logs() {
        assert_eq!(
            infer_input(Path::new("missing.ubx")).unwrap(),
            InputFormat::Raw
        );
    }
}
