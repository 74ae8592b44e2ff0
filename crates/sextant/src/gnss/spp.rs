//! Single-point positioning: iterative weighted least squares (primer eq. 2.41, through
//! [`crate::estimate::gauss_newton`]) for position, receiver clock and one inter-system clock
//! bias per extra constellation; velocity and clock drift from Doppler (linear weighted least
//! squares); DOP (primer Table 3.4); RAIM fault detection and exclusion ([`super::raim`]).
//!
//! Measurement model for satellite s of constellation k:
//! P̃ + c·Δt_sv − c·T_GD = ρ(r) + c·δt_r + b_k + I_s + T_s + ε, with ρ the Sagnac-corrected
//! geometric range to the satellite at its transmission time, I the Klobuchar delay scaled by
//! (f_L1/f)², T the Saastamoinen delay. Weights: σ² = (a² + b²/sin E) (×9 for the
//! ionosphere-free combination) + σ_URA² + (0.5·I)² + (0.3 m/(sin E + 0.1))² + (0.3 m)², the
//! error model of the RTKLIB manual (eq. E.6.24–E.6.26) so that solutions compare epoch by
//! epoch. The satellite set and weights are re-evaluated at each outer pass: pass 1 from the
//! initial guess without atmosphere or mask, then passes at the previous solution until the
//! set no longer changes.

use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::atmosphere::{klobuchar_delay_m, saastamoinen_delay_m, KlobucharParams};
use super::dop::{dop, Dop};
use super::ephemeris::{geometric_range, orbit_constants, transmit_state, EphemerisStore};
use super::error::GnssError;
use super::raim::chi_square_threshold;
use super::ranging::SatelliteRange;
use super::signals::{Constellation, SatId, SPEED_OF_LIGHT_M_S};
use super::time::GpsTime;
use crate::earth::{c_ne, Ecef, Lla};
use crate::estimate::{gauss_newton, weighted_ls, FnModel, GaussNewtonOptions, Weighting};
use crate::math::{asin, atan2, sin, sqrt};

/// Which signal a pseudorange is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SignalKind {
    /// A single-frequency pseudorange on RINEX band `band`: the broadcast group delay of that
    /// band is applied and the ionosphere model scaled to its frequency.
    Single {
        /// RINEX band digit (1 = L1/E1, 2 = L2 or BeiDou B1I, …).
        band: u8,
    },
    /// A dual-frequency ionosphere-free combination of bands `band1` (whose frequency is the
    /// measurement's) and `band2`: the same combination of the two bands' broadcast group
    /// delays is applied (zero for GPS L1/L2 and Galileo F/NAV E1/E5a; BeiDou B1I/B3I keeps
    /// f₁²·TGD1/(f₁² − f₃²)); no ionosphere model.
    IonoFree {
        /// First band (RINEX digit).
        band1: u8,
        /// Second band.
        band2: u8,
        /// Carrier frequency of the second band, Hz.
        frequency2_hz: f64,
    },
}

/// One satellite's measurements at an epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// The satellite.
    pub sat: SatId,
    /// Pseudorange, m (plus any differential correction, see [`super::dgps`]).
    pub pseudorange_m: f64,
    /// Which signal the pseudorange is.
    pub signal: SignalKind,
    /// Carrier frequency of the pseudorange (Hz): scales the ionosphere, converts Doppler.
    pub frequency_hz: f64,
    /// Doppler on the same carrier, Hz (positive when the satellite approaches), if measured.
    pub doppler_hz: Option<f64>,
    /// Carrier phase on the same carrier, cycles, if measured (used by carrier smoothing,
    /// [`super::smoothing`]; the solver ignores it).
    pub phase_cycles: Option<f64>,
    /// Loss of lock on the carrier since the previous epoch (RINEX LLI bit 0).
    pub loss_of_lock: bool,
}

/// The ionosphere model applied to single-frequency pseudoranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IonoModel {
    /// No correction.
    Off,
    /// Broadcast Klobuchar coefficients.
    Klobuchar(KlobucharParams),
}

/// RAIM settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaimOptions {
    /// False-alarm probability of the chi-square test.
    pub p_false_alarm: f64,
    /// Most satellites excluded per epoch.
    pub max_exclusions: usize,
}

