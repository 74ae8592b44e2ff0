//! The panels of a GNSS/INS report that only the run itself knows (its [`Report`]): the
//! GNSS position and velocity innovations per component against `±√S_ii`, the scale-factor
//! and lever-arm states with ±3σ, the IMU–GNSS time offset, and the filter's events (resets,
//! forced updates, corrections beyond 3σ, spoofing and position-jump alarms).

use super::downsample::{bucket_ranges, reduce_x, reduce_y};
use super::{cell, since, Chart, Note, Panel, Series, Table, PALETTE, TIME_BUCKETS};
use crate::ins::estimates::{CalibrationStates, Estimate3};
use crate::ins::{EventKind, GnssUpdate, Report};

/// The GNSS position and velocity innovations of every fix handed to the filter, each
/// component with its `±√S_ii` band (the innovation covariance `S = H P Hᵀ + R` with the
/// nominal noise, primer eq. 2.49); rejected fixes are drawn too, apart.
pub fn innovation_charts(run: &Report, t0_s: f64) -> Vec<Panel> {
    let u = &run.gnss_updates;
    // Past 2 × TIME_BUCKETS fixes, each bucket of consecutive fixes keeps its extremes.
    let ranges = bucket_ranges(u.len(), TIME_BUCKETS);
    let x = reduce_x(&since(t0_s, u.iter().map(|u| u.t_valid_s)), &ranges);
    let mut panels = Vec::new();
    type Part = fn(&GnssUpdate) -> &[[f64; 3]; 2];
    let parts: [(&str, &str, Part); 2] = [
        ("position", "m", |u| &u.position_innovation_ned_m),
        ("velocity", "m/s", |u| &u.velocity_innovation_ned_m_s),
    ];
    for (part, unit, of) in parts {
        let title = format!("GNSS {part} innovation (measured − predicted, NED) with ±√S");
        if u.iter().all(|u| of(u)[0].iter().all(|v| !v.is_finite())) {
            panels.push(Note::panel(
                &title,
                format!("no {part} innovation: no fix reached the aligned filter with a {part}"),
            ));
            continue;
        }
        let mut c = Chart::new(&title, "t − t0 (s)", unit, x.clone());
        for (k, axis) in ["north", "east", "down"].into_iter().enumerate() {
            let pick = |row: usize, used: bool| -> Vec<f32> {
                let v: Vec<f64> = u
                    .iter()
                    .map(|u| {
                        if u.used == used {
                            of(u)[row][k]
                        } else {
                            f64::NAN
                        }
                    })
                    .collect();
                reduce_y(&v, &ranges)
            };
            let sigma = reduce_y(&u.iter().map(|u| of(u)[1][k]).collect::<Vec<_>>(), &ranges);
            let used = Series::line(format!("{axis} ({unit})"), PALETTE[k], pick(0, true)).dots();
            c.with_band_about(used, Some(0.0), &sigma, 1.0, "√S");
            let rejected = pick(0, false);
            if rejected.iter().any(|v| v.is_finite()) {
                c.series.push(
                    Series::line(
                        format!("{axis}, not used ({unit})"),
                        PALETTE[k + 3],
                        rejected,
                    )
                    .dots(),
                );
            }
        }
        let outside = u
            .iter()
            .map(|u| {
                let [y, s] = of(u);
                (0..3).filter(|&k| y[k].abs() > s[k]).count()
            })
            .sum::<usize>();
        let components = u
            .iter()
            .map(|u| of(u)[0].iter().filter(|v| v.is_finite()).count())
            .sum::<usize>();
        c.note = format!(
            "{} fixes{}; {outside} of {components} components outside ±√S ({:.1} %; about \
             32 % for a consistent filter); the gate is on the joint NIS (chart above)",
            u.len(),
            if x.len() < u.len() {
                format!(
                    " drawn as {} points (minimum and maximum per bucket)",
                    x.len()
                )
            } else {
                String::new()
            },
            100.0 * outside as f64 / components.max(1) as f64
        );
        panels.push(c.panel());
    }
    panels
}

