//! Batch processing and the offline forward-backward smoother.

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};

use super::filter::{
    attitude_bias_block, lead, propagated_covariance, Ahrs, AhrsCovariance, Propagation, Status,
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
    /// The forward filter's status for this sample.
    pub status: Status,
}

impl AhrsEstimate {
    /// The current estimate of `ahrs` (its latency-compensated
    /// [`q_nb_output`](Ahrs::q_nb_output)), with the `status` its last update returned.
    pub fn of(ahrs: &Ahrs, status: Status) -> Self {
        Self {
            q_nb: ahrs.q_nb_output(),
            gyr_bias_rad_s: ahrs.gyr_bias_rad_s(),
            gyr_bias_sigma_rad_s: ahrs.gyr_bias_sigma_rad_s(),
            attitude_cov: ahrs.covariance().fixed_view::<3, 3>(0, 0).into_owned(),
            status,
        }
    }
}

fn new_filter(params: Params, use_mag: bool) -> Result<Ahrs, AhrsError> {
    if use_mag {
        Ahrs::new(params)
    } else {
        Ahrs::new_6axis(params)
    }
}

/// Runs the real-time filter over `samples` (what [`Ahrs::update`] gives sample by sample).
pub fn run_batch(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut ahrs = new_filter(params, use_mag)?;
    Ok(forward(&mut ahrs, samples))
}

fn forward(ahrs: &mut Ahrs, samples: &[AhrsSample]) -> Vec<AhrsEstimate> {
    samples
        .iter()
        .map(|s| {
            let status = ahrs.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), s.mag_ut.as_ref(), s.dt_s);
            AhrsEstimate::of(ahrs, status)
        })
        .collect()
}

