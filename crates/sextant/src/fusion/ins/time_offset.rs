//! IMU–GNSS time offset by matching turns: the GNSS course against the integrated gyro rate
//! about the vertical, over the whole record, for every trial offset.
//!
//! Both sides see the same turns whatever the IMU's mounting: the rate about the vertical is
//! the gyro vector projected on the sensor-frame up direction (the specific force low-passed
//! with a 30 s time constant: gravity's reaction, the accelerations averaged out), and the GNSS
//! course `χ = atan2(v_E, v_N)` turns with the vehicle's heading when it does not slip. With
//! the integrated rate about up `Ψ(t) = ∫ ω_b · u_b dt` and a trial offset δ (a GNSS time
//! tag `t` is the instant of IMU time tag `t + δ`), the course of each moving epoch `k` of a
//! window (at most 30 s of fixes faster than the threshold) is fitted as
//!
//! ```text
//! χ_k = −(1 + s) Ψ(t_k + δ) + c₀ + c₁ (t_k − t₀) + e_k(δ)
//! ```
//!
//! (heading offset `c₀`, gyro bias `c₁`, scale factor `s`, least squares per window). The
//! offset minimises `J(δ) = Σ e_k²` over a 10 ms grid, then a 1 ms grid around its best point,
//! refined by the parabola through the best
//! three points; its 1-σ is `√(2 (J/ν) / J'')` (ν degrees of freedom; Gauss–Newton
//! curvature). A heading error is sensitive to δ through the turn rate itself (`∂e/∂δ = Ψ̇`),
//! so a few turns fix δ to milliseconds; straight driving leaves `J` flat and no estimate.

use crate::math::{atan2, hypot, sqrt, wrap_pi};
use alloc::vec::Vec;
use nalgebra::{Matrix3, Vector3};

/// Time constant of the low-pass that finds the sensor-frame up direction, s: long, so that
/// the centripetal tilt of the specific force in a turn averages out (a lagging tilt would
/// scale the rate differently entering and leaving the turn, which biases the offset).
const UP_TAU_S: f64 = 30.0;
/// Grid step of the offset search, s.
const GRID_S: f64 = 0.001;
/// The coarse search steps this many grid steps (10 ms; `J` is smooth at that scale).
const COARSE_STEPS: i64 = 10;
/// Fewest GNSS epochs in motion for an estimate.
const MIN_EPOCHS: usize = 20;
/// Longest window of the heading match, s (its heading offset, gyro bias and scale factor
/// are fitted per window, so gyro drift and scale errors do not accumulate).
const WINDOW_S: f64 = 30.0;
/// Speed from which a fix's course gets the full weight, m/s.
const FULL_WEIGHT_SPEED_M_S: f64 = 10.0;
/// Fewest epochs in a window.
const MIN_WINDOW_EPOCHS: usize = 10;
/// Least RMS course rate (rad/s, 1.7 °/s) for the offset to be observable.
const MIN_TURN_RMS_RAD_S: f64 = 0.03;

/// An estimated IMU–GNSS time offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeOffset {
    /// GNSS time tag + offset = IMU time tag of the same instant, s.
    pub offset_s: f64,
    /// 1-σ of the offset, s.
    pub sigma_s: f64,
    /// GNSS epochs in the match.
    pub epochs: usize,
}

/// Collects IMU rates and GNSS velocities, then estimates the offset
/// ([`TimeOffsetEstimator::estimate`]). Memory: two values per IMU sample and three per fix.
#[derive(Debug, Clone, Default)]
pub struct TimeOffsetEstimator {
    imu_t_s: Vec<f64>,
    /// Integrated rate about up, rad.
    up_angle_rad: Vec<f64>,
    f_lp_b_m_s2: Option<Vector3<f64>>,
    last_imu_t_s: Option<f64>,
    /// GNSS epochs: time, course (rad), horizontal speed (m/s).
    gnss: Vec<(f64, f64, f64)>,
}

impl TimeOffsetEstimator {
    /// An empty estimator.
    pub fn new() -> Self {
        Self::default()
    }

    /// One IMU sample at `t_s`: mean angular rate and specific force over the interval ending
    /// there, sensor frame. Non-finite samples and times that do not increase are skipped.
    pub fn push_imu(&mut self, t_s: f64, gyro_rad_s: &Vector3<f64>, accel_m_s2: &Vector3<f64>) {
        let finite = t_s.is_finite()
            && gyro_rad_s.iter().all(|v| v.is_finite())
            && accel_m_s2.iter().all(|v| v.is_finite());
        if !finite || self.last_imu_t_s.is_some_and(|t0| t_s <= t0) {
            return;
        }
        let dt = self.last_imu_t_s.map_or(0.0, |t0| t_s - t0);
        self.last_imu_t_s = Some(t_s);
        let a = (dt / UP_TAU_S).min(1.0);
        let f = match self.f_lp_b_m_s2 {
            Some(f) => f + (accel_m_s2 - f) * a,
            None => *accel_m_s2,
        };
        self.f_lp_b_m_s2 = Some(f);
        let norm = f.norm();
        let rate_up = if norm > 0.0 {
            gyro_rad_s.dot(&f) / norm
        } else {
            0.0
        };
        let prev = self.up_angle_rad.last().copied().unwrap_or(0.0);
        self.imu_t_s.push(t_s);
        self.up_angle_rad.push(prev + rate_up * dt);
    }

