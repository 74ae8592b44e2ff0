//! Where the smoother keeps its smoothed corrections between the backward pass, which makes
//! them last to first, and the output pass, which reads them first to last: a `Vec` in memory,
//! or a file of fixed-size records (8(2 + 3N) bytes each) in the run's private scratch folder.
//! The file is written from its end towards its start, one block of [`BLOCK_SPANS`] records
//! at a time at the records' own offsets, so the output pass reads it forward with one
//! buffer: the memory used is a block and a buffer, whatever the length of the log.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use nalgebra::SVector;

/// The smoothed correction between two nodes, compact: the node's time and the next node's,
/// the smoothed error state at the node (`dx`) and the one it blends to at the next node
/// (`e_next`), and the smoothed 1-σ of each state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SmoothedSpan<const N: usize> {
    pub(super) t_s: f64,
    pub(super) t_next_s: f64,
    pub(super) dx: SVector<f64, N>,
    pub(super) e_next: SVector<f64, N>,
    pub(super) sigma: SVector<f64, N>,
}

impl<const N: usize> SmoothedSpan<N> {
    /// Bytes of one record.
    const BYTES: usize = 8 * (2 + 3 * N);

    fn write_to(&self, out: &mut Vec<u8>) {
        let values = [self.t_s, self.t_next_s].into_iter().chain(
            self.dx
                .iter()
                .chain(self.e_next.iter())
                .chain(self.sigma.iter())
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
        Self {
            t_s,
            t_next_s,
            dx,
            e_next,
            sigma,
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

    fn span(k: usize) -> SmoothedSpan<4> {
        let x = k as f64;
        SmoothedSpan {
            t_s: x,
            t_next_s: x + 0.1,
            dx: SVector::from_fn(|i, _| x * 1e-3 + i as f64),
            e_next: SVector::from_fn(|i, _| -x / 3.0 - i as f64),
            sigma: SVector::from_fn(|i, _| (x + i as f64).sqrt() / 7.0),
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
        assert_eq!(bytes, (n * 8 * (2 + 3 * 4)) as u64);
    }

    #[test]
    fn an_empty_store_has_no_span() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = SpanStore::<4>::in_dir(dir.path()).unwrap();
        assert_eq!(store.reader().unwrap().next_span().unwrap(), None);
    }
}
