//! A short history of nominal states, for measurements whose time of validity lies behind the
//! latest IMU sample (primer section 2.10.2). Fixed capacity, no heap; kept consistent with
//! every correction the filter injects.

use super::state::{ned_to_dlla, small_rotation};
use crate::earth::Lla;
use nalgebra::{UnitQuaternion, Vector3};

/// Entries kept.
pub(crate) const HISTORY_LEN: usize = 128;

/// The nominal state at one instant, with the compensated body rate there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Snapshot {
    pub t_s: f64,
    pub lla: Lla,
    pub v: Vector3<f64>,
    pub q_nb: UnitQuaternion<f64>,
    pub omega_ib_b: Vector3<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct History {
    buf: [Option<Snapshot>; HISTORY_LEN],
    next: usize,
    min_spacing_s: f64,
}

impl History {
    pub fn new(max_delay_s: f64) -> Self {
        Self {
            buf: [None; HISTORY_LEN],
            next: 0,
            min_spacing_s: max_delay_s / (HISTORY_LEN as f64 - 8.0),
        }
    }

    fn back(&self, k: usize) -> Option<&Snapshot> {
        self.buf[(self.next + HISTORY_LEN - k) % HISTORY_LEN].as_ref()
    }

    /// Records `s`; the newest entry is replaced instead while it is closer than the minimum
    /// spacing to the entry before it, so the buffer spans at least `max_delay_s`.
    pub fn push(&mut self, s: Snapshot) {
        if let (Some(_), Some(before)) = (self.back(1), self.back(2)) {
            if s.t_s - before.t_s < self.min_spacing_s {
                self.buf[(self.next + HISTORY_LEN - 1) % HISTORY_LEN] = Some(s);
                return;
            }
        }
        self.buf[self.next] = Some(s);
        self.next = (self.next + 1) % HISTORY_LEN;
    }

    pub fn clear(&mut self) {
        self.buf = [None; HISTORY_LEN];
        self.next = 0;
    }

    /// The state at `t_s`, interpolated between the bracketing entries; `None` if `t_s` is
    /// older than the oldest entry.
    pub fn at(&self, t_s: f64) -> Option<Snapshot> {
        let mut later: Option<&Snapshot> = None;
        for k in 1..=HISTORY_LEN {
            let e = self.back(k)?;
            if e.t_s <= t_s {
                return Some(match later {
                    None => *e,
                    Some(l) => interpolate(e, l, t_s),
                });
            }
            later = Some(e);
        }
        None
    }

    /// Applies a correction (NED position δr, velocity δv, attitude ψ) to every entry.
    pub fn correct(&mut self, dr: &Vector3<f64>, dv: &Vector3<f64>, psi: &Vector3<f64>) {
        let rot = small_rotation(psi);
        for e in self.buf.iter_mut().flatten() {
            let (dlat, dlon, dh) = ned_to_dlla(&e.lla, dr);
            if let Ok(l) = Lla::new(
                e.lla.lat_rad() + dlat,
                e.lla.lon_rad() + dlon,
                e.lla.alt_m() + dh,
            ) {
                e.lla = l;
            }
            e.v += dv;
            e.q_nb = rot * e.q_nb;
        }
    }
}

fn interpolate(a: &Snapshot, b: &Snapshot, t_s: f64) -> Snapshot {
    let span = b.t_s - a.t_s;
    let w = if span > 0.0 {
        (t_s - a.t_s) / span
    } else {
        0.0
    };
    let lerp = |x: f64, y: f64| x + (y - x) * w;
    let lla = Lla::new(
        lerp(a.lla.lat_rad(), b.lla.lat_rad()),
        lerp(a.lla.lon_rad(), b.lla.lon_rad()),
        lerp(a.lla.alt_m(), b.lla.alt_m()),
    )
    .unwrap_or(a.lla);
    Snapshot {
        t_s,
        lla,
        v: a.v + (b.v - a.v) * w,
        q_nb: a.q_nb.nlerp(&b.q_nb, w),
        omega_ib_b: if w < 0.5 { a.omega_ib_b } else { b.omega_ib_b },
    }
}
