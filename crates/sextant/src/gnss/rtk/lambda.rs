//! Integer least-squares ambiguity resolution by the LAMBDA method: the float ambiguities' covariance
//! is factored Q = Lᵀ·D·L, decorrelated by integer Gauss transformations and permutations
//! (de Jonge & Tiberius 1996, "The LAMBDA method for integer ambiguity estimation", LGR 12,
//! §3), and the best candidates of the transformed problem are found by the depth-first
//! search with shrinking ellipsoid of MLAMBDA (Chang, Yang & Zhou 2005, J. Geodesy 79,
//! Algorithm 3 and §4). The candidates are mapped back through the unimodular transform.

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{DMatrix, DVector};

use super::RtkError;
use crate::math::{round, sqrt};

/// The best integer candidates of one resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidates {
    /// Candidate integer vectors, best first (each the length of the float vector).
    pub fixes: Vec<DVector<f64>>,
    /// Their squared distances (â − ǎ)ᵀ·Q⁻¹·(â − ǎ), ascending.
    pub squared_norms: Vec<f64>,
}

impl Candidates {
    /// The ratio test statistic: second-best over best squared norm (capped at 999.9; 0 with
    /// fewer than two candidates).
    pub fn ratio(&self) -> f64 {
        match self.squared_norms.as_slice() {
            [best, second, ..] if *best > 0.0 => (second / best).min(999.9),
            [_, _, ..] => 999.9,
            _ => 0.0,
        }
    }
}

fn failed(what: &'static str) -> RtkError {
    RtkError::Ambiguity(what)
}

/// Q = Lᵀ·diag(d)·L with L unit lower triangular, computed from the last row up (de Jonge &
/// Tiberius 1996, §3.3). Errors if Q is not positive definite.
fn ltdl(q: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>), RtkError> {
    let n = q.nrows();
    let mut a = q.clone();
    let mut l = DMatrix::zeros(n, n);
    let mut d = vec![0.0; n];
    for i in (0..n).rev() {
        d[i] = a[(i, i)];
        if !(d[i] > 0.0 && d[i].is_finite()) {
            return Err(failed("covariance not positive definite"));
        }
        let root = sqrt(d[i]);
        for j in 0..=i {
            l[(i, j)] = a[(i, j)] / root;
        }
        for j in 0..i {
            for k in 0..=j {
                a[(j, k)] -= l[(i, k)] * l[(i, j)];
            }
        }
        let lii = l[(i, i)];
        for j in 0..=i {
            l[(i, j)] /= lii;
        }
    }
    Ok((l, d))
}

/// Integer Gauss transformation of column `j` by row `i` of L, applied to Z as well.
fn gauss(l: &mut DMatrix<f64>, z: &mut DMatrix<f64>, i: usize, j: usize) {
    let mu = round(l[(i, j)]);
    if mu == 0.0 {
        return;
    }
    let n = l.nrows();
    for k in i..n {
        l[(k, j)] -= mu * l[(k, i)];
    }
    for k in 0..n {
        z[(k, j)] -= mu * z[(k, i)];
    }
}

/// Swaps ambiguities `j` and `j + 1`, updating L, D and Z; `delta` is the new D[j + 1].
fn permute(l: &mut DMatrix<f64>, d: &mut [f64], j: usize, delta: f64, z: &mut DMatrix<f64>) {
    let n = l.nrows();
    let eta = d[j] / delta;
    let lambda = d[j + 1] * l[(j + 1, j)] / delta;
    d[j] = eta * d[j + 1];
    d[j + 1] = delta;
    for k in 0..j {
        let (a0, a1) = (l[(j, k)], l[(j + 1, k)]);
        l[(j, k)] = -l[(j + 1, j)] * a0 + a1;
        l[(j + 1, k)] = eta * a0 + lambda * a1;
    }
    l[(j + 1, j)] = lambda;
    for k in j + 2..n {
        l.swap((k, j), (k, j + 1));
    }
    for k in 0..n {
        z.swap((k, j), (k, j + 1));
    }
}