impl Default for RaimOptions {
    /// P_fa = 10⁻³ (RTKLIB's residual test level), at most 2 exclusions.
    fn default() -> Self {
        Self {
            p_false_alarm: 1e-3,
            max_exclusions: 2,
        }
    }
}

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SppOptions {
    /// Satellites below this elevation are not used, rad.
    pub elevation_mask_rad: f64,
    /// Ionosphere model for single-frequency pseudoranges.
    pub iono: IonoModel,
    /// Apply the Saastamoinen troposphere.
    pub troposphere: bool,
    /// Elevation-independent code noise a, m (σ² = a² + b²/sin E).
    pub code_sigma_a_m: f64,
    /// Elevation-dependent code noise b, m.
    pub code_sigma_b_m: f64,
    /// Differenced (DGPS-corrected) pseudoranges: σ² = 2·(a² + b²/sin E) only (broadcast
    /// orbit, clock and atmosphere errors cancel).
    pub differential: bool,
    /// RAIM fault detection and exclusion, or `None` to skip the test.
    pub raim: Option<RaimOptions>,
    /// Solutions with a larger GDOP are rejected.
    pub max_gdop: f64,
}

impl Default for SppOptions {
    /// 15° mask, no ionosphere, troposphere on, a = b = 0.3 m, RAIM on, GDOP ≤ 30.
    fn default() -> Self {
        Self {
            elevation_mask_rad: 15f64.to_radians(),
            iono: IonoModel::Off,
            troposphere: true,
            code_sigma_a_m: 0.3,
            code_sigma_b_m: 0.3,
            differential: false,
            raim: Some(RaimOptions::default()),
            max_gdop: 30.0,
        }
    }
}

/// Why a satellite was or was not used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SatStatus {
    /// In the solution.
    Used,
    /// No healthy ephemeris within its validity.
    NoEphemeris,
    /// No broadcast group delay for the signal's band.
    NoGroupDelay,
    /// Below the elevation mask.
    BelowMask,
    /// Excluded by RAIM.
    ExcludedByRaim,
    /// Non-finite or non-positive pseudorange.
    BadMeasurement,
}

/// One satellite's outcome at an epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatReport {
    /// The satellite.
    pub sat: SatId,
    /// What happened to it.
    pub status: SatStatus,
    /// Azimuth at the solution, rad (NaN if not computed).
    pub azimuth_rad: f64,
    /// Elevation at the solution, rad (NaN if not computed).
    pub elevation_rad: f64,
    /// Post-fit pseudorange residual, m (NaN if not computed).
    pub residual_m: f64,
}

/// The RAIM outcome of an epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct RaimReport {
    /// Weighted sum of squared residuals rᵀR⁻¹r of the final solution.
    pub statistic: f64,
    /// Degrees of freedom (used satellites − unknowns).
    pub dof: usize,
    /// Chi-square threshold (NaN when dof = 0 or RAIM is off).
    pub threshold: f64,
    /// Satellites excluded.
    pub excluded: Vec<SatId>,
    /// Whether the final solution passes the test (`None`: not testable or RAIM off).
    pub passed: Option<bool>,
}

/// A position fix.
#[derive(Debug, Clone, PartialEq)]
pub struct SppSolution {
    /// Receiver time of the epoch.
    pub time: GpsTime,
    /// Antenna position, ECEF.
    pub position: Ecef,
    /// Antenna position, geodetic.
    pub lla: Lla,
    /// Receiver clock offset × c in the reference constellation's time, m.
    pub clock_bias_m: f64,
    /// The constellation the clock refers to (the first of G, R, E, C, J, I, S present).
    pub reference_system: Constellation,
    /// Inter-system biases (clock of the system − reference clock) × c, m.
    pub system_biases_m: Vec<(Constellation, f64)>,
    /// Position covariance in NED, m².
    pub covariance_ned_m2: Matrix3<f64>,
    /// 1-σ of the clock bias, m.
    pub clock_sigma_m: f64,
    /// DOP of the satellites used.
    pub dop: Dop,
    /// Satellites used.
    pub n_used: usize,
    /// Every satellite's outcome.
    pub satellites: Vec<SatReport>,
    /// RAIM outcome.
    pub raim: RaimReport,
    /// Velocity from Doppler in NED, m/s, when at least four used satellites have Doppler.
    pub velocity_ned_m_s: Option<Vector3<f64>>,
    /// Receiver clock drift × c from Doppler, m/s.
    pub clock_drift_m_s: Option<f64>,
}

