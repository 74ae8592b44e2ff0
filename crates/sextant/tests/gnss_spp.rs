//! Single-point positioning, RAIM and DGPS on synthetic, noise-free constellations: the
//! pseudoranges are generated with the same measurement model the solver inverts (light time
//! iterated to convergence, linear Sagnac term), so the solution must come back to well below
//! a millimetre, and any deliberate fault must be found.

use sextant::earth::{Ecef, Lla};
use sextant::gnss::dgps::{corrections, solve_dgps};
use sextant::gnss::ephemeris::{geometric_range, orbit_constants, EphemerisStore, KeplerEphemeris};
use sextant::gnss::spp::{solve, IonoModel, Measurement, SatStatus, SignalKind, SppOptions};
use sextant::gnss::{Constellation, GnssError, GpsTime, SatId, SPEED_OF_LIGHT_M_S};

const F_L1: f64 = 1_575.42e6;

fn t0() -> GpsTime {
    GpsTime::new(1316, 518_400.0).unwrap()
}

/// A near-circular MEO orbit in plane `plane` (0–5) at mean anomaly `m0_deg`.
fn eph(system: Constellation, prn: u8, plane: u32, m0_deg: f64) -> KeplerEphemeris {
    let toe = t0();
    KeplerEphemeris {
        sat: SatId::new(system, prn).unwrap(),
        toc: toe,
        toe,
        af0_s: 1e-4 * f64::from(prn % 5),
        af1_s_s: 1e-12,
        af2_s_s2: 0.0,
        iode: 1,
        crs_m: 10.0,
        delta_n_rad_s: 4e-9,
        m0_rad: m0_deg.to_radians(),
        cuc_rad: 1e-6,
        e: 0.01,
        cus_rad: 5e-6,
        sqrt_a: 5153.7,
        cic_rad: 1e-7,
        omega0_rad: (f64::from(plane) * 60.0).to_radians(),
        cis_rad: -1e-7,
        i0_rad: 55f64.to_radians(),
        crc_m: 200.0,
        omega_rad: 0.5,
        omega_dot_rad_s: -8e-9,
        idot_rad_s: 1e-10,
        tgd_s: [-5e-9, -5e-9],
        accuracy_m: 2.0,
        health: 0,
        data_source: if system == Constellation::Galileo {
            0b1_0000_0101
        } else {
            0
        },
    }
}

fn receiver() -> Ecef {
    Lla::from_degrees(35.16, 139.61, 70.0).unwrap().to_ecef()
}

/// Satellites visible above 15° from the receiver.
fn visible(candidates: Vec<KeplerEphemeris>, rx: &Ecef) -> Vec<KeplerEphemeris> {
    let lla = rx.to_lla().unwrap();
    candidates
        .into_iter()
        .filter(|e| {
            let d = e.position(&t0()).vector() - rx.vector();
            let up = Ecef::from(d / d.norm()).to_enu_at(&lla).up();
            up > 20f64.to_radians().sin()
        })
        .collect()
}

fn constellation(system: Constellation, first_prn: u8) -> Vec<KeplerEphemeris> {
    let mut out = Vec::new();
    let mut prn = first_prn;
    for plane in 0..6 {
        for k in 0..4 {
            let m0 = f64::from(k) * 90.0 + f64::from(plane) * 15.0 + f64::from(first_prn);
            out.push(eph(system, prn, plane, m0));
            prn += 1;
        }
    }
    out
}

/// The pseudorange the solver's model predicts for `e` seen from `rx` with receiver clock
/// `clock_m` (no atmosphere): iterate the light time to convergence.
fn pseudorange(e: &KeplerEphemeris, rx: &Ecef, t: &GpsTime, clock_m: f64) -> f64 {
    let (_, omega_e) = orbit_constants(e.sat.system);
    let mut p = 2.2e7;
    for _ in 0..10 {
        let t_sv = t.add_seconds(-p / SPEED_OF_LIGHT_M_S);
        let mut tt = t_sv;
        for _ in 0..2 {
            tt = t_sv.add_seconds(-e.clock_polynomial_s(&tt));
        }
        let (rho, _) = geometric_range(&e.position(&tt), rx, omega_e);
        p = rho + clock_m - SPEED_OF_LIGHT_M_S * (e.clock_s(&tt) - e.tgd_s[0]);
    }
    p
}

fn store(ephs: &[KeplerEphemeris]) -> EphemerisStore {
    let mut s = EphemerisStore::new();
    ephs.iter().for_each(|e| s.insert(*e));
    s
}

