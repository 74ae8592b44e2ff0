//! KML 2.2 with Google's `gx:Track` extension (OGC 07-147r2; the `gx` namespace
//! `http://www.google.com/kml/ext/2.2`): one Placemark holding a `gx:Track` of `when` and
//! `gx:coord` (`lon lat alt`) pairs, altitude mode absolute (above mean sea level; the
//! Document's `description` states the geoid, [`HEIGHT_NOTE`]). Without times (a `gx:Track`
//! needs them) the track is written as a `LineString`.

use std::io::Write;

use super::gpx::xml_escape;
use super::time::{gpst_to_utc, iso8601_utc};
use super::{check_point, msl_height, ExportError, TrackPoint};

/// The description of a written document: what its altitudes are.
pub const HEIGHT_NOTE: &str = "altitudes: height above mean sea level (EGM96 geoid), m";

/// Writes `points` as a KML 2.2 document (altitudes H = h − N) with one Placemark named `name`.
pub fn write_kml(
    out: &mut impl Write,
    name: &str,
    points: &[TrackPoint],
) -> Result<(), ExportError> {
    let mut msl = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        check_point(i, p)?;
        msl.push(msl_height(i, p)?);
    }
    let timed = !points.is_empty() && points.iter().all(|p| p.t_gpst_s.is_some());
    writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(
        out,
        r#"<kml xmlns="http://www.opengis.net/kml/2.2" xmlns:gx="http://www.google.com/kml/ext/2.2">"#
    )?;
    let name = xml_escape(name);
    writeln!(
        out,
        "  <Document>\n    <name>{name}</name>\n    <description>{HEIGHT_NOTE}</description>\n    <Placemark>\n      <name>{name}</name>"
    )?;
    if timed {
        writeln!(
            out,
            "      <gx:Track>\n        <altitudeMode>absolute</altitudeMode>"
        )?;
        for p in points {
            if let Some(t) = p.t_gpst_s {
                writeln!(out, "        <when>{}</when>", iso8601_utc(gpst_to_utc(t)))?;
            }
        }
        for (p, h) in points.iter().zip(&msl) {
            writeln!(
                out,
                "        <gx:coord>{:.9} {:.9} {h:.4}</gx:coord>",
                p.lon_deg, p.lat_deg
            )?;
        }
        writeln!(out, "      </gx:Track>")?;
    } else {
        writeln!(out, "      <LineString>\n        <altitudeMode>absolute</altitudeMode>\n        <coordinates>")?;
        for (p, h) in points.iter().zip(&msl) {
            writeln!(out, "          {:.9},{:.9},{h:.4}", p.lon_deg, p.lat_deg)?;
        }
        writeln!(out, "        </coordinates>\n      </LineString>")?;
    }
    writeln!(out, "    </Placemark>\n  </Document>\n</kml>")?;
    Ok(())
}
