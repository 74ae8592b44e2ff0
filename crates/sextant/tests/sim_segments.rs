//! Segment and waypoint scenarios: continuous, jerk-limited motion that does what the segments
//! say, and errors that name the segment and field.

use sextant::earth::{Lla, LocalTangentPlane};
use sextant::sim::trajectory::segments::{Limits, Segment, SegmentProfile, SegmentStart, TurnRate};
use sextant::sim::truth::{TruthConfig, TruthGenerator};

const D: f64 = std::f64::consts::PI / 180.0;

fn start(speed: f64) -> SegmentStart {
    SegmentStart {
        position: Lla::from_degrees(47.0, 8.0, 400.0).unwrap(),
        heading_rad: 0.0,
        speed_m_s: speed,
    }
}

#[test]
fn motion_is_continuous_and_jerk_limited() {
    let segs = [
        Segment::Accelerate {
            speed_m_s: 15.0,
            accel_m_s2: Some(1.5),
        },
        Segment::Turn {
            by_rad: 90.0 * D,
            rate: TurnRate::Rate(10.0 * D),
            coordinated: false,
        },
        Segment::Pitch { pitch_rad: 3.0 * D },
        Segment::Hold { duration_s: 5.0 },
        Segment::Pitch { pitch_rad: 0.0 },
        Segment::Accelerate {
            speed_m_s: 0.0,
            accel_m_s2: None,
        },
        Segment::Hold { duration_s: 1.0 },
    ];
    let limits = Limits::default();
    let p = SegmentProfile::new(start(0.0), &segs, limits).unwrap();
    let rate = 100.0;
    let mut truth = TruthGenerator::new(&p, TruthConfig::at_rate(rate)).unwrap();
    let (mut prev_f, mut prev_w): (
        Option<nalgebra::Vector3<f64>>,
        Option<nalgebra::Vector3<f64>>,
    ) = (None, None);
    let (mut max_df, mut max_dw, mut max_speed) = (0.0f64, 0.0f64, 0.0f64);
    while let Some(s) = truth.step().unwrap() {
        let f = s.delta_v_b / s.dt_s;
        let w = s.delta_theta_b / s.dt_s;
        if let (Some(pf), Some(pw)) = (prev_f, prev_w) {
            max_df = max_df.max((f - pf).norm());
            max_dw = max_dw.max((w - pw).norm());
        }
        prev_f = Some(f);
        prev_w = Some(w);
        max_speed = max_speed.max(s.state.v_ned.norm());
    }
    // Specific force changes by at most jerk·dt (+ the centripetal ramp), rates by accel·dt.
    let df_bound = (limits.max_jerk_m_s3 + 15.0 * limits.max_yaw_accel_rad_s2) / rate;
    assert!(
        max_df < df_bound,
        "specific force jumps by {max_df} m/s² (bound {df_bound})"
    );
    assert!(
        max_dw < 1.01 * limits.max_yaw_accel_rad_s2 / rate + 1e-9,
        "rate jumps by {max_dw}"
    );
    assert!((max_speed - 15.0).abs() < 1e-9, "{max_speed}");
    let end = truth.current();
    assert!(end.v_ned.norm() < 1e-12, "{}", end.v_ned);
    let yaw = sextant::attitude::Euler321::from_quat(&end.q_nb).yaw_rad();
    assert!((yaw - 90.0 * D).abs() < 1e-12, "{}", yaw / D);
}

