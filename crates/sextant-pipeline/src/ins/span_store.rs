//! Where the smoother keeps its smoothed corrections between the backward pass, which makes
//! them last to first, and the output pass, which reads them first to last: a `Vec` in memory,
//! or a file of fixed-size records (8(23 + 3N) bytes each) in the run's private scratch
//! folder.
//! The file is written from its end towards its start, one block of [`BLOCK_SPANS`] records
//! at a time at the records' own offsets, so the output pass reads it forward with one
//! buffer: the memory used is a block and a buffer, whatever the length of the log.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix6, SVector};
use sextant::fusion::ins::{AttitudeCovariance, MountingCovariance};

/// Values of an [`AttitudeBlock`].
const ATTITUDE_VALUES: usize = 21;

/// The smoothed covariance of the attitude error ψ and the mounting error m at a node, the
/// part of it the vehicle attitude's 1-σ needs: the upper triangle, row by row, of the
/// symmetric 6 × 6 covariance of (ψ, m) (the found mounting, fixed, as uncorrelated with ψ;
/// zeros without a mounting).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct AttitudeBlock([f64; ATTITUDE_VALUES]);

impl AttitudeBlock {
    /// The (row, column) of each value of the upper triangle, row by row.
    fn entries() -> impl Iterator<Item = (usize, usize)> {
        (0..6).flat_map(|i| (i..6).map(move |j| (i, j)))
    }

    /// The blocks of `cov`.
    pub(super) fn new(cov: &AttitudeCovariance) -> Self {
        let (p_am, p_mm) = cov.mounting.blocks();
        let mut p = Matrix6::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&cov.p_att_ned);
        p.fixed_view_mut::<3, 3>(0, 3).copy_from(&p_am);
        p.fixed_view_mut::<3, 3>(3, 3).copy_from(&p_mm);
        let mut values = [0.0; ATTITUDE_VALUES];
        for (v, (i, j)) in values.iter_mut().zip(Self::entries()) {
            *v = p[(i, j)];
        }
        Self(values)
    }

    /// `self` blended linearly towards `next`, by `w` in [0, 1].
    pub(super) fn blend(&self, next: &Self, w: f64) -> Self {
        Self(std::array::from_fn(|k| {
            self.0[k] * (1.0 - w) + next.0[k] * w
        }))
    }

    /// The covariance, its mounting part as states (zeros when there is none).
    pub(super) fn covariance(&self) -> AttitudeCovariance {
        let mut p = Matrix6::zeros();
        for (v, (i, j)) in self.0.iter().zip(Self::entries()) {
            p[(i, j)] = *v;
            p[(j, i)] = *v;
        }
        let block =
            |i: usize, j: usize| -> Matrix3<f64> { p.fixed_view::<3, 3>(i, j).into_owned() };
        AttitudeCovariance {
            p_att_ned: block(0, 0),
            mounting: MountingCovariance::States {
                p_att_mount: block(0, 3),
                p_mount: block(3, 3),
            },
        }
    }
}

/// The smoothed correction between two nodes, compact: the node's time and the next node's,
/// the smoothed error state at the node (`dx`) and the one it blends to at the next node
/// (`e_next`), the smoothed 1-σ of each state, and the smoothed covariance of the attitude
/// and mounting errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SmoothedSpan<const N: usize> {
    pub(super) t_s: f64,
    pub(super) t_next_s: f64,
    pub(super) dx: SVector<f64, N>,
    pub(super) e_next: SVector<f64, N>,
    pub(super) sigma: SVector<f64, N>,
    pub(super) attitude: AttitudeBlock,
}

impl<const N: usize> SmoothedSpan<N> {
    /// Bytes of one record.
    const BYTES: usize = 8 * (2 + 3 * N + ATTITUDE_VALUES);

