//! Raw GNSS measurements (`[gnss_raw]`): the broadcast ephemeris and receiver parameters of
//! the scenario, and `gnss_raw.csv` (pseudorange, carrier, Doppler and C/N0 per satellite and
//! band, with every truth term beside them).

use super::gnss_rinex::RinexOutput;
use super::output::period;
use super::raw_spoof::{self, parse_constellation, RawSpoof};
use super::scenario::{GnssRawToml, Located};
use super::Plan;
use crate::atomic::Outputs;
use anyhow::Context;
use nalgebra::Vector3;
use sextant::earth::Ecef;
use sextant::gnss::ephemeris::EphemerisStore;
use sextant::gnss::ephemeris::KeplerEphemeris;
use sextant::gnss::GpsTime;
use sextant::sim::gnss_raw::{
    CarrierConfig, ClockConfig, IonoGradient, JammingWindow, RawConfig, RawGnssSimulator,
};
use sextant::sim::truth::TruthState;
use sextant_io::sensor_csv::NumericCsvWriter;
use std::path::Path;

/// The resolved `[gnss_raw]` section.
pub struct RawPlan {
    /// The broadcast ephemerides the satellites follow.
    pub eph: EphemerisStore,
    /// Constellations, bands, receiver clock, atmosphere and error terms.
    pub config: RawConfig,
    /// Measurement epochs per second, Hz.
    pub rate_hz: f64,
    /// GPS time of scenario time 0.
    pub start: GpsTime,
    /// Slips and half cycles of every receiver; the gradient's origin is set at a run's
    /// first epoch ([`RawPlan::carrier_at`]).
    pub carrier: CarrierConfig,
    /// σ of the ionospheric gradient, ppm (0: none).
    pub iono_gradient_ppm: f64,
    /// A base station at the initial position plus this NED offset, m.
    pub base_offset_ned_m: Option<Vector3<f64>>,
    /// A second antenna at this body-frame offset from the first, m.
    pub second_antenna_b_m: Option<Vector3<f64>>,
    /// The navigation file's records (written to `nav.rnx` with the RINEX output).
    pub nav_records: Vec<KeplerEphemeris>,
    /// The navigation file's leap seconds.
    pub leap_seconds: Option<i32>,
    /// Spoofers of some constellations' signals (`[[gnss_raw.spoofing]]`).
    pub spoofing: Vec<RawSpoof>,
}

impl RawPlan {
    /// The receivers' carrier configuration with the gradient's origin at `origin`.
    pub fn carrier_at(&self, origin: Ecef) -> CarrierConfig {
        CarrierConfig {
            iono_gradient: (self.iono_gradient_ppm > 0.0).then_some(IonoGradient {
                sigma_ppm: self.iono_gradient_ppm,
                origin,
            }),
            ..self.carrier
        }
    }
}

/// Default C/N0 drop of a `jamming_s` window, dB: a broadband jammer that a receiver still
/// tracks through (48 → 33 dB-Hz at zenith), so that every satellite stays in the data.
pub const DEFAULT_JAMMING_CN0_DROP_DB: f64 = 15.0;

/// The `jamming_s` windows (scenario seconds, `[start, end]`) with `jamming_cn0_drop_db`, on
/// the GPS time of scenario time 0 `start`.
fn jamming_windows(
    t: &GnssRawToml,
    start: GpsTime,
    at: &Located,
) -> anyhow::Result<Vec<JammingWindow>> {
    let drop_db = at.non_negative(
        "jamming_cn0_drop_db",
        Some(t.jamming_cn0_drop_db.unwrap_or(DEFAULT_JAMMING_CN0_DROP_DB)),
    )?;
    t.jamming_s
        .iter()
        .flatten()
        .map(|&[a, b]| {
            if a.is_finite() && b.is_finite() && b >= a && a >= 0.0 {
                Ok(JammingWindow {
                    from: start.add_seconds(a),
                    to: start.add_seconds(b),
                    cn0_drop_db: drop_db,
                })
            } else {
                Err(at.bad(
                    "jamming_s",
                    format!("window [{a}, {b}] s is invalid: expected 0 ≤ start ≤ end"),
                ))
            }
        })
        .collect()
}

