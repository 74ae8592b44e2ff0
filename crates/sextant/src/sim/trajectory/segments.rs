//! Segment and waypoint trajectories with continuous, jerk-limited motion.
//!
//! The vehicle state is four channels: speed V along the velocity, heading ψ, flight-path
//! angle γ (the pitch: the body x axis is along the velocity, no sideslip or angle of attack)
//! and roll φ. The NED velocity is `V (cos γ cos ψ, cos γ sin ψ, −sin γ)` and the attitude the
//! 3-2-1 Euler angles (ψ, γ, φ [+ coordinated bank]).
//!
//! Every change of a channel is a *move*: a rest-to-rest profile whose rate ramps up and down
//! at a bounded rate-change (trapezoidal, or triangular for short moves). So speed changes
//! with continuous acceleration and bounded jerk, and heading, pitch and roll with continuous
//! angular rates and bounded angular acceleration: the motion is continuous, jerk-limited.
//! Segments run one after the other; a segment lasts until its last move ends (or its given
//! duration). Coordinated turns add the bank `atan(V ψ̇ / g)` (continuous, since ψ̇ is).
//!
//! Waypoints are flown over: for each leg the target heading is found by fixed-point iteration
//! so that, after the turn (simulated in the local tangent plane of the first waypoint), the
//! straight leg runs exactly through the next waypoint.

use super::{body_rate_from_euler_rates, quat_from_euler, MotionPoint, MotionProfile};
use crate::earth::{Lla, LocalTangentPlane, Ned};
use crate::math::{abs, atan, atan2, cos, sin, sqrt};
use crate::sim::error::SimError;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use nalgebra::Vector3;

/// Standard gravity for the coordinated-bank law, m/s².
const G_BANK: f64 = crate::sensors::units::G0_M_S2;

/// Manoeuvre limits (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest longitudinal acceleration, m/s².
    pub max_accel_m_s2: f64,
    /// Largest jerk, m/s³.
    pub max_jerk_m_s3: f64,
    /// Largest turn rate, rad/s.
    pub max_yaw_rate_rad_s: f64,
    /// Largest turn-rate change, rad/s².
    pub max_yaw_accel_rad_s2: f64,
    /// Largest pitch rate, rad/s.
    pub max_pitch_rate_rad_s: f64,
    /// Largest pitch-rate change, rad/s².
    pub max_pitch_accel_rad_s2: f64,
    /// Largest roll rate, rad/s.
    pub max_roll_rate_rad_s: f64,
    /// Largest roll-rate change, rad/s².
    pub max_roll_accel_rad_s2: f64,
    /// Largest lateral (centripetal) acceleration, m/s²: tighter turns are impossible.
    pub max_lateral_accel_m_s2: f64,
}

impl Default for Limits {
    /// A road vehicle: 2 m/s², 2 m/s³, 30 °/s, 20 °/s², 5 °/s, 5 °/s², 30 °/s, 60 °/s², 6 m/s².
    fn default() -> Self {
        let d = core::f64::consts::PI / 180.0;
        Self {
            max_accel_m_s2: 2.0,
            max_jerk_m_s3: 2.0,
            max_yaw_rate_rad_s: 30.0 * d,
            max_yaw_accel_rad_s2: 20.0 * d,
            max_pitch_rate_rad_s: 5.0 * d,
            max_pitch_accel_rad_s2: 5.0 * d,
            max_roll_rate_rad_s: 30.0 * d,
            max_roll_accel_rad_s2: 60.0 * d,
            max_lateral_accel_m_s2: 6.0,
        }
    }
}

/// How a turn is specified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurnRate {
    /// Peak turn rate, rad/s.
    Rate(f64),
    /// Turn radius at the current speed, m.
    Radius(f64),
}

