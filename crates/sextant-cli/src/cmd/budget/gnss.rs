//! `sextant budget gnss`: the pseudorange error budget (primer Table 3.3), DOP and position
//! error = UERE × DOP.

use std::fmt::Write as _;

use anyhow::Result;
use sextant_pipeline::budget::gnss::{
    gnss_budget, parse_sky, Corrections, GnssBudgetConfig, Sky, DEFAULT_ALT_M, DEFAULT_MASK_DEG,
    DEFAULT_TIME_S,
};

use sextant_pipeline::budget::json::gnss_json;

use super::print_json;

/// Arguments of `sextant budget gnss`.
#[derive(clap::Args, Debug, Default)]
pub struct GnssArgs {
    /// Apply SBAS corrections.
    #[arg(long)]
    pub sbas: bool,
    /// Apply short-baseline differential corrections.
    #[arg(long)]
    pub dgnss: bool,
    /// Dual-frequency (L1/L2 ionosphere-free) ranging.
    #[arg(long)]
    pub dual_frequency: bool,
    /// A given PDOP (position error = UERE × PDOP).
    #[arg(long, conflicts_with_all = ["sky", "lat_deg"])]
    pub dop: Option<f64>,
    /// A sky as azimuth:elevation pairs in degrees, e.g. 0:90,0:20,120:20,240:20.
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "lat_deg",
        allow_hyphen_values = true
    )]
    pub sky: Vec<String>,
    /// Receiver latitude for the simulated nominal 24-slot GPS sky, degrees.
    #[arg(long, requires = "lon_deg", allow_hyphen_values = true)]
    pub lat_deg: Option<f64>,
    /// Receiver longitude, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub lon_deg: Option<f64>,
    /// Receiver height above the ellipsoid, m.
    #[arg(long, default_value_t = DEFAULT_ALT_M, allow_hyphen_values = true)]
    pub alt_m: f64,
    /// Time after the slot epoch (1 July 1993 00:00 UTC; the sky repeats about daily), s.
    #[arg(long, default_value_t = DEFAULT_TIME_S, allow_hyphen_values = true)]
    pub time_s: f64,
    /// Elevation mask, degrees.
    #[arg(long, default_value_t = DEFAULT_MASK_DEG, allow_hyphen_values = true)]
    pub mask_deg: f64,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

impl GnssArgs {
    fn config(&self) -> Result<GnssBudgetConfig> {
        let sky = if let Some(p) = self.dop {
            Sky::GivenPdop(p)
        } else if !self.sky.is_empty() {
            Sky::Satellites(parse_sky(&self.sky)?)
        } else if let (Some(lat_deg), Some(lon_deg)) = (self.lat_deg, self.lon_deg) {
            Sky::NominalGps {
                lat_deg,
                lon_deg,
                alt_m: self.alt_m,
                time_s: self.time_s,
            }
        } else {
            Sky::None
        };
        Ok(GnssBudgetConfig {
            corrections: Corrections {
                sbas: self.sbas,
                dgnss: self.dgnss,
                dual_frequency: self.dual_frequency,
            },
            sky,
            mask_deg: self.mask_deg,
        })
    }
}

/// Runs `sextant budget gnss`.
pub fn run_gnss(args: &GnssArgs) -> Result<()> {
    let r = gnss_budget(&args.config()?)?;
    let v = gnss_json(&r);
    if args.json {
        return print_json(&v);
    }
    let mut out = String::from("GNSS pseudorange error budget (primer Table 3.3)\n");
    for t in &r.terms {
        let _ = writeln!(out, "  {:<16} {:>6.2} m", t.source, t.sigma_m);
    }
    let _ = writeln!(
        out,
        "  {:<16} {:>6.2} m   root-sum-square (UERE, as the primer's text combines the terms)",
        "UERE",
        v["uere_m"].as_f64().unwrap_or(f64::NAN)
    );
    let _ = writeln!(
        out,
        "  {:<16} {:>6.2} m   plain sum (what Table 3.3 prints as its \"total\", 11.3 m \
         standalone)",
        "sum",
        v["sum_m"].as_f64().unwrap_or(f64::NAN)
    );
    let e = &v["position_error"];
    let g = |k: &str| e[k].as_f64().map_or("-".to_string(), |x| format!("{x:.2}"));
    if v["sky"] == "given PDOP" {
        let _ = writeln!(
            out,
            "\nposition error 1-σ = UERE × PDOP {}: {} m (3-D)",
            v["dop"]["pdop"],
            g("position_m")
        );
    } else if let Some(d) = v.get("dop") {
        let f = |k: &str| d[k].as_f64().map_or("-".to_string(), |x| format!("{x:.2}"));
        let _ = writeln!(
            out,
            "\nDOP ({}, {} used): GDOP {}, PDOP {}, HDOP {}, VDOP {}, TDOP {}",
            v["sky"].as_str().unwrap_or(""),
            d["satellites"],
            f("gdop"),
            f("pdop"),
            f("hdop"),
            f("vdop"),
            f("tdop")
        );
        let _ = writeln!(
            out,
            "position error 1-σ = UERE × DOP: 3-D {} m, horizontal {} m, vertical {} m",
            g("position_m"),
            g("horizontal_m"),
            g("vertical_m")
        );
    }
    print!("{out}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn json_of(a: &GnssArgs) -> Result<Value> {
        Ok(gnss_json(&gnss_budget(&a.config()?)?))
    }

    #[test]
    fn gnss_outputs() {
        let v = json_of(&GnssArgs::default()).unwrap();
        assert!((v["uere_m"].as_f64().unwrap() - 6.049).abs() < 1e-3);
        let a = GnssArgs {
            sbas: true,
            dop: Some(1.8),
            ..Default::default()
        };
        let v = json_of(&a).unwrap();
        let p = v["position_error"]["position_m"].as_f64().unwrap();
        assert!((p - 1.8 * v["uere_m"].as_f64().unwrap()).abs() < 1e-12);
        assert_eq!(v["sky"], "given PDOP");
        let a = GnssArgs {
            sky: vec!["0:90".into(), "0:0".into(), "120:0".into(), "240:0".into()],
            mask_deg: -1.0,
            ..Default::default()
        };
        let v = json_of(&a).unwrap();
        assert!((v["dop"]["hdop"].as_f64().unwrap() - (4.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(v["dop"]["satellites"], 4);
        let a = GnssArgs {
            sky: vec!["0:90".into(), "10".into()],
            ..Default::default()
        };
        let msg = format!("{:#}", json_of(&a).unwrap_err());
        assert!(msg.contains("--sky '10'"), "{msg}");
    }
}
