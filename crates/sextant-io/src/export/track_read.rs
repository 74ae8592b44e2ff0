//! Readers of the track formats that [`super`] writes, for tracks from this or other tools:
//!
//! - GPX 1.1: every `trkpt` (or, without any, every `rtept`, then every `wpt`) with its `lat`
//!   and `lon` attributes and optional `ele` and `time` children. GPX's `ele` is elevation
//!   above mean sea level (the GPX 1.1 schema: "Elevation (in meters) of the point").
//! - KML 2.2: each `gx:Track` as its `when` / `gx:coord` (`lon lat alt`) pairs; without a
//!   `gx:Track`, the Placemarks of one `Point` with a `TimeStamp` `when` (gpsbabel's track
//!   points); without those, the `coordinates` (`lon,lat[,alt]` tuples) of each `LineString`
//!   (or of any element) untimed. KML altitudes are
//!   above mean sea level (OGC 07-147r2, `altitudeMode` absolute).
//! - GeoJSON (RFC 7946): the `LineString`, `MultiLineString` or `Point` geometries of a
//!   FeatureCollection, Feature or bare geometry, `[lon, lat, alt]`; times from a Feature's
//!   `times` property (one ISO 8601 UTC string or `null` per point) when present. GeoJSON
//!   heights are ellipsoidal (RFC 7946 §3.1.1: "height in meters above or below the WGS 84
//!   reference ellipsoid").
//!
//! Heights are returned above the WGS84 ellipsoid: GPX and KML heights H get the EGM96
//! undulation N added, h = H + N ([`sextant::earth::geoid`]). A point without a height is at
//! H = 0 (GPX, KML) or h = 0 (GeoJSON). Times are GPST seconds since 1970 (see [`super::time`]). XML comments, processing
//! instructions and `CDATA` are skipped; entities do not occur in numbers and times.

use super::time::{parse_utc, utc_to_gpst};
use super::TrackPoint;

/// A track file that could not be read: line (1-based) and what was wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {field}: {problem}")]
pub struct TrackReadError {
    /// 1-based line of the problem.
    pub line: usize,
    /// The element, attribute or member concerned.
    pub field: String,
    /// What was wrong.
    pub problem: String,
}

/// One XML element: the attribute text of its start tag, the byte position of the tag, its
/// content and the byte range of that content (empty for a self-closing tag).
struct Element<'a> {
    attrs: &'a str,
    start: usize,
    content: &'a str,
    range: (usize, usize),
}

fn line_of(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn err(text: &str, pos: usize, field: &str, problem: impl Into<String>) -> TrackReadError {
    TrackReadError {
        line: line_of(text, pos),
        field: field.to_string(),
        problem: problem.into(),
    }
}

/// Removes comments, processing instructions and declarations, keeping byte positions (each
/// removed byte becomes a space, newlines are kept) so that lines stay right.
fn strip_markup(text: &str) -> String {
    let mut out = text.as_bytes().to_vec();
    for (open, close) in [("<!--", "-->"), ("<?", "?>"), ("<!DOCTYPE", ">")] {
        let mut i = 0;
        while let Some(s) = text[i..].find(open).map(|s| s + i) {
            let e = text[s..]
                .find(close)
                .map_or(text.len(), |e| s + e + close.len());
            for b in &mut out[s..e] {
                if *b != b'\n' {
                    *b = b' ';
                }
            }
            i = e;
        }
    }
    // Only ASCII bytes were replaced by ASCII, so the text stays UTF-8.
    String::from_utf8(out).unwrap_or_default()
}

/// The elements named `name` (exactly, prefix included) in `text`, in document order, from
/// byte `from` to `to`.
fn elements<'a>(text: &'a str, name: &str, from: usize, to: usize) -> Vec<Element<'a>> {
    let mut out = vec![];
    let open = format!("<{name}");
    let close = format!("</{name}>");
    let mut i = from;
    while let Some(s) = text[i..to].find(&open).map(|s| s + i) {
        let after = s + open.len();
        let next = text[after..].chars().next().unwrap_or('>');
        if !(next.is_whitespace() || next == '>' || next == '/') {
            i = after;
            continue;
        }
        let Some(gt) = text[after..to].find('>').map(|g| g + after) else {
            break;
        };
        let attrs = &text[after..gt];
        if let Some(attrs) = attrs.strip_suffix('/') {
            out.push(Element {
                attrs,
                start: s,
                content: "",
                range: (gt + 1, gt + 1),
            });
            i = gt + 1;
            continue;
        }
        let end = text[gt + 1..to].find(&close).map_or(to, |e| e + gt + 1);
        out.push(Element {
            attrs,
            start: s,
            content: &text[gt + 1..end],
            range: (gt + 1, end),
        });
        i = (end + close.len()).min(to);
    }
    out
}

