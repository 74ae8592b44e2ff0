//! An RTK epoch as output data: the row of the solution CSV (the `spp` columns, then the
//! fix quality, ratio and baseline columns) and the record of RTKLIB's `.pos`.

use sextant::earth::local::c_enu_e;
use sextant::earth::Ecef;
use sextant_io::export::rtklib_pos::PosRecord;

use super::{RtkEpoch, Solution};
use crate::spp::{EpochSolution, SOLUTION_COLUMNS};

/// Columns after the `spp` ones.
const EXTRA_COLUMNS: [&str; 5] = [
    "fix_quality",
    "ratio",
    "baseline_e_m",
    "baseline_n_m",
    "baseline_u_m",
];

/// Number of columns of the RTK CSV.
pub const N_RTK_COLUMNS: usize = SOLUTION_COLUMNS.len() + EXTRA_COLUMNS.len();

/// The RTK CSV's columns: every column of [`SOLUTION_COLUMNS`] with the same meaning (the
/// position and its σ are the RTK solution's; velocity, clock, DOP and RAIM are the rover's
/// single-point solution's; `fix` is 1 with a position, 0 without), then `fix_quality`
/// (1 fixed, 2 float, 5 single point, 0 none; RTKLIB's Q), `ratio` (ratio-test statistic),
/// and the baseline rover − base in the ENU frame at the base, m.
pub fn rtk_columns() -> [&'static str; N_RTK_COLUMNS] {
    let mut out = [""; N_RTK_COLUMNS];
    out[..SOLUTION_COLUMNS.len()].copy_from_slice(&SOLUTION_COLUMNS);
    out[SOLUTION_COLUMNS.len()..].copy_from_slice(&EXTRA_COLUMNS);
    out
}

/// RTKLIB's solution quality code.
pub fn quality(solution: &Solution) -> u8 {
    match solution {
        Solution::Fixed(_) => 1,
        Solution::Float(_) => 2,
        Solution::Single => 5,
        Solution::None => 0,
    }
}

impl RtkEpoch {
    /// The position written for the epoch (RTK, else the single-point fix) and its ECEF
    /// covariance, if any.
    fn position(&self) -> Option<(Ecef, nalgebra::Matrix3<f64>)> {
        match &self.solution {
            Solution::Fixed(s) | Solution::Float(s) => Some((s.position, s.covariance_ecef_m2)),
            Solution::Single => self.spp.as_ref().map(|f| {
                let c_en = sextant::earth::c_ne(&f.lla).transpose();
                (f.position, c_en * f.covariance_ned_m2 * c_en.transpose())
            }),
            Solution::None => None,
        }
    }

    /// The epoch's CSV row (see [`rtk_columns`]).
    pub fn row(&self) -> [f64; N_RTK_COLUMNS] {
        let spp = EpochSolution {
            time: self.time,
            fix: self.spp.clone(),
            n_measurements: self.n_measurements,
            quality: 1,
        }
        .row()
        .values;
        let mut out = [f64::NAN; N_RTK_COLUMNS];
        out[..spp.len()].copy_from_slice(&spp);
        let n = SOLUTION_COLUMNS.len();
        out[n] = f64::from(quality(&self.solution));
        out[n + 1] = match &self.solution {
            Solution::Fixed(s) | Solution::Float(s) => s.ratio,
            _ => 0.0,
        };
        let Some((p, cov)) = self.position() else {
            out[24] = 0.0;
            return out;
        };
        let Ok(lla) = p.to_lla() else {
            out[24] = 0.0;
            return out;
        };
        out[4] = p.x();
        out[5] = p.y();
        out[6] = p.z();
        out[7] = lla.lat_deg();
        out[8] = lla.lon_deg();
        out[9] = lla.alt_m();
        if let Solution::Fixed(s) | Solution::Float(s) = &self.solution {
            out[14] = s.n_sat as f64;
        }
        let c_ne = sextant::earth::c_ne(&lla);
        let ned = c_ne * cov * c_ne.transpose();
        for k in 0..3 {
            out[20 + k] = ned[(k, k)].max(0.0).sqrt();
        }
        out[24] = 1.0;
        if let Ok(base_lla) = self.base_position.to_lla() {
            let enu = c_enu_e(&base_lla) * (p.vector() - self.base_position.vector());
            out[n + 2] = enu[0];
            out[n + 3] = enu[1];
            out[n + 4] = enu[2];
        }
        out
    }

    /// The epoch's `.pos` record (`None` without a position).
    pub fn pos_record(&self) -> Option<PosRecord> {
        let (p, c) = self.position()?;
        let n_sat = match &self.solution {
            Solution::Fixed(s) | Solution::Float(s) => s.n_sat,
            _ => self.spp.as_ref().map_or(0, |f| f.n_used),
        };
        Some(PosRecord {
            time: self.time,
            position_ecef_m: [p.x(), p.y(), p.z()],
            covariance_ecef_m2: [
                [c[(0, 0)], c[(0, 1)], c[(0, 2)]],
                [c[(1, 0)], c[(1, 1)], c[(1, 2)]],
                [c[(2, 0)], c[(2, 1)], c[(2, 2)]],
            ],
            quality: quality(&self.solution),
            n_sat,
            age_s: 0.0,
            ratio: match &self.solution {
                Solution::Fixed(s) | Solution::Float(s) => s.ratio,
                _ => 0.0,
            },
        })
    }
}
