//! Error budgets and design calculators as result tables (primer chapters 1, 3 and 4): typed
//! inputs with their defaults, and the evaluated budgets as rows with unit-bearing fields.
//!
//! * [`ins`]: free-inertial error growth term by term (eq. 3.2–3.17), from a Table 3.2 grade
//!   or an IMU datasheet TOML.
//! * [`gnss`]: the Table 3.3 pseudorange budget, DOP of a sky, position error = UERE × DOP.
//! * [`heading`]: GNSS compass (eq. 1.5), gyrocompassing (section 1.4.2), magnetic heading
//!   error from tilt (section 3.5.4).
//! * [`serial`]: UART link utilization, time per message, what fits (Table 4.1), latency.
//! * [`rf`]: GNSS antenna chain losses against the LNA gain (section 4.5.2).
//! * [`json`]: each budget as the JSON value `sextant budget … --json` prints.

pub mod gnss;
pub mod heading;
mod imu_toml;
pub mod ins;
pub mod json;
pub mod rf;
pub mod serial;
