//! Batch processing and the offline forward-backward smoother.

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::filter::{
    attitude_bias_block, estimates_hard_iron, lead, propagated_covariance, Ahrs, Covariance,
    ErrorState, Filter, Propagation, Status, ATTITUDE_STATES, HARD_IRON_STATES,
};
use super::params::{AhrsError, Params};
use crate::math::abs;

/// One input sample for batch processing: sensor-frame gyro (rad/s), optional accelerometer
/// (m/s²) and magnetometer (µT), and the time since the previous sample (s; ignored for the
/// first sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AhrsSample {
    /// Angular rate, rad/s.
    pub gyr_rad_s: Vector3<f64>,
    /// Specific force, m/s² (`None` or non-finite: no gravity update).
    pub acc_m_s2: Option<Vector3<f64>>,
    /// Magnetic flux density, µT (`None` or non-finite: no heading update).
    pub mag_ut: Option<Vector3<f64>>,
    /// Time since the previous sample, s.
    pub dt_s: f64,
}

/// One output of batch processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AhrsEstimate {
    /// Orientation body → NED.
    pub q_nb: UnitQuaternion<f64>,
    /// Gyro bias estimate, rad/s.
    pub gyr_bias_rad_s: Vector3<f64>,
    /// 1σ of the gyro bias, rad/s.
    pub gyr_bias_sigma_rad_s: Vector3<f64>,
    /// Covariance of the NED attitude error (rad²).
    pub attitude_cov: Matrix3<f64>,
    /// Online hard-iron estimate, µT, sensor frame (zero when not estimated).
    pub mag_bias_ut: Vector3<f64>,
    /// 1σ of the online hard iron, µT (zero when not estimated).
    pub mag_bias_sigma_ut: Vector3<f64>,
    /// The forward filter's status for this sample.
    pub status: Status,
}

impl AhrsEstimate {
    /// [`AhrsEstimate::of`] for a filter instance of either size, with the attitude `q_nb`
    /// (the smoother's forward pass takes the state itself, not the latency-compensated one).
    pub(crate) fn of_filter<const N: usize>(
        ahrs: &Filter<N>,
        q_nb: UnitQuaternion<f64>,
        status: Status,
    ) -> Self {
        Self {
            q_nb,
            gyr_bias_rad_s: ahrs.gyr_bias_rad_s(),
            gyr_bias_sigma_rad_s: ahrs.gyr_bias_sigma_rad_s(),
            attitude_cov: ahrs.covariance().fixed_view::<3, 3>(0, 0).into_owned(),
            mag_bias_ut: ahrs.mag_bias_ut(),
            mag_bias_sigma_ut: ahrs.mag_bias_sigma_ut(),
            status,
        }
    }
}

/// Runs the real-time filter over `samples` (what [`Ahrs::update`] gives sample by sample).
pub fn run_batch(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut ahrs = if use_mag {
        Ahrs::new(params)?
    } else {
        Ahrs::new_6axis(params)?
    };
    Ok(samples
        .iter()
        .map(|s| {
            let status = ahrs.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
            AhrsEstimate::of(&ahrs, status)
        })
        .collect())
}

