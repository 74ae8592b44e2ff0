//! `sextant geo mag` (World Magnetic Model) and `sextant geo geoid` (EGM96 undulation and
//! mean-sea-level height): one point from the options, or many from a CSV file.
//!
//! Angles are degrees and heights metres at this edge (radians inside the library); the field
//! is printed in nT, the unit of the model and of NOAA's tables.

use std::io::{BufReader, Write};
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use sextant_pipeline::calc::geo::DEFAULT_ALT_M;
use sextant_pipeline::calc::world::{
    geoid_point, parse_date, GeoidBatch, GeoidInterpolation, MagBatch, MagConfig, MagField,
    MagneticModel, DEFAULT_GEOID_INTERPOLATION, DEFAULT_MAGNETIC_MODEL,
};

/// Magnetic model chosen on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelArg {
    /// WMM2025, degree 12, valid 2025.0–2030.0.
    Wmm2025,
    /// WMM2020, degree 12, valid 2020.0–2025.0.
    Wmm2020,
    /// High-resolution WMMHR2025, degree 133, valid 2025.0–2030.0.
    Wmmhr2025,
    /// IGRF-14, degree 13, valid 1900.0–2030.0.
    Igrf14,
}

impl From<ModelArg> for MagneticModel {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Wmm2025 => MagneticModel::Wmm2025,
            ModelArg::Wmm2020 => MagneticModel::Wmm2020,
            ModelArg::Wmmhr2025 => MagneticModel::Wmmhr2025,
            ModelArg::Igrf14 => MagneticModel::Igrf14,
        }
    }
}

impl From<MagneticModel> for ModelArg {
    fn from(m: MagneticModel) -> Self {
        match m {
            MagneticModel::Wmm2025 => ModelArg::Wmm2025,
            MagneticModel::Wmm2020 => ModelArg::Wmm2020,
            MagneticModel::Wmmhr2025 => ModelArg::Wmmhr2025,
            MagneticModel::Igrf14 => ModelArg::Igrf14,
        }
    }
}

/// Arguments of `sextant geo mag`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct MagArgs {
    /// Geodetic latitude in degrees (north positive).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "csv")]
    pub lat_deg: Option<f64>,
    /// Longitude in degrees (east positive).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "csv")]
    pub lon_deg: Option<f64>,
    /// Height above the WGS84 ellipsoid in metres.
    #[arg(long, allow_negative_numbers = true, default_value_t = DEFAULT_ALT_M)]
    pub alt_m: f64,
    /// Date as YYYY-MM-DD or a decimal year (2026.95); in CSV mode, used for rows without a
    /// `date` column.
    #[arg(long)]
    pub date: Option<String>,
    /// Magnetic model.
    #[arg(long, value_enum, default_value_t = ModelArg::from(DEFAULT_MAGNETIC_MODEL))]
    pub model: ModelArg,
    /// Allow dates outside the model's validity (extrapolates the secular variation).
    #[arg(long)]
    pub extrapolate: bool,
    /// Batch mode: CSV file with a header naming columns lat_deg, lon_deg, alt_m and
    /// optionally date; results are written as CSV to stdout.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Interpolation chosen on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterpolationArg {
    /// NGA INTPT.F 4×4 natural-spline interpolation.
    Spline,
    /// Bilinear, as PROJ does.
    Bilinear,
}

impl From<InterpolationArg> for GeoidInterpolation {
    fn from(m: InterpolationArg) -> Self {
        match m {
            InterpolationArg::Spline => GeoidInterpolation::NgaSpline,
            InterpolationArg::Bilinear => GeoidInterpolation::Bilinear,
        }
    }
}

impl From<GeoidInterpolation> for InterpolationArg {
    fn from(m: GeoidInterpolation) -> Self {
        match m {
            GeoidInterpolation::NgaSpline => InterpolationArg::Spline,
            GeoidInterpolation::Bilinear => InterpolationArg::Bilinear,
        }
    }
}

/// Arguments of `sextant geo geoid`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct GeoidArgs {
    /// Geodetic latitude in degrees (north positive).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "csv")]
    pub lat_deg: Option<f64>,
    /// Longitude in degrees (east positive).
    #[arg(long, allow_negative_numbers = true, required_unless_present = "csv")]
    pub lon_deg: Option<f64>,
    /// Height above the WGS84 ellipsoid in metres; prints the height above mean sea level.
    #[arg(long, allow_negative_numbers = true)]
    pub alt_m: Option<f64>,
    /// Interpolation between the 15' grid nodes.
    #[arg(long, value_enum, default_value_t = InterpolationArg::from(DEFAULT_GEOID_INTERPOLATION))]
    pub interpolation: InterpolationArg,
    /// Batch mode: CSV file with a header naming columns lat_deg, lon_deg and optionally
    /// alt_m; results are written as CSV to stdout.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Runs `sextant geo mag`; `json` (the `geo --json` flag) prints one JSON object instead of a
