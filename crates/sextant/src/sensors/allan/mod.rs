//! Allan-family deviations of rate data (primer §3.2.3) and noise identification.
//!
//! The input is a rate record (gyro rad/s, accelerometer m/s², any unit `u`) sampled every
//! `tau0_s`. It is integrated once into a "phase" — the cumulative sum of the mean-removed
//! samples, `s_k = Σ_{i<k} (ω_i − ω̄)`, `s_0 = 0`, summed plainly within blocks of 256 samples
//! with the block offsets compensated (Neumaier), so that rounding does not grow with the
//! record length — and every deviation at `τ = m·τ0` is an O(N) pass over differences of `s`
//! at lags `m`, 2`m`, 3`m` (NIST SP 1065, eqs. 11, 14, 20; the phase there is `x = τ0·s`, and
//! `τ0` cancels). Gap-free Allan and Hadamard curves sweep all τ together, block by block, so
//! the whole curve costs about one pass over `s` from memory plus one stream per lag beyond
//! the block; squares are summed in lanes per block of 256, block sums compensated.
//!
//! - overlapping Allan: `σ²(τ) = Σ (s_{i+2m} − 2 s_{i+m} + s_i)² / (2 n m²)`, `n = N+1 − 2m`;
//! - modified Allan: `Mod σ²(τ) = Σ_j (Σ_{i=j}^{j+m−1} (s_{i+2m} − 2 s_{i+m} + s_i))² / (2 n m⁴)`,
//!   `n = N+2 − 3m`, the inner sums by a compensated running update;
//! - overlapping Hadamard: `H σ²(τ) = Σ (s_{i+3m} − 3 s_{i+2m} + 3 s_{i+m} − s_i)² / (6 n m²)`,
//!   `n = N+1 − 3m`.
//!
//! These are the estimators of the Python package allantools (`oadev`, `mdev`, `ohdev` with
//! `data_type="freq"`), which the tests reproduce to 1e-10 relative on 10⁵ samples. On 10⁷
//! samples this code stays within 3e-13 of an extended-precision evaluation while allantools'
//! float64 cumulative sum drifts by 1.4e-10 (`bench/allan/run.py`, `docs/calibration.md`).
//!
//! **Gaps.** NaN samples are allowed: a NaN contributes zero to `s`, and every summand whose
//! span of rate samples (`2m` samples for Allan, `3m − 1` for modified Allan, `3m` for
//! Hadamard) contains a
//! NaN is left out; `n` is then the count of valid summands at that τ, reported per point as
//! [`AllanPoint::n_terms`], and the NaN count as [`AllanCurve::n_nan`]. The mean is that of the
//! valid samples. Leading and trailing NaNs therefore act as a trimmed record. ±∞ is an error.
//! Points with fewer than two valid summands are dropped (as allantools does).
//!
//! **Memory.** One `f64` per sample for `s` (plus the positions of the NaNs).
//! [`PhaseRecord::from_rate`] borrows the input and copies it once into `s`;
//! [`PhaseRecord::from_rate_vec`] integrates in the caller's vector, so 10⁸ samples need
//! 800 MB in all.

mod confidence;
mod config;
mod identify;

pub use confidence::{chi_squared_quantile, edf_greenhall, edf_simple, NoiseExponent};
pub use config::{ImuNoiseConfig, SensorNoise};
pub use identify::{
    identify_noise, AccelDatasheet, BiasInstability, FittedLine, GyroDatasheet, NoiseTerms,
    MIN_FIT_POINTS,
};

use alloc::vec::Vec;

use crate::math::{ceil, log10, powf, round, sqrt};

