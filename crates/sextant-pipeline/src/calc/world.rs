//! World models at a point or over a CSV file of points: Earth's magnetic field from the World
//! Magnetic Model or IGRF (components in nT, the model's unit, angles in degrees), and the
//! EGM96 geoid undulation N with the height above mean sea level H = h − N.

use std::io::BufRead;

use anyhow::{bail, Context, Result};
use sextant::earth::geoid;
use sextant::earth::magnetic::{decimal_year, DateRange, MagneticError};

pub use sextant::earth::geoid::GeoidInterpolation;
pub use sextant::earth::magnetic::MagneticModel;

/// The magnetic model used unless another is chosen.
pub const DEFAULT_MAGNETIC_MODEL: MagneticModel = MagneticModel::Wmm2025;

/// The geoid interpolation used unless another is chosen.
pub const DEFAULT_GEOID_INTERPOLATION: GeoidInterpolation = GeoidInterpolation::NgaSpline;

/// Parses a date as `YYYY-MM-DD` or a decimal year (2026.95) into a decimal year.
pub fn parse_date(text: &str) -> Result<f64> {
    let t = text.trim();
    let parts: Vec<&str> = t.split('-').collect();
    if parts.len() == 3 && !parts[0].is_empty() {
        let num = |s: &str, what: &str| -> Result<i64> {
            s.parse::<i64>()
                .with_context(|| format!("date {t:?}: {what} {s:?} is not an integer"))
        };
        let (y, m, d) = (
            num(parts[0], "year")?,
            num(parts[1], "month")?,
            num(parts[2], "day")?,
        );
        let (y, m, d) = (
            i32::try_from(y).with_context(|| format!("date {t:?}: year out of range"))?,
            u32::try_from(m).with_context(|| format!("date {t:?}: month out of range"))?,
            u32::try_from(d).with_context(|| format!("date {t:?}: day out of range"))?,
        );
        return Ok(decimal_year(y, m, d)?);
    }
    let year: f64 = t
        .parse()
        .with_context(|| format!("date {t:?} is neither YYYY-MM-DD nor a decimal year"))?;
    Ok(year)
}

/// Which magnetic model, and whether dates outside its validity are allowed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagConfig {
    /// The model.
    pub model: MagneticModel,
    /// Extrapolate the secular variation outside the model's validity instead of failing.
    pub extrapolate: bool,
}

impl Default for MagConfig {
    fn default() -> Self {
        Self {
            model: DEFAULT_MAGNETIC_MODEL,
            extrapolate: false,
        }
    }
}

/// The magnetic field at one point and date: components in nT (NED), angles in degrees, and
/// their annual rates of change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagField {
    /// North component X, nT.
    pub x_nt: f64,
    /// East component Y, nT.
    pub y_nt: f64,
    /// Down component Z, nT.
    pub z_nt: f64,
    /// Horizontal intensity H, nT.
    pub h_nt: f64,
    /// Total intensity F, nT.
    pub f_nt: f64,
    /// Declination, positive east of true north, degrees.
    pub declination_deg: f64,
    /// Inclination (dip), positive down, degrees.
    pub inclination_deg: f64,
    /// Grid variation (polar regions only), degrees.
    pub grid_variation_deg: Option<f64>,
    /// dX/dt, nT/year.
    pub x_nt_per_year: f64,
    /// dY/dt, nT/year.
    pub y_nt_per_year: f64,
    /// dZ/dt, nT/year.
    pub z_nt_per_year: f64,
    /// dH/dt, nT/year.
    pub h_nt_per_year: f64,
    /// dF/dt, nT/year.
    pub f_nt_per_year: f64,
    /// Declination rate, degrees/year.
    pub declination_deg_per_year: f64,
    /// Inclination rate, degrees/year.
    pub inclination_deg_per_year: f64,
}

/// One evaluated point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagPoint {
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
    /// Date, decimal year.
    pub decimal_year: f64,
    /// The field there.
    pub field: MagField,
}

