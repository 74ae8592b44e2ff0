//! `sextant noise`: converts a sensor noise specification between noise density, random walk,
//! PSD and σ at a sample rate, and gives the random-walk drift after a time (primer section
//! 3.1.2, Appendix A.2).

use sextant_pipeline::calc::noise::{compute, NoiseQuery, NoiseReport};

const EXAMPLES: &str = "Examples:
  sextant noise --density 0.01deg/s/rtHz --rate 100   σ at 100 Hz and the equivalent ARW
  sextant noise --arw 0.03deg/rthr --time 100         angle drift σ after 100 s (0.005°)
  sextant noise --sigma 0.1deg/s --rate 100           noise density from σ at a rate
  sextant noise --density 80ug/rtHz --rate 200        accelerometer σ at 200 Hz
  sextant noise --vrw 0.05m/s/rthr --time 60 --json   velocity drift σ after 60 s, as JSON

Units are parsed generously: rtHz, √Hz, sqrt(Hz), rt-Hz; h, hr; °, deg; µg, ug; dps.";

/// Arguments of `sextant noise`.
#[derive(clap::Args, Debug, Default)]
#[command(after_help = EXAMPLES)]
#[command(group(clap::ArgGroup::new("input").required(true).multiple(false)))]
pub struct Args {
    /// Noise density, gyroscope or accelerometer by its unit (e.g. 0.01deg/s/rtHz, 80ug/rtHz).
    #[arg(long, group = "input", allow_hyphen_values = true)]
    pub density: Option<String>,
    /// Angle random walk (e.g. 0.03deg/rthr, 0.1deg/sqrt(h)).
    #[arg(long, group = "input", allow_hyphen_values = true)]
    pub arw: Option<String>,
    /// Velocity random walk (e.g. 0.05m/s/rthr).
    #[arg(long, group = "input", allow_hyphen_values = true)]
    pub vrw: Option<String>,
    /// Noise σ at --rate: an angular rate (0.1deg/s) or an acceleration (2mg).
    #[arg(long, group = "input", requires = "rate", allow_hyphen_values = true)]
    pub sigma: Option<String>,
    /// Power spectral density (e.g. 1e-4(deg/s)^2/Hz, 6400ug^2/Hz).
    #[arg(long, group = "input", allow_hyphen_values = true)]
    pub psd: Option<String>,
    /// Sample rate in Hz (100 or 100Hz): prints σ at this rate.
    #[arg(long, allow_hyphen_values = true)]
    pub rate: Option<String>,
    /// Integration time in s (100, 100s, 1h): prints the random-walk drift σ after it.
    #[arg(long, allow_hyphen_values = true)]
    pub time: Option<String>,
    /// Print one JSON object (keys carry units) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `sextant noise`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let report = compute(&args.query())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&to_json(&report))?);
    } else {
        print!("{}", to_text(&report));
    }
    Ok(())
}

impl Args {
    fn query(&self) -> NoiseQuery {
        NoiseQuery {
            density: self.density.clone(),
            arw: self.arw.clone(),
            vrw: self.vrw.clone(),
            sigma: self.sigma.clone(),
            psd: self.psd.clone(),
            rate: self.rate.clone(),
            time: self.time.clone(),
        }
    }
}

/// `x` rounded to 6 significant digits, printed without an exponent where short.
fn fmt_sig(x: f64) -> String {
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    if rounded != 0.0 && (rounded.abs() < 1e-4 || rounded.abs() >= 1e9) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// The report as text: a header line, then one aligned line per value.
fn to_text(report: &NoiseReport) -> String {
    let mut out = format!("{} noise from {}", report.sensor, report.input);
    if let Some(r) = report.rate_hz {
        out.push_str(&format!(", rate {} Hz", fmt_sig(r)));
    }
    if let Some(t) = report.time_s {
        out.push_str(&format!(", time {} s", fmt_sig(t)));
    }
    out.push('\n');
    for r in &report.rows {
        let label = match r.key {
            k if k.starts_with("sigma") => {
                format!("σ at {} Hz", fmt_sig(report.rate_hz.unwrap_or(f64::NAN)))
            }
            k if k.starts_with("drift") => format!(
                "{} after {} s",
                r.label,
                fmt_sig(report.time_s.unwrap_or(f64::NAN))
            ),
            _ => r.label.to_string(),
        };
        out.push_str(&format!(
            "  {label:<28} {:>14} {}\n",
            fmt_sig(r.value),
            r.unit
        ));
    }
    out
}

/// The report as one JSON object, keyed by the rows' unit-bearing keys.
fn to_json(report: &NoiseReport) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    map.insert("sensor".into(), report.sensor.into());
    map.insert("input".into(), report.input.clone().into());
    map.insert("rate_hz".into(), report.rate_hz.into());
    map.insert("time_s".into(), report.time_s.into());
    for r in &report.rows {
        map.insert(r.key.into(), r.value.into());
    }
    serde_json::Value::Object(map)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(flag: &str, value: &str, rate: Option<&str>, time: Option<&str>) -> NoiseReport {
        let mut a = Args::default();
        let v = Some(value.to_string());
        match flag {
            "density" => a.density = v,
            "arw" => a.arw = v,
            _ => unreachable!(),
        }
        a.rate = rate.map(str::to_string);
        a.time = time.map(str::to_string);
        compute(&a.query()).unwrap()
    }

    #[test]
    fn text_and_json() {
        let r = report("density", "0.01deg/s/rtHz", Some("100"), None);
        let text = to_text(&r);
        assert!(text.contains("σ at 100 Hz"), "{text}");
        assert!(text.contains(" 0.1 °/s"), "{text}");
        let json = to_json(&r);
        assert_eq!(json["sensor"], "gyroscope");
        assert!((json["sigma_deg_s"].as_f64().unwrap() - 0.1).abs() < 1e-12);
        let r = report("arw", "0.03deg/rthr", None, Some("1min"));
        assert!(to_text(&r).contains("angle drift σ after 60 s"));
    }

    #[test]
    fn significant_digit_formatting() {
        assert_eq!(fmt_sig(0.1 + 1e-17), "0.1");
        assert_eq!(fmt_sig(0.0050000000001), "0.005");
        assert_eq!(fmt_sig(1.23456789e-7), "1.23457e-7");
        assert_eq!(fmt_sig(0.0), "0");
    }
}
