//! Single-point positioning and DGPS runs over RINEX observation and navigation files.