    /// One GNSS velocity (NED, m/s) with its time tag; only fixes faster than the caller's
    /// speed threshold should be passed (the course of a slow fix is noise).
    pub fn push_gnss(&mut self, t_s: f64, v_ned_m_s: &Vector3<f64>) {
        if t_s.is_finite() && v_ned_m_s.iter().all(|v| v.is_finite()) {
            let speed = hypot(v_ned_m_s.x, v_ned_m_s.y);
            self.gnss
                .push((t_s, atan2(v_ned_m_s.y, v_ned_m_s.x), speed));
        }
    }

    /// `Ψ(t)` by linear interpolation (`None` outside the IMU span).
    fn angle_at(&self, t_s: f64) -> Option<f64> {
        let t = &self.imu_t_s;
        if t.len() < 2 || t_s < t[0] || t_s > t[t.len() - 1] {
            return None;
        }
        let i = t.partition_point(|&x| x <= t_s).clamp(1, t.len() - 1);
        let (t0, t1) = (t[i - 1], t[i]);
        let (a0, a1) = (self.up_angle_rad[i - 1], self.up_angle_rad[i]);
        Some(a0 + (a1 - a0) * (t_s - t0) / (t1 - t0))
    }

    /// Windows of GNSS epochs for the match: runs of fixes faster than `min_speed_m_s` at most
    /// 1 s apart, the course unwrapped, cut into pieces of at most [`WINDOW_S`] with at least
    /// [`MIN_WINDOW_EPOCHS`] each. Each epoch is (time, unwrapped course, weight): the course
    /// noise is the velocity noise over the speed, so the weight is the speed² (capped at
    /// [`FULL_WEIGHT_SPEED_M_S`], above which slip rather than noise limits the course).
    fn windows(&self, min_speed_m_s: f64) -> Vec<Vec<(f64, f64, f64)>> {
        let mut out: Vec<Vec<(f64, f64, f64)>> = Vec::new();
        let mut cur: Vec<(f64, f64, f64)> = Vec::new();
        let mut flush = |cur: &mut Vec<(f64, f64, f64)>| {
            if cur.len() >= MIN_WINDOW_EPOCHS {
                out.push(core::mem::take(cur));
            }
            cur.clear();
        };
        for &(t, course, speed) in &self.gnss {
            if speed < min_speed_m_s {
                flush(&mut cur);
                continue;
            }
            let w = speed.min(FULL_WEIGHT_SPEED_M_S).powi(2);
            match cur.last() {
                Some(&(t0, c0, _)) if t - t0 <= 1.0 && t > t0 => {
                    if t - cur[0].0 > WINDOW_S {
                        flush(&mut cur);
                    }
                    cur.push((t, c0 + wrap_pi(course - c0), w));
                }
                _ => {
                    flush(&mut cur);
                    cur.push((t, course, w));
                }
            }
        }
        flush(&mut cur);
        out
    }

