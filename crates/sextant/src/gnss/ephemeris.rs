//! Broadcast Keplerian ephemerides of GPS, Galileo, BeiDou, QZSS and IRNSS: satellite position,
//! velocity and clock (IS-GPS-200 §20.3.3.4.3 Table 20-IV and §20.3.3.3.3.1; Galileo OS-SIS-ICD
//! §5.1.1; BDS-SIS-ICD §5.2.4 including the GEO rotation), the relativistic clock correction and
//! the group delays (TGD / BGD).
//!
//! Times are [`GpsTime`]s; a reader converts Galileo and BeiDou epochs into GPS time, so
//! `t − toe` is the same in every scale. The BeiDou right ascension term `Ω_e·toe` uses the toe in
//! BDT seconds of week, as the ICD defines it.

use nalgebra::Vector3;

use super::glonass::GlonassEphemeris;
use super::signals::{Constellation, SatId, SPEED_OF_LIGHT_M_S};
use super::time::GpsTime;
use crate::earth::Ecef;
use crate::math::{abs, atan2, sin, sin_cos, sqrt};

/// Gravitational constant μ (m³/s²) and Earth rotation rate Ω_e (rad/s) a system's broadcast
/// orbit is defined with.
pub fn orbit_constants(system: Constellation) -> (f64, f64) {
    match system {
        Constellation::Galileo => (3.986_004_418e14, 7.292_115_146_7e-5),
        Constellation::Beidou => (3.986_004_418e14, 7.292_115e-5),
        Constellation::Glonass => (
            super::glonass::GM_PZ90_M3_S2,
            super::glonass::OMEGA_E_PZ90_RAD_S,
        ),
        _ => (3.986_005e14, 7.292_115_146_7e-5),
    }
}

/// Nominal GPS user range accuracies (m) of URA indices 0–14 (IS-GPS-200 §20.3.3.3.1.3); a
/// RINEX "SV accuracy" in metres is rounded up to one of these.
pub const URA_NOMINAL_M: [f64; 15] = [
    2.4, 3.4, 4.85, 6.85, 9.65, 13.65, 24.0, 48.0, 96.0, 192.0, 384.0, 768.0, 1536.0, 3072.0,
    6144.0,
];

/// One broadcast ephemeris (clock and Keplerian orbit) of a GPS, Galileo, BeiDou, QZSS or IRNSS
/// satellite, in SI units (angles in rad, as RINEX writes them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerEphemeris {
    /// The satellite.
    pub sat: SatId,
    /// Clock reference time.
    pub toc: GpsTime,
    /// Ephemeris reference time.
    pub toe: GpsTime,
    /// Clock bias a_f0, s.
    pub af0_s: f64,
    /// Clock drift a_f1, s/s.
    pub af1_s_s: f64,
    /// Clock drift rate a_f2, s/s².
    pub af2_s_s2: f64,
    /// Issue of data (GPS IODE, Galileo IODnav, BeiDou AODE).
    pub iode: u32,
    /// Sine harmonic correction to the orbit radius, m.
    pub crs_m: f64,
    /// Mean motion difference, rad/s.
    pub delta_n_rad_s: f64,
    /// Mean anomaly at toe, rad.
    pub m0_rad: f64,
    /// Cosine harmonic correction to the argument of latitude, rad.
    pub cuc_rad: f64,
    /// Eccentricity.
    pub e: f64,
    /// Sine harmonic correction to the argument of latitude, rad.
    pub cus_rad: f64,
    /// Square root of the semi-major axis, √m.
    pub sqrt_a: f64,
    /// Cosine harmonic correction to the inclination, rad.
    pub cic_rad: f64,
    /// Longitude of the ascending node at the weekly epoch, rad.
    pub omega0_rad: f64,
    /// Sine harmonic correction to the inclination, rad.
    pub cis_rad: f64,
    /// Inclination at toe, rad.
    pub i0_rad: f64,
    /// Cosine harmonic correction to the orbit radius, m.
    pub crc_m: f64,
    /// Argument of perigee, rad.
    pub omega_rad: f64,
    /// Rate of right ascension, rad/s.
    pub omega_dot_rad_s: f64,
    /// Rate of inclination, rad/s.
    pub idot_rad_s: f64,
    /// Group delays, s: GPS/QZSS/IRNSS `[TGD, 0]`, Galileo `[BGD E5a/E1, BGD E5b/E1]`, BeiDou
    /// `[TGD1 (B1I/B3I), TGD2 (B2I/B3I)]`.
    pub tgd_s: [f64; 2],
    /// Broadcast accuracy (URA / SISA), m.
    pub accuracy_m: f64,
    /// Health word as broadcast (0 = healthy).
    pub health: u32,
    /// Galileo data sources (bit 0 I/NAV E1-B, bit 1 F/NAV E5a, bit 2 I/NAV E5b, bit 8/9 clock
    /// for E5a/E5b); 0 for other systems.
    pub data_source: u32,
}