/// A measurement turned into a model-ready pseudorange: satellite state at transmission time
/// and all satellite-side corrections applied.
#[derive(Debug, Clone, Copy)]
struct Prepared {
    index: usize,
    sat: SatId,
    /// P̃ + c·Δt_sv − c·T_GD, m.
    y_m: f64,
    sat_pos: Ecef,
    sat_vel: Vector3<f64>,
    sat_clock_drift_s_s: f64,
    var_eph_m2: f64,
    omega_e: f64,
    /// (f_L1/f)² for the ionosphere, 0 for ionosphere-free.
    iono_scale: f64,
    frequency_hz: f64,
    doppler_hz: Option<f64>,
}

fn prepare(
    t: &GpsTime,
    measurements: &[Measurement],
    eph: &EphemerisStore,
    reports: &mut [SatReport],
) -> Vec<Prepared> {
    let mut out = Vec::with_capacity(measurements.len());
    for (index, m) in measurements.iter().enumerate() {
        if !(m.pseudorange_m.is_finite() && m.pseudorange_m > 1e6 && m.frequency_hz > 0.0) {
            reports[index].status = SatStatus::BadMeasurement;
            continue;
        }
        let Ok(e) = eph.select(m.sat, t) else {
            reports[index].status = SatStatus::NoEphemeris;
            continue;
        };
        let (tgd, iono_scale) = match m.signal {
            SignalKind::Single { band } => match e.group_delay_s(band) {
                Some(tgd) => {
                    let f1 = 1_575.42e6;
                    (tgd, (f1 / m.frequency_hz) * (f1 / m.frequency_hz))
                }
                None => {
                    reports[index].status = SatStatus::NoGroupDelay;
                    continue;
                }
            },
            SignalKind::IonoFree {
                band1,
                band2,
                frequency2_hz,
            } => match (e.group_delay_s(band1), e.group_delay_s(band2)) {
                (Some(g1), Some(g2)) => {
                    let (a, b) = (
                        m.frequency_hz * m.frequency_hz,
                        frequency2_hz * frequency2_hz,
                    );
                    ((a * g1 - b * g2) / (a - b), 0.0)
                }
                _ => {
                    reports[index].status = SatStatus::NoGroupDelay;
                    continue;
                }
            },
        };
        let (_, state) = transmit_state(e, t, m.pseudorange_m);
        let (_, omega_e) = orbit_constants(m.sat.system);
        out.push(Prepared {
            index,
            sat: m.sat,
            y_m: m.pseudorange_m + SPEED_OF_LIGHT_M_S * (state.clock_s - tgd),
            sat_pos: state.pos,
            sat_vel: state.vel_ecef_m_s,
            sat_clock_drift_s_s: state.clock_drift_s_s,
            var_eph_m2: state.variance_m2,
            omega_e,
            iono_scale,
            frequency_hz: m.frequency_hz,
            doppler_hz: m.doppler_hz,
        });
    }
    out
}

/// Azimuth and elevation (rad) of `sat` seen from `rx` (at `rx_lla`).
fn az_el(rx: &Ecef, rx_lla: &Lla, sat: &Ecef) -> (f64, f64) {
    let d = sat.vector() - rx.vector();
    let ned = c_ne(rx_lla) * (d / d.norm());
    let az = atan2(ned[1], ned[0]);
    let az = if az < 0.0 {
        az + 2.0 * core::f64::consts::PI
    } else {
        az
    };
    (az, asin(-ned[2]))
}

/// A weighted least-squares fit: state, covariance, residuals and rᵀR⁻¹r.
struct Fit {
    x: DVector<f64>,
    p: DMatrix<f64>,
    residual: DVector<f64>,
    cost: f64,
}

/// One outer pass's outcome: state layout, satellites used, their variances, the fit.
type Pass = (Vec<Constellation>, Vec<usize>, Vec<f64>, Fit);

/// The per-epoch problem: prepared satellites and the state layout.
struct Problem<'a> {
    t: &'a GpsTime,
    sats: &'a [Prepared],
    options: &'a SppOptions,
    /// Constellations in state order; the first is the clock reference.
    systems: Vec<Constellation>,
}

