//! An epoch's solution as output data: the row of the solution CSV (position, velocity, DOP,
//! 1-σ and RAIM columns) and the NMEA 0183 GGA, RMC, GSA and GSV sentences.

use sextant::gnss::spp::{SatStatus, SppSolution};
use sextant::gnss::time::{gps_to_utc, leap_seconds_at_gps};
use sextant::gnss::Constellation;
use sextant_io::export::time::GPS_EPOCH_UNIX_S;
use sextant_io::nmea_out::{gga, gsa, gsv, rmc, NmeaFix};

use super::{EpochSolution, GpsTime};

/// The solution CSV's columns, every one a number. `t_s` is GPST in seconds since 1970-01-01
/// (CONVENTIONS.md, Time), the time column `sextant ins --gnss` and `sextant convert` read;
/// `t_gps_week` and `t_gps_s` are the same instant as GPS week and seconds of week, and
/// `t_utc_s` as UTC seconds since 1970 (GPST − leap seconds).
pub const SOLUTION_COLUMNS: [&str; 28] = [
    "t_s",
    "t_gps_week",
    "t_gps_s",
    "t_utc_s",
    "x_m",
    "y_m",
    "z_m",
    "lat_deg",
    "lon_deg",
    "alt_m",
    "vn_m_s",
    "ve_m_s",
    "vd_m_s",
    "clock_bias_m",
    "n_sat",
    "gdop",
    "pdop",
    "hdop",
    "vdop",
    "tdop",
    "sigma_n_m",
    "sigma_e_m",
    "sigma_d_m",
    "sigma_clock_m",
    "fix",
    "raim_statistic",
    "raim_threshold",
    "n_excluded",
];

/// GPST seconds since 1970-01-01 (calendar seconds, no leap seconds) of a GPS time.
fn gpst_1970_s(t: &GpsTime) -> f64 {
    GPS_EPOCH_UNIX_S + t.seconds_since_epoch()
}

/// UTC seconds since 1970-01-01 of a GPS time.
fn utc_1970_s(t: &GpsTime) -> f64 {
    gpst_1970_s(t) - f64::from(leap_seconds_at_gps(t))
}

/// One row of the solution CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct SolutionRow {
    /// The columns of [`SOLUTION_COLUMNS`], in order (NaN without a fix, except the times,
    /// `n_sat` = measurements, `fix` and `n_excluded` = 0).
    pub values: [f64; 28],
    /// UTC of the epoch, ISO 8601 with a `Z`, for display.
    pub t_utc: String,
}

impl EpochSolution {
    /// The epoch's row of the solution CSV.
    pub fn row(&self) -> SolutionRow {
        let Some(sol) = &self.fix else {
            let t_utc = format!("{}Z", gps_to_utc(&self.time));
            let mut values = [f64::NAN; 28];
            values[0] = gpst_1970_s(&self.time);
            values[1] = f64::from(self.time.week());
            values[2] = self.time.sow();
            values[3] = utc_1970_s(&self.time);
            values[14] = self.n_measurements as f64;
            values[24] = 0.0;
            values[27] = 0.0;
            return SolutionRow { values, t_utc };
        };
        let p = sol.position;
        let v = sol
            .velocity_ned_m_s
            .unwrap_or(nalgebra::Vector3::repeat(f64::NAN));
        let c = &sol.covariance_ned_m2;
        let values = [
            gpst_1970_s(&sol.time),
            f64::from(sol.time.week()),
            sol.time.sow(),
            utc_1970_s(&sol.time),
            p.x(),
            p.y(),
            p.z(),
            sol.lla.lat_deg(),
            sol.lla.lon_deg(),
            sol.lla.alt_m(),
            v[0],
            v[1],
            v[2],
            sol.clock_bias_m,
            sol.n_used as f64,
            sol.dop.gdop,
            sol.dop.pdop,
            sol.dop.hdop,
            sol.dop.vdop,
            sol.dop.tdop,
            c[(0, 0)].sqrt(),
            c[(1, 1)].sqrt(),
            c[(2, 2)].sqrt(),
            sol.clock_sigma_m,
            f64::from(self.quality),
            sol.raim.statistic,
            sol.raim.threshold,
            sol.raim.excluded.len() as f64,
        ];
        SolutionRow {
            values,
            t_utc: format!("{}Z", gps_to_utc(&sol.time)),
        }
    }

    /// GGA, RMC, GSA and GSV for the epoch (empty fields without a fix); talker `GN` when a
    /// satellite other than GPS is used, else `GP`.
    pub fn nmea_sentences(&self) -> anyhow::Result<String> {
        let fix = nmea_fix(self.fix.as_ref(), &self.time, self.quality);
        let multi = fix.used.iter().any(|(s, _)| *s != Constellation::Gps);
        let talker_id = if multi { "GN" } else { "GP" };
        let mut text = gga(&fix, talker_id)?;
        text.push_str(&rmc(&fix, talker_id)?);
        text.push_str(&gsa(&fix)?);
        text.push_str(&gsv(&fix)?);
        Ok(text)
    }
}

/// The NMEA fix of one epoch (`sol` = `None`: no fix); heights above the EGM96 geoid.
fn nmea_fix(sol: Option<&SppSolution>, t: &GpsTime, quality: u8) -> NmeaFix {
    let mut fix = NmeaFix {
        utc: gps_to_utc(t),
        lat_deg: f64::NAN,
        lon_deg: f64::NAN,
        msl_m: f64::NAN,
        geoid_separation_m: f64::NAN,
        quality: 0,
        used: Vec::new(),
        in_view: Vec::new(),
        dop: [f64::NAN; 3],
        speed_m_s: f64::NAN,
        course_deg: f64::NAN,
    };
    if let Some(sol) = sol {
        let (lat, lon, h) = (sol.lla.lat_rad(), sol.lla.lon_rad(), sol.lla.alt_m());
        let n = sextant::earth::geoid::undulation(lat, lon).unwrap_or(0.0);
        fix.lat_deg = sol.lla.lat_deg();
        fix.lon_deg = sol.lla.lon_deg();
        fix.msl_m = h - n;
        fix.geoid_separation_m = n;
        fix.quality = quality;
        fix.dop = [sol.dop.pdop, sol.dop.hdop, sol.dop.vdop];
        for r in &sol.satellites {
            if r.status == SatStatus::Used {
                fix.used.push((r.sat.system, r.sat.prn));
            }
            if r.elevation_rad.is_finite() && r.elevation_rad > 0.0 {
                fix.in_view.push((
                    r.sat.system,
                    r.sat.prn,
                    r.elevation_rad.to_degrees(),
                    r.azimuth_rad.to_degrees(),
                ));
            }
        }
        if let Some(v) = sol.velocity_ned_m_s {
            fix.speed_m_s = v[0].hypot(v[1]);
            fix.course_deg = v[1].atan2(v[0]).to_degrees().rem_euclid(360.0);
        }
    }
    fix
}
