//! The aiding-sensor updates of [`GnssIns`]: wheel odometer, true airspeed and DVL velocity,
//! each gated by its χ² NIS like GNSS (down-weighted above the down-weighting quantile,
//! taken after `max_consecutive_rejections`), at its time of validity.

use super::super::aiding::{AidingEstimates, AIDING_STATES};
use super::super::gating::{Linearized, MeasurementKind, MeasurementOutcome, Verdict};
use super::super::measurement::{airspeed, dvl, odometer};
use super::GnssIns;
use crate::math::sqrt;
use nalgebra::Vector3;

/// Consecutive gate rejections per aiding sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Rejections {
    odometer: u32,
    airspeed: u32,
    dvl: u32,
}

impl<const N: usize> GnssIns<N> {
    /// Gates and applies one aiding measurement of `kind` with `dof` components at `t_s`;
    /// `model` linearizes it at the nominal state there (`None`: not applicable now).
    fn aiding_update<const M: usize>(
        &mut self,
        kind: MeasurementKind,
        t_s: f64,
        valid: bool,
        counter: fn(&mut Rejections) -> &mut u32,
        model: impl FnOnce(&Self, &super::Snapshot) -> Option<Linearized<N, M>>,
    ) -> MeasurementOutcome {
        let dof = M as u8;
        if !valid {
            return MeasurementOutcome::all(kind, t_s, Verdict::RejectedInvalid, dof, None);
        }
        let (snap, delay) = match self.prepare(t_s) {
            Ok(x) => x,
            Err(v) => return MeasurementOutcome::all(kind, t_s, v, dof, None),
        };
        let Some(m) = model(self, &snap) else {
            return MeasurementOutcome::all(kind, t_s, Verdict::Unused, dof, None);
        };
        let force = *counter(&mut self.aiding_rejections) >= self.params.max_consecutive_rejections;
        let main = self.update(m, delay, force);
        Self::count(counter(&mut self.aiding_rejections), &main);
        MeasurementOutcome {
            kind,
            t_valid_s: t_s,
            main,
            second: None,
        }
    }

    /// A wheel-odometer forward speed (m/s, signed, at its time of validity `t_s`), with the
    /// odometer's lever arm and noise from [`super::super::AidingParams`].
    pub fn odometer(&mut self, t_s: f64, speed_m_s: f64) -> MeasurementOutcome {
        self.aiding_update(
            MeasurementKind::Odometer,
            t_s,
            speed_m_s.is_finite(),
            |r| &mut r.odometer,
            |f, snap| {
                let a = &f.params.aiding;
                Some(odometer::odometer(
                    &f.layout,
                    snap,
                    &f.state.mounting_rad,
                    f.state.aiding.odometer_scale,
                    &a.odometer_lever_arm_b_m,
                    speed_m_s,
                    a.odometer_sigma_m_s,
                ))
            },
        )
    }

    /// A true airspeed, m/s (unused below `airspeed_min_m_s`): observes the wind when the
    /// aiding block is present.
    pub fn airspeed(&mut self, t_s: f64, airspeed_m_s: f64) -> MeasurementOutcome {
        self.aiding_update(
            MeasurementKind::Airspeed,
            t_s,
            airspeed_m_s.is_finite() && airspeed_m_s >= 0.0,
            |r| &mut r.airspeed,
            |f, snap| {
                let a = &f.params.aiding;
                airspeed::airspeed(
                    &f.layout,
                    snap,
                    &f.state.aiding,
                    airspeed_m_s,
                    a.airspeed_sigma_m_s,
                    a.airspeed_min_m_s,
                )
            },
        )
    }

    /// A DVL bottom-track velocity in the DVL axes, m/s.
    pub fn dvl(&mut self, t_s: f64, v_dvl_m_s: &Vector3<f64>) -> MeasurementOutcome {
        self.aiding_update(
            MeasurementKind::Dvl,
            t_s,
            v_dvl_m_s.iter().all(|c| c.is_finite()),
            |r| &mut r.dvl,
            |f, snap| {
                let a = &f.params.aiding;
                Some(dvl::dvl(
                    &f.layout,
                    snap,
                    &f.si.aiding.c_db,
                    f.state.aiding.dvl_scale,
                    &a.dvl_lever_arm_b_m,
                    v_dvl_m_s,
                    a.dvl_sigma_m_s,
                ))
            },
        )
    }

    /// The aiding states with their 1-σ (`None` without the aiding block or before
    /// alignment).
    pub fn aiding_estimates(&self) -> Option<AidingEstimates> {
        let k = self.layout.aiding.filter(|_| self.is_aligned())?;
        let mut sigma = [0.0; AIDING_STATES];
        for (i, s) in sigma.iter_mut().enumerate() {
            *s = sqrt(self.p[(k + i, k + i)].max(0.0));
        }
        Some(AidingEstimates {
            states: self.state.aiding,
            sigma,
        })
    }
}