    fn write_to(&self, out: &mut Vec<u8>) {
        let values = [self.t_s, self.t_next_s].into_iter().chain(
            self.dx
                .iter()
                .chain(self.e_next.iter())
                .chain(self.sigma.iter())
                .chain(self.attitude.0.iter())
                .copied(),
        );
        for v in values {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }

    fn from_bytes(bytes: &[u8]) -> Self {
        let mut values = super::sample_store::le_f64s(bytes);
        let mut next = || values.next().unwrap_or(f64::NAN);
        let (t_s, t_next_s) = (next(), next());
        let dx = SVector::from_fn(|_, _| next());
        let e_next = SVector::from_fn(|_, _| next());
        let sigma = SVector::from_fn(|_, _| next());
        let attitude = AttitudeBlock(std::array::from_fn(|_| next()));
        Self {
            t_s,
            t_next_s,
            dx,
            e_next,
            sigma,
            attitude,
        }
    }
}

/// Records written to the file at once.
pub(super) const BLOCK_SPANS: usize = 512;

/// The smoothed corrections of a run.
pub(super) enum SpanStore<const N: usize> {
    /// In memory, in the order made (last first).
    Memory(Vec<SmoothedSpan<N>>),
    /// In the file `spans.bin` of a private folder.
    File {
        file: File,
        path: PathBuf,
        /// Records of the block not yet written, last first, and the index of the first.
        block: Vec<SmoothedSpan<N>>,
        block_last: usize,
        bytes: Vec<u8>,
        len: usize,
    },
}

impl<const N: usize> SpanStore<N> {
    /// A store in memory.
    pub(super) fn memory() -> Self {
        Self::Memory(Vec::new())
    }

    /// A store in the file `spans.bin` of the private folder `dir`.
    pub(super) fn in_dir(dir: &Path) -> anyhow::Result<Self> {
        let path = dir.join("spans.bin");
        let file = super::sample_store::create_private(&path)?;
        Ok(Self::File {
            file,
            path,
            block: Vec::with_capacity(BLOCK_SPANS),
            block_last: 0,
            bytes: Vec::with_capacity(BLOCK_SPANS * SmoothedSpan::<N>::BYTES),
            len: 0,
        })
    }