fn measure(ephs: &[KeplerEphemeris], rx: &Ecef, clock_m: f64, isb_gal_m: f64) -> Vec<Measurement> {
    ephs.iter()
        .map(|e| {
            let isb = if e.sat.system == Constellation::Galileo {
                isb_gal_m
            } else {
                0.0
            };
            Measurement {
                sat: e.sat,
                pseudorange_m: pseudorange(e, rx, &t0(), clock_m + isb),
                signal: SignalKind::Single { band: 1 },
                frequency_hz: F_L1,
                doppler_hz: None,
                phase_cycles: None,
                loss_of_lock: false,
            }
        })
        .collect()
}

fn options() -> SppOptions {
    SppOptions {
        iono: IonoModel::Off,
        troposphere: false,
        ..SppOptions::default()
    }
}

#[test]
fn recovers_position_and_clock_noise_free() {
    let rx = receiver();
    let ephs = visible(constellation(Constellation::Gps, 1), &rx);
    assert!(ephs.len() >= 6, "{} visible", ephs.len());
    let obs = measure(&ephs, &rx, 1234.5, 0.0);
    let sol = solve(&t0(), &obs, &store(&ephs), &options(), None).unwrap();
    assert!((sol.position.vector() - rx.vector()).norm() < 1e-3);
    assert!((sol.clock_bias_m - 1234.5).abs() < 1e-3);
    assert_eq!(sol.n_used, ephs.len());
    assert!(sol.raim.excluded.is_empty());
    assert_eq!(sol.raim.passed, Some(true));
    assert!(sol.raim.statistic < 1e-6);
    assert!(sol.dop.gdop > sol.dop.pdop && sol.dop.pdop > sol.dop.hdop);
}

#[test]
fn raim_excludes_an_injected_50_m_fault() {
    let rx = receiver();
    let ephs = visible(constellation(Constellation::Gps, 1), &rx);
    let mut obs = measure(&ephs, &rx, -300.0, 0.0);
    let faulty = obs[2].sat;
    obs[2].pseudorange_m += 50.0;
    // Without RAIM the fault pulls the solution by metres and fails the test statistic.
    let no_raim = SppOptions {
        raim: None,
        ..options()
    };
    let bad = solve(&t0(), &obs, &store(&ephs), &no_raim, None).unwrap();
    assert!((bad.position.vector() - rx.vector()).norm() > 1.0);
    let sol = solve(&t0(), &obs, &store(&ephs), &options(), None).unwrap();
    assert_eq!(sol.raim.excluded, vec![faulty]);
    assert_eq!(sol.raim.passed, Some(true));
    assert!(sol.raim.statistic < sol.raim.threshold);
    let report = sol.satellites.iter().find(|r| r.sat == faulty).unwrap();
    assert_eq!(report.status, SatStatus::ExcludedByRaim);
    assert!((sol.position.vector() - rx.vector()).norm() < 1e-3);
    assert_eq!(sol.n_used, ephs.len() - 1);
}

#[test]
fn fewer_than_four_satellites_is_no_fix() {
    let rx = receiver();
    let ephs: Vec<_> = visible(constellation(Constellation::Gps, 1), &rx)
        .into_iter()
        .take(3)
        .collect();
    let obs = measure(&ephs, &rx, 0.0, 0.0);
    let err = solve(&t0(), &obs, &store(&ephs), &options(), None).unwrap_err();
    assert_eq!(
        err,
        GnssError::TooFewSatellites {
            usable: 3,
            unknowns: 4,
            systems: 1
        }
    );
    assert!(err.to_string().contains("no fix: 3 usable satellites"));
    // Satellites without ephemeris do not count.
    let empty = EphemerisStore::new();
    assert!(matches!(
        solve(
            &t0(),
            &measure(&ephs, &rx, 0.0, 0.0),
            &empty,
            &options(),
            None
        ),
        Err(GnssError::TooFewSatellites { usable: 0, .. })
    ));
}