/// The value of attribute `name` in a start tag's attribute text.
fn attr<'a>(attrs: &'a str, name: &str) -> Option<&'a str> {
    let mut rest = attrs;
    while let Some(p) = rest.find(name) {
        let before_ok = p == 0 || rest[..p].ends_with(char::is_whitespace);
        let tail = rest[p + name.len()..].trim_start();
        if before_ok {
            if let Some(v) = tail.strip_prefix('=') {
                let v = v.trim_start();
                let q = v.chars().next()?;
                if q == '"' || q == '\'' {
                    let end = v[1..].find(q)?;
                    return Some(&v[1..1 + end]);
                }
            }
        }
        rest = &rest[p + name.len()..];
    }
    None
}

fn cdata(s: &str) -> &str {
    let t = s.trim();
    t.strip_prefix("<![CDATA[")
        .and_then(|t| t.strip_suffix("]]>"))
        .unwrap_or(t)
        .trim()
}

fn number(text: &str, pos: usize, field: &str, s: &str) -> Result<f64, TrackReadError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(err(
            text,
            pos,
            field,
            format!("`{s}` is not a finite number"),
        )),
    }
}

fn time(text: &str, pos: usize, field: &str, s: &str) -> Result<f64, TrackReadError> {
    match parse_utc(s.trim()) {
        Some(t) => Ok(utc_to_gpst(t)),
        None => Err(err(
            text,
            pos,
            field,
            format!("`{s}` is not an ISO 8601 time like 2024-08-27T17:30:00Z or 2024-08-27T19:30:00+02:00"),
        )),
    }
}

/// `p` with its height above mean sea level turned into one above the ellipsoid, h = H + N.
fn above_ellipsoid(
    text: &str,
    pos: usize,
    field: &str,
    mut p: TrackPoint,
) -> Result<TrackPoint, TrackReadError> {
    p.alt_m = sextant::earth::geoid::ellipsoidal_height(
        p.lat_deg.to_radians(),
        p.lon_deg.to_radians(),
        p.alt_m,
    )
    .map_err(|e| {
        err(
            text,
            pos,
            field,
            format!("{}, {}: {e}", p.lat_deg, p.lon_deg),
        )
    })?;
    Ok(p)
}

/// Reads the points of a GPX 1.0/1.1 document.
pub fn read_gpx(text: &str) -> Result<Vec<TrackPoint>, TrackReadError> {
    let text = &strip_markup(text);
    if !text.contains("<gpx") {
        return Err(err(text, 0, "gpx", "no <gpx> root element: not a GPX file"));
    }
    let mut pts = vec![];
    for name in ["trkpt", "rtept", "wpt"] {
        for e in elements(text, name, 0, text.len()) {
            let get = |a: &str| -> Result<f64, TrackReadError> {
                let v = attr(e.attrs, a)
                    .ok_or_else(|| err(text, e.start, &format!("{name} {a}"), "missing"))?;
                number(text, e.start, &format!("{name} {a}"), v)
            };
            let (lat, lon) = (get("lat")?, get("lon")?);
            let child = |c: &str| elements(text, c, e.range.0, e.range.1).into_iter().next();
            let alt_m = match child("ele") {
                Some(c) => number(text, c.start, "ele", cdata(c.content))?,
                None => 0.0,
            };
            let t_gpst_s = match child("time") {
                Some(c) => Some(time(text, c.start, "time", cdata(c.content))?),
                None => None,
            };
            let p = TrackPoint {
                t_gpst_s,
                lat_deg: lat,
                lon_deg: lon,
                alt_m,
            };
            pts.push(above_ellipsoid(text, e.start, name, p)?);
        }
        if !pts.is_empty() {
            break;
        }
    }
    Ok(pts)
}