impl MagConfig {
    /// The field at a point and date; a date outside the model without `extrapolate` is an
    /// error saying how to allow it.
    pub fn point(&self, lat_deg: f64, lon_deg: f64, alt_m: f64, year: f64) -> Result<MagPoint> {
        let range = if self.extrapolate {
            DateRange::Extrapolate
        } else {
            DateRange::Strict
        };
        let f = self
            .model
            .field_with(
                lat_deg.to_radians(),
                lon_deg.to_radians(),
                alt_m,
                year,
                range,
            )
            .map_err(|e| match e {
                MagneticError::DateOutsideModel { .. } => {
                    anyhow::anyhow!("{e} (pass --extrapolate to allow it)")
                }
                _ => e.into(),
            })?;
        Ok(MagPoint {
            lat_deg,
            lon_deg,
            alt_m,
            decimal_year: year,
            field: MagField {
                x_nt: f.x_nt,
                y_nt: f.y_nt,
                z_nt: f.z_nt,
                h_nt: f.h_nt,
                f_nt: f.f_nt,
                declination_deg: f.declination_rad.to_degrees(),
                inclination_deg: f.inclination_rad.to_degrees(),
                grid_variation_deg: f.grid_variation_rad.map(f64::to_degrees),
                x_nt_per_year: f.x_nt_per_year,
                y_nt_per_year: f.y_nt_per_year,
                z_nt_per_year: f.z_nt_per_year,
                h_nt_per_year: f.h_nt_per_year,
                f_nt_per_year: f.f_nt_per_year,
                declination_deg_per_year: f.declination_rad_per_year.to_degrees(),
                inclination_deg_per_year: f.inclination_rad_per_year.to_degrees(),
            },
        })
    }
}

/// A CSV input: the header's column names and the data rows with their line numbers.
struct Table {
    header: Vec<String>,
    rows: std::vec::IntoIter<(usize, Vec<String>)>,
}

impl Table {
    fn read(input: impl BufRead) -> Result<Self> {
        let mut lines = input
            .lines()
            .enumerate()
            .filter(|(_, l)| l.as_ref().map_or(true, |l| !l.trim().is_empty()));
        let Some((_, header)) = lines.next() else {
            bail!("CSV input is empty; expected a header line");
        };
        let split = |l: &str| {
            l.split(',')
                .map(|c| c.trim().to_string())
                .collect::<Vec<_>>()
        };
        let header = split(&header?);
        let mut rows = Vec::new();
        for (i, line) in lines {
            rows.push((i + 1, split(&line?)));
        }
        Ok(Self {
            header,
            rows: rows.into_iter(),
        })
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn require(&self, name: &str) -> Result<usize> {
        self.column(name).with_context(|| {
            format!(
                "CSV header {:?} has no column {name:?}",
                self.header.join(",")
            )
        })
    }
}

fn cell<'a>(row: &'a [String], col: usize, name: &str, line: usize) -> Result<&'a str> {
    row.get(col)
        .map(String::as_str)
        .with_context(|| format!("line {line}: missing column {name}"))
}

fn number(row: &[String], col: usize, name: &str, line: usize) -> Result<f64> {
    let text = cell(row, col, name, line)?;
    text.parse()
        .with_context(|| format!("line {line}: {name} {text:?} is not a number"))
}

/// The magnetic field at every row of a CSV file whose header names `lat_deg`, `lon_deg` and
/// optionally `alt_m` and `date`; yields one [`MagPoint`] per row, or an error naming the line.
pub struct MagBatch {
    config: MagConfig,
    table: Table,
    lat_c: usize,
    lon_c: usize,
    alt_c: Option<usize>,
    date_c: Option<usize>,
    default_alt_m: f64,
    default_year: Option<f64>,
}

