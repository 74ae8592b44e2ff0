//! GNSS/INS runs: configuration, inputs, the forward filter, the RTS smoother, the alignment report and the navigation rows.
