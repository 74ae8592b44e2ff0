//! Aiding sensors in a GNSS/INS run: the `[aiding]` table of the configuration (noise, lever
//! arms, DVL mounting, state priors; defaults [`AidingParams::default`]), the delivery of an
//! aiding CSV's records to the filter at their time of validity, and what became of them.

use serde::Deserialize;
use sextant::fusion::ins::{AidingEstimates, AidingParams, GnssIns, MeasurementOutcome};
use sextant_io::nav_input::AidingRecord;

use super::output::{AidingFlags, PartFlags};
use super::run::PartCounts;
use super::sources::Stream;

/// The `[aiding]` table of an INS configuration: each key overrides the field of
/// [`AidingParams`] of the same name.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AidingSection {
    odometer_sigma_m_s: Option<f64>,
    odometer_lever_arm_b_m: Option<[f64; 3]>,
    odometer_scale_sigma_ppm: Option<f64>,
    airspeed_sigma_m_s: Option<f64>,
    airspeed_scale_sigma_ppm: Option<f64>,
    airspeed_min_m_s: Option<f64>,
    wind_sigma_m_s: Option<f64>,
    wind_random_walk_m_s_per_sqrt_hr: Option<f64>,
    dvl_sigma_m_s: Option<f64>,
    dvl_lever_arm_b_m: Option<[f64; 3]>,
    dvl_mounting_rpy_deg: Option<[f64; 3]>,
    dvl_scale_sigma_ppm: Option<f64>,
    baro_sigma_m: Option<f64>,
    baro_bias_sigma_m: Option<f64>,
    baro_bias_random_walk_m_per_sqrt_hr: Option<f64>,
    scale_random_walk_ppm_per_sqrt_hr: Option<f64>,
}

impl AidingSection {
    /// Overrides the fields of `p` this table sets.
    pub(super) fn apply(&self, p: &mut AidingParams) {
        let set = |dst: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *dst = v;
            }
        };
        set(&mut p.odometer_sigma_m_s, self.odometer_sigma_m_s);
        set(
            &mut p.odometer_scale_sigma_ppm,
            self.odometer_scale_sigma_ppm,
        );
        set(&mut p.airspeed_sigma_m_s, self.airspeed_sigma_m_s);
        set(
            &mut p.airspeed_scale_sigma_ppm,
            self.airspeed_scale_sigma_ppm,
        );
        set(&mut p.airspeed_min_m_s, self.airspeed_min_m_s);
        set(&mut p.wind_sigma_m_s, self.wind_sigma_m_s);
        set(
            &mut p.wind_random_walk_m_s_per_sqrt_hr,
            self.wind_random_walk_m_s_per_sqrt_hr,
        );
        set(&mut p.dvl_sigma_m_s, self.dvl_sigma_m_s);
        set(&mut p.dvl_scale_sigma_ppm, self.dvl_scale_sigma_ppm);
        set(&mut p.baro_sigma_m, self.baro_sigma_m);
        set(&mut p.baro_bias_sigma_m, self.baro_bias_sigma_m);
        set(
            &mut p.baro_bias_random_walk_m_per_sqrt_hr,
            self.baro_bias_random_walk_m_per_sqrt_hr,
        );
        set(
            &mut p.scale_random_walk_ppm_per_sqrt_hr,
            self.scale_random_walk_ppm_per_sqrt_hr,
        );
        if let Some(l) = self.odometer_lever_arm_b_m {
            p.odometer_lever_arm_b_m = l.into();
        }
        if let Some(l) = self.dvl_lever_arm_b_m {
            p.dvl_lever_arm_b_m = l.into();
        }
        if let Some(m) = self.dvl_mounting_rpy_deg {
            p.dvl_mounting_rpy_deg = m;
        }
    }
}

/// What became of the aiding measurements of a run, and the aiding states at its end.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct AidingReport {
    /// Rows read from the aiding CSV.
    pub rows: u64,
    /// Odometer speeds.
    pub odometer: PartCounts,
    /// Airspeeds.
    pub airspeed: PartCounts,
    /// DVL velocities.
    pub dvl: PartCounts,
    /// Barometer heights.
    pub baro: PartCounts,
    /// The estimated scale factors, wind and barometer bias with their 1-σ at the end of the
    /// forward pass (`None` without aiding input, or never aligned).
    pub estimates: Option<AidingEstimates>,
}

/// The aiding CSV of a forward pass: its next record, delivered once the IMU reaches it.
pub(super) struct AidingFeed {
    stream: Stream<AidingRecord>,
    next: Option<AidingRecord>,
    baro_sigma_m: f64,
}

impl AidingFeed {
    /// The feed of `stream` (its first record read).
    pub(super) fn new(mut stream: Stream<AidingRecord>, p: &AidingParams) -> anyhow::Result<Self> {
        let next = stream.next_record()?;
        Ok(Self {
            stream,
            next,
            baro_sigma_m: p.baro_sigma_m,
        })
    }

    /// Hands `ekf` every record valid by `t_s`, counting each measurement in `report` and
    /// raising its flags in `flags`.
    pub(super) fn deliver<const N: usize>(
        &mut self,
        ekf: &mut GnssIns<N>,
        t_s: f64,
        report: &mut AidingReport,
        flags: &mut AidingFlags,
    ) -> anyhow::Result<()> {
        while let Some(r) = self.next.filter(|r| r.t_s <= t_s) {
            report.rows += 1;
            let count = |c: &mut PartCounts, f: &mut PartFlags, o: MeasurementOutcome| {
                c.count(o.main.verdict, f)
            };
            if let Some(v) = r.odometer_m_s {
                let o = ekf.odometer(r.t_s, v);
                count(&mut report.odometer, &mut flags.odometer, o);
            }
            if let Some(v) = r.airspeed_m_s {
                let o = ekf.airspeed(r.t_s, v);
                count(&mut report.airspeed, &mut flags.airspeed, o);
            }
            if let Some(v) = r.dvl_m_s {
                let o = ekf.dvl(r.t_s, &v);
                count(&mut report.dvl, &mut flags.dvl, o);
            }
            if let Some(h) = r.baro_alt_m {
                let o = ekf.baro(r.t_s, h, self.baro_sigma_m);
                count(&mut report.baro, &mut flags.baro, o);
            }
            self.next = self.stream.next_record()?;
        }
        Ok(())
    }
}