/// One scenario segment (SI).
#[derive(Debug, Clone, PartialEq)]
pub enum Segment {
    /// Keep everything as it is for a duration.
    Hold {
        /// s, ≥ 0.
        duration_s: f64,
    },
    /// Change speed with the acceleration and jerk limits.
    Accelerate {
        /// Target speed, m/s, ≥ 0.
        speed_m_s: f64,
        /// Peak acceleration (None: the limit), m/s².
        accel_m_s2: Option<f64>,
    },
    /// Turn to a heading or by an angle.
    Turn {
        /// Heading change, rad (signed: positive to the right).
        by_rad: f64,
        /// Rate or radius.
        rate: TurnRate,
        /// Bank into the turn as an aircraft does (atan(V ψ̇/g)).
        coordinated: bool,
    },
    /// Turn the shorter way to an absolute heading.
    TurnTo {
        /// Target heading, rad.
        heading_rad: f64,
        /// Rate or radius.
        rate: TurnRate,
        /// Bank into the turn.
        coordinated: bool,
    },
    /// Climb (or descend) by an altitude change at a vertical speed.
    Climb {
        /// Altitude change, m (negative: descend).
        altitude_change_m: f64,
        /// Vertical speed magnitude, m/s, > 0.
        vertical_speed_m_s: f64,
    },
    /// Set the pitch (road grade / flight-path angle) and keep it.
    Pitch {
        /// Target pitch, rad.
        pitch_rad: f64,
    },
    /// Set the roll and keep it.
    Bank {
        /// Target roll, rad.
        roll_rad: f64,
    },
    /// A figure eight: a full right turn then a full left turn at a radius.
    FigureEight {
        /// Radius, m.
        radius_m: f64,
        /// Bank into the turns.
        coordinated: bool,
    },
    /// Fly over waypoints (latitude, longitude in rad) at the current speed.
    Waypoints {
        /// (lat_rad, lon_rad) pairs.
        points: Vec<(f64, f64)>,
        /// Turn radius, m.
        turn_radius_m: f64,
    },
}

/// A rest-to-rest move of one channel.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Move {
    t0: f64,
    x0: f64,
    sign: f64,
    peak: f64,
    ramp: f64,
    cruise: f64,
    acc: f64,
}

impl Move {
    fn new(t0: f64, x0: f64, dx: f64, max_rate: f64, max_acc: f64) -> Self {
        let d = abs(dx);
        let (peak, ramp, cruise) = if d == 0.0 {
            (0.0, 0.0, 0.0)
        } else if d >= max_rate * max_rate / max_acc {
            (
                max_rate,
                max_rate / max_acc,
                (d - max_rate * max_rate / max_acc) / max_rate,
            )
        } else {
            let p = sqrt(d * max_acc);
            (p, p / max_acc, 0.0)
        };
        Self {
            t0,
            x0,
            sign: if dx < 0.0 { -1.0 } else { 1.0 },
            peak,
            ramp,
            cruise,
            acc: max_acc,
        }
    }

    fn duration(&self) -> f64 {
        2.0 * self.ramp + self.cruise
    }

    fn end_value(&self) -> f64 {
        self.eval(self.t0 + self.duration()).0
    }

    /// (value, rate, rate-change) at `t`.
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        let tau = (t - self.t0).max(0.0);
        let (a, r, c) = (self.acc, self.ramp, self.cruise);
        let (s, v, j) = if tau < r {
            (0.5 * a * tau * tau, a * tau, a)
        } else if tau < r + c {
            (0.5 * a * r * r + self.peak * (tau - r), self.peak, 0.0)
        } else if tau < 2.0 * r + c {
            let u = 2.0 * r + c - tau;
            (a * r * r + self.peak * c - 0.5 * a * u * u, a * u, -a)
        } else {
            (a * r * r + self.peak * c, 0.0, 0.0)
        };
        (self.x0 + self.sign * s, self.sign * v, self.sign * j)
    }
}

/// The moves of one channel, in time order, never overlapping.
#[derive(Debug, Clone, Default)]
struct Channel {
    initial: f64,
    moves: Vec<Move>,
}

impl Channel {
    fn value_at_end(&self) -> f64 {
        self.moves.last().map_or(self.initial, Move::end_value)
    }

    fn free_at(&self) -> f64 {
        self.moves.last().map_or(0.0, |m| m.t0 + m.duration())
    }

    fn eval(&self, t: f64) -> (f64, f64, f64) {
        let i = self.moves.partition_point(|m| m.t0 <= t);
        if i == 0 {
            (self.initial, 0.0, 0.0)
        } else {
            self.moves[i - 1].eval(t)
        }
    }
}