/// Heading residuals of the magnetometer samples the forward filter used, against the
/// smoothed attitudes `est`, low-passed forward and backward; true where they exceed
/// [`Params::offline_mag_outlier_rad`].
fn mag_outliers(
    params: Params,
    samples: &[AhrsSample],
    est: &[AhrsEstimate],
) -> Result<Vec<bool>, AhrsError> {
    // Only the filter's magnetometer calibration is used (the hard iron comes with `est`).
    let ahrs = Filter::<ATTITUDE_STATES>::new(params, true)?;
    let residual: Vec<Option<(f64, f64)>> = samples
        .iter()
        .zip(est)
        .map(|(s, e)| {
            let m = s.mag_ut.filter(|_| e.status.mag_used)?;
            Some((s.dt_s, ahrs.heading_residual(&e.q_nb, &e.mag_bias_ut, &m)?))
        })
        .collect();
    // First-order low-pass (gain Δt/(τ + Δt)) run forwards, then backwards over the forward
    // output: zero phase. Samples without a residual are passed over.
    let tau = params.offline_mag_outlier_tau_s;
    let gain = |dt: f64| if tau > 0.0 { dt / (tau + dt) } else { 1.0 };
    let mut forward_lp = vec![None; samples.len()];
    let mut state: Option<f64> = None;
    for (lp, r) in forward_lp.iter_mut().zip(&residual) {
        if let Some((dt, r)) = *r {
            let y = state.map_or(r, |y| y + gain(dt) * (r - y));
            state = Some(y);
            *lp = Some(y);
        }
    }
    let mut out = vec![false; samples.len()];
    let mut state: Option<f64> = None;
    for k in (0..samples.len()).rev() {
        if let Some(r) = forward_lp[k] {
            let dt = samples.get(k + 1).map_or(0.0, |s| s.dt_s);
            let y = state.map_or(r, |y| y + gain(dt) * (r - y));
            state = Some(y);
            out[k] = abs(y) > params.offline_mag_outlier_rad;
        }
    }
    Ok(out)
}

/// The nominal state the error state corrects: attitude, gyro bias (rad/s), hard iron (µT).
type Nominal = (UnitQuaternion<f64>, Vector3<f64>, Vector3<f64>);

fn nominal(e: &AhrsEstimate) -> Nominal {
    (e.q_nb, e.gyr_bias_rad_s, e.mag_bias_ut)
}

fn set_nominal(e: &mut AhrsEstimate, x: Nominal) {
    (e.q_nb, e.gyr_bias_rad_s, e.mag_bias_ut) = x;
}

/// A Kalman step (or an initialization) of the forward pass, as the backward pass needs it:
/// the sample it ran on, the filtered covariance P after it (its `U` = N(N + 1)/2 upper
/// triangle; the filter keeps P exactly symmetric) and the propagation that led to it, from
/// which P⁻ and Φ are formed again (None at an initialization, where the chain breaks).
#[derive(Debug, Clone, Copy)]
struct Node<const U: usize> {
    index: usize,
    p_upper: [f64; U],
    propagation: Option<Propagation>,
}

fn pack<const N: usize, const U: usize>(p: &Covariance<N>) -> [f64; U] {
    const { assert!(U == N * (N + 1) / 2) };
    let mut out = [0.0; U];
    let mut n = 0;
    for i in 0..N {
        for j in i..N {
            out[n] = p[(i, j)];
            n += 1;
        }
    }
    out
}

fn unpack<const N: usize, const U: usize>(upper: &[f64; U]) -> Covariance<N> {
    const { assert!(U == N * (N + 1) / 2) };
    let mut p = Covariance::<N>::zeros();
    let mut n = 0;
    for i in 0..N {
        for j in i..N {
            p[(i, j)] = upper[n];
            p[(j, i)] = upper[n];
            n += 1;
        }
    }
    p
}

/// (log(q_a ⊗ q_b⁻¹), b_a − b_b[, m_a − m_b]): the error state that takes state b to state a.
fn difference<const N: usize>(a: &Nominal, b: &Nominal) -> ErrorState<N> {
    let mut e = ErrorState::<N>::zeros();
    e.fixed_view_mut::<3, 1>(0, 0)
        .copy_from(&(a.0 * b.0.inverse()).scaled_axis());
    e.fixed_view_mut::<3, 1>(3, 0).copy_from(&(a.1 - b.1));
    if N == HARD_IRON_STATES {
        e.fixed_view_mut::<3, 1>(6, 0).copy_from(&(a.2 - b.2));
    }
    e
}

