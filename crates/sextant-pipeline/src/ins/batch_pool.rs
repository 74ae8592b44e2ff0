//! A bounded pool of reusable batches for a producer thread that hands records to a consumer
//! thread in `Vec`s (the IMU reader to the filter, the filter to the CSV writer).
//!
//! The consumer sends each batch back once it has used it; the producer takes its next empty
//! batch from those, allocates a new one only while fewer than the pool's limit exist, and
//! otherwise waits for one to come back. The producer can therefore run at most that many
//! batches ahead of the consumer, and a run allocates a few batches in all, never one per
//! batch (fresh allocations cost page faults that reuse avoids).

use std::sync::mpsc::{channel, Receiver, Sender};

/// The producer's side: where its empty batches come from.
#[derive(Debug)]
pub(crate) struct BatchPool<T> {
    recycled: Receiver<Vec<T>>,
    /// Batches allocated so far.
    allocated: usize,
    /// Batches that may exist at once.
    batches: usize,
    /// Capacity of a new batch.
    capacity: usize,
}

impl<T> BatchPool<T> {
    /// A pool of at most `batches` batches of `capacity` records each, and the sender through
    /// which the consumer gives emptied (or full) batches back.
    pub(crate) fn new(batches: usize, capacity: usize) -> (Self, Sender<Vec<T>>) {
        let (give_back, recycled) = channel();
        let pool = Self {
            recycled,
            allocated: 0,
            batches,
            capacity,
        };
        (pool, give_back)
    }

    /// An empty batch without waiting: one given back, else a new one while the limit allows;
    /// `None` when every batch is out.
    pub(crate) fn try_take(&mut self) -> Option<Vec<T>> {
        match self.recycled.try_recv() {
            Ok(mut b) => {
                b.clear();
                Some(b)
            }
            Err(_) if self.allocated < self.batches => {
                self.allocated += 1;
                Some(Vec::with_capacity(self.capacity))
            }
            Err(_) => None,
        }
    }

    /// An empty batch: [`BatchPool::try_take`], else the next one given back (waiting for
    /// it). `None` when every batch is out and the consumer has dropped its sender, which
    /// means it stopped.
    pub(crate) fn take(&mut self) -> Option<Vec<T>> {
        self.try_take().or_else(|| {
            let mut b = self.recycled.recv().ok()?;
            b.clear();
            Some(b)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_are_reused_and_bounded() {
        let (mut pool, give_back) = BatchPool::<u32>::new(2, 8);
        let mut a = pool.take().unwrap();
        let b = pool.try_take().unwrap();
        assert_eq!((a.capacity(), b.capacity()), (8, 8));
        assert!(pool.try_take().is_none(), "the limit is reached");
        a.extend([1, 2, 3]);
        let address = a.as_ptr();
        give_back.send(a).unwrap();
        // The limit is reached: the batch given back comes out again, emptied.
        let again = pool.take().unwrap();
        assert_eq!((again.len(), again.as_ptr()), (0, address));
        // Every batch out and the consumer gone: no batch, instead of waiting forever.
        drop(give_back);
        assert!(pool.take().is_none());
    }
}