/// The built-in navigation file: GPS broadcast ephemerides of 2005-04-02 (toe from 2005-04-01
/// 23:59:44 to 2005-04-03 00:00 GPST; GSI station 0759, RTKLIB test data, BSD-2;
/// examples/scenarios/data/07590920.05n).
pub(super) const DEFAULT_NAV: &str =
    include_str!("../../../../examples/scenarios/data/07590920.05n");

/// The `[gnss_raw]` section resolved: the navigation file (relative to `scenario_dir`, or the
/// built-in one), defaults from [`RawConfig::default`], parameters validated once here.
pub(super) fn gnss_raw_plan(
    t: &GnssRawToml,
    scenario_dir: &Path,
    at: &Located,
) -> anyhow::Result<RawPlan> {
    let nav = match &t.nav {
        Some(p) => {
            let p = scenario_dir.join(p);
            sextant_io::rinex::read_nav(&p)
                .map_err(|e| at.bad("nav", format!("{}: {e}", p.display())))?
        }
        None => sextant_io::rinex::read_nav_from(
            std::io::Cursor::new(DEFAULT_NAV.as_bytes()),
            "built-in 07590920.05n",
        )?,
    };
    let mut eph = EphemerisStore::new();
    nav.ephemerides.iter().for_each(|e| eph.insert(*e));
    let Some((first_toe, _)) = eph.toe_span() else {
        return Err(at.bad("nav", "the file holds no GPS/Galileo ephemeris"));
    };
    let dflt = RawConfig::default();
    let constellations = match &t.constellations {
        None => dflt.constellations.clone(),
        Some(list) => list
            .iter()
            .map(|name| {
                parse_constellation(name).ok_or_else(|| {
                    at.bad(
                        "constellations",
                        format!("`{name}`: expected \"GPS\" or \"Galileo\""),
                    )
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?,
    };
    let ionosphere = t.ionosphere.unwrap_or(true);
    let klobuchar = match (ionosphere, nav.klobuchar) {
        (false, _) => None,
        (true, Some(k)) if k.is_set() => Some(k),
        (true, _) => {
            return Err(at.bad(
                "ionosphere",
                "the navigation file has no Klobuchar coefficients (ION ALPHA/BETA); \
                 set ionosphere = false or use a file with them",
            ))
        }
    };
    let nn = |key: &str, v: Option<f64>, d: f64| at.non_negative(key, Some(v.unwrap_or(d)));
    // Allan power-law coefficients → random-walk intensities (Brown & Hwang §9.3):
    // q₁ = h₀/2, q₂ = 2π²·h₋₂.
    let h0 = nn("clock_h0_s", t.clock_h0_s, 2.0 * dflt.clock.q_bias_s2_per_s)?;
    let hm2 = nn(
        "clock_h_minus2_per_s",
        t.clock_h_minus2_per_s,
        dflt.clock.q_drift_s2_per_s3 / (2.0 * std::f64::consts::PI * std::f64::consts::PI),
    )?;
    let finite = |key: &str, v: Option<f64>, d: f64| {
        let v = v.unwrap_or(d);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(at.bad(key, format!("{v}: expected a finite value")))
        }
    };
    let config = RawConfig {
        constellations,
        bands: t.bands.clone().unwrap_or(dflt.bands.clone()),
        elevation_mask_rad: nn(
            "elevation_mask_deg",
            t.elevation_mask_deg,
            dflt.elevation_mask_rad.to_degrees(),
        )?
        .to_radians(),
        clock: ClockConfig {
            bias_s: finite("clock_bias_s", t.clock_bias_s, dflt.clock.bias_s)?,
            drift_s_s: finite("clock_drift_s_s", t.clock_drift_s_s, dflt.clock.drift_s_s)?,
            q_bias_s2_per_s: h0 / 2.0,
            q_drift_s2_per_s3: 2.0 * std::f64::consts::PI * std::f64::consts::PI * hm2,
        },
        klobuchar,
        troposphere: t.troposphere.unwrap_or(true),
        code_sigma_m: nn("code_sigma_m", t.code_sigma_m, dflt.code_sigma_m)?,
        phase_sigma_m: nn("phase_sigma_m", t.phase_sigma_m, dflt.phase_sigma_m)?,
        doppler_sigma_hz: nn(
            "doppler_sigma_hz",
            t.doppler_sigma_hz,
            dflt.doppler_sigma_hz,
        )?,
        multipath_sigma_m: nn(
            "multipath_sigma_m",
            t.multipath_sigma_m,
            dflt.multipath_sigma_m,
        )?,
        multipath_tau_s: nn("multipath_tau_s", t.multipath_tau_s, dflt.multipath_tau_s)?,
        phase_multipath_ratio: nn(
            "phase_multipath_ratio",
            t.phase_multipath_ratio,
            dflt.phase_multipath_ratio,
        )?,
        cn0_zenith_dbhz: finite("cn0_zenith_dbhz", t.cn0_zenith_dbhz, dflt.cn0_zenith_dbhz)?,
        cn0_horizon_dbhz: finite(
            "cn0_horizon_dbhz",
            t.cn0_horizon_dbhz,
            dflt.cn0_horizon_dbhz,
        )?,
        jamming: Vec::new(),
    };
    let start =
        match (t.start_gps_week, t.start_gps_sow) {
            (None, None) => first_toe,
            (Some(w), Some(s)) => {
                GpsTime::new(w, s).map_err(|e| at.bad("start_gps_sow", e.to_string()))?
            }
            _ => return Err(at.bad(
                "start_gps_week",
                "give both start_gps_week and start_gps_sow, or neither (start at the first toe)",
            )),
        };
    let config = RawConfig {
        jamming: jamming_windows(t, start, at)?,
        ..config
    };
    // Validate the parameters now rather than in every run.
    RawGnssSimulator::new(&eph, config.clone(), 0).map_err(|e| match &e {
        sextant::sim::SimError::InvalidField { field, .. } if *field == "bands" => {
            at.bad("bands", e)
        }
        _ => at.bad("nav", e),
    })?;
    let carrier = CarrierConfig {
        cycle_slip_rate_hz: nn("cycle_slips_per_hour", t.cycle_slips_per_hour, 0.0)? / 3600.0,
        cycle_slip_lli: t.cycle_slip_lli.unwrap_or(true),
        half_cycle_s: nn("half_cycle_s", t.half_cycle_s, 0.0)?,
        iono_gradient: None,
    };
    let vector = |key: &str, v: [f64; 3]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(Vector3::from(v))
        } else {
            Err(at.bad(key, format!("{v:?}: expected three finite metres")))
        }
    };
    Ok(RawPlan {
        spoofing: raw_spoof::raw_spoofing(t, &config.constellations, at)?,
        eph,
        config,
        rate_hz: at.positive("rate_hz", t.rate_hz, 1.0)?,
        start,
        carrier,
        iono_gradient_ppm: nn("iono_gradient_ppm", t.iono_gradient_ppm, 0.0)?,
        base_offset_ned_m: t
            .base
            .as_ref()
            .map(|b| vector("offset_ned_m", b.offset_ned_m))
            .transpose()?,
        second_antenna_b_m: t
            .second_antenna
            .as_ref()
            .map(|b| vector("lever_arm_b_m", b.lever_arm_b_m))
            .transpose()?,
        nav_records: nav.ephemerides.clone(),
        leap_seconds: nav.leap_seconds,
    })
}

/// `gnss_raw.csv` columns (docs/simulate.md); `sat` (index 3) is text. The last one,
/// `truth_spoofed`, only when the scenario has a spoofer.
const RAW_COLUMNS: [&str; 26] = [
    "t_gps_week",
    "t_gps_s",
    "t_s",
    "sat",
    "band",
    "frequency_hz",
    "pseudorange_m",
    "carrier_cycles",
    "doppler_hz",
    "cn0_dbhz",
    "elevation_deg",
    "azimuth_deg",
    "loss_of_lock",
    "truth_t_gps_s",
    "truth_range_m",
    "truth_range_rate_m_s",
    "truth_clock_bias_s",
    "truth_clock_drift_s_s",
    "truth_sat_clock_s",
    "truth_sat_clock_drift_s_s",
    "truth_group_delay_m",
    "truth_iono_m",
    "truth_tropo_m",
    "truth_multipath_m",
    "truth_ambiguity_cycles",
    "truth_spoofed",
];

/// The raw-measurement generator of a run and its CSV writer.
pub(super) struct RawOutput<'a> {
    plan: &'a RawPlan,
    seed: u64,
    /// The generator, made at the first epoch (the gradient's origin is there).
    sim: Option<RawGnssSimulator<'a>>,
    period: u64,
    start: GpsTime,
    pub(super) csv: NumericCsvWriter<std::io::BufWriter<std::fs::File>>,
    /// The RINEX files, with a base or a second antenna.
    pub(super) rinex: Option<RinexOutput<'a>>,
    /// Whether each observation of the epoch is spoofed.
    spoofed: Vec<bool>,
}

