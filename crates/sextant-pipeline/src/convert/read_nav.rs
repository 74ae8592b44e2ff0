//! The navigation readers of `convert`: a navigation CSV (the schema of
//! [`crate::ins::output::COLUMNS`], written by `ins`, `simulate`, `spp` and `convert`), an
//! RTKLIB `.pos` solution, and GPX, KML and GeoJSON tracks.

use std::path::Path;

use anyhow::{bail, Context};
use sextant_io::export::time::utc_to_gpst;
use sextant_io::export::track_read::{read_geojson, read_gpx, read_kml};
use sextant_io::export::TrackPoint;
use sextant_io::nav_input::{GnssQuality, GnssRecord, PosHeight, RecordSource, RtklibPosReader};
use sextant_io::sensor_csv::{SensorCsvReader, SensorSample};

use super::{FixQuality, NavPoint, ABSOLUTE_T_S};
use crate::ins::output::COLUMNS;

/// The velocity columns of the navigation schema (`vn_m_s, ve_m_s, vd_m_s`).
pub(crate) fn velocity_columns() -> [&'static str; 3] {
    [COLUMNS[4], COLUMNS[5], COLUMNS[6]]
}

/// The attitude columns of the navigation schema, yaw first (`yaw_deg, pitch_deg, roll_deg`).
pub(crate) fn ypr_columns() -> [&'static str; 3] {
    [COLUMNS[9], COLUMNS[8], COLUMNS[7]]
}