impl MagBatch {
    /// Reads the file's rows and checks its header. `default_alt_m` and `default_date` serve
    /// rows of a file without an `alt_m` or `date` column.
    pub fn new(
        config: MagConfig,
        input: impl BufRead,
        default_alt_m: f64,
        default_date: Option<&str>,
    ) -> Result<Self> {
        let table = Table::read(input)?;
        let (lat_c, lon_c) = (table.require("lat_deg")?, table.require("lon_deg")?);
        let alt_c = table.column("alt_m");
        let date_c = table.column("date");
        let default_year = default_date.map(parse_date).transpose()?;
        if date_c.is_none() && default_year.is_none() {
            bail!("the CSV has no date column; give --date");
        }
        Ok(Self {
            config,
            table,
            lat_c,
            lon_c,
            alt_c,
            date_c,
            default_alt_m,
            default_year,
        })
    }

    fn point(&self, line: usize, row: &[String]) -> Result<MagPoint> {
        let lat = number(row, self.lat_c, "lat_deg", line)?;
        let lon = number(row, self.lon_c, "lon_deg", line)?;
        let alt = match self.alt_c {
            Some(c) => number(row, c, "alt_m", line)?,
            None => self.default_alt_m,
        };
        let year = match (self.date_c, self.default_year) {
            (Some(c), _) => {
                parse_date(cell(row, c, "date", line)?).with_context(|| format!("line {line}"))?
            }
            (None, Some(y)) => y,
            (None, None) => bail!("line {line}: no date"),
        };
        self.config
            .point(lat, lon, alt, year)
            .with_context(|| format!("line {line}"))
    }
}

impl Iterator for MagBatch {
    type Item = Result<MagPoint>;

    fn next(&mut self) -> Option<Self::Item> {
        let (line, row) = self.table.rows.next()?;
        Some(self.point(line, &row))
    }
}

/// The geoid at one point, and the height above mean sea level when a height is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoidPoint {
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// EGM96 undulation N (geoid above the ellipsoid), m.
    pub undulation_m: f64,
    /// The given height above the ellipsoid h, m.
    pub alt_m: Option<f64>,
    /// Height above mean sea level H = h − N, m.
    pub msl_height_m: Option<f64>,
}

/// The EGM96 undulation at a point, and H = h − N when `alt_m` is given.
pub fn geoid_point(
    interpolation: GeoidInterpolation,
    lat_deg: f64,
    lon_deg: f64,
    alt_m: Option<f64>,
) -> Result<GeoidPoint> {
    let n = geoid::undulation_with(lat_deg.to_radians(), lon_deg.to_radians(), interpolation)?;
    Ok(GeoidPoint {
        lat_deg,
        lon_deg,
        undulation_m: n,
        alt_m,
        msl_height_m: alt_m.map(|h| h - n),
    })
}

/// The geoid at every row of a CSV file whose header names `lat_deg`, `lon_deg` and
/// optionally `alt_m`; yields one [`GeoidPoint`] per row, or an error naming the line.
pub struct GeoidBatch {
    interpolation: GeoidInterpolation,
    table: Table,
    lat_c: usize,
    lon_c: usize,
    alt_c: Option<usize>,
}

impl GeoidBatch {
    /// Reads the file's rows and checks its header.
    pub fn new(interpolation: GeoidInterpolation, input: impl BufRead) -> Result<Self> {
        let table = Table::read(input)?;
        let (lat_c, lon_c) = (table.require("lat_deg")?, table.require("lon_deg")?);
        let alt_c = table.column("alt_m");
        Ok(Self {
            interpolation,
            table,
            lat_c,
            lon_c,
            alt_c,
        })
    }

    /// The file has an `alt_m` column: every point carries its mean-sea-level height.
    pub fn has_alt_m(&self) -> bool {
        self.alt_c.is_some()
    }

    fn point(&self, line: usize, row: &[String]) -> Result<GeoidPoint> {
        let lat = number(row, self.lat_c, "lat_deg", line)?;
        let lon = number(row, self.lon_c, "lon_deg", line)?;
        let p = geoid_point(self.interpolation, lat, lon, None)
            .with_context(|| format!("line {line}"))?;
        match self.alt_c {
            Some(c) => {
                let h = number(row, c, "alt_m", line)?;
                Ok(GeoidPoint {
                    alt_m: Some(h),
                    msl_height_m: Some(h - p.undulation_m),
                    ..p
                })
            }
            None => Ok(p),
        }
    }
}