/// Position, velocity and clock of a satellite at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatState {
    /// Position in ECEF (the Earth-fixed frame at the instant itself), m.
    pub pos: Ecef,
    /// Velocity in ECEF, m/s.
    pub vel_ecef_m_s: Vector3<f64>,
    /// Clock offset including the relativistic correction, s (not including group delay).
    pub clock_s: f64,
    /// Clock drift, s/s.
    pub clock_drift_s_s: f64,
    /// Variance of the signal-in-space range error (broadcast accuracy²), m².
    pub variance_m2: f64,
}

impl KeplerEphemeris {
    /// The broadcast clock polynomial a_f0 + a_f1·Δt + a_f2·Δt² at `t` (no relativistic term).
    pub fn clock_polynomial_s(&self, t: &GpsTime) -> f64 {
        let dt = t.diff(&self.toc);
        self.af0_s + dt * (self.af1_s_s + dt * self.af2_s_s2)
    }

    /// Time of ephemeris in the system's own seconds of week (BDT for BeiDou).
    fn toe_system_sow(&self) -> f64 {
        match self.sat.system {
            Constellation::Beidou => self.toe.to_bdt().1,
            _ => self.toe.sow(),
        }
    }

    /// Eccentric anomaly at `tk` seconds from toe (Kepler's equation by Newton iteration).
    fn eccentric_anomaly(&self, tk: f64, mu: f64) -> f64 {
        let a = self.sqrt_a * self.sqrt_a;
        let n = sqrt(mu / (a * a * a)) + self.delta_n_rad_s;
        let m = self.m0_rad + n * tk;
        let mut ecc = m;
        for _ in 0..30 {
            let (s, c) = sin_cos(ecc);
            let step = (ecc - self.e * s - m) / (1.0 - self.e * c);
            ecc -= step;
            if abs(step) < 1e-14 {
                break;
            }
        }
        ecc
    }

    /// Eccentric anomaly at `t` (shared by [`Self::position_at`] and [`Self::clock_at`]).
    fn eccentric_anomaly_at(&self, t: &GpsTime) -> f64 {
        let (mu, _) = orbit_constants(self.sat.system);
        self.eccentric_anomaly(t.diff(&self.toe), mu)
    }

    /// Satellite ECEF position at `t` (IS-GPS-200 Table 20-IV; BeiDou GEO per BDS-SIS-ICD).
    pub fn position(&self, t: &GpsTime) -> Ecef {
        self.position_at(t, self.eccentric_anomaly_at(t))
    }

    /// [`Self::position`] with the eccentric anomaly `ecc` at `t` already solved.
    fn position_at(&self, t: &GpsTime, ecc: f64) -> Ecef {
        let (_, omega_e) = orbit_constants(self.sat.system);
        let tk = t.diff(&self.toe);
        let a = self.sqrt_a * self.sqrt_a;
        let (sin_e, cos_e) = sin_cos(ecc);
        let nu = atan2(sqrt(1.0 - self.e * self.e) * sin_e, cos_e - self.e);
        let phi = nu + self.omega_rad;
        let (s2, c2) = sin_cos(2.0 * phi);
        let u = phi + self.cus_rad * s2 + self.cuc_rad * c2;
        let r = a * (1.0 - self.e * cos_e) + self.crs_m * s2 + self.crc_m * c2;
        let i = self.i0_rad + self.idot_rad_s * tk + self.cis_rad * s2 + self.cic_rad * c2;
        let (su, cu) = sin_cos(u);
        let (xp, yp) = (r * cu, r * su);
        let (si, ci) = sin_cos(i);
        if self.sat.is_beidou_geo() {
            let big_omega =
                self.omega0_rad + self.omega_dot_rad_s * tk - omega_e * self.toe_system_sow();
            let (so, co) = sin_cos(big_omega);
            let xg = xp * co - yp * ci * so;
            let yg = xp * so + yp * ci * co;
            let zg = yp * si;
            // Rotate by R_X(−5°) then R_Z(Ω_e·tk).
            let (sf, cf) = sin_cos(-5.0_f64.to_radians());
            let y1 = cf * yg + sf * zg;
            let z1 = -sf * yg + cf * zg;
            let (st, ct) = sin_cos(omega_e * tk);
            Ecef::new(ct * xg + st * y1, -st * xg + ct * y1, z1)
        } else {
            let big_omega = self.omega0_rad + (self.omega_dot_rad_s - omega_e) * tk
                - omega_e * self.toe_system_sow();
            let (so, co) = sin_cos(big_omega);
            Ecef::new(xp * co - yp * ci * so, xp * so + yp * ci * co, yp * si)
        }
    }

