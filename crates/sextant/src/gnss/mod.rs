//! GNSS positioning: time scales, constellations and signals, broadcast ephemerides,
//! atmospheric models, single-point positioning with DOP and RAIM, and DGPS (primer §1.2,
//! §1.5.1–1.5.2, §2.7.3, §3.4).
//!
//! * [`time`]: GPS week/seconds, 1024-week rollover, leap seconds, GST and BDT.
//! * [`signals`]: constellations, satellite names, bands and frequencies, RINEX 3 codes.
//! * [`ephemeris`]: Keplerian broadcast orbits and clocks (GPS, Galileo, BeiDou, QZSS, IRNSS).
//! * [`glonass`]: GLONASS state-vector ephemerides (RK4 integration).
//! * [`atmosphere`]: Klobuchar, ionosphere-free combination, Saastamoinen.
//! * [`dop`]: DOP from line-of-sight geometry.
//! * [`raim`]: chi-square test statistic and threshold.
//! * [`ranging`]: a satellite's corrected pseudorange and range rate for a filter.
//! * `spp` (feature `alloc`): the per-epoch position / clock / velocity solution.
//! * `dgps` (feature `alloc`): base-station pseudorange corrections.
//! * `smoothing` (feature `alloc`): Hatch carrier-smoothing of code.
//! * `rtk` (feature `alloc`): carrier-phase relative positioning with integer ambiguities.
//!
//! Positions are ECEF metres ([`crate::earth::Ecef`]); times are [`time::GpsTime`].

pub mod atmosphere;
#[cfg(feature = "alloc")]
pub mod dgps;
pub mod dop;
pub mod ephemeris;
pub mod error;
pub mod glonass;
pub mod raim;
pub mod ranging;
#[cfg(feature = "alloc")]
pub mod rtk;
pub mod signals;
#[cfg(feature = "alloc")]
pub mod smoothing;
#[cfg(feature = "alloc")]
pub mod spp;
pub mod time;

pub use error::GnssError;
pub use signals::{Constellation, ObsCode, ObsKind, SatId, SPEED_OF_LIGHT_M_S};
pub use time::{CalendarTime, GpsTime, TimeSystem};