/// `lon lat [alt]` (or comma-separated) as a point.
fn lon_lat_alt(
    text: &str,
    pos: usize,
    field: &str,
    tuple: &str,
    sep: &[char],
) -> Result<TrackPoint, TrackReadError> {
    let v: Vec<&str> = tuple.split(sep).filter(|s| !s.is_empty()).collect();
    if !(2..=3).contains(&v.len()) {
        return Err(err(
            text,
            pos,
            field,
            format!("`{tuple}`: expected lon, lat and an optional altitude"),
        ));
    }
    Ok(TrackPoint {
        t_gpst_s: None,
        lon_deg: number(text, pos, field, v[0])?,
        lat_deg: number(text, pos, field, v[1])?,
        alt_m: match v.get(2) {
            Some(a) => number(text, pos, field, a)?,
            None => 0.0,
        },
    })
}

/// Reads the points of a KML 2.2 document.
pub fn read_kml(text: &str) -> Result<Vec<TrackPoint>, TrackReadError> {
    let text = &strip_markup(text);
    if !text.contains("<kml") {
        return Err(err(text, 0, "kml", "no <kml> root element: not a KML file"));
    }
    let mut pts = vec![];
    let tracks = elements(text, "gx:Track", 0, text.len());
    for tr in &tracks {
        let (off, end) = tr.range;
        let whens = elements(text, "when", off, end);
        let coords = elements(text, "gx:coord", off, end);
        if !whens.is_empty() && whens.len() != coords.len() {
            return Err(err(
                text,
                tr.start,
                "gx:Track",
                format!("{} <when> for {} <gx:coord>", whens.len(), coords.len()),
            ));
        }
        for (i, c) in coords.iter().enumerate() {
            let mut p = lon_lat_alt(text, c.start, "gx:coord", cdata(c.content), &[' ', '\t'])?;
            if let Some(w) = whens.get(i) {
                p.t_gpst_s = Some(time(text, w.start, "when", cdata(w.content))?);
            }
            pts.push(above_ellipsoid(text, c.start, "gx:coord", p)?);
        }
    }
    if tracks.is_empty() {
        pts = kml_timed_points(text)?;
    }
    if pts.is_empty() {
        let lines = elements(text, "LineString", 0, text.len());
        let within: Vec<(usize, usize)> = if lines.is_empty() {
            vec![(0, text.len())]
        } else {
            lines.iter().map(|l| l.range).collect()
        };
        for (a, b) in within {
            for c in elements(text, "coordinates", a, b) {
                for tuple in cdata(c.content).split_whitespace() {
                    let p = lon_lat_alt(text, c.start, "coordinates", tuple, &[','])?;
                    pts.push(above_ellipsoid(text, c.start, "coordinates", p)?);
                }
            }
        }
    }
    Ok(pts)
}

/// The Placemarks of a KML that hold one `Point` and one `when` (as gpsbabel writes a track's
/// points), as timed points.
fn kml_timed_points(text: &str) -> Result<Vec<TrackPoint>, TrackReadError> {
    let mut pts = vec![];
    for pm in elements(text, "Placemark", 0, text.len()) {
        let (a, b) = pm.range;
        let (whens, points) = (elements(text, "when", a, b), elements(text, "Point", a, b));
        let ([w], [pt]) = (&whens[..], &points[..]) else {
            continue;
        };
        let coords = elements(text, "coordinates", pt.range.0, pt.range.1);
        let Some(c) = coords.first() else { continue };
        let mut p = lon_lat_alt(text, c.start, "coordinates", cdata(c.content), &[','])?;
        p.t_gpst_s = Some(time(text, w.start, "when", cdata(w.content))?);
        pts.push(above_ellipsoid(text, c.start, "coordinates", p)?);
    }
    Ok(pts)
}