/// The 1-σ columns of the navigation schema: position NED, velocity NED, attitude yaw first.
fn sigma_columns() -> [[&'static str; 3]; 3] {
    [
        [COLUMNS[10], COLUMNS[11], COLUMNS[12]],
        [COLUMNS[13], COLUMNS[14], COLUMNS[15]],
        [COLUMNS[18], COLUMNS[17], COLUMNS[16]],
    ]
}

/// GGA fix quality of an RTKLIB solution quality (`None` when the source did not say).
pub(crate) fn gga_quality(q: GnssQuality) -> Option<u8> {
    match q {
        GnssQuality::Fixed => Some(4),
        GnssQuality::Float => Some(5),
        GnssQuality::Sbas | GnssQuality::Dgps => Some(2),
        GnssQuality::Single | GnssQuality::Ppp => Some(1),
        GnssQuality::Unknown => None,
    }
}

/// The velocity columns that `convert` wrote before it used the navigation schema's names;
/// still read.
const OLD_VELOCITY_COLUMNS: [&str; 3] = ["vel_n_m_s", "vel_e_m_s", "vel_d_m_s"];

/// Points read, and rows without a solution skipped.
#[derive(Debug, Default)]
pub(crate) struct NavRead {
    pub points: Vec<NavPoint>,
    pub unsolved: u64,
}

/// Reads a navigation CSV: `t_s` (or `t_ns`), `lat_deg`, `lon_deg`, `alt_m`, optional
/// velocity and attitude, optional `t_utc_s`. Rows whose time or position is not finite (the
/// empty cells of `ins` output before alignment) have no solution: they are skipped and
/// counted. Relative times are made absolute by `epoch_utc` when given.
pub(crate) fn read_nav_csv(path: &Path, epoch_utc: Option<f64>) -> anyhow::Result<NavRead> {
    let mut r = SensorCsvReader::open(path)?;
    let s = r.schema();
    let col = |n: &str| s.extra_index(n);
    let (Some(lat), Some(lon), Some(alt)) = (col("lat_deg"), col("lon_deg"), col("alt_m")) else {
        bail!(
            "{}: a navigation CSV needs columns lat_deg, lon_deg and alt_m",
            path.display()
        );
    };
    let find3 = |names: [&str; 3]| names.map(col);
    let mut vel = find3(velocity_columns());
    if vel.iter().all(Option::is_none) {
        vel = find3(OLD_VELOCITY_COLUMNS);
    }
    let ypr = find3(ypr_columns());
    let [sigma_pos, sigma_vel, sigma_att] = sigma_columns().map(find3);
    let t_utc = col("t_utc_s");
    let mut out = NavRead::default();
    let mut sample = SensorSample::default();
    while r.read_sample(&mut sample)? {
        let e = &sample.extras;
        let three = |c: [Option<usize>; 3]| -> Option<[f64; 3]> {
            let v = [e[c[0]?], e[c[1]?], e[c[2]?]];
            v.iter().all(|x| x.is_finite()).then_some(v)
        };
        let t_s = match (t_utc, epoch_utc) {
            (Some(i), _) => utc_to_gpst(e[i]),
            (None, _) if sample.t_s >= ABSOLUTE_T_S => sample.t_s,
            (None, Some(ep)) => utc_to_gpst(ep + sample.t_s),
            (None, None) => sample.t_s,
        };
        if ![t_s, e[lat], e[lon], e[alt]].iter().all(|v| v.is_finite()) {
            out.unsolved += 1;
            continue;
        }
        out.points.push(NavPoint {
            t_s,
            lat_deg: e[lat],
            lon_deg: e[lon],
            alt_m: e[alt],
            vel_ned_m_s: three(vel),
            ypr_deg: three(ypr),
            sigma_ned_m: three(sigma_pos),
            sigma_vel_ned_m_s: three(sigma_vel),
            sigma_ypr_deg: three(sigma_att),
            quality: None,
        });
    }
    Ok(out)
}

/// A GNSS fix as a navigation point: position, velocity and their σ, the fix quality and the
/// satellite count (a `.pos` solution, an MCAP NavSatFix).
pub(crate) fn fix_point(f: &GnssRecord) -> NavPoint {
    NavPoint {
        t_s: f.t_s,
        lat_deg: f.lat_deg,
        lon_deg: f.lon_deg,
        alt_m: f.alt_m,
        vel_ned_m_s: f.v_ned_m_s.map(Into::into),
        sigma_ned_m: f.sigma_ned_m.map(Into::into),
        sigma_vel_ned_m_s: f.sigma_v_ned_m_s.map(Into::into),
        quality: Some(FixQuality {
            gga_quality: gga_quality(f.quality),
            num_sats: f.n_sat.map(|n| n.min(u32::from(u8::MAX)) as u8),
            hdop: None,
        }),
        ..Default::default()
    }
}

/// Reads an RTKLIB `.pos` solution (GPST since 1970, so absolute times); `heights` says what
/// its height column is measured from.
pub(crate) fn read_pos(path: &Path, heights: PosHeight) -> anyhow::Result<NavRead> {
    let mut r = RtklibPosReader::open(path)?.heights(heights);
    let mut out = NavRead::default();
    while let Some(f) = r.next_record()? {
        out.points.push(fix_point(&f));
    }
    Ok(out)
}

/// The track formats read by [`read_track`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Track {
    Gpx,
    Kml,
    Geojson,
}

/// Reads a GPX, KML or GeoJSON track (heights back to ellipsoidal). Untimed points get
/// t_s = 0, 1, 2, … (relative seconds, in file order).
pub(crate) fn read_track(path: &Path, kind: Track) -> anyhow::Result<NavRead> {
    let text = sextant_io::whole_file::read_text(
        path,
        sextant_io::whole_file::MAX_TRACK_BYTES,
        "GPX, KML or GeoJSON track",
    )
    .with_context(|| format!("reading {}", path.display()))?;
    let read = match kind {
        Track::Gpx => read_gpx,
        Track::Kml => read_kml,
        Track::Geojson => read_geojson,
    };
    let pts: Vec<TrackPoint> = read(&text).map_err(|e| {
        anyhow::anyhow!("{}:{}: {}: {}", path.display(), e.line, e.field, e.problem)
    })?;
    let points = pts
        .iter()
        .enumerate()
        .map(|(i, p)| NavPoint {
            t_s: p.t_gpst_s.unwrap_or(i as f64),
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
            alt_m: p.alt_m,
            ..Default::default()
        })
        .collect();
    Ok(NavRead {
        points,
        unsolved: 0,
    })
}