    /// Keeps span `k`; spans come last to first (k = K … 0), as the backward pass makes them.
    pub(super) fn push(&mut self, k: usize, span: SmoothedSpan<N>) -> anyhow::Result<()> {
        let full = match self {
            Self::Memory(v) => {
                v.push(span);
                false
            }
            Self::File {
                block,
                block_last,
                len,
                ..
            } => {
                if block.is_empty() {
                    *block_last = k;
                    *len = (*len).max(k + 1);
                }
                block.push(span);
                block.len() == BLOCK_SPANS
            }
        };
        if full {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the pending block at its records' offsets (first record first).
    fn flush(&mut self) -> anyhow::Result<()> {
        let Self::File {
            file,
            path,
            block,
            block_last,
            bytes,
            ..
        } = self
        else {
            return Ok(());
        };
        if block.is_empty() {
            return Ok(());
        }
        let first = *block_last + 1 - block.len();
        bytes.clear();
        block.iter().rev().for_each(|s| s.write_to(bytes));
        let io = |e: std::io::Error| anyhow::anyhow!("writing {}: {e}", path.display());
        file.seek(SeekFrom::Start((first * SmoothedSpan::<N>::BYTES) as u64))
            .map_err(io)?;
        file.write_all(bytes).map_err(io)?;
        block.clear();
        Ok(())
    }

    /// The spans first to last.
    pub(super) fn reader(&mut self) -> anyhow::Result<SpanReader<'_, N>> {
        self.flush()?;
        Ok(match self {
            Self::Memory(v) => SpanReader::Memory(v.iter().rev()),
            Self::File {
                file, path, len, ..
            } => {
                let io = |e: std::io::Error| anyhow::anyhow!("reading {}: {e}", path.display());
                file.flush().map_err(io)?;
                file.seek(SeekFrom::Start(0)).map_err(io)?;
                SpanReader::File {
                    reader: BufReader::with_capacity(1 << 16, file),
                    path,
                    left: *len,
                    bytes: vec![0; SmoothedSpan::<N>::BYTES],
                }
            }
        })
    }
}

/// The spans of a [`SpanStore`], first to last.
pub(super) enum SpanReader<'a, const N: usize> {
    Memory(std::iter::Rev<std::slice::Iter<'a, SmoothedSpan<N>>>),
    File {
        reader: BufReader<&'a mut File>,
        path: &'a Path,
        left: usize,
        bytes: Vec<u8>,
    },
}

impl<const N: usize> SpanReader<'_, N> {
    /// The next span, `None` after the last.
    pub(super) fn next_span(&mut self) -> anyhow::Result<Option<SmoothedSpan<N>>> {
        match self {
            Self::Memory(it) => Ok(it.next().copied()),
            Self::File {
                reader,
                path,
                left,
                bytes,
            } => {
                if *left == 0 {
                    return Ok(None);
                }
                *left -= 1;
                reader
                    .read_exact(bytes)
                    .map_err(|e| anyhow::anyhow!("reading {}: {e}", path.display()))?;
                Ok(Some(SmoothedSpan::from_bytes(bytes)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn span(k: usize) -> SmoothedSpan<4> {
        let x = k as f64;
        SmoothedSpan {
            t_s: x,
            t_next_s: x + 0.1,
            dx: SVector::from_fn(|i, _| x * 1e-3 + i as f64),
            e_next: SVector::from_fn(|i, _| -x / 3.0 - i as f64),
            sigma: SVector::from_fn(|i, _| (x + i as f64).sqrt() / 7.0),
            attitude: AttitudeBlock(std::array::from_fn(|i| x * 1e-6 - i as f64)),
        }
    }

    #[test]
    fn both_stores_give_the_spans_back_first_to_last_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        // More than two blocks, the last one partial.
        let n = 2 * BLOCK_SPANS + 37;
        for mut store in [SpanStore::memory(), SpanStore::in_dir(dir.path()).unwrap()] {
            for k in (0..n).rev() {
                store.push(k, span(k)).unwrap();
            }
            let mut reader = store.reader().unwrap();
            for k in 0..n {
                assert_eq!(reader.next_span().unwrap(), Some(span(k)), "span {k}");
            }
            assert_eq!(reader.next_span().unwrap(), None);
        }
        let bytes = std::fs::metadata(dir.path().join("spans.bin"))
            .unwrap()
            .len();
        assert_eq!(bytes, (n * 8 * (2 + 3 * 4 + 21)) as u64);
    }

    #[test]
    fn the_attitude_block_folds_the_mounting_as_the_filter_does() {
        let c_nb = nalgebra::Rotation3::from_euler_angles(0.1, -0.2, 2.9).into_inner();
        let p_att_ned = Matrix3::new(4.0, 1.0, -0.5, 1.0, 3.0, 0.2, -0.5, 0.2, 9.0) * 1e-6;
        let p_mount = Matrix3::new(2.0, 0.3, 0.0, 0.3, 5.0, -0.4, 0.0, -0.4, 1.0) * 1e-5;
        let p_att_mount = Matrix3::new(-1.0, 0.2, 0.0, 0.1, -2.0, 0.3, 0.0, 0.4, -0.5) * 1e-6;
        let mountings = [
            MountingCovariance::None,
            MountingCovariance::Fixed {
                sigma_rad: Vector3::new(0.03, 0.05, 0.2),
            },
            MountingCovariance::States {
                p_att_mount,
                p_mount,
            },
        ];
        for mounting in mountings {
            let cov = AttitudeCovariance {
                p_att_ned,
                mounting,
            };
            let back = AttitudeBlock::new(&cov).covariance().vehicle_ned(&c_nb);
            let want = cov.vehicle_ned(&c_nb);
            assert!((back - want).norm() <= 1e-15 * want.norm(), "{mounting:?}");
            // The mounting adds to the navigated frame's own covariance.
            assert!(want.trace() > p_att_ned.trace() || mounting == MountingCovariance::None);
        }
    }

    #[test]
    fn an_empty_store_has_no_span() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = SpanStore::<4>::in_dir(dir.path()).unwrap();
        assert_eq!(store.reader().unwrap().next_span().unwrap(), None);
    }
}