/// Errors of Allan-variance computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AllanError {
    /// The sample period is not a positive finite number.
    #[error("sample period tau0_s = {0} s is invalid: expected a positive finite number")]
    BadSamplePeriod(f64),
    /// A sample is infinite.
    #[error("sample {index} is {value}: expected a finite number (NaN marks a gap)")]
    InfiniteSample {
        /// Index of the offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Too few valid samples to form any deviation.
    #[error("only {valid} valid (non-NaN) samples: need at least {needed}")]
    TooFewSamples {
        /// Valid samples found.
        valid: usize,
        /// Samples needed.
        needed: usize,
    },
    /// No τ of the grid has two or more valid summands.
    #[error(
        "no averaging time of the grid has two or more valid summands (record of {0} samples)"
    )]
    EmptyCurve(usize),
    /// The confidence level is not in (0, 1).
    #[error("confidence level {0} is invalid: expected a number in (0, 1), e.g. 0.683")]
    BadConfidence(f64),
    /// The τ grid is invalid.
    #[error("invalid tau grid: {0}")]
    BadGrid(&'static str),
    /// The deviation curve has too few points for noise identification.
    #[error("the deviation curve has {0} points: noise identification needs at least 3")]
    CurveTooShort(usize),
}

/// Which member of the Allan family to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeviationKind {
    /// Overlapping Allan deviation (NIST SP 1065 eq. 11; allantools `oadev`).
    Overlapping,
    /// Modified Allan deviation (NIST SP 1065 eq. 14; allantools `mdev`).
    Modified,
    /// Overlapping Hadamard deviation (NIST SP 1065 eq. 20; allantools `ohdev`).
    Hadamard,
}

impl DeviationKind {
    /// Number of rate samples spanned by one summand at averaging factor `m`.
    fn span(self, m: usize) -> usize {
        match self {
            DeviationKind::Overlapping => 2 * m,
            DeviationKind::Hadamard => 3 * m,
            DeviationKind::Modified => 3 * m - 1,
        }
    }

    /// Number of summands at factor `m` for `n_phase = N + 1` phase points (before gaps).
    fn n_terms(self, n_phase: usize, m: usize) -> usize {
        match self {
            DeviationKind::Overlapping => n_phase.saturating_sub(2 * m),
            DeviationKind::Hadamard => n_phase.saturating_sub(3 * m),
            DeviationKind::Modified => (n_phase + 1).saturating_sub(3 * m),
        }
    }

    /// Log-log slope of this deviation for a power-law rate noise `S(f) ∝ f^α`
    /// (NIST SP 1065 Table 2 / Fig. 13).
    fn slope_of(self, alpha: i32) -> f64 {
        let mu = match self {
            // σ² ∝ τ^μ, μ = −α − 1 for −3 ≤ α ≤ 1, μ = −2 for α = 2.
            DeviationKind::Overlapping | DeviationKind::Hadamard => {
                if alpha >= 1 {
                    -2.0
                } else {
                    -(alpha as f64) - 1.0
                }
            }
            DeviationKind::Modified => -(alpha as f64) - 1.0,
        };
        mu / 2.0
    }
}

/// The averaging factors `m` (τ = m·τ0) at which to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum TauGrid {
    /// m = 1, 2, 4, 8, … (allantools `taus="octave"`).
    Octave,
    /// `k` points per decade: m = round(10^(i/k)), deduplicated, i = 0, 1, …
    PerDecade(u32),
    /// Explicit averaging factors (sorted and deduplicated; 0 is an error).
    Factors(Vec<usize>),
}

impl TauGrid {
    /// The sorted, deduplicated averaging factors for a record of `n_samples` samples, keeping
    /// only `m` with at least two summands for `kind`.
    pub fn factors(&self, n_samples: usize, kind: DeviationKind) -> Result<Vec<usize>, AllanError> {
        let n_phase = n_samples + 1;
        let mut ms: Vec<usize> = match self {
            TauGrid::Octave => {
                let mut v = Vec::new();
                let mut m = 1usize;
                while m <= n_phase {
                    v.push(m);
                    m *= 2;
                }
                v
            }
            TauGrid::PerDecade(k) => {
                if *k == 0 {
                    return Err(AllanError::BadGrid(
                        "PerDecade(0): need at least 1 per decade",
                    ));
                }
                let mut v = Vec::new();
                let max_i = ceil(log10(n_phase as f64) * (*k as f64)) as u32;
                for i in 0..=max_i {
                    let m = round(powf(10.0, i as f64 / *k as f64)) as usize;
                    if m <= n_phase {
                        v.push(m);
                    }
                }
                v
            }
            TauGrid::Factors(f) => {
                if f.contains(&0) {
                    return Err(AllanError::BadGrid("averaging factor 0 is not allowed"));
                }
                f.clone()
            }
        };
        ms.sort_unstable();
        ms.dedup();
        ms.retain(|&m| kind.n_terms(n_phase, m) >= 2);
        Ok(ms)
    }
}

