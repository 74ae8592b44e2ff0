//! Whole named columns of a sensor CSV in memory, for the batch analyses.