/// Atmospheric delays of satellite `p` seen from `x` (zero when `x` has no valid geodetic
/// position, e.g. the Earth's centre at the first iteration).
fn atmosphere_m(
    p: &Prepared,
    x: &Ecef,
    lla: Option<&Lla>,
    t: &GpsTime,
    o: &SppOptions,
) -> (f64, f64) {
    let Some(lla) = lla else { return (0.0, 0.0) };
    let (az, el) = az_el(x, lla, &p.sat_pos);
    let iono = match o.iono {
        IonoModel::Klobuchar(k) if p.iono_scale > 0.0 => {
            p.iono_scale * klobuchar_delay_m(&k, lla, az, el, t.sow())
        }
        _ => 0.0,
    };
    let tropo = if o.troposphere {
        saastamoinen_delay_m(lla, el)
    } else {
        0.0
    };
    (iono, tropo)
}

/// A geodetic position for `x` if it is a plausible receiver position (within 1000 km of the
/// ellipsoid surface), used to switch the atmosphere on after the first pass.
fn plausible_lla(x: &Ecef) -> Option<Lla> {
    let lla = x.to_lla().ok()?;
    (lla.alt_m().abs() < 1e6).then_some(lla)
}

impl Problem<'_> {
    fn unknowns(&self) -> usize {
        3 + self.systems.len()
    }

    fn clock_column(&self, system: Constellation) -> Option<usize> {
        self.systems
            .iter()
            .position(|s| *s == system)
            .map(|i| 3 + i)
    }

    /// Solves with the satellites `used` (indices into `sats`), atmosphere switched on when
    /// `with_atmosphere`, variances `var` (one per used satellite), from `x0`.
    fn solve(
        &self,
        used: &[usize],
        var: &[f64],
        with_atmosphere: bool,
        x0: &DVector<f64>,
    ) -> Result<Fit, GnssError> {
        let n = used.len();
        let nx = self.unknowns();
        let predict = |x: &DVector<f64>| {
            let rx = Ecef::new(x[0], x[1], x[2]);
            let lla = if with_atmosphere {
                plausible_lla(&rx)
            } else {
                None
            };
            DVector::from_iterator(
                n,
                used.iter().map(|&i| {
                    let p = &self.sats[i];
                    let (rho, _) = geometric_range(&p.sat_pos, &rx, p.omega_e);
                    let (iono, tropo) = atmosphere_m(p, &rx, lla.as_ref(), self.t, self.options);
                    let clock = x[3]
                        + self
                            .clock_column(p.sat.system)
                            .filter(|&c| c > 3)
                            .map_or(0.0, |c| x[c]);
                    rho + clock + iono + tropo
                }),
            )
        };
        let jacobian = |x: &DVector<f64>| {
            let rx = Ecef::new(x[0], x[1], x[2]);
            let mut h = DMatrix::zeros(n, nx);
            for (row, &i) in used.iter().enumerate() {
                let p = &self.sats[i];
                let (_, e) = geometric_range(&p.sat_pos, &rx, p.omega_e);
                for k in 0..3 {
                    h[(row, k)] = -e[k];
                }
                h[(row, 3)] = 1.0;
                if let Some(c) = self.clock_column(p.sat.system).filter(|&c| c > 3) {
                    h[(row, c)] = 1.0;
                }
            }
            h
        };
        let y = DVector::from_iterator(n, used.iter().map(|&i| self.sats[i].y_m));
        let r = DMatrix::from_diagonal(&DVector::from_column_slice(var));
        let options = GaussNewtonOptions {
            step_tolerance: 1e-4,
            relative_step_tolerance: 0.0,
            max_iterations: 20,
            ..GaussNewtonOptions::default()
        };
        let model = FnModel {
            h: predict,
            jacobian,
        };
        let sol = gauss_newton(&model, &y, x0, Weighting::Covariance(&r), &options)?;
        Ok(Fit {
            x: sol.x,
            p: sol.p,
            residual: sol.residual,
            cost: sol.cost,
        })
    }
}

