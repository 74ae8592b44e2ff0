//! Measurement update: χ² innovation gating, Huber-like down-weighting and sequential scalar
//! Joseph-form updates in O(N²) each (primer eq. 2.49–2.50; Bierman 1977 for the sequential
//! processing of uncorrelated components).

use nalgebra::{SMatrix, SVector};

use crate::math::sqrt;

/// What became of a measurement (or of one part of it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Used with its nominal noise.
    Accepted,
    /// Used with an inflated noise (NIS above the down-weighting quantile, or taken after
    /// too many consecutive rejections).
    DownWeighted,
    /// NIS above the χ² gate: not used.
    RejectedGate,
    /// A NaN or infinite value (or a σ ≤ 0): not used.
    RejectedInvalid,
    /// Time of validity older than `max_delay_s` behind the latest IMU sample.
    RejectedTooOld,
    /// Time of validity later than the latest IMU sample (feed the IMU first).
    RejectedAhead,
    /// The innovation covariance was not positive definite.
    RejectedNumerical,
    /// Not used because the filter is not aligned yet (it may have fed the alignment).
    NotAligned,
    /// Not used: this measurement is disabled in the parameters or not applicable now
    /// (e.g. magnetometer while moving).
    Unused,
}

impl Verdict {
    /// Whether the measurement changed the state.
    pub fn used(self) -> bool {
        matches!(self, Verdict::Accepted | Verdict::DownWeighted)
    }

    /// Whether the measurement was refused as an outlier or as invalid.
    pub fn rejected(self) -> bool {
        matches!(
            self,
            Verdict::RejectedGate
                | Verdict::RejectedInvalid
                | Verdict::RejectedTooOld
                | Verdict::RejectedAhead
                | Verdict::RejectedNumerical
        )
    }
}

/// The outcome of one vector measurement part (e.g. GNSS position).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartOutcome {
    /// What happened.
    pub verdict: Verdict,
    /// Normalized innovation squared `yᵀ S⁻¹ y` with the nominal noise (NaN if not computed).
    pub nis: f64,
    /// Degrees of freedom of the NIS.
    pub dof: u8,
    /// Factor applied to the measurement noise R (1 unless down-weighted).
    pub r_scale: f64,
    /// Innovation `y = z − h(x̂)` per component, in the measurement's unit (NED m for a GNSS
    /// position, NED m/s for its velocity); NaN past the measurement's size (at most three
    /// are kept) or when not computed.
    pub innovation: [f64; 3],
    /// `√S_ii` of each innovation component, with `S = H P Hᵀ + R` and the nominal noise
    /// (primer eq. 2.49); NaN like [`innovation`](Self::innovation).
    pub innovation_sigma: [f64; 3],
}

impl PartOutcome {
    /// A part not processed for `verdict`.
    pub fn skipped(verdict: Verdict, dof: u8) -> Self {
        Self {
            verdict,
            nis: f64::NAN,
            dof,
            r_scale: 1.0,
            innovation: [f64::NAN; 3],
            innovation_sigma: [f64::NAN; 3],
        }
    }
}

/// Which measurement an outcome belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeasurementKind {
    /// GNSS position (main) and velocity (second).
    Gnss,
    /// Dual-antenna heading (main) and pitch (second).
    Heading,
    /// Magnetometer heading.
    Magnetometer,
    /// Barometric altitude.
    Baro,
    /// Zero-velocity update (main) and zero-angular-rate update (second).
    Zupt,
    /// Non-holonomic constraint.
    Nhc,
    /// Wheel odometer forward speed.
    Odometer,
    /// True airspeed.
    Airspeed,
    /// DVL body-frame velocity.
    Dvl,
}

/// The report of one measurement call: every rejection is visible here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementOutcome {
    /// Which measurement.
    pub kind: MeasurementKind,
    /// Its time of validity, s.
    pub t_valid_s: f64,
    /// Main part (position, heading, …).
    pub main: PartOutcome,
    /// Second part when the measurement has one (GNSS velocity, antenna pitch, ZARU).
    pub second: Option<PartOutcome>,
}

impl MeasurementOutcome {
    /// Whether any part changed the state.
    pub fn used(&self) -> bool {
        self.main.verdict.used() || self.second.is_some_and(|s| s.verdict.used())
    }

    /// Whether any part was rejected.
    pub fn rejected(&self) -> bool {
        self.main.verdict.rejected() || self.second.is_some_and(|s| s.verdict.rejected())
    }

    /// An outcome with every part set to `verdict`.
    pub fn all(
        kind: MeasurementKind,
        t_valid_s: f64,
        verdict: Verdict,
        dof: u8,
        second_dof: Option<u8>,
    ) -> Self {
        Self {
            kind,
            t_valid_s,
            main: PartOutcome::skipped(verdict, dof),
            second: second_dof.map(|d| PartOutcome::skipped(verdict, d)),
        }
    }
}

/// A linearized vector measurement with `M` uncorrelated components:
/// innovation `y = z − h(x̂)`, Jacobian rows `H` (w.r.t. the error state), noise variances.
pub(crate) struct Linearized<const N: usize, const M: usize> {
    pub y: SVector<f64, M>,
    pub h: [SVector<f64, N>; M],
    pub r: SVector<f64, M>,
}

/// Gating thresholds for one NIS.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Gate {
    pub reject_nis: f64,
    pub downweight_nis: f64,
    /// Take the measurement (down-weighted) even above the gate.
    pub force: bool,
}

