//! `sextant geo`: geodetic calculators on WGS84 (LLA ↔ ECEF, local NED/ENU coordinates,
//! radii of curvature, normal gravity) and the world models (magnetic field, geoid). Degrees at the command line, metres throughout.

use serde_json::json;
use sextant_pipeline::calc::geo::{self, EcefM, GeodeticDeg, DEFAULT_ALT_M};

/// Arguments of `sextant geo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print machine-readable JSON instead of text.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: GeoCommand,
}

/// A geodetic position given as degrees, degrees, metres.
#[derive(clap::Args, Debug)]
struct LlaArgs {
    /// Geodetic latitude, degrees [-90, 90].
    #[arg(long, allow_hyphen_values = true)]
    lat_deg: f64,
    /// Longitude, degrees.
    #[arg(long, allow_hyphen_values = true)]
    lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_ALT_M)]
    alt_m: f64,
}

impl LlaArgs {
    fn position(&self) -> GeodeticDeg {
        GeodeticDeg {
            lat_deg: self.lat_deg,
            lon_deg: self.lon_deg,
            alt_m: self.alt_m,
        }
    }
}

#[derive(clap::Subcommand, Debug)]
enum GeoCommand {
    /// Geodetic latitude/longitude/height → ECEF x, y, z.
    Lla2ecef(LlaArgs),
    /// ECEF x, y, z → geodetic latitude/longitude/height (exact, Vermeille 2011).
    Ecef2lla {
        /// ECEF x, m.
        #[arg(long, allow_hyphen_values = true)]
        x_m: f64,
        /// ECEF y, m.
        #[arg(long, allow_hyphen_values = true)]
        y_m: f64,
        /// ECEF z, m.
        #[arg(long, allow_hyphen_values = true)]
        z_m: f64,
    },
    /// NED and ENU coordinates of a point about a reference point (exact, not flat-Earth).
    Ned {
        #[command(flatten)]
        point: LlaArgs,
        /// Reference latitude, degrees.
        #[arg(long, allow_hyphen_values = true)]
        ref_lat_deg: f64,
        /// Reference longitude, degrees.
        #[arg(long, allow_hyphen_values = true)]
        ref_lon_deg: f64,
        /// Reference height above the ellipsoid, m.
        #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_ALT_M)]
        ref_alt_m: f64,
    },
    /// Meridian and transverse radii of curvature at a latitude.
    Radii {
        /// Geodetic latitude, degrees [-90, 90].
        #[arg(long, allow_hyphen_values = true)]
        lat_deg: f64,
    },
    /// Earth's magnetic field from the World Magnetic Model (WMM2025 by default; WMM2020,
    /// WMMHR2025, IGRF-14): components in nT, declination, inclination and annual change.
    Mag(super::geo_world::MagArgs),
    /// EGM96 geoid undulation N and the height above mean sea level H = h − N.
    Geoid(super::geo_world::GeoidArgs),
    /// WGS84 normal gravity (Somigliana + TR8350.2 height correction, for h ≲ a few 10 km).
    Gravity {
        /// Geodetic latitude, degrees [-90, 90].
        #[arg(long, allow_hyphen_values = true)]
        lat_deg: f64,
        /// Height above the ellipsoid, m.
        #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_ALT_M)]
        alt_m: f64,
    },
}

/// Runs `sextant geo`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let (text, value) = match &args.command {
        GeoCommand::Mag(mag) => return super::geo_world::run_mag(mag, args.json),
        GeoCommand::Geoid(geoid) => return super::geo_world::run_geoid(geoid, args.json),
        GeoCommand::Lla2ecef(p) => {
            let e = geo::lla_to_ecef(&p.position())?;
            (
                format!("x = {:.4} m\ny = {:.4} m\nz = {:.4} m", e.x_m, e.y_m, e.z_m),
                json!({"x_m": e.x_m, "y_m": e.y_m, "z_m": e.z_m}),
            )
        }
        GeoCommand::Ecef2lla { x_m, y_m, z_m } => {
            let p = geo::ecef_to_lla(&EcefM {
                x_m: *x_m,
                y_m: *y_m,
                z_m: *z_m,
            })?;
            (
                format!(
                    "lat = {:.10} deg\nlon = {:.10} deg\nalt = {:.4} m (above WGS84 ellipsoid)",
                    p.lat_deg, p.lon_deg, p.alt_m
                ),
                json!({"lat_deg": p.lat_deg, "lon_deg": p.lon_deg, "alt_m": p.alt_m}),
            )
        }
        GeoCommand::Ned {
            point,
            ref_lat_deg,
            ref_lon_deg,
            ref_alt_m,
        } => {
            let reference = GeodeticDeg {
                lat_deg: *ref_lat_deg,
                lon_deg: *ref_lon_deg,
                alt_m: *ref_alt_m,
            };
            let l = geo::local_coordinates(&point.position(), &reference)?;
            (
                format!(
                    "north = {:.4} m\neast  = {:.4} m\ndown  = {:.4} m\nup    = {:.4} m\nrange = {:.4} m",
                    l.north_m, l.east_m, l.down_m, l.enu_m[2], l.range_m
                ),
                json!({
                    "north_m": l.north_m, "east_m": l.east_m, "down_m": l.down_m,
                    "enu_m": l.enu_m, "range_m": l.range_m
                }),
            )
        }
        GeoCommand::Radii { lat_deg } => {
            let r = geo::radii(*lat_deg)?;
            (
                format!(
                    "meridian R_M   = {:.4} m\ntransverse R_N = {:.4} m",
                    r.meridian_m, r.transverse_m
                ),
                json!({"meridian_m": r.meridian_m, "transverse_m": r.transverse_m}),
            )
        }
        GeoCommand::Gravity { lat_deg, alt_m } => {
            let g = geo::gravity_m_s2(*lat_deg, *alt_m)?;
            (
                format!("normal gravity = {g:.10} m/s^2"),
                json!({"gravity_m_s2": g}),
            )
        }
    };
    if args.json {
        println!("{value}");
    } else {
        println!("{text}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    fn parse(argv: &[&str]) -> Args {
        crate::cmd::try_parse_args("geo", argv).unwrap()
    }

    #[test]
    fn negative_numbers_parse_and_bad_latitudes_are_errors() {
        let args = parse(&[
            "lla2ecef",
            "--lat-deg",
            "-33.9",
            "--lon-deg",
            "-151.2",
            "--alt-m",
            "-20",
        ]);
        assert!(
            matches!(&args.command, GeoCommand::Lla2ecef(p) if p.lat_deg == -33.9 && p.alt_m == -20.0)
        );
        assert!(run(&args).is_ok());
        let err = run(&parse(&["gravity", "--lat-deg", "95"])).unwrap_err();
        assert!(format!("{err:#}").contains("95 deg"), "{err:#}");
        assert!(run(&parse(&["radii", "--lat-deg", "NaN"])).is_err());
        assert!(run(&parse(&[
            "ecef2lla", "--x-m", "inf", "--y-m", "0", "--z-m", "0"
        ]))
        .is_err());
        let ned = parse(&[
            "--json",
            "ned",
            "--lat-deg",
            "1",
            "--lon-deg",
            "2",
            "--ref-lat-deg",
            "-1",
            "--ref-lon-deg",
            "2",
        ]);
        assert!(ned.json && run(&ned).is_ok());
    }
}