/// The pseudorange error variance (m²) of satellite `p` at elevation `el` with ionosphere
/// correction `iono_m` (module docs).
fn variance_m2(o: &SppOptions, p: &Prepared, el: f64, iono_m: f64) -> f64 {
    let s = sin(el).max(0.05);
    let mut code = o.code_sigma_a_m * o.code_sigma_a_m + o.code_sigma_b_m * o.code_sigma_b_m / s;
    if p.iono_scale == 0.0 {
        code *= 9.0;
    }
    if o.differential {
        // Differenced code noise, σ² = 2·(a² + b²/sin²E) (RTKLIB manual eq. E.7.x).
        let b = o.code_sigma_b_m / s;
        let f = if p.iono_scale == 0.0 { 9.0 } else { 1.0 };
        return 2.0 * f * (o.code_sigma_a_m * o.code_sigma_a_m + b * b);
    }
    let tropo = if o.troposphere { 0.3 / (s + 0.1) } else { 0.0 };
    code + p.var_eph_m2 + (0.5 * iono_m) * (0.5 * iono_m) + tropo * tropo + 0.3 * 0.3
}

/// Solves one epoch received at `t` (receiver time) from `measurements`, with broadcast
/// ephemerides `eph`, starting from `initial` (e.g. the previous fix; the Earth's centre if
/// `None`).
///
/// Errors: [`GnssError::TooFewSatellites`] when fewer satellites survive the checks than there
/// are unknowns (3 + one clock per constellation) — the primer's four-satellite minimum, more
/// with more constellations; [`GnssError::GdopTooLarge`]; [`GnssError::Estimate`] when the
/// least squares fails (e.g. degenerate geometry).
pub fn solve(
    t: &GpsTime,
    measurements: &[Measurement],
    eph: &EphemerisStore,
    options: &SppOptions,
    initial: Option<Ecef>,
) -> Result<SppSolution, GnssError> {
    let mut reports: Vec<SatReport> = measurements
        .iter()
        .map(|m| SatReport {
            sat: m.sat,
            status: SatStatus::Used,
            azimuth_rad: f64::NAN,
            elevation_rad: f64::NAN,
            residual_m: f64::NAN,
        })
        .collect();
    let sats = prepare(t, measurements, eph, &mut reports);
    let all: Vec<usize> = (0..sats.len()).collect();
    let x_init = initial.map_or(Vector3::zeros(), |e| e.vector());

    // Pass 1: every prepared satellite, no atmosphere, unit-ish weights.
    let first = problem_for(t, &sats, options, &all);
    check_count(&first, all.len())?;
    let mut x0 = DVector::zeros(first.unknowns());
    x0.fixed_rows_mut::<3>(0).copy_from(&x_init);
    let var1 = alloc::vec![1.0; all.len()];
    let x1 = first.solve(&all, &var1, false, &x0)?.x;
    let mut pos = Ecef::new(x1[0], x1[1], x1[2]);

    let mut used_prev: Vec<usize> = Vec::new();
    let mut excluded: Vec<usize> = Vec::new();
    let mut thresholds = ThresholdMemo::default();
    let mut result: Option<Pass> = None;
    let max_passes = 4 + 2 * options.raim.map_or(0, |r| r.max_exclusions);
    for _pass in 0..max_passes {
        let lla = plausible_lla(&pos).ok_or(GnssError::InvalidValue {
            what: "first-pass receiver height",
            value: pos.norm(),
            expected: "a position near the Earth's surface",
        })?;
        let mut used = Vec::new();
        let mut var = Vec::new();
        for (i, p) in sats.iter().enumerate() {
            let (_, el) = az_el(&pos, &lla, &p.sat_pos);
            if el < options.elevation_mask_rad || excluded.contains(&i) {
                continue;
            }
            let (iono, _) = atmosphere_m(p, &pos, Some(&lla), t, options);
            used.push(i);
            var.push(variance_m2(options, p, el, iono));
        }
        let problem = problem_for(t, &sats, options, &used);
        check_count(&problem, used.len())?;
        let mut x0 = DVector::zeros(problem.unknowns());
        x0.fixed_rows_mut::<3>(0).copy_from(&pos.vector());
        let fit = problem.solve(&used, &var, true, &x0)?;
        let cost = fit.cost;
        let new_pos = Ecef::new(fit.x[0], fit.x[1], fit.x[2]);
        let moved = (new_pos.vector() - pos.vector()).norm();
        pos = new_pos;
        let converged = used == used_prev && moved < 1e-3;
        used_prev.clone_from(&used);
        result = Some((problem.systems.clone(), used.clone(), var.clone(), fit));
        if converged {
            // RAIM on the converged solution; an exclusion restarts the passes.
            if let Some(raim) = options.raim {
                let dof = used.len() - problem.unknowns();
                if dof >= 2 && excluded.len() < raim.max_exclusions {
                    let threshold = thresholds.get(dof, raim.p_false_alarm)?;
                    if cost > threshold {
                        if let Some(worst) =
                            best_exclusion(&problem, &used, &var, &x0, raim.p_false_alarm)
                        {
                            excluded.push(worst);
                            used_prev.clear();
                            continue;
                        }
                    }
                }
            }
            break;
        }
    }
    let Some((
        systems,
        used,
        var,
        Fit {
            x,
            p,
            residual,
            cost,
        },
    )) = result
    else {
        return Err(GnssError::TooFewSatellites {
            usable: 0,
            unknowns: 4,
            systems: 1,
        });
    };
    let lla = pos.to_lla().map_err(|_| GnssError::InvalidValue {
        what: "solution position norm",
        value: pos.norm(),
        expected: "a position with a geodetic latitude",
    })?;
    let problem = Problem {
        t,
        sats: &sats,
        options,
        systems: systems.clone(),
    };
    let nx = problem.unknowns();

    // Reports.
    for (i, s) in sats.iter().enumerate() {
        let (az, el) = az_el(&pos, &lla, &s.sat_pos);
        let r = &mut reports[s.index];
        r.azimuth_rad = az;
        r.elevation_rad = el;
        r.status = if excluded.contains(&i) {
            SatStatus::ExcludedByRaim
        } else if used.contains(&i) {
            SatStatus::Used
        } else {
            SatStatus::BelowMask
        };
    }
    for (row, &i) in used.iter().enumerate() {
        reports[sats[i].index].residual_m = residual[row];
    }
    let los = used.iter().map(|&i| {
        let d = sats[i].sat_pos.vector() - pos.vector();
        Ecef::from(d / d.norm()).to_enu_at(&lla)
    });
    let dop = dop(los)?;
    if dop.gdop > options.max_gdop {
        return Err(GnssError::GdopTooLarge {
            gdop: dop.gdop,
            limit: options.max_gdop,
        });
    }
    let dof = used.len() - nx;
    let threshold = match options.raim {
        Some(r) if dof > 0 => thresholds.get(dof, r.p_false_alarm)?,
        _ => f64::NAN,
    };
    let c = c_ne(&lla);
    let p_pos: Matrix3<f64> = p.fixed_view::<3, 3>(0, 0).into_owned();
    let covariance_ned_m2 = c * p_pos * c.transpose();
    let (velocity_ned_m_s, clock_drift_m_s) = match doppler_velocity(&sats, &used, &var, &pos) {
        Some((v, d)) => (Some(c * v), Some(d)),
        None => (None, None),
    };
    Ok(SppSolution {
        time: *t,
        position: pos,
        lla,
        clock_bias_m: x[3],
        reference_system: systems[0],
        system_biases_m: systems
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, s)| (*s, x[3 + k]))
            .collect(),
        covariance_ned_m2,
        clock_sigma_m: sqrt(p[(3, 3)].max(0.0)),
        dop,
        n_used: used.len(),
        satellites: reports,
        raim: RaimReport {
            statistic: cost,
            dof,
            threshold,
            excluded: excluded.iter().map(|&i| sats[i].sat).collect(),
            passed: threshold.is_finite().then_some(cost <= threshold),
        },
        velocity_ned_m_s,
        clock_drift_m_s,
    })
}

