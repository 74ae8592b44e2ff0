//! The packed node record shared by every store ([`RtsNode::packed`], [`RtsNode::from_packed`]).

use nalgebra::{SMatrix, SVector};

use super::RtsNode;

/// Number of f64 in one stored node of N states: 1 + N² + 2·N(N+1)/2 + N = 1 + 2N² + 2N.
pub const fn record_len(n: usize) -> usize {
    1 + 2 * n * n + 2 * n
}

/// Bytes of one stored node of N states, in memory and on file: 8 · [`record_len`].
pub const fn record_bytes(n: usize) -> usize {
    8 * record_len(n)
}

impl<const N: usize> RtsNode<N> {
    /// The node as its packed record of [`record_len`]`(N)` values, in storage order: t, Φ
    /// (column-major), upper triangle of P⁻ (column by column), δ⁺, upper triangle of P⁺. This
    /// is what [`super::MemoryStore`] and [`super::TempFileStore`] keep; a custom
    /// [`super::RtsStore`] (e.g. on flash) can use it too.
    pub fn packed(&self) -> impl Iterator<Item = f64> + '_ {
        core::iter::once(self.t_s)
            .chain(self.phi_from_prev.iter().copied())
            .chain(upper(&self.p_prior))
            .chain(self.dx_injected.iter().copied())
            .chain(upper(&self.p_post))
    }

    /// Rebuilds a node from its packed record ([`RtsNode::packed`]), mirroring the stored upper
    /// triangles; `None` if `values` runs short. Values past the record are not consumed.
    pub fn from_packed(mut values: impl Iterator<Item = f64>) -> Option<Self> {
        let t_s = values.next()?;
        let mut phi_from_prev = SMatrix::<f64, N, N>::zeros();
        for v in phi_from_prev.iter_mut() {
            *v = values.next()?;
        }
        let p_prior = read_upper(&mut values)?;
        let mut dx_injected = SVector::<f64, N>::zeros();
        for v in dx_injected.iter_mut() {
            *v = values.next()?;
        }
        let p_post = read_upper(&mut values)?;
        Some(Self {
            t_s,
            phi_from_prev,
            p_prior,
            dx_injected,
            p_post,
        })
    }
}

fn upper<const N: usize>(m: &SMatrix<f64, N, N>) -> impl Iterator<Item = f64> + '_ {
    (0..N).flat_map(move |j| (0..=j).map(move |i| m[(i, j)]))
}

fn read_upper<const N: usize>(
    values: &mut impl Iterator<Item = f64>,
) -> Option<SMatrix<f64, N, N>> {
    let mut m = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        for i in 0..=j {
            let v = values.next()?;
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_mirrors_the_upper_triangle() {
        let node = RtsNode::<3> {
            t_s: 1.5,
            phi_from_prev: SMatrix::from_fn(|i, j| (3 * i + j) as f64),
            p_prior: SMatrix::from_fn(|i, j| if i <= j { (i + 10 * j) as f64 } else { -1.0 }),
            dx_injected: SVector::from_fn(|i, _| i as f64 - 0.5),
            p_post: SMatrix::from_fn(|i, j| (i * j) as f64 + 2.0),
        };
        let values: Vec<f64> = node.packed().collect();
        assert_eq!(values.len(), record_len(3));
        let back: RtsNode<3> = RtsNode::from_packed(values.iter().copied()).unwrap();
        assert_eq!(back.t_s, node.t_s);
        assert_eq!(back.phi_from_prev, node.phi_from_prev);
        assert_eq!(back.dx_injected, node.dx_injected);
        assert_eq!(back.p_post, node.p_post);
        assert_eq!(back.p_prior[(0, 2)], 20.0);
        assert_eq!(back.p_prior[(2, 0)], 20.0);
        assert!(RtsNode::<3>::from_packed(values[..values.len() - 1].iter().copied()).is_none());
    }
}
