//! The AHRS's detectors: rest (for fast gyro-bias estimation) and magnetic disturbance
//! (against a learned reference norm and dip, with acceptance of a new field and a timeout).

use nalgebra::Vector3;

use crate::estimate::digital_filter::LowPass;
use crate::math::{abs, exp};

use super::params::Params;

/// Rest detector: the gyro must stay within a threshold of its low-passed value, the low-passed
/// rate below the same threshold, and the accelerometer within a threshold of its low-passed
/// value, for a minimum time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RestDetector {
    gyr_lp: LowPass<3>,
    acc_lp: LowPass<3>,
    time_s: f64,
}

impl RestDetector {
    pub(crate) fn new(tau_s: f64) -> Self {
        // `tau_s` was validated by `Params::validate`.
        let lp = LowPass::from_validated_tau(tau_s);
        Self {
            gyr_lp: lp,
            acc_lp: lp,
            time_s: 0.0,
        }
    }

    /// Feeds one sample; returns `Some(low-passed gyro)` when at rest.
    pub(crate) fn update(
        &mut self,
        p: &Params,
        gyr: &Vector3<f64>,
        acc: Option<&Vector3<f64>>,
        dt_s: f64,
    ) -> Option<Vector3<f64>> {
        let gyr_lp = self.gyr_lp.filter_dt(gyr, dt_s);
        let acc_still = match acc {
            Some(acc) => {
                let acc_lp = self.acc_lp.filter_dt(acc, dt_s);
                (acc - acc_lp).norm_squared()
                    <= p.rest_acc_threshold_m_s2 * p.rest_acc_threshold_m_s2
            }
            None => false,
        };
        let th = p.rest_gyr_threshold_rad_s;
        let th2 = th * th;
        if acc_still && (gyr - gyr_lp).norm_squared() <= th2 && gyr_lp.norm_squared() <= th2 {
            self.time_s += dt_s;
        } else {
            self.time_s = 0.0;
        }
        (self.time_s >= p.rest_min_time_s).then_some(gyr_lp)
    }

    /// Forgets the history (after a time jump).
    pub(crate) fn reset(&mut self) {
        self.gyr_lp.reset();
        self.acc_lp.reset();
        self.time_s = 0.0;
    }
}

/// Verdict of the magnetic-disturbance detector for one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MagVerdict {
    /// The field matches the reference: use it.
    Accepted,
    /// A new reference was just adopted (first sample, new homogeneous field, or timeout).
    NewReference,
    /// Disturbed: do not use it.
    Disturbed,
}

/// Magnetic-disturbance detector: compares each sample's norm and dip with a learned reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MagDetector {
    reference: Option<(f64, f64)>,
    candidate: Option<(f64, f64)>,
    candidate_time_s: f64,
    disturbed_time_s: f64,
    /// Low-pass gain 1 − exp(−Δt/τ) and the Δt it was computed for.
    gain: (f64, f64),
}

impl MagDetector {
    pub(crate) fn new() -> Self {
        Self {
            reference: None,
            candidate: None,
            candidate_time_s: 0.0,
            disturbed_time_s: 0.0,
            gain: (f64::NAN, 0.0),
        }
    }

    fn gain(&mut self, p: &Params, dt_s: f64) -> f64 {
        if dt_s != self.gain.0 {
            self.gain = (dt_s, 1.0 - exp(-dt_s / p.mag_ref_tau_s));
        }
        self.gain.1
    }

    /// The learned reference `(norm µT, dip rad)`, if any.
    pub(crate) fn reference(&self) -> Option<(f64, f64)> {
        self.reference
    }

    fn matches(p: &Params, (rn, rd): (f64, f64), norm: f64, dip: f64) -> bool {
        abs(norm - rn) <= p.mag_norm_threshold * rn && abs(dip - rd) <= p.mag_dip_threshold_rad
    }

    /// Judges a sample of field norm `norm` (µT) and dip `dip` (rad, down positive), taken
    /// while rotating at `rate_rad_s`, `elapsed_s` after the filter started.
    pub(crate) fn update(
        &mut self,
        p: &Params,
        norm: f64,
        dip: f64,
        rate_rad_s: f64,
        dt_s: f64,
        elapsed_s: f64,
    ) -> MagVerdict {
        let Some(reference) = self.reference else {
            self.reference = Some((norm, dip));
            return MagVerdict::NewReference;
        };
        if Self::matches(p, reference, norm, dip) {
            let k = self.gain(p, dt_s);
            self.reference = Some((
                reference.0 + k * (norm - reference.0),
                reference.1 + k * (dip - reference.1),
            ));
            self.disturbed_time_s = 0.0;
            self.candidate = None;
            return MagVerdict::Accepted;
        }
        self.disturbed_time_s += dt_s;
        match self.candidate {
            Some(c) if Self::matches(p, c, norm, dip) => {
                let k = self.gain(p, dt_s);
                self.candidate = Some((c.0 + k * (norm - c.0), c.1 + k * (dip - c.1)));
                if rate_rad_s >= p.mag_new_field_min_rate_rad_s {
                    self.candidate_time_s += dt_s;
                }
            }
            _ => {
                self.candidate = Some((norm, dip));
                self.candidate_time_s = 0.0;
            }
        }
        let needed_s = if elapsed_s < p.mag_startup_time_s {
            p.mag_new_field_first_time_s
        } else {
            p.mag_new_field_time_s
        };
        if self.candidate_time_s >= needed_s || self.disturbed_time_s >= p.mag_reject_timeout_s {
            self.reference = Some((norm, dip));
            self.candidate = None;
            self.candidate_time_s = 0.0;
            self.disturbed_time_s = 0.0;
            return MagVerdict::NewReference;
        }
        MagVerdict::Disturbed
    }
}