/// The last chi-square threshold computed (the converged pass and the final report usually
/// test the same degrees of freedom; the quantile is a root search, so it is worth keeping).
#[derive(Default)]
struct ThresholdMemo(Option<(usize, f64)>);

impl ThresholdMemo {
    fn get(&mut self, dof: usize, p_false_alarm: f64) -> Result<f64, GnssError> {
        match self.0 {
            Some((d, t)) if d == dof => Ok(t),
            _ => {
                let t = chi_square_threshold(dof, p_false_alarm)?;
                self.0 = Some((dof, t));
                Ok(t)
            }
        }
    }
}

fn problem_for<'a>(
    t: &'a GpsTime,
    sats: &'a [Prepared],
    options: &'a SppOptions,
    used: &[usize],
) -> Problem<'a> {
    let mut systems: Vec<Constellation> = used.iter().map(|&i| sats[i].sat.system).collect();
    systems.sort();
    systems.dedup();
    Problem {
        t,
        sats,
        options,
        systems,
    }
}

fn check_count(problem: &Problem<'_>, usable: usize) -> Result<(), GnssError> {
    let unknowns = problem.unknowns().max(4);
    if usable < unknowns {
        return Err(GnssError::TooFewSatellites {
            usable,
            unknowns,
            systems: problem.systems.len().max(1),
        });
    }
    Ok(())
}