/// (exp(δθ) ⊗ q, b + δb[, m + δm]).
fn apply<const N: usize>(d: &ErrorState<N>, x: &Nominal) -> Nominal {
    let m = if N == HARD_IRON_STATES {
        x.2 + Vector3::new(d[6], d[7], d[8])
    } else {
        x.2
    };
    (
        UnitQuaternion::from_scaled_axis(Vector3::new(d[0], d[1], d[2])) * x.0,
        x.1 + Vector3::new(d[3], d[4], d[5]),
        m,
    )
}

/// The Rauch–Tung–Striebel correction of step k, C_k e_{k+1} with C_k = P_k Φᵀ (P⁻)⁻¹, from
/// its filtered covariance `p_k`, the propagation to step k + 1 and that step's
/// smoothed-minus-predicted error `e_next`. P⁻ and Φ are formed exactly as the filter formed
/// them ([`propagated_covariance`]). `None` if P⁻ is not positive definite.
fn rts_correction<const N: usize>(
    params: &Params,
    p_k: &Covariance<N>,
    propagation: &Propagation,
    e_next: &ErrorState<N>,
) -> Option<ErrorState<N>> {
    let p_pred = propagated_covariance(p_k, &propagation.q_nb, propagation.dt_s, params);
    // Cᵀ = (P⁻)⁻¹ Φ P_k, with Φ = [[I, G], [0, I]] (and I for the hard iron).
    let mut phi = Covariance::<N>::identity();
    phi.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&attitude_bias_block(&propagation.q_nb, propagation.dt_s));
    // Solved in place (the same arithmetic as `solve`, without its copy of the right side).
    let mut c_t = phi * p_k;
    p_pred.cholesky()?.solve_mut(&mut c_t);
    Some(c_t.tr_mul(e_next))
}

/// The forward filter (offline densities, a Kalman step per [`Params::update_period_s`]) and
/// the RTS pass over its steps; the samples marked in `mag_mask` are given to the filter
/// without magnetometer.
///
/// Between two steps the filter only integrates the gyro, so the smoothed error of a sample
/// there is interpolated linearly in time between the correction of the earlier step and the
/// smoothed-minus-predicted error of the later one (both relative to the same integrated
/// trajectory). A re-initialization or a reset of the hard-iron states (a jump of the
/// modelled field, which no covariance propagation describes) breaks the chain: the step
/// before it keeps its filtered state, as do the samples after the last step.
fn forward_backward<const N: usize, const U: usize>(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
    mag_mask: Option<&[bool]>,
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut ahrs = Filter::<N>::new(params, use_mag)?;
    ahrs.offline = true;
    ahrs.record_propagation = true;
    let mut out = Vec::with_capacity(samples.len());
    let mut nodes: Vec<Node<U>> = Vec::new();
    for (k, s) in samples.iter().enumerate() {
        let masked = mag_mask.is_some_and(|m| m[k]);
        let mag = if masked { None } else { s.mag_ut.as_ref() };
        let mut status = ahrs.update_aided(&s.gyr_rad_s, s.acc_m_s2.as_ref(), mag, None, s.dt_s);
        status.mag_disturbed |= masked;
        out.push(AhrsEstimate::of_filter(&ahrs, ahrs.q_nb(), status));
        if ahrs.propagation.is_some() || status.initialized {
            nodes.push(Node {
                index: k,
                p_upper: pack(ahrs.covariance()),
                propagation: ahrs.propagation.filter(|_| !status.mag_bias_reset),
            });
        }
    }
    // The later step while walking back: its index, propagation and smoothed-minus-predicted
    // error; None at the end and across a chain break.
    let mut later: Option<(usize, Propagation, ErrorState<N>)> = None;
    for (j, node) in nodes.iter().enumerate().rev() {
        let k = node.index;
        let filtered = nominal(&out[k]);
        let correction = later
            .and_then(|(_, prop, e)| {
                rts_correction(&params, &unpack::<N, U>(&node.p_upper), &prop, &e)
            })
            .unwrap_or_else(ErrorState::<N>::zeros);
        if let Some((k_next, prop, e)) = later {
            let mut elapsed_s = 0.0;
            let between = k + 1..k_next;
            for (est, s) in out[between.clone()].iter_mut().zip(&samples[between]) {
                if !est.status.skipped {
                    elapsed_s += s.dt_s;
                }
                let a = if prop.dt_s > 0.0 {
                    elapsed_s / prop.dt_s
                } else {
                    0.0
                };
                let d = correction * (1.0 - a) + e * a;
                set_nominal(est, apply(&d, &nominal(est)));
            }
        }
        let smoothed = apply(&correction, &filtered);
        set_nominal(&mut out[k], smoothed);
        // The prediction of this step started from the previous step's filtered biases.
        later = j.checked_sub(1).zip(node.propagation).map(|(prev, prop)| {
            let before = &out[nodes[prev].index];
            let predicted = (prop.q_nb, before.gyr_bias_rad_s, before.mag_bias_ut);
            (k, prop, difference(&smoothed, &predicted))
        });
    }
    Ok(out)
}