    /// `J(δ)` and its degrees of freedom: the sum over the windows of the weighted
    /// least-squares residual of `χ_k + Ψ(t_k + δ)` on `[1, t_k − t_0, Ψ(t_k + δ)]` (heading offset, gyro
    /// bias, scale factor per window).
    fn cost(&self, windows: &[Vec<(f64, f64, f64)>], delta_s: f64) -> (f64, usize) {
        let mut j = 0.0;
        let mut dof = 0usize;
        'windows: for w in windows {
            let mut ata = Matrix3::<f64>::zeros();
            let mut atb = Vector3::<f64>::zeros();
            let mut btb = 0.0;
            for &(t, chi, wt) in w {
                let Some(psi) = self.angle_at(t + delta_s) else {
                    continue 'windows;
                };
                let a = Vector3::new(1.0, t - w[0].0, psi);
                let y = chi + psi;
                ata += a * a.transpose() * wt;
                atb += a * (y * wt);
                btb += y * y * wt;
            }
            let Some(ch) = ata.cholesky() else {
                continue;
            };
            j += btb - atb.dot(&ch.solve(&atb));
            dof += w.len() - 3;
        }
        if dof == 0 {
            return (f64::INFINITY, 0);
        }
        (j, dof)
    }

    /// The offset within ±`max_offset_s` from the GNSS epochs faster than `min_speed_m_s`.
    /// `None` when fewer than 20 epochs remain, when the course hardly turns (RMS course
    /// rate under 1.7 °/s) or when the best offset lies on the edge of the search.
    pub fn estimate(&self, max_offset_s: f64, min_speed_m_s: f64) -> Option<TimeOffset> {
        let (Some(&t_first), Some(&t_last)) = (self.imu_t_s.first(), self.imu_t_s.last()) else {
            return None;
        };
        // Only windows inside the IMU span at every trial offset: the same terms for all δ.
        let mut windows = self.windows(min_speed_m_s);
        windows.retain(|w| {
            w[0].0 - max_offset_s >= t_first && w[w.len() - 1].0 + max_offset_s <= t_last
        });
        let epochs: usize = windows.iter().map(Vec::len).sum();
        if epochs < MIN_EPOCHS || max_offset_s.is_nan() || max_offset_s <= 0.0 {
            return None;
        }
        let (mut turn2, mut n_rates) = (0.0, 0usize);
        for w in &windows {
            for p in w.windows(2) {
                let r = (p[1].1 - p[0].1) / (p[1].0 - p[0].0);
                turn2 += r * r;
                n_rates += 1;
            }
        }
        if n_rates == 0 || sqrt(turn2 / n_rates as f64) < MIN_TURN_RMS_RAD_S {
            return None;
        }
        let steps = (max_offset_s / GRID_S) as i64;
        let j = |k: i64| self.cost(&windows, k as f64 * GRID_S);
        let search = |ks: &mut dyn Iterator<Item = i64>| {
            let mut best = (i64::MIN, f64::INFINITY, 0usize);
            for k in ks {
                let (c, n) = j(k);
                if n > 0 && c < best.1 {
                    best = (k, c, n);
                }
            }
            best
        };
        // Coarse grid, then every millisecond around its best point.
        let coarse = search(&mut (-steps..=steps).step_by(COARSE_STEPS as usize)).0;
        if coarse == i64::MIN {
            return None;
        }
        let fine = (coarse - COARSE_STEPS).max(-steps)..=(coarse + COARSE_STEPS).min(steps);
        let (k, j0, n) = search(&mut fine.into_iter());
        if k == i64::MIN || k.abs() == steps {
            return None;
        }
        let (jm, jp) = (j(k - 1).0, j(k + 1).0);
        let second = jp - 2.0 * j0 + jm;
        if second.is_nan() || second <= 0.0 {
            return None;
        }
        let shift = (0.5 * (jm - jp) / second).clamp(-1.0, 1.0);
        let curv = second / (GRID_S * GRID_S);
        Some(TimeOffset {
            offset_s: (k as f64 + shift) * GRID_S,
            sigma_s: sqrt(2.0 * (j0 / n as f64) / curv),
            epochs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use crate::sim::rng::SimRng;

    /// A vehicle turning with the yaw rate `r(t) = 0.3 sin(0.4 t)` rad/s at 10 m/s, its IMU
    /// mounted on its side (sensor y = up), IMU time tags `lag_s` behind the truth.
    fn scenario(lag_s: f64) -> TimeOffsetEstimator {
        let mut est = TimeOffsetEstimator::new();
        let mut rng = SimRng::stream(3, 0);
        let rate = |t: f64| 0.3 * sin(0.4 * t);
        // Heading: ∫ r dt = 0.75 (1 − cos 0.4 t).
        let heading = |t: f64| 0.75 * (1.0 - cos(0.4 * t));
        for k in 1..=12_000 {
            let t = k as f64 * 0.01;
            // Sensor y is up: a rate about down r reads −r on y; specific force +g on y.
            let gyro =
                Vector3::new(0.0, -rate(t - 0.005), 0.0) + rng.normal3(&Vector3::repeat(0.002));
            let acc = Vector3::new(0.0, 9.81, 0.0) + rng.normal3(&Vector3::repeat(0.05));
            est.push_imu(t + lag_s, &gyro, &acc);
        }
        for k in 0..=600 {
            let t = k as f64 * 0.2;
            let h = heading(t);
            let v = Vector3::new(10.0 * cos(h), 10.0 * sin(h), 0.0)
                + rng.normal3(&Vector3::repeat(0.05));
            est.push_gnss(t, &v);
        }
        est
    }

    #[test]
    fn a_100_ms_offset_is_found_to_a_millisecond() {
        // Course noise 5 mrad per fix over about 400 moving fixes: σ ≈ 1 ms.
        for lag_s in [0.1, -0.06] {
            let e = scenario(lag_s).estimate(0.5, 1.0).unwrap();
            assert!((e.offset_s - lag_s).abs() < 0.003, "{e:?}");
            assert!(e.sigma_s > 2e-4 && e.sigma_s < 0.002, "{e:?}");
            assert!((e.offset_s - lag_s).abs() < 3.0 * e.sigma_s, "{e:?}");
        }
    }

    #[test]
    fn straight_driving_or_too_few_fixes_give_no_estimate() {
        let mut est = TimeOffsetEstimator::new();
        for k in 1..=1000 {
            est.push_imu(
                k as f64 * 0.01,
                &Vector3::zeros(),
                &Vector3::new(0.0, 0.0, -9.81),
            );
        }
        for k in 0..50 {
            est.push_gnss(k as f64 * 0.2, &Vector3::new(10.0, 0.0, 0.0));
        }
        assert_eq!(est.estimate(0.5, 1.0), None);
        assert_eq!(TimeOffsetEstimator::new().estimate(0.5, 1.0), None);
    }
}