/// A segment scenario compiled into channel moves; a [`MotionProfile`].
#[derive(Debug, Clone)]
pub struct SegmentProfile {
    start: Lla,
    speed: Channel,
    heading: Channel,
    pitch: Channel,
    roll: Channel,
    coordinated: Vec<(f64, f64)>,
    duration: f64,
    segment_starts: Vec<f64>,
}

fn invalid(i: usize, field: &'static str, problem: String) -> SimError {
    SimError::InvalidField {
        item: format!("segment {}", i + 1),
        field,
        problem,
    }
}

fn finite(i: usize, field: &'static str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(invalid(i, field, format!("{v} is not a finite number")))
    }
}

/// The longest scenario a segment list may describe, s (about 116 days). The trajectory is
/// integrated at 50 steps per second of a turn, so an absurd length (a turn radius of 1e84 m,
/// a hold of 1e300 s) must stop here rather than overflow a step count or run for ever.
pub const MAX_SCENARIO_S: f64 = 1.0e7;

/// `end_s`, or an error naming `field` of segment `i` when it is past [`MAX_SCENARIO_S`].
fn within_scenario(i: usize, field: &'static str, end_s: f64) -> Result<f64, SimError> {
    if end_s <= MAX_SCENARIO_S {
        Ok(end_s)
    } else {
        Err(invalid(
            i,
            field,
            format!("the scenario would end at {end_s:.3e} s: the longest is {MAX_SCENARIO_S:e} s"),
        ))
    }
}

/// Start state of a segment scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentStart {
    /// Position.
    pub position: Lla,
    /// Heading, rad.
    pub heading_rad: f64,
    /// Speed, m/s.
    pub speed_m_s: f64,
}

struct Builder {
    p: SegmentProfile,
    t: f64,
    limits: Limits,
}

impl Builder {
    fn add(
        &mut self,
        ch: fn(&mut SegmentProfile) -> &mut Channel,
        target: f64,
        rate: f64,
        acc: f64,
    ) -> f64 {
        let t = self.t;
        let c = ch(&mut self.p);
        let x0 = c.value_at_end();
        let m = Move::new(t.max(c.free_at()), x0, target - x0, rate, acc);
        let end = m.t0 + m.duration();
        if m.duration() > 0.0 {
            c.moves.push(m);
        }
        end
    }

    fn turn(
        &mut self,
        i: usize,
        by: f64,
        rate: TurnRate,
        coordinated: bool,
    ) -> Result<f64, SimError> {
        let v = self.p.speed.value_at_end();
        let l = self.limits;
        let r = match rate {
            TurnRate::Rate(r) => {
                let r = finite(i, "rate_deg_s", r)?;
                if r <= 0.0 || r > l.max_yaw_rate_rad_s {
                    return Err(invalid(
                        i,
                        "rate_deg_s",
                        format!(
                            "{} deg/s is impossible: expected > 0 and ≤ the limit {} deg/s",
                            r.to_degrees(),
                            l.max_yaw_rate_rad_s.to_degrees()
                        ),
                    ));
                }
                if v * r > l.max_lateral_accel_m_s2 {
                    return Err(invalid(i, "rate_deg_s", format!(
                        "{} deg/s at {v} m/s needs {} m/s² of lateral acceleration: the limit is {} m/s²",
                        r.to_degrees(), v * r, l.max_lateral_accel_m_s2)));
                }
                r
            }
            TurnRate::Radius(radius) => {
                let radius = finite(i, "radius_m", radius)?;
                if radius <= 0.0 || v <= 0.0 {
                    return Err(invalid(i, "radius_m", format!(
                        "a turn of radius {radius} m at speed {v} m/s is impossible: expected radius > 0 and speed > 0")));
                }
                if v * v / radius > l.max_lateral_accel_m_s2 {
                    return Err(invalid(i, "radius_m", format!(
                        "radius {radius} m at {v} m/s needs {:.2} m/s² of lateral acceleration: the limit is {} m/s² (radius ≥ {:.1} m)",
                        v * v / radius, l.max_lateral_accel_m_s2, v * v / l.max_lateral_accel_m_s2)));
                }
                let r = v / radius;
                if r > l.max_yaw_rate_rad_s {
                    return Err(invalid(i, "radius_m", format!(
                        "radius {radius} m at {v} m/s turns at {:.1} deg/s: the limit is {:.1} deg/s",
                        r.to_degrees(), l.max_yaw_rate_rad_s.to_degrees())));
                }
                r
            }
        };
        let field = match rate {
            TurnRate::Rate(_) => "rate_deg_s",
            TurnRate::Radius(_) => "radius_m",
        };
        within_scenario(i, field, self.t + abs(by) / r)?;
        let target = self.p.heading.value_at_end() + by;
        let t0 = self.t;
        let end = self.add(|p| &mut p.heading, target, r, l.max_yaw_accel_rad_s2);
        if coordinated {
            self.p.coordinated.push((t0, end));
        }
        Ok(end)
    }

