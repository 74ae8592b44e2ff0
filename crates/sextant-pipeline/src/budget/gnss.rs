//! The GNSS pseudorange error budget of primer Table 3.3 (root-sum-square UERE and the table's
//! plain sum) with SBAS / DGNSS / dual-frequency corrections, the DOP of a sky (Table 3.4) —
//! given satellites or the nominal 24-slot GPS constellation at a place and time — and the
//! position error = UERE × DOP.

use anyhow::{anyhow, bail, Context, Result};
use sextant::budget::gnss::{dop, gps_nominal_sky, position_error, ErrorSource, PseudorangeBudget};
use sextant::earth::Lla;
use sextant::sensors::units::deg_to_rad;

pub use sextant::budget::gnss::{AzEl, Corrections, PositionError};

/// Elevation mask used unless another is given, degrees.
pub const DEFAULT_MASK_DEG: f64 = 5.0;

/// Receiver height for the nominal sky unless another is given, m above the ellipsoid.
pub const DEFAULT_ALT_M: f64 = 0.0;

/// Time of the nominal sky unless another is given, s after the slot epoch.
pub const DEFAULT_TIME_S: f64 = 0.0;

/// The sky the DOP comes from.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Sky {
    /// No sky: the pseudorange budget only.
    #[default]
    None,
    /// A given PDOP (≥ 1).
    GivenPdop(f64),
    /// Given satellites (see [`parse_sky`]).
    Satellites(Vec<AzEl>),
    /// The nominal 24-slot GPS constellation seen from a place at a time.
    NominalGps {
        /// Latitude, degrees.
        lat_deg: f64,
        /// Longitude, degrees.
        lon_deg: f64,
        /// Height above the ellipsoid, m.
        alt_m: f64,
        /// Time after the slot epoch (1 July 1993 00:00 UTC), s.
        time_s: f64,
    },
}

/// A GNSS budget run.
#[derive(Debug, Clone, PartialEq)]
pub struct GnssBudgetConfig {
    /// Corrections applied.
    pub corrections: Corrections,
    /// The sky.
    pub sky: Sky,
    /// Elevation mask, degrees.
    pub mask_deg: f64,
}

impl Default for GnssBudgetConfig {
    fn default() -> Self {
        Self {
            corrections: Corrections::default(),
            sky: Sky::None,
            mask_deg: DEFAULT_MASK_DEG,
        }
    }
}

/// Parses satellites given as `azimuth:elevation` in degrees, one item each.
pub fn parse_sky(items: &[String]) -> Result<Vec<AzEl>> {
    items
        .iter()
        .map(|s| {
            let (a, e) = s
                .split_once(':')
                .ok_or_else(|| anyhow!("--sky '{s}': expected azimuth:elevation in degrees"))?;
            let num = |x: &str| {
                x.trim()
                    .parse::<f64>()
                    .map_err(|_| anyhow!("--sky '{s}': '{x}' is not a number"))
            };
            AzEl::from_degrees(num(a)?, num(e)?).with_context(|| format!("--sky '{s}'"))
        })
        .collect()
}

/// DOP values of a sky and the satellites above the mask.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopValues {
    /// Geometric DOP.
    pub gdop: f64,
    /// Position DOP.
    pub pdop: f64,
    /// Horizontal DOP.
    pub hdop: f64,
    /// Vertical DOP.
    pub vdop: f64,
    /// Time DOP.
    pub tdop: f64,
    /// Satellites used.
    pub satellites: usize,
}

/// The position error part of the budget.
#[derive(Debug, Clone, PartialEq)]
pub enum SkyReport {
    /// From a given PDOP.
    GivenPdop {
        /// The PDOP.
        pdop: f64,
        /// UERE × PDOP, m.
        position_m: f64,
    },
    /// From a sky's DOP.
    Dop {
        /// What the sky is, e.g. `4 given satellites, mask 5°`.
        description: String,
        /// Its DOP.
        dop: DopValues,
        /// UERE × DOP.
        error: PositionError,
    },
}

/// One error source's σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceSigma {
    /// The source's name (`ephemeris`, `ionosphere`, ...).
    pub source: &'static str,
    /// Its 1-σ pseudorange error, m.
    pub sigma_m: f64,
}

/// The evaluated GNSS budget.
#[derive(Debug, Clone, PartialEq)]
pub struct GnssBudgetReport {
    /// Corrections applied.
    pub corrections: Corrections,
    /// Each error source's σ, m, in Table 3.3's order.
    pub terms: Vec<SourceSigma>,
    /// Root-sum-square of the terms (UERE), m.
    pub uere_m: f64,
    /// Plain sum of the terms (Table 3.3's "total"), m.
    pub sum_m: f64,
    /// Position error, when a sky or PDOP is given.
    pub sky: Option<SkyReport>,
}