/// [`forward_backward`] with the filter instance [`Ahrs::new`] would pick: 9 error states
/// with online hard iron, else 6.
fn forward_backward_picked(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
    mag_mask: Option<&[bool]>,
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    if use_mag && estimates_hard_iron(&params) {
        forward_backward::<HARD_IRON_STATES, 45>(params, use_mag, samples, mag_mask)
    } else {
        forward_backward::<ATTITUDE_STATES, 21>(params, use_mag, samples, mag_mask)
    }
}

/// Offline smoothing: the real-time filter forward, then a Rauch–Tung–Striebel pass backwards
/// over its Kalman steps (error-state form; between steps the error is interpolated, see
/// `forward_backward`): with
/// C_k = P_k Φ_{k+1}ᵀ (P⁻_{k+1})⁻¹ and the smoothed-minus-predicted error
/// e_{k+1} = (log(q^s_{k+1} ⊗ (q⁻_{k+1})⁻¹), b^s_{k+1} − b⁻_{k+1}, m^s_{k+1} − m⁻_{k+1})
/// (gyro bias b, online hard iron m), the smoothed state is q^s_k = exp(δθ) ⊗ q_k,
/// b^s_k = b_k + δb, m^s_k = m_k + δm with (δθ, δb, δm) = C_k e_{k+1}.
///
/// With [`Params::offline_mag_outlier_rad`] > 0, the magnetometer heading residuals against
/// this first solution are low-passed without phase shift (first-order, forward and back,
/// [`Params::offline_mag_outlier_tau_s`]); the samples where they exceed the threshold are
/// left out (flagged `mag_disturbed`) and both passes run again.
///
/// The mean recursion does not need the smoothed covariance, so it is not computed: the
/// `attitude_cov` and `gyr_bias_sigma_rad_s` of the result are the forward filter's (an upper
/// bound of the smoothed ones).
///
/// Initializations, time jumps and hard-iron resets break the chain: the smoother restarts
/// from the filtered state there. Samples the forward filter skipped keep the state they were given.
pub fn smooth(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut out = forward_backward_picked(params, use_mag, samples, None)?;
    let n = samples.len();
    if n == 0 {
        return Ok(out);
    }
    if use_mag && params.offline_mag_outlier_rad > 0.0 {
        let outliers = mag_outliers(params, samples, &out)?;
        if outliers.iter().any(|&o| o) {
            out = forward_backward_picked(params, use_mag, samples, Some(&outliers))?;
        }
    }
    // Latency compensation with the rate that follows each sample (the next sample's gyro,
    // which integrates the interval after this timestamp).
    let tau = params.sensor_latency_s;
    for k in 0..n {
        let gyr = samples[(k + 1).min(n - 1)].gyr_rad_s;
        if gyr.iter().all(|v| v.is_finite()) {
            out[k].q_nb = lead(&out[k].q_nb, &(gyr - out[k].gyr_bias_rad_s), tau);
        }
    }
    Ok(out)
}