/// Gates `m` against `p` and, if it passes, updates `p` and accumulates the correction into
/// `dx` by sequential scalar Joseph updates.
pub(crate) fn gate_and_update<const N: usize, const M: usize>(
    p: &mut SMatrix<f64, N, N>,
    dx: &mut SVector<f64, N>,
    m: &Linearized<N, M>,
    gate: Gate,
) -> PartOutcome {
    let dof = M as u8;
    // Joint innovation covariance S = H P Hᵀ + R.
    let mut s = SMatrix::<f64, M, M>::zeros();
    for i in 0..M {
        let ph = p_times_sparse(p, &m.h[i]);
        for j in 0..M {
            s[(j, i)] = m.h[j].dot(&ph);
        }
        s[(i, i)] += m.r[i];
    }
    let mut innovation = [f64::NAN; 3];
    let mut innovation_sigma = [f64::NAN; 3];
    for i in 0..M.min(3) {
        innovation[i] = m.y[i];
        innovation_sigma[i] = sqrt(s[(i, i)].max(0.0));
    }
    let part = |verdict, nis, r_scale| PartOutcome {
        verdict,
        nis,
        dof,
        r_scale,
        innovation,
        innovation_sigma,
    };
    let Some(chol) = s.cholesky() else {
        return part(Verdict::RejectedNumerical, f64::NAN, 1.0);
    };
    let nis = m.y.dot(&chol.solve(&m.y));
    if !nis.is_finite() {
        return part(Verdict::RejectedNumerical, f64::NAN, 1.0);
    }
    let (verdict, r_scale) = if nis > gate.reject_nis && !gate.force {
        return part(Verdict::RejectedGate, nis, 1.0);
    } else if nis > gate.downweight_nis {
        (Verdict::DownWeighted, nis / gate.downweight_nis)
    } else {
        (Verdict::Accepted, 1.0)
    };
    for i in 0..M {
        let yi = m.y[i] - m.h[i].dot(dx);
        scalar_joseph(p, dx, &m.h[i], yi, m.r[i] * r_scale);
    }
    part(verdict, nis, r_scale)
}

/// One scalar update in Joseph form, O(N²): with `a = P h`, `s = hᵀ a + r`, `K = a / s`,
/// `P⁺ = (I − K hᵀ) P (I − K hᵀ)ᵀ + r K Kᵀ = P − K aᵀ − a Kᵀ + s K Kᵀ` (exact for any gain)
/// `= P − (K wᵀ + w Kᵀ)` with `w = a − ½ s K`. Each entry is `P_ij − (K_i w_j + w_i K_j)`,
/// the same two products summed in either order for `(i, j)` and `(j, i)`, so `P⁺` stays
/// exactly symmetric. `a` skips the zero entries of `h` (most rows touch a few states).
pub(crate) fn scalar_joseph<const N: usize>(
    p: &mut SMatrix<f64, N, N>,
    dx: &mut SVector<f64, N>,
    h: &SVector<f64, N>,
    y: f64,
    r: f64,
) {
    let a = p_times_sparse(p, h);
    let s = h.dot(&a) + r;
    if !(s > 0.0 && s.is_finite()) {
        return;
    }
    let k = a / s;
    *dx += k * y;
    let w = a - k * (0.5 * s);
    let (ks, ws) = (k.as_slice(), w.as_slice());
    for (col, (&kj, &wj)) in p.as_mut_slice().chunks_exact_mut(N).zip(ks.iter().zip(ws)) {
        for ((pij, ki), wi) in col.iter_mut().zip(ks).zip(ws) {
            *pij -= ki * wj + wi * kj;
        }
    }
}

/// `P h`, skipping the zero entries of `h`.
fn p_times_sparse<const N: usize>(p: &SMatrix<f64, N, N>, h: &SVector<f64, N>) -> SVector<f64, N> {
    let mut a = SVector::<f64, N>::zeros();
    for (col, &hj) in p.as_slice().chunks_exact(N).zip(h.as_slice()) {
        if hj != 0.0 {
            for (ai, pij) in a.as_mut_slice().iter_mut().zip(col) {
                *ai += pij * hj;
            }
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_outcome_carries_the_innovation_and_the_square_root_of_s() {
        // P = diag(4, 9), H picks both states, R = diag(5, 16): S = diag(9, 25) (primer eq.
        // 2.49), so √S = (3, 5); y = (1, −2) gives NIS = 1/9 + 4/25.
        let mut p = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::from([4.0, 9.0]));
        let mut dx = SVector::<f64, 2>::zeros();
        let m = Linearized {
            y: SVector::from([1.0, -2.0]),
            h: [SVector::from([1.0, 0.0]), SVector::from([0.0, 1.0])],
            r: SVector::from([5.0, 16.0]),
        };
        let gate = Gate {
            reject_nis: 100.0,
            downweight_nis: 100.0,
            force: false,
        };
        let o = gate_and_update(&mut p, &mut dx, &m, gate);
        assert_eq!(o.verdict, Verdict::Accepted);
        assert!((o.nis - (1.0 / 9.0 + 4.0 / 25.0)).abs() < 1e-12);
        assert_eq!(o.innovation[..2], [1.0, -2.0]);
        assert!(o.innovation[2].is_nan(), "two components only");
        assert!((o.innovation_sigma[0] - 3.0).abs() < 1e-12);
        assert!((o.innovation_sigma[1] - 5.0).abs() < 1e-12);
        // A rejected measurement keeps its innovation for the report.
        let strict = Gate {
            reject_nis: 0.1,
            ..gate
        };
        let o = gate_and_update(&mut p, &mut dx, &m, strict);
        assert_eq!(o.verdict, Verdict::RejectedGate);
        assert_eq!(o.innovation[..2], [1.0, -2.0]);
    }
}