/// Reads the points of a GeoJSON document with the `geojson` crate (typed RFC 7946 objects;
/// syntax errors carry their line). Positions of other than two or three numbers are errors
/// (the crate checks only a Point's). Per-point times come
/// from a Feature's `times` property (this crate's writer) or `coordTimes` (mapbox/togeojson's
/// GPX and KML conversions), one ISO 8601 string or `null` per position, flat or one array per
/// line of a MultiLineString.
pub fn read_geojson(text: &str) -> Result<Vec<TrackPoint>, TrackReadError> {
    use geojson::{GeoJson, GeometryValue, Position};
    let doc: GeoJson = serde_json::from_str(text).map_err(|e| TrackReadError {
        line: e.line(),
        field: "GeoJSON".into(),
        problem: e.to_string(),
    })?;
    let (features, bare) = match doc {
        GeoJson::FeatureCollection(c) => (c.features, None),
        GeoJson::Feature(f) => (vec![f], None),
        GeoJson::Geometry(g) => (vec![], Some(g)),
    };
    let mut pts = vec![];
    let mut push = |g: &geojson::Geometry,
                    times: Vec<&serde_json::Value>,
                    at: &str|
     -> Result<(), TrackReadError> {
        let positions: Vec<&Position> = match &g.value {
            GeometryValue::Point { coordinates } => vec![coordinates],
            GeometryValue::MultiPoint { coordinates }
            | GeometryValue::LineString { coordinates } => coordinates.iter().collect(),
            GeometryValue::MultiLineString { coordinates } => {
                coordinates.iter().flatten().collect()
            }
            _ => return Ok(()),
        };
        for (i, c) in positions.iter().enumerate() {
            let v = c.as_slice();
            if !(2..=3).contains(&v.len()) || v.iter().any(|x| !x.is_finite()) {
                return Err(TrackReadError {
                    line: 0,
                    field: format!("{at}.coordinates[{i}]"),
                    problem: "expected [lon, lat] or [lon, lat, alt] of finite numbers".into(),
                });
            }
            let t_gpst_s = match times.get(i) {
                Some(serde_json::Value::String(s)) => Some(
                    parse_utc(s)
                        .map(utc_to_gpst)
                        .ok_or_else(|| TrackReadError {
                            line: 0,
                            field: format!("{at}.times[{i}]"),
                            problem: format!("`{s}` is not an ISO 8601 time"),
                        })?,
                ),
                _ => None,
            };
            pts.push(TrackPoint {
                t_gpst_s,
                lon_deg: v[0],
                lat_deg: v[1],
                alt_m: v.get(2).copied().unwrap_or(0.0),
            });
        }
        Ok(())
    };
    if let Some(g) = bare {
        push(&g, vec![], "geometry")?;
    }
    for (k, f) in features.iter().enumerate() {
        let Some(g) = &f.geometry else { continue };
        let times = ["times", "coordTimes"]
            .iter()
            .find_map(|key| f.property(key).and_then(|t| t.as_array()))
            .map(|t| {
                t.iter()
                    .flat_map(|x| match x.as_array() {
                        Some(line) => line.iter().collect(),
                        None => vec![x],
                    })
                    .collect()
            })
            .unwrap_or_default();
        push(g, times, &format!("features[{k}].geometry"))?;
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::time::gpst_to_utc;

    fn n(lat_deg: f64, lon_deg: f64) -> f64 {
        sextant::earth::geoid::undulation(lat_deg.to_radians(), lon_deg.to_radians()).unwrap()
    }

    #[test]
    fn gpx_points_with_elevation_and_time() {
        let g = "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\">\n<!-- <trkpt lat=\"9\" lon=\"9\"/> -->\n<trk><trkseg>\n<trkpt lon='8.5' lat=\"47.25\"><ele>410.5</ele><time>2024-08-27T17:30:00.500Z</time></trkpt>\n<trkpt lat=\"47.5\" lon=\"8.75\"/>\n</trkseg></trk></gpx>";
        let p = read_gpx(g).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].lat_deg, p[0].lon_deg), (47.25, 8.5));
        assert!((p[0].alt_m - (410.5 + n(47.25, 8.5))).abs() < 1e-9);
        let utc = parse_utc("2024-08-27T17:30:00.5Z").unwrap();
        assert_eq!(p[0].t_gpst_s, Some(utc_to_gpst(utc)));
        assert_eq!((p[1].alt_m, p[1].t_gpst_s), (n(47.5, 8.75), None));
        let e = read_gpx("<gpx>\n<trkpt lat=\"x\" lon=\"1\"/></gpx>").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "trkpt lat"), "{e}");
        assert!(read_gpx("<kml/>").is_err());
    }

    #[test]
    fn kml_tracks_and_line_strings() {
        let k = "<kml><gx:Track><when>2024-08-27T17:30:00Z</when><when>2024-08-27T17:30:01Z</when>\n<gx:coord>8.5 47.25 410</gx:coord><gx:coord>8.5 47.26 411</gx:coord></gx:Track></kml>";
        let p = read_kml(k).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!((p[1].lat_deg, p[1].alt_m), (47.26, 411.0 + n(47.26, 8.5)));
        assert!(p[1].t_gpst_s.unwrap() - p[0].t_gpst_s.unwrap() == 1.0);
        let l =
            read_kml("<kml><coordinates>\n 8.5,47.25,410 8.6,47.3\n</coordinates></kml>").unwrap();
        assert_eq!(
            (l.len(), l[1].alt_m, l[1].t_gpst_s),
            (2, n(47.3, 8.6), None)
        );
        let g = "<kml><Placemark><TimeStamp><when>2024-08-27T17:30:00Z</when></TimeStamp><Point><coordinates>8.5,47.25,410</coordinates></Point></Placemark>\n<Placemark><LineString><coordinates>8.5,47.25,410 8.6,47.3,1</coordinates></LineString></Placemark></kml>";
        let p = read_kml(g).unwrap();
        assert_eq!(p.len(), 1, "timed points before the line");
        assert!(p[0].t_gpst_s.is_some());
        let e = read_kml("<kml>\n<coordinates>8.5</coordinates></kml>").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "coordinates"), "{e}");
    }

    #[test]
    fn geojson_line_strings_with_times() {
        let j = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"times":["2024-08-27T17:30:00Z",null]},"geometry":{"type":"LineString","coordinates":[[8.5,47.25,460],[8.6,47.3]]}}]}"#;
        let p = read_geojson(j).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].lon_deg, p[0].alt_m), (8.5, 460.0));
        assert!(p[0].t_gpst_s.is_some() && p[1].t_gpst_s.is_none());
        for bad in ["[1]", "[1,2,3,4]"] {
            let j = format!(r#"{{"type":"LineString","coordinates":[[1,2],{bad}]}}"#);
            let e = read_geojson(&j).unwrap_err();
            assert_eq!(e.field, "geometry.coordinates[1]", "{bad}");
        }
        assert!(read_geojson("{\n\"type\": ").unwrap_err().line == 2);
    }

    /// togeojson (mapbox), the usual GPX → GeoJSON converter, writes a MultiLineString's times
    /// as `coordTimes`, one array per line.
    #[test]
    fn geojson_coord_times_of_multi_line_strings() {
        let j = r#"{"type":"Feature","properties":{"coordTimes":[["2024-08-27T17:30:00Z"],["2024-08-27T19:30:01+02:00"]]},
            "geometry":{"type":"MultiLineString","coordinates":[[[8.5,47.25]],[[8.6,47.3,1.5]]]}}"#;
        let p = read_geojson(j).unwrap();
        let t: Vec<f64> = p.iter().map(|q| gpst_to_utc(q.t_gpst_s.unwrap())).collect();
        assert_eq!(t, [1_724_779_800.0, 1_724_779_801.0]);
        assert_eq!((p[1].lat_deg, p[1].alt_m), (47.3, 1.5));
    }

    /// A GPX time with a 19-digit year overflowed the calendar day count (found by fuzzing
    /// `convert_read`; the input is `fuzz/corpus/convert_read/found_gpx_huge_year`): every
    /// reader of a UTC text time now gives an error naming the element.
    #[test]
    fn a_time_with_an_absurd_year_is_an_error_not_an_overflow() {
        let g = "<gpx>\n<trkpt lat=\"47\" lon=\"8\"><time>9223372036854775807-01-01T00:00:00Z</time></trkpt></gpx>";
        let e = read_gpx(g).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "time"), "{e}");
        let k = "<kml><gx:Track>\n<when>-922337203685477580-01-01T00:00:00Z</when><gx:coord>8 47 0</gx:coord></gx:Track></kml>";
        assert_eq!(read_kml(k).unwrap_err().line, 2);
        let j = r#"{"type":"Feature","properties":{"times":["99999999999999999-01-01T00:00:00Z"]},"geometry":{"type":"LineString","coordinates":[[8,47]]}}"#;
        assert_eq!(
            read_geojson(j).unwrap_err().field,
            "features[0].geometry.times[0]"
        );
    }
}
