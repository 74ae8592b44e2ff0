//! A short history of nominal states, for measurements whose time of validity lies behind the
//! latest IMU sample (primer section 2.10.2). Fixed capacity, no heap.
//!
//! Corrections the filter injects after an entry was recorded must be applied to it before
//! use. Instead of touching every entry at every update, the history keeps the running sums of
//! all corrections (NED position, velocity; the product of the attitude rotations) and each
//! entry remembers the sums at its recording: the correction still owed to an entry is the
//! difference, O(1) per update and per query.

use super::state::{ned_to_dlla, small_rotation};
use crate::earth::Lla;
use nalgebra::{UnitQuaternion, Vector3};

/// Entries kept.
pub(crate) const HISTORY_LEN: usize = 32;

/// The nominal state at one instant, with the compensated body rate there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Snapshot {
    pub t_s: f64,
    pub lla: Lla,
    pub v: Vector3<f64>,
    pub q_nb: UnitQuaternion<f64>,
    pub omega_ib_b: Vector3<f64>,
}

/// Running sums of the injected corrections.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Corrections {
    dr: Vector3<f64>,
    dv: Vector3<f64>,
    rot: UnitQuaternion<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    snap: Snapshot,
    at: Corrections,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct History {
    buf: [Option<Entry>; HISTORY_LEN],
    next: usize,
    min_spacing_s: f64,
    total: Corrections,
}

const NONE: Corrections = Corrections {
    dr: Vector3::new(0.0, 0.0, 0.0),
    dv: Vector3::new(0.0, 0.0, 0.0),
    rot: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.0, 0.0, 0.0, 0.0)),
};

impl History {
    pub fn new(max_delay_s: f64) -> Self {
        Self {
            buf: [None; HISTORY_LEN],
            next: 0,
            min_spacing_s: max_delay_s / (HISTORY_LEN as f64 - 4.0),
            total: NONE,
        }
    }

    fn back(&self, k: usize) -> Option<&Entry> {
        self.buf[(self.next + HISTORY_LEN - k) % HISTORY_LEN].as_ref()
    }

    /// Records `s`; the newest entry is replaced instead while it is closer than the minimum
    /// spacing to the entry before it, so the buffer spans at least `max_delay_s`.
    pub fn push(&mut self, s: Snapshot) {
        let e = Some(Entry {
            snap: s,
            at: self.total,
        });
        if let (Some(_), Some(before)) = (self.back(1), self.back(2)) {
            if s.t_s - before.snap.t_s < self.min_spacing_s {
                self.buf[(self.next + HISTORY_LEN - 1) % HISTORY_LEN] = e;
                return;
            }
        }
        self.buf[self.next] = e;
        self.next = (self.next + 1) % HISTORY_LEN;
    }

    pub fn clear(&mut self) {
        *self = Self {
            buf: [None; HISTORY_LEN],
            next: 0,
            min_spacing_s: self.min_spacing_s,
            total: NONE,
        };
    }

    /// An entry with the corrections injected since its recording applied.
    fn corrected(&self, e: &Entry) -> Snapshot {
        let mut s = e.snap;
        let dr = self.total.dr - e.at.dr;
        let (dlat, dlon, dh) = ned_to_dlla(&s.lla, &dr);
        if let Ok(l) = Lla::new(
            s.lla.lat_rad() + dlat,
            s.lla.lon_rad() + dlon,
            s.lla.alt_m() + dh,
        ) {
            s.lla = l;
        }
        s.v += self.total.dv - e.at.dv;
        s.q_nb = self.total.rot * e.at.rot.inverse() * s.q_nb;
        s
    }

    /// The state at `t_s`, interpolated between the bracketing entries; `None` if `t_s` is
    /// older than the oldest entry.
    pub fn at(&self, t_s: f64) -> Option<Snapshot> {
        let mut later: Option<&Entry> = None;
        for k in 1..=HISTORY_LEN {
            let e = self.back(k)?;
            if e.snap.t_s <= t_s {
                let a = self.corrected(e);
                return Some(match later {
                    None => a,
                    Some(l) => interpolate(&a, &self.corrected(l), t_s),
                });
            }
            later = Some(e);
        }
        None
    }

    /// Records a correction (NED position δr, velocity δv, attitude ψ) injected now.
    pub fn correct(&mut self, dr: &Vector3<f64>, dv: &Vector3<f64>, psi: &Vector3<f64>) {
        self.total.dr += dr;
        self.total.dv += dv;
        self.total.rot =
            UnitQuaternion::new_normalize(*(small_rotation(psi) * self.total.rot).quaternion());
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
