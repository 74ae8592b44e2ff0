//! Times sextant-io's GPX and GeoJSON readers against the `gpx` crate's and `geojson` crate's
//! parsers on the same files (written by sextant-io's own writers from a 1 h, 100 Hz track),
//! best of seven, and checks that the points agree.

use sextant_io::export::{geojson::write_geojson, gpx::write_gpx, time, track_read, TrackPoint};
use std::time::Instant;

fn best_s<T>(rounds: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..rounds)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let n = 360_000;
    let track: Vec<TrackPoint> = (0..n)
        .map(|i| TrackPoint {
            t_gpst_s: Some(1.7e9 + i as f64 * 0.01),
            lat_deg: 47.3 + i as f64 * 1e-7,
            lon_deg: 8.5 + i as f64 * 2e-7,
            alt_m: 500.0 + (i % 1000) as f64 * 0.01,
        })
        .collect();
    let (mut gpx_doc, mut json_doc) = (Vec::new(), Vec::new());
    write_gpx(&mut gpx_doc, "t", &track).expect("GPX written");
    write_geojson(&mut json_doc, "t", &track).expect("GeoJSON written");
    let gpx_doc = String::from_utf8(gpx_doc).expect("UTF-8");
    let json_doc = String::from_utf8(json_doc).expect("UTF-8");

    let ours = track_read::read_gpx(&gpx_doc).expect("our GPX reader");
    let theirs = gpx::read(gpx_doc.as_bytes()).expect("gpx crate");
    let theirs = &theirs.tracks[0].segments[0].points;
    assert_eq!(ours.len(), theirs.len());
    let mut max_dt_s: f64 = 0.0;
    for (p, q) in ours.iter().zip(theirs) {
        assert_eq!((p.lat_deg, p.lon_deg), (q.point().y(), q.point().x()));
        let utc: ::time::OffsetDateTime = q.time.expect("time").into();
        let utc_s = utc.unix_timestamp_nanos() as f64 * 1e-9;
        max_dt_s = max_dt_s.max((time::gpst_to_utc(p.t_gpst_s.expect("time")) - utc_s).abs());
    }
    let rounds = 7;
    let ours_s = best_s(rounds, || track_read::read_gpx(&gpx_doc));
    let crate_s = best_s(rounds, || gpx::read(gpx_doc.as_bytes()));
    println!(
        "GPX, {n} points, {} MB, best of {rounds}: sextant-io {ours_s:.3} s (EGM96 height per point included), \
         gpx crate {crate_s:.3} s (no geoid), ratio {:.1}; same positions, times within {max_dt_s:.1e} s",
        gpx_doc.len() / 1_000_000,
        crate_s / ours_s
    );
    let read_s = best_s(rounds, || track_read::read_geojson(&json_doc));
    let parse_s = best_s(rounds, || json_doc.parse::<geojson::GeoJson>());
    println!(
        "GeoJSON, {} MB: sextant-io reader (geojson crate) {read_s:.3} s, of which the crate's parse {parse_s:.3} s",
        json_doc.len() / 1_000_000
    );
}
