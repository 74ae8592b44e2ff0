//! The integration of [`PhaseRecord::from_rate`] cut into independent parts, for callers that
//! run them on several threads. The record is cut at multiples of [`PART_SAMPLES`], a multiple
//! of the integration block, and each part computes on its own:
//!
//! 1. the plain sum of each of its blocks (as the scan for the mean does);
//! 2. its blocks' local phases, `Σ_{j<i} (ω_j − ω̄)` from each block's start, and their totals.
//!
//! One thread then compensates the block totals in order into each block's offset, exactly as
//! `from_rate` carries them, and the parts add their offsets. Every value is formed by the
//! same operations in the same order as in `from_rate`, so the phase is the same bit for bit
//! whatever the number of threads. A record with a NaN or an infinite sample goes through
//! `from_rate` itself (its gaps are found by a sequential scan).

use alloc::vec::Vec;

use super::{block_sum, integrate_block, AllanError, Kahan, PhaseRecord, BLOCK};

/// Samples per part: 64 blocks (128 KiB of rate and of phase).
pub const PART_SAMPLES: usize = 64 * BLOCK;

/// Runs independent work items, possibly several at once on other threads.
pub trait PartRunner {
    /// Applies `work` to every item; the items share nothing.
    fn run<T: Send>(&self, items: &mut [T], work: &(dyn Fn(&mut T) + Sync));

    /// A buffer of `len` zeros whose pages are not yet touched (the parts touch them). The
    /// default asks the allocator for zeroed memory; a runner may also advise the system on
    /// how to back it.
    fn zeroed(&self, len: usize) -> Vec<f64> {
        alloc::vec![0.0; len]
    }
}

/// Runs the items one after the other on the calling thread.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sequential;

impl PartRunner for Sequential {
    fn run<T: Send>(&self, items: &mut [T], work: &(dyn Fn(&mut T) + Sync)) {
        items.iter_mut().for_each(work);
    }
}

impl PhaseRecord {
    /// [`Self::from_rate`] computed in parts of [`PART_SAMPLES`] run by `runner`: the same
    /// record, bit for bit.
    ///
    /// Errors: as [`Self::from_rate`].
    pub fn from_rate_in_parts(
        rate: &[f64],
        tau0_s: f64,
        runner: &impl PartRunner,
    ) -> Result<Self, AllanError> {
        if !(tau0_s.is_finite() && tau0_s > 0.0) || rate.len() < 3 {
            return Self::from_rate(rate, tau0_s);
        }
        let n = rate.len();
        let blocks_per_part = PART_SAMPLES / BLOCK;
        let mut block_values = alloc::vec![0.0; n.div_ceil(BLOCK)];

        let mut sums: Vec<(&[f64], &mut [f64])> = rate
            .chunks(PART_SAMPLES)
            .zip(block_values.chunks_mut(blocks_per_part))
            .collect();
        runner.run(&mut sums, &|(part, out)| {
            for (block, sum) in part.chunks(BLOCK).zip(out.iter_mut()) {
                *sum = block_sum(block);
            }
        });
        let mut total = Kahan::default();
        for &sum in &block_values {
            total.add(sum);
        }
        if !total.sum().is_finite() {
            return Self::from_rate(rate, tau0_s);
        }
        let mean = total.sum() / n as f64;

        let mut cumsum = runner.zeroed(n + 1);
        let mut locals: Vec<(&[f64], &mut [f64], &mut [f64])> = rate
            .chunks(PART_SAMPLES)
            .zip(cumsum[..n].chunks_mut(PART_SAMPLES))
            .zip(block_values.chunks_mut(blocks_per_part))
            .map(|((part, phase), totals)| (part, phase, totals))
            .collect();
        runner.run(&mut locals, &|(part, phase, totals)| {
            let blocks = part.chunks(BLOCK).zip(phase.chunks_mut(BLOCK));
            for ((block, phase), total) in blocks.zip(totals.iter_mut()) {
                // At a zero offset the block's phase is its local sum: 0 + (0 + local).
                *total = integrate_block(block, Kahan::default(), mean, phase);
            }
        });

        let mut offset = Kahan::default();
        let starts: Vec<Kahan> = block_values
            .iter()
            .map(|&block_total| {
                let start = offset;
                offset.add(block_total);
                start
            })
            .collect();
        cumsum[n] = offset.sum();
        let mut shifts: Vec<(&mut [f64], &[Kahan])> = cumsum[..n]
            .chunks_mut(PART_SAMPLES)
            .zip(starts.chunks(blocks_per_part))
            .collect();
        runner.run(&mut shifts, &|(phase, starts)| {
            for (block, start) in phase.chunks_mut(BLOCK).zip(starts.iter()) {
                let (hi, lo) = (start.sum, start.comp);
                for v in block {
                    *v = hi + (lo + *v);
                }
            }
        });
        Ok(Self::from_phase(cumsum, Vec::new(), tau0_s, mean))
    }
}