/// The scale-factor and lever-arm states against time with ±3σ when estimated (one line
/// saying so when not), and the IMU–GNSS time offset with its σ.
pub fn calibration_panels(run: &Report, t0_s: f64) -> Vec<Panel> {
    let states = &run.calibration_states;
    let x = since(t0_s, states.iter().map(|s| s.t_s));
    type Block = fn(&CalibrationStates) -> Option<Estimate3>;
    let blocks: [(&str, &str, &str, Block); 3] = [
        (
            "Gyroscope scale-factor error with ±3σ",
            "ppm",
            "estimate_scale_factors",
            |s| s.gyro_scale_ppm,
        ),
        (
            "Accelerometer scale-factor error with ±3σ",
            "ppm",
            "estimate_scale_factors",
            |s| s.accel_scale_ppm,
        ),
        (
            "GNSS antenna lever arm (body frame) with ±3σ",
            "m",
            "estimate_lever_arm",
            |s| s.lever_arm_b_m,
        ),
    ];
    let mut panels = Vec::new();
    for (title, unit, key, block) in blocks {
        if states.iter().all(|s| block(s).is_none()) {
            panels.push(Note::panel(
                title,
                format!("not estimated ({key} = false in the configuration)"),
            ));
            continue;
        }
        let mut c = Chart::new(title, "t − t0 (s)", unit, x.clone());
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            let pick = |sigma: bool| -> Vec<f32> {
                states
                    .iter()
                    .map(|s| {
                        block(s).map_or(f32::NAN, |e| {
                            (if sigma { e.sigma[k] } else { e.value[k] }) as f32
                        })
                    })
                    .collect()
            };
            c.with_band(
                &format!("{axis} ({unit})"),
                PALETTE[k],
                pick(false),
                Some(pick(true)),
            );
        }
        let last = states.iter().rev().find_map(block);
        c.note = format!(
            "after each of {} GNSS fixes; at the end {}",
            states.len(),
            last.map_or("—".into(), |e| (0..3)
                .map(|k| format!("{} ± {} {unit}", cell(e.value[k], 4), cell(e.sigma[k], 4)))
                .collect::<Vec<_>>()
                .join(", "))
        );
        panels.push(c.panel());
    }
    let title = "IMU–GNSS time offset";
    panels.push(match &run.time_offset {
        Some(t) => Table::key_values(
            title,
            vec![
                (
                    "offset added to the GNSS time tags (ms)".into(),
                    cell(t.offset_s * 1e3, 2),
                ),
                ("1-σ (ms)".into(), cell(t.sigma_s * 1e3, 2)),
                ("GNSS epochs in the match".into(), t.epochs.to_string()),
                (
                    "estimated".into(),
                    "before the filter run, from the record's turns (GNSS course against \
                     the integrated gyro rate about the vertical)"
                        .into(),
                ),
            ],
        )
        .panel(),
        None => Note::panel(
            title,
            "not estimated (without --estimate-time-offset, or the record's turns gave none)",
        ),
    });
    panels
}

