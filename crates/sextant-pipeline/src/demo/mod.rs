//! The bundled demonstration job: needs no arguments, no data files and no network.
//!
//! 1. [`primer`]: the primer's worked examples (Appendix A.1–A.3) computed by the library, each
//!    beside the value the primer prints;
//! 2. [`car`]: a car drive through a 60 s tunnel (examples/scenarios/car_tunnel.toml, compiled in),
//!    simulated, run through the GNSS/INS filter and the RTS smoother, and scored against the
//!    simulator's truth next to GNSS alone, with the bounds the result must meet.

pub mod car;
pub mod primer;