/// Decorrelation: returns the reduced L and D and the unimodular Z with z = Zᵀ·a.
fn reduce(mut l: DMatrix<f64>, mut d: Vec<f64>) -> (DMatrix<f64>, Vec<f64>, DMatrix<f64>) {
    let n = d.len();
    let mut z = DMatrix::identity(n, n);
    if n < 2 {
        return (l, d, z);
    }
    let mut j = n as isize - 2;
    let mut k = n as isize - 2;
    while j >= 0 {
        let ju = j as usize;
        if j <= k {
            for i in ju + 1..n {
                gauss(&mut l, &mut z, i, ju);
            }
        }
        let delta = d[ju] + l[(ju + 1, ju)] * l[(ju + 1, ju)] * d[ju + 1];
        if delta + 1e-6 < d[ju + 1] {
            permute(&mut l, &mut d, ju, delta, &mut z);
            k = j;
            j = n as isize - 2;
        } else {
            j -= 1;
        }
    }
    (l, d, z)
}

fn sign(y: f64) -> f64 {
    if y <= 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The `m` integer vectors closest to `zs` in the metric of Lᵀ·D·L (MLAMBDA search), with
/// their squared distances, unsorted.
fn search(
    l: &DMatrix<f64>,
    d: &[f64],
    zs: &[f64],
    m: usize,
) -> Result<(Vec<Vec<f64>>, Vec<f64>), RtkError> {
    let n = d.len();
    let mut s = DMatrix::<f64>::zeros(n, n);
    let mut dist = vec![0.0; n];
    let mut zb = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut step = vec![0.0; n];
    let mut found: Vec<Vec<f64>> = Vec::with_capacity(m);
    let mut norms: Vec<f64> = Vec::with_capacity(m);
    let mut chi2 = f64::INFINITY;
    let mut worst = 0;
    let mut k = n - 1;
    zb[k] = zs[k];
    z[k] = round(zb[k]);
    let mut y = zb[k] - z[k];
    step[k] = sign(y);
    for _ in 0..10_000_000u32 {
        let new_dist = dist[k] + y * y / d[k];
        if new_dist < chi2 {
            if k != 0 {
                k -= 1;
                dist[k] = new_dist;
                for i in 0..=k {
                    s[(k, i)] = s[(k + 1, i)] + (z[k + 1] - zb[k + 1]) * l[(k + 1, i)];
                }
                zb[k] = zs[k] + s[(k, k)];
                z[k] = round(zb[k]);
                y = zb[k] - z[k];
                step[k] = sign(y);
            } else {
                if found.len() < m {
                    if found.is_empty() || new_dist > norms[worst] {
                        worst = found.len();
                    }
                    found.push(z.clone());
                    norms.push(new_dist);
                } else {
                    if new_dist < norms[worst] {
                        found[worst].copy_from_slice(&z);
                        norms[worst] = new_dist;
                        worst = (0..m)
                            .max_by(|&a, &b| norms[a].total_cmp(&norms[b]))
                            .unwrap_or(0);
                    }
                    chi2 = norms[worst];
                }
                z[0] += step[0];
                y = zb[0] - z[0];
                step[0] = -step[0] - sign(step[0]);
            }
        } else {
            if k == n - 1 {
                return Ok((found, norms));
            }
            k += 1;
            z[k] += step[k];
            y = zb[k] - z[k];
            step[k] = -step[k] - sign(step[k]);
        }
    }
    Err(failed("search did not terminate"))
}

/// The `m` (≥ 2 for a ratio test) best integer vectors for float ambiguities `a_float` with
/// covariance `q` (positive definite, same size), best first.
pub fn lambda(a_float: &DVector<f64>, q: &DMatrix<f64>, m: usize) -> Result<Candidates, RtkError> {
    let n = a_float.len();
    if n == 0 || m == 0 || q.nrows() != n || q.ncols() != n {
        return Err(failed("empty or mismatched ambiguity problem"));
    }
    if !a_float.iter().all(|v| v.is_finite()) {
        return Err(failed("non-finite float ambiguity"));
    }
    let (l, d) = ltdl(q)?;
    let (l, d, z) = reduce(l, d);
    // Transformed float ambiguities ẑ = Zᵀ·â.
    let zs: Vec<f64> = (z.transpose() * a_float).iter().copied().collect();
    let (found, norms) = search(&l, &d, &zs, m)?;
    let mut order: Vec<usize> = (0..found.len()).collect();
    order.sort_by(|&a, &b| norms[a].total_cmp(&norms[b]));
    // a = Z⁻ᵀ·z (Z is unimodular: the inverse is integer; rounding removes round-off).
    let zt_inv = z
        .transpose()
        .try_inverse()
        .ok_or(failed("singular transform"))?;
    let fixes = order
        .iter()
        .map(|&i| (&zt_inv * DVector::from_column_slice(&found[i])).map(round))
        .collect();
    let squared_norms = order.iter().map(|&i| norms[i]).collect();
    Ok(Candidates {
        fixes,
        squared_norms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three-dimensional example of de Jonge & Tiberius (1996, §4 and appendix) used
    /// throughout the LAMBDA literature (also in Teunissen's 1995 J. Geodesy paper).
    fn example() -> (DVector<f64>, DMatrix<f64>) {
        let q = DMatrix::from_row_slice(
            3,
            3,
            &[
                6.290, 5.978, 0.544, 5.978, 6.292, 2.340, 0.544, 2.340, 6.288,
            ],
        );
        (DVector::from_column_slice(&[5.45, 3.10, 2.97]), q)
    }

    fn quad(a: &DVector<f64>, c: &DVector<f64>, q_inv: &DMatrix<f64>) -> f64 {
        let r = a - c;
        (r.transpose() * q_inv * &r)[(0, 0)]
    }

    #[test]
    fn ltdl_reproduces_the_covariance() {
        let (_, q) = example();
        let (l, d) = ltdl(&q).unwrap();
        let back = l.transpose() * DMatrix::from_diagonal(&DVector::from_vec(d)) * &l;
        assert!((back - q).abs().max() < 1e-12);
    }

    #[test]
    fn decorrelation_is_unimodular_and_reduces_the_conditioning() {
        let (_, q) = example();
        let (l, d) = ltdl(&q).unwrap();
        let (_, _, z) = reduce(l, d);
        assert!((z.determinant().abs() - 1.0).abs() < 1e-9);
        assert!(z.iter().all(|v| *v == round(*v)));
        let qz = z.transpose() * &q * &z;
        let cond = |m: &DMatrix<f64>| {
            let e = m.clone().symmetric_eigen().eigenvalues;
            e.max() / e.min()
        };
        assert!(cond(&qz) < cond(&q) / 10.0, "{} vs {}", cond(&qz), cond(&q));
    }

    #[test]
    fn published_example_and_exhaustive_search_agree() {
        let (a, q) = example();
        let c = lambda(&a, &q, 2).unwrap();
        // de Jonge & Tiberius (1996): the integer least-squares solution is (5, 3, 4).
        assert_eq!(c.fixes[0].as_slice(), &[5.0, 3.0, 4.0]);
        // Brute force over a box around the float solution: the same two best candidates.
        let q_inv = q.clone().try_inverse().unwrap();
        let mut all = Vec::new();
        for i in -5..=15 {
            for j in -7..=13 {
                for k in -7..=13 {
                    let cand = DVector::from_column_slice(&[i as f64, j as f64, k as f64]);
                    all.push((quad(&a, &cand, &q_inv), cand));
                }
            }
        }
        all.sort_by(|x, y| x.0.total_cmp(&y.0));
        for (r, (norm, fix)) in all.iter().take(2).enumerate() {
            assert_eq!(&c.fixes[r], fix);
            assert!((c.squared_norms[r] - norm).abs() < 1e-9);
        }
        assert!(c.ratio() > 1.0);
    }

    #[test]
    fn rejects_an_indefinite_covariance() {
        let q = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let a = DVector::from_column_slice(&[0.2, 0.3]);
        assert!(lambda(&a, &q, 2).is_err());
    }
}