/// The run's own events as rows of the events table (time since `t0_s`, event, detail);
/// the alignment and the end of outages are left to the rows drawn from the navigation file.
pub fn event_rows(run: &Report, t0_s: f64) -> Vec<(f64, String, String)> {
    let mut rows: Vec<(f64, String, String)> = run
        .events
        .iter()
        .filter_map(|e| {
            let detail = match e.kind {
                EventKind::Aligned | EventKind::OutageEnd => return None,
                EventKind::ForcedUpdate => format!(
                    "filter reset of the gate: a GNSS position forced in after {} rejections",
                    e.value
                ),
                EventKind::Correction => format!(
                    "GNSS update moved the position {} m, {} σ of the position before it",
                    cell(e.value, 2),
                    cell(e.sigmas, 1)
                ),
                EventKind::SpoofingSuspected => format!(
                    "CUSUM of the GNSS innovations {} crossed its threshold",
                    cell(e.value, 1)
                ),
                EventKind::SpoofingCleared => "CUSUM back to zero".into(),
                EventKind::GnssPositionJump => format!(
                    "fix jumped {} m beyond what the velocities explain",
                    cell(e.value, 2)
                ),
                EventKind::GnssJammingSuspected => format!(
                    "C/N0 of the tracked satellites dropped together, by {} dB on average",
                    cell(e.value, 1)
                ),
                EventKind::GnssJammingReported => format!(
                    "the receiver reported interference (CW jamming indicator {})",
                    cell(e.value, 0)
                ),
                EventKind::GnssJammingCleared => {
                    "C/N0 and the receiver's monitors back to normal".into()
                }
                EventKind::GnssTimeBackwards => format!(
                    "GNSS epoch {} s after the previous one, left out",
                    cell(e.value, 3)
                ),
                EventKind::GnssTimeJump => format!(
                    "receiver time tag jumped {} s against the run's time base",
                    cell(e.value, 6)
                ),
                EventKind::GnssClockJump => format!(
                    "receiver clock bias re-initialized, {} m from its prediction",
                    cell(e.value, 1)
                ),
                EventKind::GnssClockDriftJump => {
                    format!("receiver clock drift stepped by {} m/s", cell(e.value, 2))
                }
                EventKind::GnssConstellationInconsistent(c) => format!(
                    "{c} range rates disagree with the other constellations' (CUSUM {})",
                    cell(e.value, 1)
                ),
                EventKind::GnssConstellationConsistent => {
                    "the constellations' range rates agree again".into()
                }
            };
            Some((e.t_s - t0_s, e.kind.name().replace('_', " "), detail))
        })
        .collect();
    if run.spoofing_excluded > 0 {
        rows.push((
            f64::NAN,
            "warning".into(),
            format!(
                "{} GNSS fixes excluded while spoofing was suspected",
                run.spoofing_excluded
            ),
        ));
    }
    if let Some(r) = run.raw.as_ref().filter(|r| r.clock_resets > 0) {
        rows.push((
            f64::NAN,
            "warning".into(),
            format!(
                "{} receiver-clock (re-)initializations (raw GNSS)",
                r.clock_resets
            ),
        ));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn update(t_valid_s: f64, used: bool) -> GnssUpdate {
        GnssUpdate {
            t_valid_s,
            position_nis: 1.0,
            position_gate: 11.3,
            velocity_nis: f64::NAN,
            velocity_gate: f64::NAN,
            used,
            rejected: !used,
            down_weighted: false,
            position_innovation_ned_m: [[0.5, -2.0, 0.1], [1.0, 1.0, 1.0]],
            velocity_innovation_ned_m_s: [[f64::NAN; 3]; 2],
        }
    }

    fn panel_titles(panels: &[Panel]) -> Vec<(String, &'static str)> {
        panels
            .iter()
            .map(|p| match p {
                Panel::Chart(c) => (c.title.clone(), "chart"),
                Panel::Table(t) => (t.title.clone(), "table"),
                Panel::Note(n) => (n.title.clone(), "note"),
            })
            .collect()
    }

    #[test]
    fn innovations_are_drawn_against_their_band_and_a_missing_part_is_a_note() {
        let run = Report {
            gnss_updates: vec![update(10.0, true), update(11.0, false)],
            ..Report::default()
        };
        let panels = innovation_charts(&run, 10.0);
        let kinds = panel_titles(&panels);
        assert_eq!(kinds[0].1, "chart");
        assert_eq!(kinds[1].1, "note", "no fix had a velocity");
        let Panel::Chart(c) = &panels[0] else {
            unreachable!()
        };
        // North used: its value and the ±√S edges about zero; the fix not used apart.
        assert_eq!(c.series[0].y[0], 0.5);
        assert!(c.series[0].y[1].is_nan());
        assert_eq!((c.series[1].y[0], c.series[2].y[0]), (1.0, -1.0));
        assert_eq!(c.series[3].label, "north, not used (m)");
        assert_eq!(c.series[3].y[1], 0.5);
        // One of three components (east, −2 against ±1) is outside ±√S in each fix.
        assert!(c.note.contains("2 of 6 components"), "{}", c.note);
        // 3000 fixes are drawn as the extremes of at most 1200 buckets; the outlier survives.
        let mut many: Vec<GnssUpdate> = (0..3000).map(|i| update(f64::from(i), true)).collect();
        many[1234].position_innovation_ned_m[0][0] = 40.0;
        let run = Report {
            gnss_updates: many,
            ..Report::default()
        };
        let Panel::Chart(c) = &innovation_charts(&run, 0.0)[0] else {
            unreachable!()
        };
        assert!(c.x.len() <= 2 * TIME_BUCKETS, "{} points", c.x.len());
        assert!(c.series[0].y.contains(&40.0));
        let drawn = format!("drawn as {} points", c.x.len());
        assert!(c.note.contains(&drawn), "{}", c.note);
    }

    #[test]
    fn quantities_not_estimated_are_one_line_each() {
        let panels = calibration_panels(&Report::default(), 0.0);
        let kinds: Vec<&str> = panel_titles(&panels).iter().map(|k| k.1).collect();
        assert_eq!(kinds, ["note", "note", "note", "note"]);
        let estimated = |v: f64| Estimate3 {
            value: [v; 3],
            sigma: [1.0; 3],
        };
        let run = Report {
            calibration_states: vec![CalibrationStates {
                t_s: 5.0,
                gyro_scale_ppm: None,
                accel_scale_ppm: None,
                lever_arm_b_m: Some(estimated(0.3)),
            }],
            time_offset: Some(crate::ins::TimeOffset {
                offset_s: 0.012,
                sigma_s: 0.002,
                epochs: 40,
            }),
            ..Report::default()
        };
        let panels = calibration_panels(&run, 0.0);
        let kinds: Vec<&str> = panel_titles(&panels).iter().map(|k| k.1).collect();
        assert_eq!(kinds, ["note", "note", "chart", "table"]);
        // The offset and its σ, in ms, as the run estimated them before the filter ran.
        let Panel::Table(t) = &panels[3] else {
            unreachable!()
        };
        let row = |k: usize| (t.rows[k][0].as_str(), t.rows[k][1].as_str());
        assert_eq!(row(0), ("offset added to the GNSS time tags (ms)", "12.00"));
        assert_eq!(row(1), ("1-σ (ms)", "2.00"));
        assert!(
            row(3).1.starts_with("before the filter run"),
            "{:?}",
            t.rows
        );
    }
}