    /// Planar displacement (north, east) from `t0` to `t1` by integrating the profile.
    fn displacement(&self, t0: f64, t1: f64) -> (f64, f64) {
        let n = (crate::math::ceil((t1 - t0) * 50.0) as usize).max(2);
        let n = n + n % 2;
        let h = (t1 - t0) / n as f64;
        let (mut sn, mut se) = (0.0, 0.0);
        for k in 0..=n {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let v = self.p.velocity_ned(t0 + k as f64 * h);
            sn += w * v.x;
            se += w * v.y;
        }
        (sn * h / 3.0, se * h / 3.0)
    }

    fn segment(&mut self, i: usize, seg: &Segment) -> Result<(), SimError> {
        let l = self.limits;
        let end = match seg {
            Segment::Hold { duration_s } => {
                let d = finite(i, "duration_s", *duration_s)?;
                if d < 0.0 {
                    return Err(invalid(
                        i,
                        "duration_s",
                        format!("{d} s is negative: expected ≥ 0"),
                    ));
                }
                within_scenario(i, "duration_s", self.t + d)?
            }
            Segment::Accelerate {
                speed_m_s,
                accel_m_s2,
            } => {
                let v = finite(i, "speed_m_s", *speed_m_s)?;
                if v < 0.0 {
                    return Err(invalid(
                        i,
                        "speed_m_s",
                        format!("{v} m/s is negative: expected ≥ 0"),
                    ));
                }
                let a = finite(i, "accel_m_s2", accel_m_s2.unwrap_or(l.max_accel_m_s2))?;
                if a <= 0.0 || a > l.max_accel_m_s2 {
                    return Err(invalid(
                        i,
                        "accel_m_s2",
                        format!(
                            "{a} m/s²: expected > 0 and ≤ the limit {} m/s²",
                            l.max_accel_m_s2
                        ),
                    ));
                }
                self.add(|p| &mut p.speed, v, a, l.max_jerk_m_s3)
            }
            Segment::Turn {
                by_rad,
                rate,
                coordinated,
            } => {
                let by = finite(i, "by_deg", *by_rad)?;
                self.turn(i, by, *rate, *coordinated)?
            }
            Segment::TurnTo {
                heading_rad,
                rate,
                coordinated,
            } => {
                let target = finite(i, "heading_deg", *heading_rad)?;
                let by = crate::math::wrap_pi(target - self.p.heading.value_at_end());
                self.turn(i, by, *rate, *coordinated)?
            }
            Segment::Climb {
                altitude_change_m,
                vertical_speed_m_s,
            } => {
                let dh = finite(i, "altitude_change_m", *altitude_change_m)?;
                let vs = finite(i, "vertical_speed_m_s", *vertical_speed_m_s)?;
                let v = self.p.speed.value_at_end();
                if vs <= 0.0 || vs >= v {
                    return Err(invalid(
                        i,
                        "vertical_speed_m_s",
                        format!("{vs} m/s at speed {v} m/s: expected > 0 and below the speed"),
                    ));
                }
                let gamma = crate::math::asin(vs / v) * if dh < 0.0 { -1.0 } else { 1.0 };
                let p0 = self.p.pitch.value_at_end();
                let t_up = self.add(
                    |p| &mut p.pitch,
                    p0 + gamma,
                    l.max_pitch_rate_rad_s,
                    l.max_pitch_accel_rad_s2,
                );
                // Altitude gained on the two ramps (the down ramp mirrors the up ramp), by the
                // midpoint rule on 200 steps.
                let ramp_dh = {
                    let n = 200;
                    let h = (t_up - self.t) / n as f64;
                    (0..n)
                        .map(|k| -self.p.velocity_ned(self.t + (k as f64 + 0.5) * h).z * h)
                        .sum::<f64>()
                } * 2.0;
                let cruise = (dh - ramp_dh) / (v * sin(p0 + gamma));
                if cruise.is_nan() || cruise < 0.0 {
                    return Err(invalid(i, "altitude_change_m", format!(
                        "{dh} m is less than the {ramp_dh:.1} m the pitch ramps alone climb at {vs} m/s")));
                }
                self.t = t_up + cruise;
                self.add(
                    |p| &mut p.pitch,
                    p0,
                    l.max_pitch_rate_rad_s,
                    l.max_pitch_accel_rad_s2,
                )
            }
            Segment::Pitch { pitch_rad } => {
                let p = finite(i, "pitch_deg", *pitch_rad)?;
                if abs(p) >= core::f64::consts::FRAC_PI_2 {
                    return Err(invalid(
                        i,
                        "pitch_deg",
                        format!("{} deg: expected |pitch| < 90 deg", p.to_degrees()),
                    ));
                }
                self.add(
                    |q| &mut q.pitch,
                    p,
                    l.max_pitch_rate_rad_s,
                    l.max_pitch_accel_rad_s2,
                )
            }
            Segment::Bank { roll_rad } => {
                let r = finite(i, "roll_deg", *roll_rad)?;
                self.add(
                    |p| &mut p.roll,
                    r,
                    l.max_roll_rate_rad_s,
                    l.max_roll_accel_rad_s2,
                )
            }
            Segment::FigureEight {
                radius_m,
                coordinated,
            } => {
                let tau = 2.0 * core::f64::consts::PI;
                self.t = self.turn(i, tau, TurnRate::Radius(*radius_m), *coordinated)?;
                self.turn(i, -tau, TurnRate::Radius(*radius_m), *coordinated)?
            }
            Segment::Waypoints {
                points,
                turn_radius_m,
            } => {
                if points.is_empty() {
                    return Err(invalid(
                        i,
                        "points",
                        "no waypoint: expected at least one [lat_deg, lon_deg]".into(),
                    ));
                }
                let v = self.p.speed.value_at_end();
                if v <= 0.0 {
                    return Err(invalid(
                        i,
                        "points",
                        format!(
                            "waypoints need a speed > 0, the speed is {v} m/s: accelerate first"
                        ),
                    ));
                }
                let ltp = LocalTangentPlane::new(self.p.start);
                let start = self.p.start;
                let (mut pn, mut pe) = self.displacement(0.0, self.t);
                for (k, &(lat, lon)) in points.iter().enumerate() {
                    let w = Lla::new(lat, lon, start.alt_m())
                        .map_err(|e| invalid(i, "points", format!("waypoint {}: {e}", k + 1)))?;
                    let wp = ltp.lla_to_ned(&w);
                    let psi0 = self.p.heading.value_at_end();
                    let mut target = atan2(wp.east() - pe, wp.north() - pn);
                    let mut end_pos = (pn, pe);
                    let mut t_turn_end = self.t;
                    for _ in 0..8 {
                        let by = crate::math::wrap_pi(target - psi0);
                        let saved = (self.p.heading.moves.len(), self.p.coordinated.len());
                        t_turn_end = if abs(by) > 1e-9 {
                            self.turn(i, by, TurnRate::Radius(*turn_radius_m), false)?
                        } else {
                            self.t
                        };
                        let (dn, de) = self.displacement(self.t, t_turn_end);
                        end_pos = (pn + dn, pe + de);
                        let new_target = atan2(wp.east() - end_pos.1, wp.north() - end_pos.0);
                        let converged = abs(crate::math::wrap_pi(new_target - target)) < 1e-10;
                        if !converged {
                            self.p.heading.moves.truncate(saved.0);
                            self.p.coordinated.truncate(saved.1);
                            target = psi0 + crate::math::wrap_pi(new_target - psi0);
                        } else {
                            break;
                        }
                    }
                    let dist = crate::math::hypot(wp.north() - end_pos.0, wp.east() - end_pos.1);
                    if dist < 1e-6 && k > 0 {
                        return Err(invalid(
                            i,
                            "points",
                            format!("waypoint {} repeats the previous one", k + 1),
                        ));
                    }
                    self.t = t_turn_end + dist / v;
                    pn = wp.north();
                    pe = wp.east();
                }
                self.t
            }
        };
        self.t = within_scenario(i, "end", end.max(self.t))?;
        Ok(())
    }
}