    /// Satellite clock offset at `t` including the relativistic correction
    /// Δt_r = F·e·√A·sin E with F = −2√μ/c² (IS-GPS-200 §20.3.3.3.3.1).
    pub fn clock_s(&self, t: &GpsTime) -> f64 {
        self.clock_at(t, self.eccentric_anomaly_at(t))
    }

    /// [`Self::clock_s`] with the eccentric anomaly `ecc` at `t` already solved.
    fn clock_at(&self, t: &GpsTime, ecc: f64) -> f64 {
        let (mu, _) = orbit_constants(self.sat.system);
        let f = -2.0 * sqrt(mu) / (SPEED_OF_LIGHT_M_S * SPEED_OF_LIGHT_M_S);
        self.clock_polynomial_s(t) + f * self.e * self.sqrt_a * sin(ecc)
    }

    /// Position, velocity (central difference of the position over ±5 ms, error < 1 mm/s), clock
    /// and clock drift at `t`.
    pub fn state(&self, t: &GpsTime) -> SatState {
        const H: f64 = 5e-3;
        // Position and clock at each instant from one solution of Kepler's equation.
        let at = |t: &GpsTime| {
            let ecc = self.eccentric_anomaly_at(t);
            (self.position_at(t, ecc), self.clock_at(t, ecc))
        };
        let (before, after) = (at(&t.add_seconds(-H)), at(&t.add_seconds(H)));
        let (pos, clock_s) = at(t);
        SatState {
            pos,
            vel_ecef_m_s: (after.0.vector() - before.0.vector()) / (2.0 * H),
            clock_s,
            clock_drift_s_s: (after.1 - before.1) / (2.0 * H),
            variance_m2: self.range_accuracy_m() * self.range_accuracy_m(),
        }
    }

    /// Broadcast range accuracy (m): GPS/QZSS/IRNSS SV accuracy rounded up to its nominal URA
    /// value; Galileo SISA and BeiDou accuracy as given (a missing or unknown value counts as
    /// 6144 m).
    pub fn range_accuracy_m(&self) -> f64 {
        let a = self.accuracy_m;
        if !(a.is_finite() && a >= 0.0) {
            return 6144.0;
        }
        match self.sat.system {
            Constellation::Gps | Constellation::Qzss | Constellation::Irnss => URA_NOMINAL_M
                .iter()
                .copied()
                .find(|&u| u >= a)
                .unwrap_or(6144.0),
            _ => a.max(0.01),
        }
    }

    /// Whether the Galileo record is an I/NAV one (E1-B or E5b data source).
    pub fn is_galileo_inav(&self) -> bool {
        self.data_source & 0b101 != 0
    }

    /// Group delay (s) to subtract (times c) from a single-frequency pseudorange on `band`:
    /// GPS/QZSS/IRNSS (f_L1/f)²·TGD; Galileo E1 BGD (E5a/E1 for F/NAV, E5b/E1 for I/NAV), E5a/E5b
    /// scaled by (f_E1/f)²; BeiDou B1I TGD1, B2I TGD2, B3I 0. `None` if the band's group delay is
    /// not broadcast in this record.
    pub fn group_delay_s(&self, band: u8) -> Option<f64> {
        let system = self.sat.system;
        let f1 = system.band_frequency_hz(1, None)?;
        let ratio = |b: u8| {
            system
                .band_frequency_hz(b, None)
                .map(|f| (f1 / f) * (f1 / f))
        };
        match system {
            Constellation::Gps | Constellation::Qzss | Constellation::Irnss => {
                Some(ratio(band)? * self.tgd_s[0])
            }
            Constellation::Galileo => match band {
                1 if self.is_galileo_inav() => Some(self.tgd_s[1]),
                1 => Some(self.tgd_s[0]),
                5 => Some(ratio(5)? * self.tgd_s[0]),
                7 => Some(ratio(7)? * self.tgd_s[1]),
                _ => None,
            },
            Constellation::Beidou => match band {
                2 => Some(self.tgd_s[0]),
                7 => Some(self.tgd_s[1]),
                6 => Some(0.0),
                _ => None,
            },
            _ => None,
        }
    }