#[test]
fn two_constellations_estimate_the_inter_system_bias() {
    let rx = receiver();
    let mut ephs = visible(constellation(Constellation::Gps, 1), &rx);
    let gal = visible(constellation(Constellation::Galileo, 3), &rx);
    assert!(gal.len() >= 3);
    ephs.extend(gal);
    let obs = measure(&ephs, &rx, 100.0, 25.0);
    let sol = solve(&t0(), &obs, &store(&ephs), &options(), None).unwrap();
    assert!((sol.position.vector() - rx.vector()).norm() < 1e-3);
    assert_eq!(sol.reference_system, Constellation::Gps);
    assert_eq!(sol.system_biases_m.len(), 1);
    assert_eq!(sol.system_biases_m[0].0, Constellation::Galileo);
    assert!((sol.system_biases_m[0].1 - 25.0).abs() < 1e-3);
    // Four satellites of two systems: five unknowns, no fix.
    let few: Vec<_> = obs
        .iter()
        .filter(|m| m.sat.system == Constellation::Gps)
        .take(3)
        .chain(
            obs.iter()
                .filter(|m| m.sat.system == Constellation::Galileo)
                .take(1),
        )
        .copied()
        .collect();
    assert!(matches!(
        solve(&t0(), &few, &store(&ephs), &options(), None),
        Err(GnssError::TooFewSatellites {
            usable: 4,
            unknowns: 5,
            systems: 2
        })
    ));
}

#[test]
fn doppler_gives_velocity_and_clock_drift() {
    let rx = receiver();
    let ephs = visible(constellation(Constellation::Gps, 1), &rx);
    let mut obs = measure(&ephs, &rx, 0.0, 0.0);
    let drift_m_s = 40.0;
    // A static receiver: range rate from the pseudorange difference over ±0.5 s.
    for (m, e) in obs.iter_mut().zip(&ephs) {
        let dt = 0.5;
        let p_after = pseudorange(e, &rx, &t0().add_seconds(dt), drift_m_s * dt);
        let p_before = pseudorange(e, &rx, &t0().add_seconds(-dt), -drift_m_s * dt);
        let rate = (p_after - p_before) / (2.0 * dt);
        m.doppler_hz = Some(-rate * F_L1 / SPEED_OF_LIGHT_M_S);
    }
    let sol = solve(&t0(), &obs, &store(&ephs), &options(), None).unwrap();
    let v = sol.velocity_ned_m_s.unwrap();
    assert!(v.norm() < 0.01, "{v:?}");
    assert!((sol.clock_drift_m_s.unwrap() - drift_m_s).abs() < 0.01);
}

#[test]
fn dgps_removes_errors_common_to_base_and_rover() {
    let rover = receiver();
    let base = Lla::from_degrees(35.14, 139.62, 40.0).unwrap().to_ecef();
    let ephs = visible(constellation(Constellation::Gps, 1), &rover);
    // Satellite-specific errors seen identically at both sites (e.g. orbit/clock errors).
    let common: Vec<f64> = (0..ephs.len())
        .map(|i| 3.0 * ((i as f64) * 1.7).sin())
        .collect();
    let with_errors = |rx: &Ecef, clock: f64| -> Vec<Measurement> {
        let mut m = measure(&ephs, rx, clock, 0.0);
        m.iter_mut()
            .zip(&common)
            .for_each(|(m, c)| m.pseudorange_m += c);
        m
    };
    let rover_obs = with_errors(&rover, 55.0);
    let base_obs = with_errors(&base, -710.0);
    let s = store(&ephs);
    let spp = solve(
        &t0(),
        &rover_obs,
        &s,
        &SppOptions {
            raim: None,
            ..options()
        },
        None,
    )
    .unwrap();
    assert!((spp.position.vector() - rover.vector()).norm() > 0.5);
    let corr = corrections(&t0(), &base_obs, &base, &s, &options()).unwrap();
    assert_eq!(corr.len(), ephs.len());
    let sol = solve_dgps(&t0(), &rover_obs, &corr, &s, &options(), None).unwrap();
    assert!((sol.position.vector() - rover.vector()).norm() < 1e-3);
}

/// Galileo records count from their toe on (a later toe was not broadcast yet, its batch's
/// validity starts at t0e); GPS takes the nearest toe on either side (toe is mid fit interval).
#[test]
fn galileo_ephemeris_is_used_from_its_toe_on_and_gps_at_the_nearest_toe() {
    let t = t0();
    for (system, expected_toe_offset_s) in [
        (Constellation::Galileo, -600.0),
        (Constellation::Gps, 300.0),
    ] {
        let mut early = eph(system, 5, 0, 0.0);
        early.toe = t.add_seconds(-600.0);
        early.toc = early.toe;
        let mut late = eph(system, 5, 0, 0.0);
        late.toe = t.add_seconds(300.0);
        late.toc = late.toe;
        late.iode = 2;
        let chosen = store(&[early, late]).select(early.sat, &t).unwrap().toe();
        assert_eq!(chosen.diff(&t), expected_toe_offset_s, "{}", system.name());
    }
    let at_toe = eph(Constellation::Galileo, 5, 0, 0.0);
    let chosen = store(&[at_toe]).select(at_toe.sat, &t).unwrap().toe();
    assert_eq!(chosen, t);
}