impl<'a> RawOutput<'a> {
    pub(super) fn new(
        plan: &'a Plan,
        seed: u64,
        dir: &Path,
        outs: &mut Outputs,
    ) -> anyhow::Result<Option<Self>> {
        let Some(r) = &plan.gnss_raw else {
            return Ok(None);
        };
        Ok(Some(Self {
            plan: r,
            seed,
            sim: None,
            period: period(plan.imu_rate_hz, r.rate_hz),
            start: r.start,
            csv: outs.csv(
                dir.join("gnss_raw.csv"),
                &RAW_COLUMNS[..RAW_COLUMNS.len() - usize::from(r.spoofing.is_empty())],
            )?,
            spoofed: Vec::new(),
            rinex: RinexOutput::new(r, seed, dir, outs)?,
        }))
    }

    /// Writes the epoch of output interval `k` (every `period`-th one) at truth state `s`.
    pub(super) fn write(&mut self, k: u64, s: &TruthState) -> anyhow::Result<()> {
        if k % self.period != 0 {
            return Ok(());
        }
        let t = self.start.add_seconds(s.t_s);
        let v_ecef = sextant::earth::c_ne(&s.lla).transpose() * s.v_ned;
        let sim = match &mut self.sim {
            Some(sim) => sim,
            None => self.sim.insert(RawGnssSimulator::new_receiver(
                &self.plan.eph,
                self.plan.config.clone(),
                self.plan.carrier_at(s.lla.to_ecef()),
                self.seed,
                0,
            )?),
        };
        let mut e = sim
            .epoch(&t, &s.lla.to_ecef(), &v_ecef)
            .with_context(|| format!("[gnss_raw] at scenario time {} s", s.t_s))?;
        raw_spoof::apply(&self.plan.spoofing, s.t_s, &mut e, &mut self.spoofed);
        // The numeric values of a row: every column but `sat`.
        let values = RAW_COLUMNS.len() - 1 - usize::from(self.plan.spoofing.is_empty());
        if let Some(r) = self.rinex.as_mut() {
            r.write(&t, s, &e)
                .with_context(|| format!("[gnss_raw] at scenario time {} s", s.t_s))?;
        }
        for (o, spoofed) in e.observations.iter().zip(&self.spoofed) {
            let name = o.sat.to_string();
            self.csv.write_row_with_text(
                &[
                    f64::from(e.t_rx.week()),
                    e.t_rx.sow(),
                    s.t_s,
                    f64::from(o.band),
                    o.frequency_hz,
                    o.pseudorange_m,
                    o.carrier_cycles,
                    o.doppler_hz,
                    o.cn0_dbhz,
                    o.elevation_rad.to_degrees(),
                    o.azimuth_rad.to_degrees(),
                    f64::from(u8::from(o.loss_of_lock)),
                    t.sow(),
                    o.truth_range_m,
                    o.truth_range_rate_m_s,
                    e.truth_clock_bias_s,
                    e.truth_clock_drift_s_s,
                    o.truth_sat_clock_s,
                    o.truth_sat_clock_drift_s_s,
                    o.truth_group_delay_m,
                    o.truth_iono_m,
                    o.truth_tropo_m,
                    o.truth_multipath_m,
                    o.truth_ambiguity_cycles,
                    f64::from(u8::from(*spoofed)),
                ][..values],
                &[(3, &name)],
            )?;
        }
        Ok(())
    }
}