/// Leave-one-out exclusion: the satellite whose removal gives the smallest test statistic
/// relative to its threshold, if that subset passes.
fn best_exclusion(
    problem: &Problem<'_>,
    used: &[usize],
    var: &[f64],
    x0: &DVector<f64>,
    p_fa: f64,
) -> Option<usize> {
    let mut best: Option<(f64, usize)> = None;
    for k in 0..used.len() {
        let subset: Vec<usize> = used
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, &i)| i)
            .collect();
        let sub_var: Vec<f64> = var
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, &v)| v)
            .collect();
        let sub = problem_for(problem.t, problem.sats, problem.options, &subset);
        if subset.len() <= sub.unknowns() {
            continue;
        }
        let mut x = DVector::zeros(sub.unknowns());
        x.fixed_rows_mut::<3>(0).copy_from(&x0.fixed_rows::<3>(0));
        let Ok(Fit { cost, .. }) = sub.solve(&subset, &sub_var, true, &x) else {
            continue;
        };
        let Ok(threshold) = chi_square_threshold(subset.len() - sub.unknowns(), p_fa) else {
            continue;
        };
        let ratio = cost / threshold;
        if ratio <= 1.0 && best.is_none_or(|(r, _)| ratio < r) {
            best = Some((ratio, used[k]));
        }
    }
    best.map(|(_, i)| i)
}

/// Velocity (ECEF) and clock drift × c from Doppler of the used satellites (linear weighted
/// least squares, range-rate model with the Sagnac rate), if ≥ 4 have Doppler.
fn doppler_velocity(
    sats: &[Prepared],
    used: &[usize],
    var: &[f64],
    pos: &Ecef,
) -> Option<(Vector3<f64>, f64)> {
    let rows: Vec<(usize, f64)> = used
        .iter()
        .zip(var)
        .filter(|(&i, _)| sats[i].doppler_hz.is_some_and(f64::is_finite))
        .map(|(&i, &v)| (i, v))
        .collect();
    if rows.len() < 4 {
        return None;
    }
    let n = rows.len();
    let mut h = DMatrix::zeros(n, 4);
    let mut y = DVector::zeros(n);
    let mut r = DMatrix::zeros(n, n);
    for (row, &(i, v)) in rows.iter().enumerate() {
        let p = &sats[i];
        let (_, e) = geometric_range(&p.sat_pos, pos, p.omega_e);
        let w = p.omega_e / SPEED_OF_LIGHT_M_S;
        let lambda = SPEED_OF_LIGHT_M_S / p.frequency_hz;
        let range_rate = -lambda * p.doppler_hz.unwrap_or(0.0);
        let (xs, ys) = (p.sat_pos.x(), p.sat_pos.y());
        let (vxs, vys) = (p.sat_vel[0], p.sat_vel[1]);
        y[row] = range_rate + SPEED_OF_LIGHT_M_S * p.sat_clock_drift_s_s
            - e.dot(&p.sat_vel)
            - w * (vxs * pos.y() - vys * pos.x());
        h[(row, 0)] = -e[0] - w * ys;
        h[(row, 1)] = -e[1] + w * xs;
        h[(row, 2)] = -e[2];
        h[(row, 3)] = 1.0;
        // Doppler noise taken as 1 % of the code variance shape (≈ 0.05–0.2 m/s).
        r[(row, row)] = 0.01 * v;
    }
    let sol = weighted_ls(
        &h,
        &y,
        Weighting::Covariance(&r),
        crate::estimate::least_squares::DEFAULT_MAX_CONDITION,
    )
    .ok()?;
    Some((Vector3::new(sol.x[0], sol.x[1], sol.x[2]), sol.x[3]))
}

/// A measurement above the mask seen from a known receiver position: the prepared satellite,
/// its elevation (rad) and ionospheric and tropospheric delays (m).
type Seen = (Prepared, f64, f64, f64);