impl Iterator for GeoidBatch {
    type Item = Result<GeoidPoint>;

    fn next(&mut self) -> Option<Self::Item> {
        let (line, row) = self.table.rows.next()?;
        Some(self.point(line, &row))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_parse() {
        assert_eq!(parse_date("2025-01-01").unwrap(), 2025.0);
        assert!((parse_date("2026-12-13").unwrap() - (2026.0 + 346.0 / 365.0)).abs() < 1e-12);
        assert_eq!(parse_date("2027.5").unwrap(), 2027.5);
        assert!(parse_date("2025-02-30").is_err());
        assert!(parse_date("soon").is_err());
    }

    /// NOAA WMM2025 test value (2025.0, 65 km, 43° N, 93° E).
    #[test]
    fn noaa_test_value() {
        let p = MagConfig::default()
            .point(43.0, 93.0, 65000.0, 2025.0)
            .unwrap();
        assert!((p.field.x_nt - 24299.852822).abs() < 0.05);
        assert!((p.field.z_nt - 50037.923998).abs() < 0.05);
    }

    #[test]
    fn dates_outside_the_model_need_extrapolate() {
        let err = MagConfig::default()
            .point(0.0, 0.0, 0.0, 2031.4)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("2025.0 to 2030.0") && err.contains("--extrapolate"),
            "{err}"
        );
        let extrapolate = MagConfig {
            extrapolate: true,
            ..MagConfig::default()
        };
        assert!(extrapolate.point(0.0, 0.0, 0.0, 2031.4).is_ok());
        let wmm2020 = MagConfig {
            model: MagneticModel::Wmm2020,
            ..MagConfig::default()
        };
        assert!(wmm2020.point(0.0, 0.0, 0.0, 2022.4).is_ok());
        assert!(MagConfig::default()
            .point(91.0, 0.0, 0.0, 2026.0)
            .unwrap_err()
            .to_string()
            .contains("latitude"));
    }

    #[test]
    fn mag_batch() {
        let input = "lat_deg,lon_deg,alt_m,date\n43,93,65000,2025-01-01\n\n-33,109,51000,2025.0\n";
        let rows = MagBatch::new(MagConfig::default(), input.as_bytes(), 0.0, Some("2025.0"))
            .unwrap()
            .collect::<Result<Vec<_>>>()
            .unwrap();
        assert_eq!(rows.len(), 2);
        assert!((rows[1].field.x_nt - 21737.778822).abs() < 0.05);
        // Without a date column the default date is used; a bad cell names its line.
        let mut batch = MagBatch::new(
            MagConfig::default(),
            "lat_deg,lon_deg\n1,2\nx,3\n".as_bytes(),
            0.0,
            Some("2025.0"),
        )
        .unwrap();
        assert!(batch.next().unwrap().is_ok());
        let err = batch.next().unwrap().unwrap_err().to_string();
        assert!(err.contains("line 3"), "{err}");
        assert!(MagBatch::new(
            MagConfig::default(),
            "lat_deg,lon_deg\n1,2\n".as_bytes(),
            0.0,
            None
        )
        .is_err());
    }

    /// NGA's INTPT test points.
    #[test]
    fn geoid_point_and_batch() {
        let p = geoid_point(
            DEFAULT_GEOID_INTERPOLATION,
            38.6281550,
            -90.2208450,
            Some(100.0),
        )
        .unwrap();
        assert!((p.undulation_m + 31.628).abs() < 1e-3);
        assert!((p.msl_height_m.unwrap() - 131.628).abs() < 1e-3);
        assert!(geoid_point(DEFAULT_GEOID_INTERPOLATION, -90.5, 0.0, None).is_err());
        let batch = GeoidBatch::new(
            DEFAULT_GEOID_INTERPOLATION,
            "lat_deg,lon_deg\n-14.6212170,305.0211140\n".as_bytes(),
        )
        .unwrap();
        assert!(!batch.has_alt_m());
        let rows = batch.collect::<Result<Vec<_>>>().unwrap();
        assert!((rows[0].undulation_m + 2.969).abs() < 1e-3);
    }
}
