//! GPX / KML / GeoJSON writers: structure, UTC times from GPST, coordinate order, heights
//! above mean sea level in GPX and KML, read back by `track_read`, invalid input rejected. (XSD validation with xmllint and reading back with gpsbabel are in
//! `.ci/export_test.sh`.)

use sextant_io::export::geojson::write_geojson;
use sextant_io::export::gpx::write_gpx;
use sextant_io::export::kml::write_kml;
use sextant_io::export::time::utc_to_gpst;
use sextant_io::export::{ExportError, TrackPoint};

fn points() -> Vec<TrackPoint> {
    (0..3)
        .map(|k| TrackPoint {
            t_gpst_s: Some(utc_to_gpst(1_724_779_800.0 + 0.25 * k as f64)),
            lat_deg: 40.1 + 1e-5 * k as f64,
            lon_deg: -88.2,
            alt_m: 210.5,
        })
        .collect()
}

#[test]
fn gpx_has_points_with_utc_times() {
    let mut out = vec![];
    write_gpx(&mut out, "walk <1>", &points()).unwrap();
    let s = String::from_utf8(out).unwrap();
    assert_eq!(s.matches("<trkpt ").count(), 3);
    assert!(s.contains(r#"<trkpt lat="40.100010000" lon="-88.200000000"><ele>243.0948</ele><time>2024-08-27T17:30:00.250Z</time></trkpt>"#), "{s}");
    // h = 210.5 m, N = −32.5948 m (EGM96 near Champaign, IL): H = h − N, and the file says so.
    assert!(s.contains("<desc>ele: height above mean sea level (EGM96 geoid), m</desc>"));
    assert!(s.contains("<name>walk &lt;1&gt;</name>"));
}

#[test]
fn kml_track_pairs_when_and_coord() {
    let mut out = vec![];
    write_kml(&mut out, "t", &points()).unwrap();
    let s = String::from_utf8(out).unwrap();
    assert_eq!(s.matches("<when>").count(), 3);
    assert_eq!(s.matches("<gx:coord>").count(), 3);
    assert!(s.contains("<when>2024-08-27T17:30:00.500Z</when>"));
    assert!(
        s.contains("<gx:coord>-88.200000000 40.100020000 243.0948</gx:coord>"),
        "lon lat alt order, height above mean sea level"
    );
    assert!(s.contains(
        "<description>altitudes: height above mean sea level (EGM96 geoid), m</description>"
    ));
    // Without times: a LineString.
    let mut untimed = points();
    untimed[1].t_gpst_s = None;
    let mut out = vec![];
    write_kml(&mut out, "t", &untimed).unwrap();
    let s = String::from_utf8(out).unwrap();
    assert!(s.contains("<LineString>") && !s.contains("gx:Track"));
}

#[test]
fn geojson_is_lon_lat_alt() {
    let mut out = vec![];
    write_geojson(&mut out, "a\"b", &points()).unwrap();
    let s = String::from_utf8(out).unwrap();
    assert!(s.contains(r#""name":"a\"b""#));
    assert!(s.contains("[-88.200000000,40.100000000,210.5000]"));
    assert!(s.contains(r#""times":["2024-08-27T17:30:00.000Z","#));
}

#[test]
fn tracks_read_back_with_ellipsoidal_heights_and_times() {
    use sextant_io::export::track_read::{read_geojson, read_gpx, read_kml};
    type Reader =
        fn(&str) -> Result<Vec<TrackPoint>, sextant_io::export::track_read::TrackReadError>;
    let writers: [(&str, Reader); 3] = [
        ("gpx", read_gpx),
        ("kml", read_kml),
        ("geojson", read_geojson),
    ];
    for (name, read) in writers {
        let mut out = vec![];
        match name {
            "gpx" => write_gpx(&mut out, "t", &points()).unwrap(),
            "kml" => write_kml(&mut out, "t", &points()).unwrap(),
            _ => write_geojson(&mut out, "t", &points()).unwrap(),
        }
        let back = read(&String::from_utf8(out).unwrap()).unwrap();
        assert_eq!(back.len(), 3, "{name}");
        for (a, b) in points().iter().zip(&back) {
            assert!((a.lat_deg - b.lat_deg).abs() < 1e-9, "{name}");
            assert!(
                (a.alt_m - b.alt_m).abs() < 1e-4,
                "{name}: {} vs {}",
                a.alt_m,
                b.alt_m
            );
            let dt = a.t_gpst_s.unwrap() - b.t_gpst_s.unwrap();
            assert!(dt.abs() < 1e-3, "{name}: time {dt}");
        }
    }
}

#[test]
fn invalid_points_are_errors() {
    let mut p = points();
    p[2].lat_deg = 91.0;
    let err = write_gpx(&mut vec![], "x", &p).unwrap_err();
    assert!(
        matches!(
            err,
            ExportError::BadValue {
                index: 2,
                what: "lat_deg",
                ..
            }
        ),
        "{err}"
    );
    p[2].lat_deg = 0.0;
    p[2].alt_m = f64::NAN;
    assert!(write_kml(&mut vec![], "x", &p).is_err());
    p[2].alt_m = 0.0;
    p[2].t_gpst_s = Some(0.0);
    assert!(write_geojson(&mut vec![], "x", &p).is_err());
}

#[test]
fn mcap_imu_cdr_layout() {
    use sextant_io::export::mcap::{encode_imu, frd_to_flu, ned_to_enu, ImuMsg};
    let m = ImuMsg {
        t_s: 12.25,
        orientation_xyzw: None,
        angular_velocity_rad_s: frd_to_flu([0.1, 0.2, 0.3]),
        linear_acceleration_m_s2: frd_to_flu([0.0, 0.0, -9.8]),
    };
    let b = encode_imu(&m, "base_link");
    // Encapsulation (4) + stamp (8) + string (4 + 10) padded to 8 + 4+9+3+9+3+9 f64s.
    assert_eq!(b.len(), 4 + 24 + 8 * 37);
    assert_eq!(&b[..4], &[0, 1, 0, 0]);
    assert_eq!(i32::from_le_bytes(b[4..8].try_into().unwrap()), 12);
    assert_eq!(
        u32::from_le_bytes(b[8..12].try_into().unwrap()),
        250_000_000
    );
    let f = |i: usize| f64::from_le_bytes(b[28 + 8 * i..36 + 8 * i].try_into().unwrap());
    assert_eq!(f(3), 1.0, "identity quaternion w");
    assert_eq!(f(4), -1.0, "orientation covariance[0] = -1: no orientation");
    assert_eq!([f(13), f(14), f(15)], [0.1, -0.2, -0.3]);
    assert_eq!(f(27), 9.8, "FLU specific force at rest points up");
    assert_eq!(ned_to_enu([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0]);
}

/// A GeoJSON coordinate is read as the nearest f64 of its digits, as Rust's own parser reads
/// them. Without serde_json's `float_roundtrip` feature its fast parser reads this value one
/// unit in the last place high (1.0004995775946537; found as a calibration matrix entry that
/// `calibrate imu --json` passed through changed).
#[test]
fn geojson_coordinates_are_read_to_the_nearest_double() {
    use sextant_io::export::track_read::read_geojson;
    let digits = "1.0004995775946535";
    let doc = format!(r#"{{"type":"Point","coordinates":[{digits},47.0,400.0]}}"#);
    let points = read_geojson(&doc).unwrap();
    assert_eq!(points[0].lon_deg, digits.parse::<f64>().unwrap());
}