    /// Longest |t − toe| for which the record is used (s): GPS/QZSS/IRNSS 2 h, Galileo 4 h,
    /// BeiDou 6 h (the fit intervals these systems' ephemerides are broadcast for, plus margin).
    pub fn max_age_s(&self) -> f64 {
        match self.sat.system {
            Constellation::Galileo => 14_400.0,
            Constellation::Beidou => 21_600.0,
            _ => 7_200.0,
        }
    }
}

/// Signal transmission time and satellite state for a pseudorange received at `t_rx`
/// (receiver time): t_tx = t_rx − P/c − Δt_sv, with Δt_sv from the clock polynomial (two
/// fixed-point iterations), then the full state at t_tx.
pub fn transmit_state(eph: &Ephemeris, t_rx: &GpsTime, pseudorange_m: f64) -> (GpsTime, SatState) {
    let t_sv = t_rx.add_seconds(-pseudorange_m / SPEED_OF_LIGHT_M_S);
    let mut t = t_sv;
    for _ in 0..2 {
        t = t_sv.add_seconds(-eph.clock_polynomial_s(&t));
    }
    (t, eph.state(&t))
}

/// Geometric range (m) from receiver `rx` to satellite `sat_pos` (the satellite position in the
/// ECEF frame of its transmission time), with the Earth-rotation (Sagnac) correction
/// Ω_e·(x_s·y_r − y_s·x_r)/c, and the receiver-to-satellite unit vector (ECEF).
pub fn geometric_range(sat_pos: &Ecef, rx: &Ecef, omega_e: f64) -> (f64, Vector3<f64>) {
    let d = sat_pos.vector() - rx.vector();
    let r = d.norm();
    let sagnac = omega_e * (sat_pos.x() * rx.y() - sat_pos.y() * rx.x()) / SPEED_OF_LIGHT_M_S;
    (r + sagnac, d / r)
}

/// A broadcast ephemeris of any supported system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ephemeris {
    /// GPS, Galileo, BeiDou, QZSS or IRNSS Keplerian elements.
    Kepler(KeplerEphemeris),
    /// GLONASS state vector.
    Glonass(GlonassEphemeris),
}

impl From<KeplerEphemeris> for Ephemeris {
    fn from(e: KeplerEphemeris) -> Self {
        Self::Kepler(e)
    }
}

impl From<GlonassEphemeris> for Ephemeris {
    fn from(e: GlonassEphemeris) -> Self {
        Self::Glonass(e)
    }
}

impl Ephemeris {
    /// The satellite.
    pub fn sat(&self) -> SatId {
        match self {
            Self::Kepler(e) => e.sat,
            Self::Glonass(e) => e.sat,
        }
    }

    /// Reference time (toe, or GLONASS t_b).
    pub fn toe(&self) -> GpsTime {
        match self {
            Self::Kepler(e) => e.toe,
            Self::Glonass(e) => e.toe,
        }
    }

    /// Health word 0 and a plausible orbit.
    pub fn is_healthy(&self) -> bool {
        match self {
            Self::Kepler(e) => e.health == 0 && e.sqrt_a > 1000.0,
            Self::Glonass(e) => e.health == 0 && e.pos_m.norm() > 1e7,
        }
    }

    /// Longest |t − toe| for which the record is used, s (GLONASS 30 min).
    pub fn max_age_s(&self) -> f64 {
        match self {
            Self::Kepler(e) => e.max_age_s(),
            Self::Glonass(_) => 1_800.0,
        }
    }

    /// Clock offset without the relativistic term (used to find the transmission time).
    pub fn clock_polynomial_s(&self, t: &GpsTime) -> f64 {
        match self {
            Self::Kepler(e) => e.clock_polynomial_s(t),
            Self::Glonass(e) => e.clock_s(t),
        }
    }

    /// Position, velocity and clock at `t`.
    pub fn state(&self, t: &GpsTime) -> SatState {
        match self {
            Self::Kepler(e) => e.state(t),
            Self::Glonass(e) => e.state(t),
        }
    }

    /// Group delay for a single-frequency pseudorange on `band` (GLONASS: 0 on G1/G2, its
    /// inter-frequency biases are left to the GLONASS clock state).
    pub fn group_delay_s(&self, band: u8) -> Option<f64> {
        match self {
            Self::Kepler(e) => e.group_delay_s(band),
            Self::Glonass(_) => matches!(band, 1..=3).then_some(0.0),
        }
    }