/// table and does not combine with `--csv`.
pub fn run_mag(args: &MagArgs, json: bool) -> Result<()> {
    point_or_batch(
        args.csv.as_deref(),
        json,
        |out| mag_single(args, json, out),
        |input, out| mag_csv(args, input, out),
    )
}

/// Runs `sextant geo geoid`; `json` as for [`run_mag`].
pub fn run_geoid(args: &GeoidArgs, json: bool) -> Result<()> {
    point_or_batch(
        args.csv.as_deref(),
        json,
        |out| geoid_single(args, json, out),
        |input, out| geoid_csv(args, input, out),
    )
}

/// One point from the options, or (with `--csv FILE`) every row of the file, to stdout.
fn point_or_batch(
    csv: Option<&std::path::Path>,
    json: bool,
    single: impl FnOnce(&mut std::io::StdoutLock<'static>) -> Result<()>,
    batch: impl FnOnce(BufReader<std::fs::File>, &mut std::io::StdoutLock<'static>) -> Result<()>,
) -> Result<()> {
    if json && csv.is_some() {
        bail!("--json prints one point; --csv writes CSV: use one of them");
    }
    let mut out = std::io::stdout().lock();
    match csv {
        Some(path) => {
            let file = std::fs::File::open(path)
                .with_context(|| format!("cannot open CSV file {}", path.display()))?;
            batch(BufReader::new(file), &mut out)
        }
        None => single(&mut out),
    }
}

impl MagArgs {
    fn config(&self) -> MagConfig {
        MagConfig {
            model: self.model.into(),
            extrapolate: self.extrapolate,
        }
    }
}

fn mag_single(args: &MagArgs, json: bool, out: &mut impl Write) -> Result<()> {
    let (Some(lat), Some(lon)) = (args.lat_deg, args.lon_deg) else {
        bail!("--lat-deg and --lon-deg are required without --csv");
    };
    let Some(date) = &args.date else {
        bail!("--date is required (YYYY-MM-DD or decimal year)");
    };
    let year = parse_date(date)?;
    let config = args.config();
    let f = config.point(lat, lon, args.alt_m, year)?.field;
    let model = config.model;
    if json {
        let mut v = mag_json(&f);
        v["model"] = model.name().into();
        v["decimal_year"] = year.into();
        v["lat_deg"] = lat.into();
        v["lon_deg"] = lon.into();
        v["alt_m"] = args.alt_m.into();
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    let (from, to) = model.valid_range();
    writeln!(
        out,
        "model        {} (valid {from:.1} to {to:.1})",
        model.name()
    )?;
    writeln!(out, "date         {year:.4} (decimal year)")?;
    writeln!(
        out,
        "position     lat {lat}°, lon {lon}°, {} m above WGS84",
        args.alt_m
    )?;
    writeln!(out, "{:<12} {:>12}   {:>12}", "", "value", "per year")?;
    for (name, v, rate, unit) in [
        ("X (north)", f.x_nt, f.x_nt_per_year, "nT"),
        ("Y (east)", f.y_nt, f.y_nt_per_year, "nT"),
        ("Z (down)", f.z_nt, f.z_nt_per_year, "nT"),
        ("H", f.h_nt, f.h_nt_per_year, "nT"),
        ("F", f.f_nt, f.f_nt_per_year, "nT"),
    ] {
        writeln!(out, "{name:<12} {v:>12.1}   {rate:>+12.1}  {unit}")?;
    }
    for (name, v, rate) in [
        ("declination", f.declination_deg, f.declination_deg_per_year),
        ("inclination", f.inclination_deg, f.inclination_deg_per_year),
    ] {
        writeln!(out, "{name:<12} {v:>12.2}   {rate:>+12.2}  deg")?;
    }
    if let Some(gv) = f.grid_variation_deg {
        writeln!(
            out,
            "{:<12} {gv:>12.2}   {:>+12.2}  deg",
            "grid var.", f.declination_deg_per_year
        )?;
    }
    Ok(())
}

/// The JSON object of one field: components, angles and their rates.
fn mag_json(f: &MagField) -> serde_json::Value {
    serde_json::json!({
        "x_nt": f.x_nt, "y_nt": f.y_nt, "z_nt": f.z_nt, "h_nt": f.h_nt, "f_nt": f.f_nt,
        "declination_deg": f.declination_deg,
        "inclination_deg": f.inclination_deg,
        "grid_variation_deg": f.grid_variation_deg,
        "x_nt_per_year": f.x_nt_per_year, "y_nt_per_year": f.y_nt_per_year,
        "z_nt_per_year": f.z_nt_per_year, "h_nt_per_year": f.h_nt_per_year,
        "f_nt_per_year": f.f_nt_per_year,
        "declination_deg_per_year": f.declination_deg_per_year,
        "inclination_deg_per_year": f.inclination_deg_per_year,
    })
}

fn mag_csv(args: &MagArgs, input: impl std::io::BufRead, out: &mut impl Write) -> Result<()> {
    let batch = MagBatch::new(args.config(), input, args.alt_m, args.date.as_deref())?;
    writeln!(
        out,
        "lat_deg,lon_deg,alt_m,decimal_year,x_nt,y_nt,z_nt,h_nt,f_nt,declination_deg,\
         inclination_deg,x_nt_per_year,y_nt_per_year,z_nt_per_year,h_nt_per_year,\
         f_nt_per_year,declination_deg_per_year,inclination_deg_per_year"
    )?;
    for point in batch {
        let p = point?;
        let f = &p.field;
        writeln!(
            out,
            "{},{},{},{:.6},{:.4},{:.4},{:.4},{:.4},{:.4},{:.6},{:.6},{:.4},{:.4},{:.4},\
             {:.4},{:.4},{:.6},{:.6}",
            p.lat_deg,
            p.lon_deg,
            p.alt_m,
            p.decimal_year,
            f.x_nt,
            f.y_nt,
            f.z_nt,
            f.h_nt,
            f.f_nt,
            f.declination_deg,
            f.inclination_deg,
            f.x_nt_per_year,
            f.y_nt_per_year,
            f.z_nt_per_year,
            f.h_nt_per_year,
            f.f_nt_per_year,
            f.declination_deg_per_year,
            f.inclination_deg_per_year
        )?;
    }
    Ok(())
}

fn geoid_single(args: &GeoidArgs, json: bool, out: &mut impl Write) -> Result<()> {
    let (Some(lat), Some(lon)) = (args.lat_deg, args.lon_deg) else {
        bail!("--lat-deg and --lon-deg are required without --csv");
    };
    if let Some(h) = args.alt_m {
        if !h.is_finite() {
            bail!("--alt-m is {h}; expected a finite height in metres");
        }
    }
    let p = geoid_point(args.interpolation.into(), lat, lon, args.alt_m)?;
    let n = p.undulation_m;
    if json {
        let mut v = serde_json::json!({ "lat_deg": lat, "lon_deg": lon, "undulation_m": n });
        if let (Some(h), Some(msl)) = (p.alt_m, p.msl_height_m) {
            v["alt_m"] = h.into();
            v["msl_height_m"] = msl.into();
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    writeln!(out, "position     lat {lat}°, lon {lon}°")?;
    writeln!(
        out,
        "undulation   {n:.3} m (EGM96 geoid above WGS84 ellipsoid)"
    )?;
    if let (Some(h), Some(msl)) = (p.alt_m, p.msl_height_m) {
        writeln!(out, "ellipsoidal  {h:.3} m")?;
        writeln!(out, "MSL height   {msl:.3} m (H = h - N)")?;
    }
    Ok(())
}

fn geoid_csv(args: &GeoidArgs, input: impl std::io::BufRead, out: &mut impl Write) -> Result<()> {
    let batch = GeoidBatch::new(args.interpolation.into(), input)?;
    if batch.has_alt_m() {
        writeln!(out, "lat_deg,lon_deg,alt_m,undulation_m,msl_height_m")?;
    } else {
        writeln!(out, "lat_deg,lon_deg,undulation_m")?;
    }
    for point in batch {
        let p = point?;
        match (p.alt_m, p.msl_height_m) {
            (Some(h), Some(msl)) => writeln!(
                out,
                "{},{},{h},{:.4},{msl:.4}",
                p.lat_deg, p.lon_deg, p.undulation_m
            )?,
            _ => writeln!(out, "{},{},{:.4}", p.lat_deg, p.lon_deg, p.undulation_m)?,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser, Debug)]
    struct Mag {
        #[command(flatten)]
        args: MagArgs,
    }

    #[derive(Parser, Debug)]
    struct Geoid {
        #[command(flatten)]
        args: GeoidArgs,
    }

    fn mag(argv: &[&str]) -> MagArgs {
        Mag::try_parse_from(std::iter::once("mag").chain(argv.iter().copied()))
            .unwrap()
            .args
    }

    fn geoid(argv: &[&str]) -> GeoidArgs {
        Geoid::try_parse_from(std::iter::once("geoid").chain(argv.iter().copied()))
            .unwrap()
            .args
    }

    /// NOAA WMM2025 test value (2025.0, 65 km, 43° N, 93° E) through the JSON path.
    #[test]
    fn mag_json_has_the_documented_keys_and_values() {
        let a = mag(&[
            "--lat-deg",
            "43",
            "--lon-deg",
            "93",
            "--alt-m",
            "65000",
            "--date",
            "2025-01-01",
        ]);
        let mut out = Vec::new();
        mag_single(&a, true, &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert!((v["x_nt"].as_f64().unwrap() - 24299.852822).abs() < 0.05);
        assert!((v["z_nt"].as_f64().unwrap() - 50037.923998).abs() < 0.05);
        for key in [
            "y_nt",
            "h_nt",
            "f_nt",
            "declination_deg",
            "inclination_deg",
            "x_nt_per_year",
            "y_nt_per_year",
            "z_nt_per_year",
            "h_nt_per_year",
            "f_nt_per_year",
            "declination_deg_per_year",
            "inclination_deg_per_year",
        ] {
            assert!(v[key].is_f64(), "{key}");
        }
        assert_eq!(v["model"], "WMM-2025");
    }

    #[test]
    fn negative_numbers_parse_and_the_table_prints() {
        let a = mag(&[
            "--lat-deg",
            "-80",
            "--lon-deg",
            "-120",
            "--alt-m",
            "-100",
            "--date",
            "2026.5",
        ]);
        assert_eq!(
            (a.lat_deg, a.lon_deg, a.alt_m),
            (Some(-80.0), Some(-120.0), -100.0)
        );
        let mut out = Vec::new();
        mag_single(&a, false, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(
            text.contains("declination") && text.contains("grid var."),
            "{text}"
        );
    }

    #[test]
    fn single_point_needs_position_and_date() {
        let a = mag(&["--lat-deg", "0", "--lon-deg", "0"]);
        let err = mag_single(&a, false, &mut Vec::new())
            .unwrap_err()
            .to_string();
        assert!(err.contains("--date is required"), "{err}");
        let a = mag(&["--lat-deg", "0", "--lon-deg", "0", "--date", "2031-06-01"]);
        let err = mag_single(&a, false, &mut Vec::new())
            .unwrap_err()
            .to_string();
        assert!(err.contains("--extrapolate"), "{err}");
        let g = geoid(&["--lat-deg", "0", "--lon-deg", "0", "--alt-m", "inf"]);
        assert!(geoid_single(&g, false, &mut Vec::new()).is_err());
    }

    #[test]
    fn mag_csv_batch() {
        let a = mag(&["--csv", "unused.csv", "--date", "2025.0"]);
        let input = "lat_deg,lon_deg,alt_m,date\n43,93,65000,2025-01-01\n\n-33,109,51000,2025.0\n";
        let mut out = Vec::new();
        mag_csv(&a, input.as_bytes(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("lat_deg,lon_deg,alt_m,decimal_year,x_nt"));
        let x: f64 = lines[2].split(',').nth(4).unwrap().parse().unwrap();
        assert!((x - 21737.778822).abs() < 0.05, "{x}");
        // Without a date column, --date is used; a bad cell names its line.
        let err = mag_csv(
            &a,
            "lat_deg,lon_deg\n1,2\nx,3\n".as_bytes(),
            &mut Vec::new(),
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("line 3"), "{err}");
        let no_date = mag(&["--csv", "unused.csv"]);
        assert!(mag_csv(
            &no_date,
            "lat_deg,lon_deg\n1,2\n".as_bytes(),
            &mut Vec::new()
        )
        .is_err());
    }

    /// NGA's first INTPT test point, with an ellipsoidal height of 100 m.
    #[test]
    fn geoid_single_and_csv() {
        let g = geoid(&[
            "--lat-deg",
            "38.6281550",
            "--lon-deg",
            "-90.2208450",
            "--alt-m",
            "100",
        ]);
        let mut out = Vec::new();
        geoid_single(&g, true, &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert!((v["undulation_m"].as_f64().unwrap() + 31.628).abs() < 1e-3);
        assert!((v["msl_height_m"].as_f64().unwrap() - 131.628).abs() < 1e-3);

        let g = geoid(&["--csv", "unused.csv"]);
        let mut out = Vec::new();
        geoid_csv(
            &g,
            "lat_deg,lon_deg\n-14.6212170,305.0211140\n".as_bytes(),
            &mut out,
        )
        .unwrap();
        let text = String::from_utf8(out).unwrap();
        let n: f64 = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(2)
            .unwrap()
            .parse()
            .unwrap();
        assert!((n + 2.969).abs() < 1e-3, "{text}");
    }
}