/// One point of a deviation curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllanPoint {
    /// Averaging time τ = m·τ0 in seconds.
    pub tau_s: f64,
    /// Averaging factor m.
    pub m: usize,
    /// The deviation, in the unit of the input rate.
    pub deviation: f64,
    /// Number of valid summands used.
    pub n_terms: usize,
    /// Equivalent degrees of freedom used for the confidence interval.
    pub edf: f64,
    /// Noise type assumed for the EDF (from the curve's local slope).
    pub noise: NoiseExponent,
    /// Lower end of the confidence interval.
    pub deviation_lo: f64,
    /// Upper end of the confidence interval.
    pub deviation_hi: f64,
}

/// A deviation curve over a τ grid.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanCurve {
    /// Which deviation.
    pub kind: DeviationKind,
    /// Sample period in seconds.
    pub tau0_s: f64,
    /// Number of input samples, NaNs included.
    pub n_samples: usize,
    /// Number of NaN samples (gaps).
    pub n_nan: usize,
    /// Two-sided confidence level of the intervals (e.g. 0.683).
    pub confidence: f64,
    /// The points, by increasing τ.
    pub points: Vec<AllanPoint>,
}

/// A rate record integrated once (see the module documentation), ready for any deviation.
#[derive(Debug, Clone)]
pub struct PhaseRecord {
    /// `s_k = Σ_{i<k} (ω_i − ω̄)` with NaN samples counted as 0; `N + 1` values.
    cumsum: Vec<f64>,
    /// Sorted indices of the NaN samples.
    nan_at: Vec<usize>,
    tau0_s: f64,
    mean: f64,
}

impl PhaseRecord {
    /// Integrates a rate record sampled every `tau0_s` seconds (straight into a new phase
    /// buffer; see [`Self::from_rate_vec`] to reuse the caller's buffer instead).
    ///
    /// Errors: invalid `tau0_s`, an infinite sample, or fewer than 3 valid samples.
    pub fn from_rate(rate: &[f64], tau0_s: f64) -> Result<Self, AllanError> {
        let (mean, nan_at) = scan(rate, tau0_s)?;
        // One pass from the caller's slice into fresh memory (zeroed on demand by the system).
        let mut cumsum = alloc::vec![0.0; rate.len() + 1];
        let mut offset = Kahan::default();
        for (block, phase) in rate.chunks(BLOCK).zip(cumsum.chunks_mut(BLOCK)) {
            offset.add(integrate_block(block, offset, mean, phase));
        }
        cumsum[rate.len()] = offset.sum();
        Ok(Self::from_phase(cumsum, nan_at, tau0_s, mean))
    }

    /// As [`Self::from_rate`], but integrates in place in the caller's buffer, so a record of
    /// N samples needs 8(N + 1) bytes in all instead of twice that. Give the vector a capacity
    /// of at least `N + 1` (`Vec::with_capacity(n + 1)`) or the final push reallocates it.
    ///
    /// Errors: as [`Self::from_rate`].
    pub fn from_rate_vec(rate: Vec<f64>, tau0_s: f64) -> Result<Self, AllanError> {
        let (mean, nan_at) = scan(&rate, tau0_s)?;
        Ok(Self::integrate(rate, nan_at, tau0_s, mean))
    }

    /// Replaces `buf[k]` (the rate) by `s_k` and appends `s_N`. Blocks of [`BLOCK`] samples are
    /// summed plainly from the block start (one addition per sample on the dependency chain);
    /// the running offset of the blocks is a compensated sum, so the error does not grow with
    /// the record length.
    fn integrate(mut buf: Vec<f64>, nan_at: Vec<usize>, tau0_s: f64, mean: f64) -> Self {
        let mut offset = Kahan::default();
        for block in buf.chunks_mut(BLOCK) {
            let mut rates = [0.0; BLOCK];
            let rates = &mut rates[..block.len()];
            rates.copy_from_slice(block);
            offset.add(integrate_block(rates, offset, mean, block));
        }
        buf.push(offset.sum());
        Self::from_phase(buf, nan_at, tau0_s, mean)
    }

