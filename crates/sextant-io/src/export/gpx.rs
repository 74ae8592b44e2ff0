//! GPX 1.1 (<https://www.topografix.com/GPX/1/1/>): one `trk` with one `trkseg`; each point
//! has `lat`, `lon`, `ele` and, when known, `time` (UTC). `ele` is elevation above mean sea
//! level, as GPX defines it; the track's `desc` states the geoid ([`HEIGHT_NOTE`]).

use std::io::Write;

use super::time::{gpst_to_utc, iso8601_utc};
use super::{check_point, msl_height, ExportError, TrackPoint};

/// The description of a written track: what its heights are.
pub const HEIGHT_NOTE: &str = "ele: height above mean sea level (EGM96 geoid), m";

/// Writes `points` as a GPX 1.1 document (`ele` = H = h − N) with a track named `name` (XML-escaped).
pub fn write_gpx(
    out: &mut impl Write,
    name: &str,
    points: &[TrackPoint],
) -> Result<(), ExportError> {
    writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    writeln!(
        out,
        r#"<gpx version="1.1" creator="sextant" xmlns="http://www.topografix.com/GPX/1/1" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd">"#
    )?;
    writeln!(
        out,
        "  <trk>\n    <name>{}</name>\n    <desc>{HEIGHT_NOTE}</desc>\n    <trkseg>",
        xml_escape(name)
    )?;
    for (i, p) in points.iter().enumerate() {
        check_point(i, p)?;
        write!(
            out,
            r#"      <trkpt lat="{:.9}" lon="{:.9}"><ele>{:.4}</ele>"#,
            p.lat_deg,
            p.lon_deg,
            msl_height(i, p)?
        )?;
        if let Some(t) = p.t_gpst_s {
            write!(out, "<time>{}</time>", iso8601_utc(gpst_to_utc(t)))?;
        }
        writeln!(out, "</trkpt>")?;
    }
    writeln!(out, "    </trkseg>\n  </trk>\n</gpx>")?;
    Ok(())
}

/// Escapes `&`, `<`, `>`, `"` and `'` for XML text and attributes.
pub fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => {}
            c => o.push(c),
        }
    }
    o
}
