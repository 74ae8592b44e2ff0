//! Smoother support: the filter's `RtsNode` records follow the shared contract (Φ, P⁻, δ⁺,
//! P⁺ per node) — checked structurally and by running the contract's backward pass, which must
//! shrink the error inside a GNSS outage well below the forward filter's. Also the heading
//! observability indicator at rest without heading aids.

mod ins_ekf_support;

use ins_ekf_support::*;
use nalgebra::{SMatrix, SVector};
use sextant::estimate::RtsNode;
use sextant::fusion::ins::{GnssIns15, MagnetometerUse, NominalState};
use sextant::sim::trajectory::segments::Segment;

const RATE_HZ: f64 = 50.0;

#[test]
fn nodes_follow_the_contract_and_smooth_an_outage() {
    let truth = truth(start(15.0), &drive_segments(10.0, 80.0), RATE_HZ);
    let mut p = params();
    p.smoothing = true;
    p.covariance_interval_s = 0.2;
    let mut f = GnssIns15::new(p).unwrap();
    let (o0, o1) = (50.0, 70.0);
    let mut nodes: Vec<(RtsNode<15>, NominalState)> = vec![];
    let mut filter_err = vec![];
    run(
        &mut f,
        &truth,
        11,
        10,
        &|t| !(o0..o1).contains(&t),
        &mut |f, s, m| {
            if let Some(n) = f.take_node_with_state() {
                nodes.push(n);
            }
            if let Some(m) = m {
                f.gnss(&m);
            }
            if let Some(n) = f.take_node_with_state() {
                nodes.push(n);
            }
            if (o0..o1).contains(&s.t_s) && f.is_aligned() {
                filter_err.push(error(&f.solution(), s).0.xy().norm());
            }
        },
    );
    nodes.extend(f.finish_node());
    assert!(nodes.len() > 300);
    let first = &nodes[0].0;
    assert_eq!(first.phi_from_prev, SMatrix::<f64, 15, 15>::identity());
    // Node 0 is the start: P⁻ = P0 (position from the fix's σ, symmetric; fixes at the
    // alignment time update it into P⁺).
    assert_eq!(first.p_prior, first.p_prior.transpose());
    assert_eq!(first.p_prior[(0, 0)], 4.0);
    assert_eq!(first.p_prior[(2, 2)], 9.0);
    let mut updated = 0;
    for w in nodes.windows(2) {
        assert!(w[1].0.t_s > w[0].0.t_s);
        let n = &w[1].0;
        if n.dx_injected == SVector::<f64, 15>::zeros() {
            assert_eq!(n.p_post, n.p_prior, "no update: P⁺ = P⁻");
        } else {
            updated += 1;
            assert!(n.p_post.trace() < n.p_prior.trace());
        }
        assert!(n.phi_from_prev != SMatrix::<f64, 15, 15>::identity());
    }
    assert!(updated > 200);

    // The contract's backward pass.
    let k_last = nodes.len() - 1;
    let mut ds = SVector::<f64, 15>::zeros();
    let mut smoothed_err = vec![];
    for k in (0..k_last).rev() {
        let next = &nodes[k + 1].0;
        let e = next.dx_injected + ds;
        let cur = &nodes[k].0;
        let chol = next.p_prior.cholesky().unwrap();
        // C = P⁺_k Φᵀ (P⁻)⁻¹  ⇒  Cᵀ = (P⁻)⁻¹ Φ P⁺_k.
        let ct = chol.solve(&(next.phi_from_prev * cur.p_post));
        ds = ct.transpose() * e;
        let t = cur.t_s;
        if (o0..o1).contains(&t) {
            let s = &truth[(t * RATE_HZ).round() as usize];
            let x = nodes[k].1.inject(&ds);
            let sol_like = sextant::fusion::ins::Solution {
                state: x,
                ..f.solution()
            };
            smoothed_err.push(error(&sol_like, s).0.xy().norm());
        }
    }
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let max = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    println!(
        "20 s outage: filter RMS {:.2} m (max {:.2}), smoothed RMS {:.2} m (max {:.2})",
        rms(&filter_err),
        max(&filter_err),
        rms(&smoothed_err),
        max(&smoothed_err)
    );
    assert!(!smoothed_err.is_empty());
    assert!(rms(&smoothed_err) < 0.5 * rms(&filter_err));
    assert!(max(&smoothed_err) < 0.5 * max(&filter_err));
}

#[test]
fn heading_is_flagged_unobservable_at_rest_without_heading_aids() {
    let truth = truth(start(70.0), &[Segment::Hold { duration_s: 80.0 }], 20.0);
    let mut p = params();
    p.magnetometer = MagnetometerUse::Off;
    p.heading_observable_window_s = 30.0;
    let s0 = truth[0];
    p.initial_state = Some(NominalState::new(
        0.0,
        s0.lla,
        s0.v,
        s0.q_nb,
        sextant::fusion::ins::StateLayout::from_params(&p),
    ));
    let mut f = GnssIns15::new(p).unwrap();
    let mut flags = vec![];
    run(&mut f, &truth, 12, 4, &|_| true, &mut |f, s, m| {
        if let Some(m) = m {
            f.gnss(&m);
        }
        flags.push((
            s.t_s,
            f.solution().flags.heading_observable,
            f.solution().sigma_att_ned_rad.z,
        ));
    });
    assert!(
        flags.iter().filter(|x| x.0 < 25.0).all(|x| x.1),
        "observable right after the initial heading"
    );
    assert!(
        flags.iter().filter(|x| x.0 > 35.0).all(|x| !x.1),
        "unobservable at rest without heading aids"
    );
    // Only slow gyrocompassing through the Earth rate remains: the yaw σ barely moves.
    let (s_start, s_end) = (flags[0].2, flags.last().unwrap().2);
    assert!(s_end > 0.8 * s_start, "yaw σ {s_start} → {s_end}");
}
