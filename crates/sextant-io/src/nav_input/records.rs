//! The records the readers produce (the contract of `docs/ins_inputs.md`): IMU samples, GNSS
//! solutions and truth, in library units and one time scale per data set.

use nalgebra::Vector3;

/// One IMU sample's measurement, in the sensor's own frame as recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImuData {
    /// Angular rate and specific force at the time stamp.
    Rates {
        /// Angular rate, rad/s.
        gyr_rad_s: Vector3<f64>,
        /// Specific force f = a − g, m/s².
        acc_m_s2: Vector3<f64>,
    },
    /// Angle and velocity increments over the interval ending at the time stamp.
    Increments {
        /// Δθ, rad.
        dtheta_rad: Vector3<f64>,
        /// Δv (integrated specific force), m/s.
        dv_m_s: Vector3<f64>,
    },
}

/// One IMU sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuRecord {
    /// Time of the sample (end of the interval for increments), s.
    pub t_s: f64,
    /// Rates or increments.
    pub data: ImuData,
    /// Magnetic flux density, µT, sensor frame, if the source has a magnetometer.
    pub mag_ut: Option<Vector3<f64>>,
    /// 1-based source line (of the time column's file for multi-file sources).
    pub line: u64,
}

/// Solution quality of a GNSS fix (RTKLIB's Q codes, used also by the project's GNSS CSV
/// column `fix_quality`: 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GnssQuality {
    /// RTK with fixed ambiguities (code 1).
    Fixed,
    /// RTK with float ambiguities (code 2).
    Float,
    /// SBAS-corrected (code 3).
    Sbas,
    /// Differential code (code 4).
    Dgps,
    /// Single point positioning (code 5).
    Single,
    /// Precise point positioning (code 6).
    Ppp,
    /// Not given by the source (simulators, KF-GINS, code 0 or any other code).
    #[default]
    Unknown,
}

impl GnssQuality {
    /// From RTKLIB's Q code (also `fix_quality` in the GNSS CSV); other codes are `Unknown`.
    pub fn from_code(code: u32) -> Self {
        match code {
            1 => Self::Fixed,
            2 => Self::Float,
            3 => Self::Sbas,
            4 => Self::Dgps,
            5 => Self::Single,
            6 => Self::Ppp,
            _ => Self::Unknown,
        }
    }

    /// The RTKLIB Q code (0 for `Unknown`).
    pub fn code(self) -> u32 {
        match self {
            Self::Fixed => 1,
            Self::Float => 2,
            Self::Sbas => 3,
            Self::Dgps => 4,
            Self::Single => 5,
            Self::Ppp => 6,
            Self::Unknown => 0,
        }
    }
}

/// One GNSS position (and possibly velocity) fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssRecord {
    /// Time of validity, s, in the same time scale as the IMU records of the data set.
    pub t_s: f64,
    /// Geodetic latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
    /// Velocity north, east, down, m/s, if given.
    pub v_ned_m_s: Option<Vector3<f64>>,
    /// 1-σ position uncertainty north, east, down, m, if given.
    pub sigma_ned_m: Option<Vector3<f64>>,
    /// 1-σ velocity uncertainty north, east, down, m/s, if given.
    pub sigma_v_ned_m_s: Option<Vector3<f64>>,
    /// Solution quality.
    pub quality: GnssQuality,
    /// Number of satellites used, if given.
    pub n_sat: Option<u32>,
    /// 1-based source line (of the time column's file for multi-file sources).
    pub line: u64,
}

/// One truth (or reference solution) epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthRecord {
    /// Time, s, in the data set's time scale.
    pub t_s: f64,
    /// Geodetic latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub alt_m: f64,
    /// Velocity north, east, down, m/s.
    pub v_ned_m_s: Vector3<f64>,
    /// Yaw ψ (3-2-1 Euler), degrees.
    pub yaw_deg: f64,
    /// Pitch θ, degrees.
    pub pitch_deg: f64,
    /// Roll φ, degrees.
    pub roll_deg: f64,
    /// 1-based source line (of the time column's file for multi-file sources).
    pub line: u64,
}

/// A streaming source of records: IMU samples, GNSS fixes or truth epochs. Implemented by every
/// reader of this module, so a driver can hold a `Box<dyn RecordSource<Item = ImuRecord>>`.
pub trait RecordSource {
    /// The record type.
    type Item;
    /// The next record in time order, or `None` at the end of the input.
    fn next_record(&mut self) -> Result<Option<Self::Item>, super::NavInputError>;

    /// The rows skipped so far under [`BadRowPolicy::Skip`], for a source that can skip rows
    /// (a sensor CSV); `None` for the others.
    ///
    /// [`BadRowPolicy::Skip`]: crate::sensor_csv::BadRowPolicy::Skip
    fn skipped_rows(&self) -> Option<&crate::sensor_csv::SkippedRows> {
        None
    }
}
