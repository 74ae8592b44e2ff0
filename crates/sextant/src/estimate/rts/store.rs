//! Where the forward pass keeps its nodes until the backward pass reads them, last to first.

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

#[cfg(feature = "alloc")]
use super::{backward::check_node, record::record_len};
use super::{RtsError, RtsNode};

/// A store of [`RtsNode`]s: appended in forward order, read back in reverse.
pub trait RtsStore<const N: usize> {
    /// Appends node `len()` (the next in forward order). The stores of this module first check
    /// it as the backward pass will (finite fields, symmetric covariances), so a bad node is
    /// an error here, in the forward pass, naming its index and time.
    fn push(&mut self, node: &RtsNode<N>) -> Result<(), RtsError>;

    /// Number of nodes stored.
    fn len(&self) -> usize;

    /// Whether no node is stored.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `f(k, node_k)` for k = len−1 down to 0, stopping at the first error (from the
    /// store or from `f`). The store is unchanged and can be pushed to or read again after.
    fn for_each_rev<F>(&mut self, f: F) -> Result<(), RtsError>
    where
        F: FnMut(usize, &RtsNode<N>) -> Result<(), RtsError>;
}

/// Nodes kept in memory as packed records ([`super::record_bytes`] bytes each) in one `Vec`,
/// which grows by amortized doubling.
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MemoryStore<const N: usize> {
    values: Vec<f64>,
}

#[cfg(feature = "alloc")]
impl<const N: usize> MemoryStore<N> {
    /// An empty store.
    pub fn new() -> Self {
        Self { values: Vec::new() }
    }

    /// An empty store with room for `nodes` nodes before it reallocates.
    pub fn with_capacity(nodes: usize) -> Self {
        Self {
            values: Vec::with_capacity(nodes.saturating_mul(record_len(N))),
        }
    }
}

#[cfg(feature = "alloc")]
impl<const N: usize> RtsStore<N> for MemoryStore<N> {
    fn push(&mut self, node: &RtsNode<N>) -> Result<(), RtsError> {
        check_node(self.len(), node)?;
        self.values.extend(node.packed());
        Ok(())
    }

    fn len(&self) -> usize {
        self.values.len() / record_len(N)
    }

    fn for_each_rev<F>(&mut self, mut f: F) -> Result<(), RtsError>
    where
        F: FnMut(usize, &RtsNode<N>) -> Result<(), RtsError>,
    {
        let len = self.len();
        for (k, record) in self.values.chunks_exact(record_len(N)).enumerate().rev() {
            let node = RtsNode::from_packed(record.iter().copied())
                .ok_or(RtsError::Truncated { index: k, len })?;
            f(k, &node)?;
        }
        Ok(())
    }
}