    /// The record of an integrated phase buffer.
    fn from_phase(cumsum: Vec<f64>, nan_at: Vec<usize>, tau0_s: f64, mean: f64) -> Self {
        PhaseRecord {
            cumsum,
            nan_at,
            tau0_s,
            mean,
        }
    }

    /// Number of input samples (NaNs included).
    pub fn n_samples(&self) -> usize {
        self.cumsum.len() - 1
    }

    /// The integrated phase `s_0 … s_N` (see the module documentation).
    pub fn phase(&self) -> &[f64] {
        &self.cumsum
    }

    /// Number of NaN samples.
    pub fn n_nan(&self) -> usize {
        self.nan_at.len()
    }

    /// Mean of the valid samples (removed before integration).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Sample period in seconds.
    pub fn tau0_s(&self) -> f64 {
        self.tau0_s
    }

    /// The deviation at one averaging factor `m`: `(deviation, valid summands)`, or `None` when
    /// fewer than two summands are valid.
    pub fn deviation_at(&self, kind: DeviationKind, m: usize) -> Option<(f64, usize)> {
        if m == 0 {
            return None;
        }
        let n = kind.n_terms(self.cumsum.len(), m);
        if n < 2 {
            return None;
        }
        let span = kind.span(m);
        let (sum_sq, count) = match kind {
            DeviationKind::Overlapping => self.sum_squares(n, m, span, allan_term),
            DeviationKind::Hadamard => self.sum_squares(n, m, span, hadamard_term),
            DeviationKind::Modified => self.modified_sum_squares(n, m, span),
        };
        finish(kind, m, sum_sq, count)
    }

    /// [`Self::deviation_at`] for every factor of `ms` (sorted, each ≥ 1). Gap-free Allan and
    /// Hadamard records are swept once in blocks of `SWEEP_BLOCK` (2¹⁴) summands: for each block
    /// every `m` adds its terms while the block's part of `s` is still in cache, so the small
    /// factors cost one pass over `s` in all and a large factor streams only `s_{i+m}`, … .
    /// The summation order, hence the result, is exactly that of the per-`m` evaluation, so
    /// any split of the factors (over threads, say) gives the same numbers. Always inlined, so
    /// a caller compiled for wider vector registers (the Python package's AVX2 sweep) gets the
    /// loops in them, with the same arithmetic in the same order.
    #[inline(always)]
    pub fn deviations_at(&self, kind: DeviationKind, ms: &[usize]) -> Vec<Option<(f64, usize)>> {
        if !self.nan_at.is_empty() || kind == DeviationKind::Modified {
            return ms.iter().map(|&m| self.deviation_at(kind, m)).collect();
        }
        let n_phase = self.cumsum.len();
        let ns: Vec<usize> = ms.iter().map(|&m| kind.n_terms(n_phase, m)).collect();
        let mut totals = alloc::vec![Kahan::default(); ms.len()];
        let n_max = ns.iter().copied().max().unwrap_or(0);
        let s = &self.cumsum;
        let mut start = 0;
        while start < n_max {
            for ((&m, &n), total) in ms.iter().zip(&ns).zip(totals.iter_mut()) {
                if start >= n || m == 0 {
                    continue;
                }
                let end = (start + SWEEP_BLOCK).min(n);
                match kind {
                    DeviationKind::Hadamard => blocked_sum_squares(
                        total,
                        [0, 1, 2, 3].map(|k| &s[start + k * m..end + k * m]),
                        hadamard_term,
                    ),
                    _ => blocked_sum_squares(
                        total,
                        [0, 1, 2].map(|k| &s[start + k * m..end + k * m]),
                        allan_term,
                    ),
                }
            }
            start += SWEEP_BLOCK;
        }
        ms.iter()
            .zip(ns)
            .zip(totals)
            .map(|((&m, n), total)| {
                if n < 2 {
                    None
                } else {
                    finish(kind, m, total.sum(), n)
                }
            })
            .collect()
    }