/// Every measurement's report (direction and status) seen from the fixed receiver position
/// `rx`, and the prepared satellites above the mask with their atmosphere ([`atmosphere_m`]).
fn seen_from(
    t: &GpsTime,
    measurements: &[Measurement],
    eph: &EphemerisStore,
    options: &SppOptions,
    rx: &Ecef,
) -> Result<(Vec<SatReport>, Vec<Seen>), GnssError> {
    let lla = rx.to_lla().map_err(|_| GnssError::InvalidValue {
        what: "known receiver position norm",
        value: rx.norm(),
        expected: "a position with a geodetic latitude",
    })?;
    let mut reports: Vec<SatReport> = measurements
        .iter()
        .map(|m| SatReport {
            sat: m.sat,
            status: SatStatus::Used,
            azimuth_rad: f64::NAN,
            elevation_rad: f64::NAN,
            residual_m: f64::NAN,
        })
        .collect();
    let mut seen = Vec::with_capacity(measurements.len());
    for p in prepare(t, measurements, eph, &mut reports) {
        let (az, el) = az_el(rx, &lla, &p.sat_pos);
        let r = &mut reports[p.index];
        r.azimuth_rad = az;
        r.elevation_rad = el;
        if el < options.elevation_mask_rad {
            r.status = SatStatus::BelowMask;
            continue;
        }
        let (iono, tropo) = atmosphere_m(&p, rx, Some(&lla), t, options);
        seen.push((p, el, iono, tropo));
    }
    Ok((reports, seen))
}

/// Pseudorange residuals ỹ − (ρ + I + T) of every satellite at a fixed, known receiver position
/// `rx` (no clock estimated: the receiver clock remains in every residual). Satellites below
/// the mask or without ephemeris get their status and a NaN residual.
pub fn residuals_at(
    t: &GpsTime,
    measurements: &[Measurement],
    eph: &EphemerisStore,
    options: &SppOptions,
    rx: &Ecef,
) -> Result<Vec<SatReport>, GnssError> {
    let (mut reports, seen) = seen_from(t, measurements, eph, options, rx)?;
    for (p, _, iono, tropo) in seen {
        let (rho, _) = geometric_range(&p.sat_pos, rx, p.omega_e);
        reports[p.index].residual_m = p.y_m - (rho + iono + tropo);
    }
    Ok(reports)
}

/// The measurements of the constellations `systems` (the first is the clock reference, the
/// second gets an inter-system bias; others are left out) as corrected ranges for a filter
/// ([`SatelliteRange`]): satellite state, clock, group delay and the atmosphere at the
/// predicted receiver position `rx` removed exactly as [`solve`] removes them, the pseudorange
/// σ of [`solve`]'s weights, the range rate `−λ·D + c·δṫ_sv` with 1-σ
/// `range_rate_sigma_m_s / sin E`. Also every measurement's report, as [`residuals_at`] gives.
///
/// Errors: [`GnssError::InvalidValue`] when `rx` has no geodetic position.
pub fn satellite_ranges(
    t: &GpsTime,
    measurements: &[Measurement],
    eph: &EphemerisStore,
    options: &SppOptions,
    rx: &Ecef,
    systems: &[Constellation],
    range_rate_sigma_m_s: f64,
) -> Result<(Vec<SatReport>, Vec<SatelliteRange>), GnssError> {
    let (reports, seen) = seen_from(t, measurements, eph, options, rx)?;
    let ranges = seen
        .into_iter()
        .filter_map(|(p, el, iono, tropo)| {
            let slot = systems.iter().take(2).position(|s| *s == p.sat.system)?;
            let lambda = SPEED_OF_LIGHT_M_S / p.frequency_hz;
            Some(SatelliteRange {
                sat: p.sat,
                clock_slot: slot as u8,
                sat_pos: p.sat_pos,
                sat_vel_ecef_m_s: p.sat_vel,
                omega_e_rad_s: p.omega_e,
                pseudorange_m: p.y_m - iono - tropo,
                sigma_pseudorange_m: sqrt(variance_m2(options, &p, el, iono)),
                range_rate_m_s: p
                    .doppler_hz
                    .map(|d| -lambda * d + SPEED_OF_LIGHT_M_S * p.sat_clock_drift_s_s),
                sigma_range_rate_m_s: range_rate_sigma_m_s / sin(el).max(0.1),
                elevation_rad: el,
            })
        })
        .collect();
    Ok((reports, ranges))
}