impl SegmentProfile {
    /// Compiles `segments` from `start` under `limits`.
    ///
    /// # Errors
    /// [`SimError::InvalidField`] naming the segment (1-based) and field: negative durations,
    /// impossible turns (beyond the lateral-acceleration or turn-rate limit, or at zero speed),
    /// climbs faster than the speed, unreachable altitude changes, empty waypoint lists.
    pub fn new(
        start: SegmentStart,
        segments: &[Segment],
        limits: Limits,
    ) -> Result<Self, SimError> {
        if !(start.speed_m_s.is_finite() && start.speed_m_s >= 0.0 && start.heading_rad.is_finite())
        {
            return Err(SimError::InvalidField {
                item: "trajectory".into(),
                field: "start_speed_m_s",
                problem: format!(
                    "start speed {} m/s / heading {} rad: expected a finite speed ≥ 0 and heading",
                    start.speed_m_s, start.heading_rad
                ),
            });
        }
        let ch = |x| Channel {
            initial: x,
            moves: Vec::new(),
        };
        let mut b = Builder {
            p: SegmentProfile {
                start: start.position,
                speed: ch(start.speed_m_s),
                heading: ch(start.heading_rad),
                pitch: ch(0.0),
                roll: ch(0.0),
                coordinated: Vec::new(),
                // Unbounded while building, so that planning can evaluate the profile ahead.
                duration: f64::INFINITY,
                segment_starts: Vec::new(),
            },
            t: 0.0,
            limits,
        };
        for (i, s) in segments.iter().enumerate() {
            b.p.segment_starts.push(b.t);
            b.segment(i, s)?;
        }
        b.p.duration = b.t;
        Ok(b.p)
    }