    /// Σ term(i)² over i < n whose rate span `[i, i + span)` has no NaN; returns (sum, count).
    /// `term(parts, i)` reads `parts[k][i] = s_{i+km}`, k < K.
    fn sum_squares<const K: usize>(
        &self,
        n: usize,
        m: usize,
        span: usize,
        term: impl Fn(&[&[f64]; K], usize) -> f64,
    ) -> (f64, usize) {
        let s = &self.cumsum;
        let mut k = 0;
        let parts: [&[f64]; K] = [(); K].map(|_| {
            let p = &s[k * m..k * m + n];
            k += 1;
            p
        });
        let mut total = Kahan::default();
        if self.nan_at.is_empty() {
            blocked_sum_squares(&mut total, parts, term);
            (total.sum(), n)
        } else {
            let mut gaps = GapCursor::new(&self.nan_at);
            let mut count = 0;
            for i in 0..n {
                if gaps.clear(i, span) {
                    let d = term(&parts, i);
                    total.add(d * d);
                    count += 1;
                }
            }
            (total.sum(), count)
        }
    }

    /// The modified-Allan sum of squared inner sums, with a compensated running inner sum.
    fn modified_sum_squares(&self, n: usize, m: usize, span: usize) -> (f64, usize) {
        let s = &self.cumsum;
        let d = |i: usize| s[i + 2 * m] - 2.0 * s[i + m] + s[i];
        let mut inner = Kahan::default();
        for i in 0..m {
            inner.add(d(i));
        }
        let mut total = Kahan::default();
        let mut gaps = GapCursor::new(&self.nan_at);
        let mut count = 0;
        for j in 0..n {
            if j > 0 {
                // inner_j = inner_{j−1} + d(j−1+m) − d(j−1)
                let k = j - 1;
                inner.add((s[k + 3 * m] - s[k]) - 3.0 * (s[k + 2 * m] - s[k + m]));
            }
            if gaps.clear(j, span) {
                let v = inner.sum();
                total.add(v * v);
                count += 1;
            }
        }
        (total.sum(), count)
    }

    /// The deviation curve of `kind` over `grid`, with confidence intervals at `confidence`
    /// (two-sided, e.g. 0.683) from the χ² distribution with the EDF of Greenhall & Riley
    /// ([`edf_greenhall`]) for the overlapping Allan deviation, [`edf_simple`] for the others.
    pub fn deviation(
        &self,
        kind: DeviationKind,
        grid: &TauGrid,
        confidence: f64,
    ) -> Result<AllanCurve, AllanError> {
        let ms = grid.factors(self.n_samples(), kind)?;
        let values = self.deviations_at(kind, &ms);
        self.curve_from(kind, &ms, values, confidence)
    }

    /// The curve of [`Self::deviation`] from the values [`Self::deviations_at`] returned for
    /// the factors `ms` (sorted): τ, the confidence intervals at `confidence` and the noise
    /// exponents, points without a value left out.
    ///
    /// Errors: `confidence` outside (0, 1), or no point has a value.
    pub fn curve_from(
        &self,
        kind: DeviationKind,
        ms: &[usize],
        values: Vec<Option<(f64, usize)>>,
        confidence: f64,
    ) -> Result<AllanCurve, AllanError> {
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(AllanError::BadConfidence(confidence));
        }
        let raw: Vec<(usize, f64, usize)> = ms
            .iter()
            .zip(values)
            .filter_map(|(&m, r)| r.map(|(dev, count)| (m, dev, count)))
            .collect();
        if raw.is_empty() {
            return Err(AllanError::EmptyCurve(self.n_samples()));
        }
        let n_phase = self.n_samples() + 1;
        let mut points = Vec::with_capacity(raw.len());
        for (idx, &(m, dev, count)) in raw.iter().enumerate() {
            let noise = NoiseExponent::from_slope(kind, local_slope(&raw, idx));
            let edf = match kind {
                DeviationKind::Overlapping => edf_greenhall(n_phase, m, noise),
                _ => edf_simple(n_phase, m, noise),
            };
            let (lo, hi) = confidence::interval(dev, edf, confidence);
            points.push(AllanPoint {
                tau_s: m as f64 * self.tau0_s,
                m,
                deviation: dev,
                n_terms: count,
                edf,
                noise,
                deviation_lo: lo,
                deviation_hi: hi,
            });
        }
        Ok(AllanCurve {
            kind,
            tau0_s: self.tau0_s,
            n_samples: self.n_samples(),
            n_nan: self.n_nan(),
            confidence,
            points,
        })
    }
}