    /// Whether the record is a Galileo I/NAV one.
    #[cfg(feature = "alloc")]
    fn is_galileo_inav(&self) -> bool {
        matches!(self, Self::Kepler(e) if e.is_galileo_inav())
    }

    /// Identity for de-duplication: toe plus issue of data and data source.
    #[cfg(feature = "alloc")]
    fn same_record(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::Kepler(a), Self::Kepler(b)) => {
                a.toe == b.toe && a.iode == b.iode && a.data_source == b.data_source
            }
            (Self::Glonass(a), Self::Glonass(b)) => a.toe == b.toe,
            _ => false,
        }
    }
}

#[cfg(feature = "alloc")]
pub use store::EphemerisStore;

#[cfg(feature = "alloc")]
mod store {
    use alloc::collections::BTreeMap;
    use alloc::vec::Vec;

    use super::super::error::GnssError;
    use super::super::signals::{Constellation, SatId};
    use super::super::time::GpsTime;
    use super::Ephemeris;
    use crate::math::abs;

    /// All broadcast ephemerides read, per satellite, with selection by age and health.
    #[derive(Debug, Clone, Default)]
    pub struct EphemerisStore {
        by_sat: BTreeMap<SatId, Vec<Ephemeris>>,
    }

    impl EphemerisStore {
        /// An empty store.
        pub fn new() -> Self {
            Self::default()
        }

        /// Adds a record (a duplicate of an existing toe/IODE replaces it).
        pub fn insert(&mut self, eph: impl Into<Ephemeris>) {
            let eph = eph.into();
            let list = self.by_sat.entry(eph.sat()).or_default();
            if let Some(old) = list.iter_mut().find(|e| e.same_record(&eph)) {
                *old = eph;
            } else {
                list.push(eph);
            }
        }

        /// Number of records.
        pub fn len(&self) -> usize {
            self.by_sat.values().map(Vec::len).sum()
        }

        /// Whether the store is empty.
        pub fn is_empty(&self) -> bool {
            self.by_sat.is_empty()
        }

        /// Earliest and latest toe in the store.
        pub fn toe_span(&self) -> Option<(GpsTime, GpsTime)> {
            let mut it = self.by_sat.values().flatten().map(Ephemeris::toe);
            let first = it.next()?;
            Some(it.fold((first, first), |(lo, hi), t| {
                (
                    if t.diff(&lo) < 0.0 { t } else { lo },
                    if t.diff(&hi) > 0.0 { t } else { hi },
                )
            }))
        }

        /// The record for `sat` to use at `t`: healthy, |t − toe| within
        /// [`Ephemeris::max_age_s`], nearest toe (the later one on a tie); Galileo I/NAV
        /// records are preferred to F/NAV ones. Errors with [`GnssError::NoEphemeris`].
        ///
        /// Galileo records count only from their toe on (age of data ≥ 0): a Galileo batch's
        /// t0e opens its validity interval and the batch is broadcast after it (the RINEX
        /// transmission times follow t0e by minutes), so a record with a later toe had not
        /// been sent at `t` and would be used before its fit interval. GPS toe is the
        /// middle of the fit interval (IS-GPS-200 §20.3.4.5), so the nearest toe is used.
        pub fn select(&self, sat: SatId, t: &GpsTime) -> Result<&Ephemeris, GnssError> {
            let list = self
                .by_sat
                .get(&sat)
                .ok_or(GnssError::NoEphemeris { sat })?;
            let usable = |e: &&Ephemeris| {
                let age_s = t.diff(&e.toe());
                e.is_healthy()
                    && abs(age_s) <= e.max_age_s()
                    && (sat.system != Constellation::Galileo || age_s >= 0.0)
            };
            let best = |inav_only: bool| {
                list.iter()
                    .filter(usable)
                    .filter(|e| !inav_only || e.is_galileo_inav())
                    .min_by(|a, b| {
                        let (da, db) = (abs(t.diff(&a.toe())), abs(t.diff(&b.toe())));
                        da.total_cmp(&db)
                            .then_with(|| b.toe().diff(&a.toe()).total_cmp(&0.0))
                    })
            };
            let chosen = if sat.system == Constellation::Galileo {
                best(true).or_else(|| best(false))
            } else {
                best(false)
            };
            chosen.ok_or(GnssError::NoEphemeris { sat })
        }
    }
}