/// Heading residuals of the magnetometer samples the forward filter used, against the
/// smoothed attitudes `est`, low-passed forward and backward; true where they exceed
/// [`Params::offline_mag_outlier_rad`].
fn mag_outliers(
    params: Params,
    samples: &[AhrsSample],
    est: &[AhrsEstimate],
) -> Result<Vec<bool>, AhrsError> {
    let ahrs = Ahrs::new(params)?;
    let residual: Vec<Option<(f64, f64)>> = samples
        .iter()
        .zip(est)
        .map(|(s, e)| {
            let m = s.mag_ut.filter(|_| e.status.mag_used)?;
            Some((s.dt_s, ahrs.heading_residual(&e.q_nb, &m)?))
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

/// Number of elements in the upper triangle of the 6×6 covariance.
const UPPER: usize = 21;

/// What the backward pass keeps of one forward sample besides its [`AhrsEstimate`]: the
/// filtered covariance P_k (upper triangle; the filter keeps P exactly symmetric) and the
/// propagation that led to the sample (None where the chain breaks: skipped samples,
/// initializations, time jumps). 208 bytes instead of the 6×6 P_k, P⁻_k and Φ_k.
#[derive(Debug, Clone, Copy)]
struct Node {
    p_upper: [f64; UPPER],
    propagation: Option<Propagation>,
}

fn pack(p: &AhrsCovariance) -> [f64; UPPER] {
    let mut out = [0.0; UPPER];
    let mut n = 0;
    for i in 0..6 {
        for j in i..6 {
            out[n] = p[(i, j)];
            n += 1;
        }
    }
    out
}

fn unpack(upper: &[f64; UPPER]) -> AhrsCovariance {
    let mut p = AhrsCovariance::zeros();
    let mut n = 0;
    for i in 0..6 {
        for j in i..6 {
            p[(i, j)] = upper[n];
            p[(j, i)] = upper[n];
            n += 1;
        }
    }
    p
}

/// One Rauch–Tung–Striebel step in error-state form: the smoothed (attitude, bias) at k from
/// the filtered one at k (`filtered`, with covariance `p_k`), the propagation to k + 1 and the
/// smoothed state at k + 1 (`next`). P⁻ and Φ are recomputed exactly as the filter formed
/// them ([`propagated_covariance`]); the predicted bias is the filtered one (a random walk
/// propagates unchanged). `None` if P⁻ is not positive definite.
fn rts_step(
    params: &Params,
    filtered: (UnitQuaternion<f64>, Vector3<f64>),
    p_k: &AhrsCovariance,
    propagation: &Propagation,
    next: (UnitQuaternion<f64>, Vector3<f64>),
) -> Option<(UnitQuaternion<f64>, Vector3<f64>)> {
    let (q_f, b_f) = filtered;
    let p_pred = propagated_covariance(p_k, &propagation.q_nb, propagation.dt_s, params);
    // Cᵀ = (P⁻)⁻¹ Φ P_k, with Φ = [[I, G], [0, I]].
    let mut phi = AhrsCovariance::identity();
    phi.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&attitude_bias_block(&propagation.q_nb, propagation.dt_s));
    let c_t = p_pred.cholesky()?.solve(&(phi * p_k));
    let mut e = SMatrix::<f64, 6, 1>::zeros();
    let dtheta = (next.0 * propagation.q_nb.inverse()).scaled_axis();
    e.fixed_view_mut::<3, 1>(0, 0).copy_from(&dtheta);
    e.fixed_view_mut::<3, 1>(3, 0).copy_from(&(next.1 - b_f));
    let d = c_t.tr_mul(&e);
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(d[0], d[1], d[2])) * q_f;
    Some((q, b_f + Vector3::new(d[3], d[4], d[5])))
}

/// The forward filter (offline densities, one Kalman step per sample) and the RTS pass; the
/// samples marked in `mag_mask` are given to the filter without magnetometer.
fn forward_backward(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
    mag_mask: Option<&[bool]>,
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut ahrs = new_filter(params, use_mag)?;
    ahrs.offline = true;
    ahrs.record_propagation = true;
    let mut out = Vec::with_capacity(samples.len());
    let mut nodes = Vec::with_capacity(samples.len());
    for (k, s) in samples.iter().enumerate() {
        let masked = mag_mask.is_some_and(|m| m[k]);
        let mag = if masked { None } else { s.mag_ut.as_ref() };
        let mut status = ahrs.update(&s.gyr_rad_s, s.acc_m_s2.as_ref(), mag, s.dt_s);
        status.mag_disturbed |= masked;
        let mut estimate = AhrsEstimate::of(&ahrs, status);
        estimate.q_nb = ahrs.q_nb();
        out.push(estimate);
        nodes.push(Node {
            p_upper: pack(ahrs.covariance()),
            propagation: ahrs.propagation,
        });
    }
    // Smoothed state at k + 1 (attitude, bias).
    let Some(last) = out.last() else {
        return Ok(out);
    };
    let mut next = (last.q_nb, last.gyr_bias_rad_s);
    for k in (0..samples.len() - 1).rev() {
        let filtered = (out[k].q_nb, out[k].gyr_bias_rad_s);
        next = nodes[k + 1]
            .propagation
            .and_then(|prop| rts_step(&params, filtered, &unpack(&nodes[k].p_upper), &prop, next))
            .unwrap_or(filtered);
        out[k].q_nb = next.0;
        out[k].gyr_bias_rad_s = next.1;
    }
    Ok(out)
}

/// Offline smoothing: the real-time filter forward, then a Rauch–Tung–Striebel pass backwards
/// over its stored filtered and predicted states (error-state form): with
/// C_k = P_k Φ_{k+1}ᵀ (P⁻_{k+1})⁻¹ and the smoothed-minus-predicted error
/// e_{k+1} = (log(q^s_{k+1} ⊗ (q⁻_{k+1})⁻¹), b^s_{k+1} − b⁻_{k+1}), the smoothed state is
/// q^s_k = exp(δθ) ⊗ q_k, b^s_k = b_k + δb with (δθ, δb) = C_k e_{k+1}.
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
/// Samples the forward filter skipped, initializations and time jumps break the chain: the
/// smoother restarts from the filtered state there.
pub fn smooth(
    params: Params,
    use_mag: bool,
    samples: &[AhrsSample],
) -> Result<Vec<AhrsEstimate>, AhrsError> {
    let mut out = forward_backward(params, use_mag, samples, None)?;
    let n = samples.len();
    if n == 0 {
        return Ok(out);
    }
    if use_mag && params.offline_mag_outlier_rad > 0.0 {
        let outliers = mag_outliers(params, samples, &out)?;
        if outliers.iter().any(|&o| o) {
            out = forward_backward(params, use_mag, samples, Some(&outliers))?;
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
