//! AHRS runs over a sensor record: real-time filter and offline smoother, estimate rows.