/// Evaluates the pseudorange budget and, with a sky, the DOP and position error.
pub fn gnss_budget(config: &GnssBudgetConfig) -> Result<GnssBudgetReport> {
    let b = PseudorangeBudget::new(config.corrections);
    let uere = b.rss_m();
    let mask = deg_to_rad(config.mask_deg);
    let mask_deg = config.mask_deg;
    let sky_dop = match &config.sky {
        Sky::None => None,
        Sky::GivenPdop(p) => {
            let p = *p;
            if !(p.is_finite() && p >= 1.0) {
                bail!("--dop {p}: a PDOP must be a finite number ≥ 1");
            }
            None
        }
        Sky::Satellites(sky) => Some((
            format!("{} given satellites, mask {mask_deg}°", sky.len()),
            dop(sky, mask).context("--sky")?,
        )),
        Sky::NominalGps {
            lat_deg,
            lon_deg,
            alt_m,
            time_s,
        } => {
            let rx =
                Lla::from_degrees(*lat_deg, *lon_deg, *alt_m).context("--lat-deg/--lon-deg")?;
            let sky = gps_nominal_sky(&rx, *time_s).context("--time-s")?;
            let description = format!(
                "nominal 24-slot GPS at {lat_deg}°, {lon_deg}°, t = {time_s} s, mask {mask_deg}°"
            );
            Some((description, dop(&sky, mask).context("nominal GPS sky")?))
        }
    };
    let sky = match (&config.sky, sky_dop) {
        (Sky::GivenPdop(p), _) => Some(SkyReport::GivenPdop {
            pdop: *p,
            position_m: uere * p,
        }),
        (_, Some((description, d))) => Some(SkyReport::Dop {
            description,
            error: position_error(uere, &d.dop)?,
            dop: DopValues {
                gdop: d.dop.gdop,
                pdop: d.dop.pdop,
                hdop: d.dop.hdop,
                vdop: d.dop.vdop,
                tdop: d.dop.tdop,
                satellites: d.satellites,
            },
        }),
        _ => None,
    };
    Ok(GnssBudgetReport {
        corrections: config.corrections,
        terms: ErrorSource::ALL
            .iter()
            .map(|s| SourceSigma {
                source: s.name(),
                sigma_m: b.term_m(*s),
            })
            .collect(),
        uere_m: uere,
        sum_m: b.sum_m(),
        sky,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sky(items: &[&str]) -> Result<Vec<AzEl>> {
        parse_sky(&items.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    #[test]
    fn budgets() {
        let r = gnss_budget(&GnssBudgetConfig::default()).unwrap();
        assert!((r.uere_m - 6.049).abs() < 1e-3);
        assert!((r.sum_m - 11.3).abs() < 1e-12);
        assert!(r.sky.is_none());
        let c = GnssBudgetConfig {
            corrections: Corrections {
                sbas: true,
                ..Corrections::default()
            },
            sky: Sky::GivenPdop(1.8),
            ..GnssBudgetConfig::default()
        };
        let r = gnss_budget(&c).unwrap();
        let Some(SkyReport::GivenPdop { position_m, .. }) = r.sky else {
            panic!("{r:?}")
        };
        assert!((position_m - 1.8 * r.uere_m).abs() < 1e-12);
        let c = GnssBudgetConfig {
            sky: Sky::Satellites(sky(&["0:90", "0:0", "120:0", "240:0"]).unwrap()),
            mask_deg: -1.0,
            ..GnssBudgetConfig::default()
        };
        let Some(SkyReport::Dop { dop, .. }) = gnss_budget(&c).unwrap().sky else {
            panic!()
        };
        assert!((dop.hdop - (4.0f64 / 3.0).sqrt()).abs() < 1e-12);
        let c = GnssBudgetConfig {
            sky: Sky::NominalGps {
                lat_deg: 45.0,
                lon_deg: 7.0,
                alt_m: 0.0,
                time_s: 0.0,
            },
            mask_deg: 10.0,
            ..GnssBudgetConfig::default()
        };
        let Some(SkyReport::Dop { dop, .. }) = gnss_budget(&c).unwrap().sky else {
            panic!()
        };
        assert!(dop.satellites >= 4);
    }

    #[test]
    fn bad_skies() {
        let msg = format!("{:#}", sky(&["0:90", "10"]).unwrap_err());
        assert!(msg.contains("--sky '10'"), "{msg}");
        let c = GnssBudgetConfig {
            sky: Sky::Satellites(sky(&["0:90", "10:45"]).unwrap()),
            ..GnssBudgetConfig::default()
        };
        let msg = format!("{:#}", gnss_budget(&c).unwrap_err());
        assert!(msg.contains("at least 4"), "{msg}");
        let c = GnssBudgetConfig {
            sky: Sky::GivenPdop(0.5),
            ..GnssBudgetConfig::default()
        };
        assert!(gnss_budget(&c).is_err());
    }
}
