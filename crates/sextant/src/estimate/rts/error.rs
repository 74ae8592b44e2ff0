//! The error type of the RTS smoother and its node stores.

/// What went wrong while storing nodes or running the backward pass.
///
/// Every variant names the node (its index in the forward order, k = 0 first, and its time)
/// or, for the file store, the file.
#[derive(Debug, thiserror::Error)]
pub enum RtsError {
    /// A node field held NaN or infinity.
    #[error("RTS node {index} (t = {t_s} s): {field} is not finite (found {value}); expected finite numbers only")]
    NonFinite {
        /// Index of the node in forward order.
        index: usize,
        /// The node's time, s.
        t_s: f64,
        /// Which field (e.g. "p_post").
        field: &'static str,
        /// The first non-finite value found.
        value: f64,
    },
    /// A covariance of a node is not symmetric (only its upper triangle would be used).
    #[error(
        "RTS node {index} (t = {t_s} s): {field} is not symmetric (|a_ij − a_ji| = {asymmetry:e} \
         at ({row}, {col})); expected a covariance symmetric to 1e-9 of its largest element"
    )]
    NotSymmetric {
        /// Index of the node in forward order.
        index: usize,
        /// The node's time, s.
        t_s: f64,
        /// Which field ("p_prior" or "p_post").
        field: &'static str,
        /// Row of the worst element pair.
        row: usize,
        /// Column of the worst element pair.
        col: usize,
        /// The absolute difference found.
        asymmetry: f64,
    },
    /// The predicted covariance P⁻ of a node is not positive definite, so the smoother gain
    /// C = P⁺Φᵀ(P⁻)⁻¹ cannot be formed.
    #[error(
        "RTS node {index} (t = {t_s} s): predicted covariance P⁻ is not positive definite \
         (Cholesky factorisation failed); expected a valid covariance"
    )]
    NotPositiveDefinite {
        /// Index of the node whose P⁻ failed.
        index: usize,
        /// The node's time, s.
        t_s: f64,
    },
    /// The backward pass produced a non-finite smoothed state or covariance (overflow from
    /// badly scaled inputs).
    #[error(
        "RTS node {index} (t = {t_s} s): the smoothed {field} is not finite (found {value}); \
         the node's covariances are too badly conditioned"
    )]
    Diverged {
        /// Index of the node in forward order.
        index: usize,
        /// The node's time, s.
        t_s: f64,
        /// "state" or "covariance".
        field: &'static str,
        /// The first non-finite value.
        value: f64,
    },
    /// Node times go backwards.
    #[error(
        "RTS node {index} has t = {t_s} s but the next node has t = {t_next_s} s; expected \
         non-decreasing node times"
    )]
    TimeOrder {
        /// Index of the earlier node.
        index: usize,
        /// Its time, s.
        t_s: f64,
        /// Time of node index + 1, s.
        t_next_s: f64,
    },
    /// The streaming backward pass was fed nodes out of order.
    #[error("RTS backward pass got node {index}; expected node {expected} (nodes must come last to first, one by one)")]
    OutOfOrder {
        /// The index given.
        index: usize,
        /// The index expected (one less than the previous one).
        expected: usize,
    },
    /// A correction was asked for at a time outside the smoothed nodes.
    #[error(
        "no smoothed correction at t = {t_s} s: the smoothed nodes cover [{first_s}, {last_s}] s; \
         expected a time inside that span"
    )]
    OutsideSpan {
        /// The time asked for, s.
        t_s: f64,
        /// Time of the first node, s (NaN when there are no nodes).
        first_s: f64,
        /// Time of the last node, s (NaN when there are no nodes).
        last_s: f64,
    },
    /// A stored record could not be read back whole.
    #[error("RTS node store is truncated: record {index} of {len} is incomplete")]
    Truncated {
        /// Index of the incomplete record.
        index: usize,
        /// Number of nodes the store claims to hold.
        len: usize,
    },
    /// Reading or writing the temporary node file failed.
    #[cfg(feature = "std")]
    #[error("could not {action} the RTS node file {}: {source}", path.display())]
    Io {
        /// What was being done ("create", "write", "read", "seek in", "flush").
        action: &'static str,
        /// The file.
        path: std::path::PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}