    /// Start time of each segment, s.
    pub fn segment_starts(&self) -> &[f64] {
        &self.segment_starts
    }

    fn bank(&self, t: f64) -> (f64, f64) {
        if !self.coordinated.iter().any(|&(a, b)| t >= a && t <= b) {
            return (0.0, 0.0);
        }
        let (v, vd, _) = self.speed.eval(t);
        let (_, r, rd) = self.heading.eval(t);
        let u = v * r / G_BANK;
        let ud = (vd * r + v * rd) / G_BANK;
        (atan(u), ud / (1.0 + u * u))
    }
}

impl MotionProfile for SegmentProfile {
    fn start(&self) -> Lla {
        self.start
    }

    fn duration_s(&self) -> f64 {
        self.duration
    }

    fn velocity_ned(&self, t_s: f64) -> Vector3<f64> {
        let t = t_s.clamp(0.0, self.duration);
        let v = self.speed.eval(t).0;
        let psi = self.heading.eval(t).0;
        let g = self.pitch.eval(t).0;
        Vector3::new(v * cos(g) * cos(psi), v * cos(g) * sin(psi), -v * sin(g))
    }

    fn at(&self, t_s: f64) -> MotionPoint {
        let t = t_s.clamp(0.0, self.duration);
        let (psi, psi_r, _) = self.heading.eval(t);
        let (g, g_r, _) = self.pitch.eval(t);
        let (r0, r0_r, _) = self.roll.eval(t);
        let (b, b_r) = self.bank(t);
        let (phi, phi_r) = (r0 + b, r0_r + b_r);
        MotionPoint {
            v_ned: self.velocity_ned(t),
            q_nb: quat_from_euler(psi, g, phi),
            omega_nb_b: body_rate_from_euler_rates(g, phi, psi_r, g_r, phi_r),
        }
    }
}

/// Position of a profile's start plus a planar NED offset (helper for scenario checks).
pub fn offset(start: &Lla, north_m: f64, east_m: f64) -> Result<Lla, SimError> {
    LocalTangentPlane::new(*start)
        .ned_to_lla(&Ned::new(north_m, east_m, 0.0))
        .map_err(|source| SimError::Earth { t_s: 0.0, source })
}