#[test]
fn climb_reaches_its_altitude_and_waypoints_are_flown_over() {
    let s = start(20.0);
    let wps = [(47.01, 8.0), (47.01, 8.02), (47.0, 8.01)];
    let segs = [
        Segment::Climb {
            altitude_change_m: 100.0,
            vertical_speed_m_s: 3.0,
        },
        Segment::Waypoints {
            points: wps.iter().map(|&(a, b)| (a * D, b * D)).collect(),
            turn_radius_m: 150.0,
        },
    ];
    let p = SegmentProfile::new(s, &segs, Limits::default()).unwrap();
    let mut truth = TruthGenerator::new(&p, TruthConfig::at_rate(20.0)).unwrap();
    let climb_end = p.segment_starts()[1];
    let mut closest = [f64::INFINITY; 3];
    let mut alt_at_climb_end = f64::NAN;
    while let Some(st) = truth.step().unwrap() {
        if (st.state.t_s - climb_end).abs() < 0.025 {
            alt_at_climb_end = st.state.lla.alt_m();
        }
        for (k, &(lat, lon)) in wps.iter().enumerate() {
            let w = Lla::from_degrees(lat, lon, st.state.lla.alt_m()).unwrap();
            let d = LocalTangentPlane::new(w).lla_to_ned(&st.state.lla);
            closest[k] = closest[k].min(d.north().hypot(d.east()));
        }
    }
    assert!(
        (alt_at_climb_end - 500.0).abs() < 0.05,
        "{alt_at_climb_end}"
    );
    // Within the sampling distance (20 m/s / 20 Hz) plus the plane-vs-ellipsoid planning error.
    for c in closest {
        assert!(c < 2.0, "missed a waypoint by {c} m");
    }
}

#[test]
fn impossible_input_names_segment_and_field() {
    let l = Limits::default();
    let e = SegmentProfile::new(
        start(30.0),
        &[
            Segment::Hold { duration_s: 1.0 },
            Segment::Turn {
                by_rad: 1.0,
                rate: TurnRate::Radius(20.0),
                coordinated: false,
            },
        ],
        l,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("segment 2") && e.contains("radius_m") && e.contains("lateral"),
        "{e}"
    );
    let e = SegmentProfile::new(start(0.0), &[Segment::Hold { duration_s: -3.0 }], l)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("segment 1") && e.contains("duration_s") && e.contains("negative"),
        "{e}"
    );
    let e = SegmentProfile::new(
        start(0.0),
        &[Segment::Turn {
            by_rad: 1.0,
            rate: TurnRate::Radius(50.0),
            coordinated: false,
        }],
        l,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("speed 0"), "{e}");
    let e = SegmentProfile::new(
        start(10.0),
        &[Segment::Climb {
            altitude_change_m: 1.0,
            vertical_speed_m_s: 5.0,
        }],
        l,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("altitude_change_m"), "{e}");
}

/// Lengths past the longest scenario are errors naming the field, not an overflowing step count
/// or a loop without end: a waypoint turn of radius 2e84 m (found by the `toml_config` fuzz
/// target, which panicked with `attempt to add with overflow`; input kept as
/// `fuzz/corpus/toml_config/found_huge_turn_radius`), a hold of 1e300 s, and a turn at 1e-300 °/s.
#[test]
fn absurd_lengths_are_errors_naming_the_field() {
    let l = Limits::default();
    let message = |segments: &[Segment]| {
        SegmentProfile::new(start(8.0), segments, l)
            .unwrap_err()
            .to_string()
    };
    let s = start(8.0);
    let e = message(&[Segment::Waypoints {
        points: vec![(s.position.lat_rad() + 1e-4, s.position.lon_rad() + 1e-4)],
        turn_radius_m: 2e84,
    }]);
    assert!(e.contains("segment 1") && e.contains("radius_m"), "{e}");
    assert!(e.contains("the longest is 1e7 s"), "{e}");
    let e = message(&[Segment::Hold { duration_s: 1e300 }]);
    assert!(e.contains("segment 1") && e.contains("duration_s"), "{e}");
    let e = message(&[
        Segment::Hold { duration_s: 1.0 },
        Segment::Turn {
            by_rad: 1.0,
            rate: TurnRate::Rate(1e-300),
            coordinated: false,
        },
    ]);
    assert!(e.contains("segment 2") && e.contains("rate_deg_s"), "{e}");
}