/// Computes a deviation curve of a rate record in one call (see [`PhaseRecord`]).
pub fn allan_deviation(
    rate: &[f64],
    tau0_s: f64,
    kind: DeviationKind,
    grid: &TauGrid,
    confidence: f64,
) -> Result<AllanCurve, AllanError> {
    PhaseRecord::from_rate(rate, tau0_s)?.deviation(kind, grid, confidence)
}

/// Σ term(parts[·][i])² over equal-length slices: blocks of 256 summed plainly in [`LANES`]
/// lanes (so the loop vectorizes and does not wait on one addition chain), the block sums
/// compensated.
#[inline(always)]
fn blocked_sum_squares<const K: usize>(
    total: &mut Kahan,
    parts: [&[f64]; K],
    term: impl Fn(&[&[f64]; K], usize) -> f64,
) {
    let n = parts.iter().map(|p| p.len()).min().unwrap_or(0);
    let mut start = 0;
    while start < n {
        let end = (start + BLOCK).min(n);
        let block: [&[f64]; K] = parts.map(|p| &p[start..end]);
        let len = end - start;
        let mut lanes = [0.0f64; LANES];
        let mut i = 0;
        while i + LANES <= len {
            // Slices of exactly LANES: one bounds check per part, then straight-line lane code.
            let quad: [&[f64]; K] = block.map(|p| &p[i..i + LANES]);
            for (l, lane) in lanes.iter_mut().enumerate() {
                let d = term(&quad, l);
                *lane += d * d;
            }
            i += LANES;
        }
        while i < len {
            let d = term(&block, i);
            lanes[0] += d * d;
            i += 1;
        }
        total.add(pairwise(&lanes));
        start = end;
    }
}

/// Independent accumulators of [`blocked_sum_squares`] (enough to hide the addition latency).
const LANES: usize = 8;

/// Pairwise sum of the lanes.
#[inline(always)]
fn pairwise(l: &[f64; LANES]) -> f64 {
    ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
}

/// Summands of [`blocked_sum_squares`] per block (a multiple of it divides [`SWEEP_BLOCK`]).
const BLOCK: usize = 256;

/// Summands per block of the all-τ sweep: 2¹⁴ values of `s` (128 KiB) per stream, so the
/// streams of all factors below it stay in the L2 cache.
const SWEEP_BLOCK: usize = 64 * BLOCK;

/// The overlapping-Allan second difference of the phase, `s_{i+2m} − 2 s_{i+m} + s_i`, grouped
/// as a difference of first differences (less cancellation).
#[inline(always)]
fn allan_term(s: &[&[f64]; 3], i: usize) -> f64 {
    let (a, b, c) = (s[0][i], s[1][i], s[2][i]);
    (c - b) - (b - a)
}

/// The Hadamard third difference `s_{i+3m} − 3 s_{i+2m} + 3 s_{i+m} − s_i`.
#[inline(always)]
fn hadamard_term(s: &[&[f64]; 4], i: usize) -> f64 {
    let (a, b, c, d) = (s[0][i], s[1][i], s[2][i], s[3][i]);
    (d - a) - 3.0 * (c - b)
}

/// The deviation from a sum of squared differences over `count` summands at factor `m`
/// (NIST SP 1065 eqs. 11, 14, 20 normalisations), `None` below two summands.
fn finish(kind: DeviationKind, m: usize, sum_sq: f64, count: usize) -> Option<(f64, usize)> {
    if count < 2 {
        return None;
    }
    let mf = m as f64;
    let var = match kind {
        DeviationKind::Overlapping => sum_sq / (2.0 * count as f64 * mf * mf),
        DeviationKind::Hadamard => sum_sq / (6.0 * count as f64 * mf * mf),
        DeviationKind::Modified => sum_sq / (2.0 * count as f64 * mf * mf * mf * mf),
    };
    Some((sqrt(var), count))
}

/// Checks `tau0_s` and the samples; returns the mean of the valid samples and the positions of
/// the NaNs. The common all-finite case is one vectorizable pass (4 lanes per block of
/// [`BLOCK`], block sums compensated); a non-finite total sends it to the sample-by-sample scan.
fn scan(rate: &[f64], tau0_s: f64) -> Result<(f64, Vec<usize>), AllanError> {
    if !(tau0_s.is_finite() && tau0_s > 0.0) {
        return Err(AllanError::BadSamplePeriod(tau0_s));
    }
    let mut total = Kahan::default();
    for block in rate.chunks(BLOCK) {
        let mut lanes = [0.0f64; 4];
        let mut quads = block.chunks_exact(4);
        for q in &mut quads {
            for (lane, &x) in lanes.iter_mut().zip(q) {
                *lane += x;
            }
        }
        for &x in quads.remainder() {
            lanes[0] += x;
        }
        total.add((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]));
    }
    let mut nan_at = Vec::new();
    let sum = if total.sum().is_finite() {
        total.sum()
    } else {
        let mut slow = Kahan::default();
        for (index, &value) in rate.iter().enumerate() {
            if value.is_nan() {
                nan_at.push(index);
            } else if value.is_infinite() {
                return Err(AllanError::InfiniteSample { index, value });
            } else {
                slow.add(value);
            }
        }
        slow.sum()
    };
    let valid = rate.len() - nan_at.len();
    if valid < 3 {
        return Err(AllanError::TooFewSamples { valid, needed: 3 });
    }
    Ok((sum / valid as f64, nan_at))
}

/// Log-log slope of the curve at point `idx` from its neighbours (one-sided at the ends);
/// 0 for a single point.
fn local_slope(raw: &[(usize, f64, usize)], idx: usize) -> f64 {
    if raw.len() < 2 {
        return 0.0;
    }
    let a = idx.saturating_sub(1);
    let b = (idx + 1).min(raw.len() - 1);
    let (ma, da, _) = raw[a];
    let (mb, db, _) = raw[b];
    if da <= 0.0 || db <= 0.0 {
        return 0.0;
    }
    (log10(db) - log10(da)) / (log10(mb as f64) - log10(ma as f64))
}

/// One block of the integration: `phase[i] = offset + Σ_{j<i} (rate[j] − mean)` (NaN counted
/// as 0), summed plainly from the block start (one addition per sample on the dependency
/// chain) and added to the compensated offset of the blocks before; returns the block's sum.
#[inline(always)]
fn integrate_block(rate: &[f64], offset: Kahan, mean: f64, phase: &mut [f64]) -> f64 {
    let (hi, lo) = (offset.sum, offset.comp);
    let mut local = 0.0;
    for (&x, v) in rate.iter().zip(phase) {
        *v = hi + (lo + local);
        local += if x.is_nan() { 0.0 } else { x - mean };
    }
    local
}

/// Kahan–Babuška (Neumaier) compensated sum.
#[derive(Debug, Default, Clone, Copy)]
struct Kahan {
    sum: f64,
    comp: f64,
}

impl Kahan {
    #[inline(always)]
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if crate::math::abs(self.sum) >= crate::math::abs(x) {
            self.comp += (self.sum - t) + x;
        } else {
            self.comp += (x - t) + self.sum;
        }
        self.sum = t;
    }

    #[inline(always)]
    fn sum(&self) -> f64 {
        self.sum + self.comp
    }
}

/// Walks the sorted NaN positions alongside a monotone index.
struct GapCursor<'a> {
    nan_at: &'a [usize],
    next: usize,
}

impl<'a> GapCursor<'a> {
    fn new(nan_at: &'a [usize]) -> Self {
        GapCursor { nan_at, next: 0 }
    }

    /// True when no NaN lies in `[i, i + span)`; `i` must not decrease between calls.
    fn clear(&mut self, i: usize, span: usize) -> bool {
        while self.next < self.nan_at.len() && self.nan_at[self.next] < i {
            self.next += 1;
        }
        self.next >= self.nan_at.len() || self.nan_at[self.next] >= i + span
    }
}
