//! Raw GNSS measurements (`sextant::sim::gnss_raw`) against the project's own single-point
//! positioning: the generator is the inverse of `gnss::spp`'s measurement model, so SPP on
//! error-free simulated pseudoranges must give back the truth position and clock; the noise,
//! mask, carrier-minus-code and ephemeris-validity behaviour are checked from the truth
//! columns. The constellation is synthetic (two 24-satellite Walker-like shells, GPS and
//! Galileo) so the test needs no file reader.

use nalgebra::Vector3;
use sextant::earth::{c_ne, Ecef, Lla};
use sextant::gnss::atmosphere::KlobucharParams;
use sextant::gnss::ephemeris::{EphemerisStore, KeplerEphemeris};
use sextant::gnss::spp::{solve, IonoModel, Measurement, SppOptions};
use sextant::gnss::{Constellation, GpsTime, SatId, SPEED_OF_LIGHT_M_S};
use sextant::sim::gnss_raw::{ClockConfig, RawConfig, RawEpoch, RawGnssSimulator};

fn t0() -> GpsTime {
    GpsTime::new(1316, 518_400.0).unwrap()
}

fn eph(system: Constellation, prn: u8, plane: u32, m0_deg: f64) -> KeplerEphemeris {
    let toe = t0();
    let galileo = system == Constellation::Galileo;
    KeplerEphemeris {
        sat: SatId::new(system, prn).unwrap(),
        toc: toe,
        toe,
        af0_s: 1e-4 * f64::from(prn % 5) - 2e-4,
        af1_s_s: 1e-11,
        af2_s_s2: 0.0,
        iode: 1,
        crs_m: 10.0,
        delta_n_rad_s: 4e-9,
        m0_rad: m0_deg.to_radians(),
        cuc_rad: 1e-6,
        e: 0.01,
        cus_rad: 5e-6,
        sqrt_a: if galileo { 5440.6 } else { 5153.7 },
        cic_rad: 1e-7,
        omega0_rad: (f64::from(plane) * 60.0 + if galileo { 20.0 } else { 0.0 }).to_radians(),
        cis_rad: -1e-7,
        i0_rad: if galileo { 56f64 } else { 55.0 }.to_radians(),
        crc_m: 200.0,
        omega_rad: 0.5,
        omega_dot_rad_s: -8e-9,
        idot_rad_s: 1e-10,
        tgd_s: [-5e-9 * f64::from(prn % 3), 3e-9],
        accuracy_m: 2.0,
        health: 0,
        data_source: if galileo { 0b1_0000_0101 } else { 0 },
    }
}

fn store(systems: &[Constellation]) -> EphemerisStore {
    let mut s = EphemerisStore::new();
    for &system in systems {
        let mut prn = 1;
        for plane in 0..6 {
            for k in 0..4 {
                let m0 = f64::from(k) * 90.0 + f64::from(plane) * 15.0 + f64::from(prn);
                s.insert(eph(system, prn, plane, m0));
                prn += 1;
            }
        }
    }
    s
}

fn receiver() -> Lla {
    Lla::from_degrees(35.16, 139.61, 70.0).unwrap()
}

/// No errors but the receiver clock (no clock noise: a known bias and drift).
fn clean(systems: &[Constellation]) -> RawConfig {
    RawConfig {
        constellations: systems.to_vec(),
        bands: vec![1],
        elevation_mask_rad: 5f64.to_radians(),
        clock: ClockConfig {
            bias_s: 2.5e-4,
            drift_s_s: 3e-8,
            q_bias_s2_per_s: 0.0,
            q_drift_s2_per_s3: 0.0,
        },
        klobuchar: None,
        troposphere: false,
        code_sigma_m: 0.0,
        phase_sigma_m: 0.0,
        doppler_sigma_hz: 0.0,
        multipath_sigma_m: 0.0,
        multipath_tau_s: 0.0,
        phase_multipath_ratio: 0.0,
        cn0_zenith_dbhz: 48.0,
        cn0_horizon_dbhz: 35.0,
        jamming: Vec::new(),
    }
}

fn spp_options(iono: IonoModel, tropo: bool) -> SppOptions {
    SppOptions {
        elevation_mask_rad: 0.0,
        iono,
        troposphere: tropo,
        raim: None,
        ..SppOptions::default()
    }
}

fn measurements(e: &RawEpoch) -> Vec<Measurement> {
    e.observations.iter().map(|o| o.to_measurement()).collect()
}

const KLOBUCHAR: KlobucharParams = KlobucharParams {
    alpha: [1.1180e-08, 1.4900e-08, -5.9600e-08, -5.9600e-08],
    beta: [8.8060e+04, 1.6380e+04, -1.9660e+05, -1.3110e+05],
};

#[test]
fn spp_recovers_truth_position_and_clock_without_errors() {
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut sim = RawGnssSimulator::new(&eph, clean(&systems), 1).unwrap();
    for k in 0..5 {
        let t = t0().add_seconds(600.0 * f64::from(k));
        let e = sim.epoch(&t, &rx, &Vector3::zeros()).unwrap();
        assert!(e.observations.len() >= 8, "{}", e.observations.len());
        let sol = solve(
            &e.t_rx,
            &measurements(&e),
            &eph,
            &spp_options(IonoModel::Off, false),
            None,
        )
        .unwrap();
        let err = (sol.position.vector() - rx.vector()).norm();
        // Achieved ≈ 10 µm (the solver's 0.1 mm step tolerance); the requirement is 1 mm.
        assert!(err < 1e-4, "epoch {k}: position error {err} m");
        let clock_err = sol.clock_bias_m - SPEED_OF_LIGHT_M_S * e.truth_clock_bias_s;
        assert!(clock_err.abs() < 1e-4, "clock error {clock_err} m");
        for (s, isb) in &sol.system_biases_m {
            assert!(isb.abs() < 1e-3, "{s:?} inter-system bias {isb} m");
        }
    }
}

#[test]
fn spp_with_same_atmosphere_models_recovers_truth() {
    let systems = [Constellation::Gps];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut cfg = clean(&systems);
    cfg.klobuchar = Some(KLOBUCHAR);
    cfg.troposphere = true;
    let mut sim = RawGnssSimulator::new(&eph, cfg, 2).unwrap();
    let e = sim.epoch(&t0(), &rx, &Vector3::zeros()).unwrap();
    let iono_max = e
        .observations
        .iter()
        .map(|o| o.truth_iono_m)
        .fold(0.0, f64::max);
    assert!(iono_max > 2.0, "ionosphere present: {iono_max} m");
    let options = spp_options(IonoModel::Klobuchar(KLOBUCHAR), true);
    let sol = solve(&e.t_rx, &measurements(&e), &eph, &options, None).unwrap();
    let err = (sol.position.vector() - rx.vector()).norm();
    // Achieved ≈ 10 µm; the requirement is 1 cm.
    assert!(err < 1e-4, "position error {err} m");
    // Without the models SPP is off by metres: the delays are really in the pseudoranges.
    let sol = solve(
        &e.t_rx,
        &measurements(&e),
        &eph,
        &spp_options(IonoModel::Off, false),
        None,
    )
    .unwrap();
    let err = (sol.position.vector() - rx.vector()).norm();
    assert!(err > 1.0, "uncorrected error {err} m");
}

#[test]
fn doppler_velocity_and_drift_match_truth() {
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let lla = receiver();
    let v_ned = Vector3::new(20.0, -15.0, 1.0);
    let v_ecef = c_ne(&lla).transpose() * v_ned;
    let mut sim = RawGnssSimulator::new(&eph, clean(&systems), 3).unwrap();
    for k in 0..3 {
        let dt = 1.0 * f64::from(k);
        let rx = Ecef::from(lla.to_ecef().vector() + v_ecef * dt);
        let e = sim.epoch(&t0().add_seconds(dt), &rx, &v_ecef).unwrap();
        let sol = solve(
            &e.t_rx,
            &measurements(&e),
            &eph,
            &spp_options(IonoModel::Off, false),
            None,
        )
        .unwrap();
        assert!((sol.position.vector() - rx.vector()).norm() < 1e-3);
        let v = sol.velocity_ned_m_s.unwrap();
        let truth = c_ne(&sol.lla) * v_ecef;
        assert!((v - truth).norm() < 1e-4, "velocity {v} vs {truth}");
        let drift = sol.clock_drift_m_s.unwrap();
        assert!(
            (drift - SPEED_OF_LIGHT_M_S * 3e-8).abs() < 1e-3,
            "drift {drift} m/s"
        );
        // The clock bias grows with the configured drift.
        let expect = 2.5e-4 + 3e-8 * dt;
        assert!((e.truth_clock_bias_s - expect).abs() < 1e-15);
    }
}

#[test]
fn carrier_minus_code_is_minus_twice_iono_plus_ambiguity() {
    let systems = [Constellation::Gps];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut cfg = clean(&systems);
    cfg.klobuchar = Some(KLOBUCHAR);
    cfg.troposphere = true;
    cfg.bands = vec![1, 2];
    let mut sim = RawGnssSimulator::new(&eph, cfg, 4).unwrap();
    let first = sim.epoch(&t0(), &rx, &Vector3::zeros()).unwrap();
    let later = sim
        .epoch(&t0().add_seconds(30.0), &rx, &Vector3::zeros())
        .unwrap();
    for (epoch, new_arc) in [(&first, true), (&later, false)] {
        for o in &epoch.observations {
            let lambda = SPEED_OF_LIGHT_M_S / o.frequency_hz;
            let cmc = o.carrier_cycles * lambda - o.pseudorange_m;
            let n = o.truth_ambiguity_cycles;
            assert_eq!(n, n.round(), "integer ambiguity");
            let expect = -2.0 * o.truth_iono_m - o.truth_group_delay_m + n * lambda;
            assert!(
                (cmc - expect).abs() < 1e-5,
                "{:?}: {cmc} vs {expect}",
                o.sat
            );
            assert_eq!(o.loss_of_lock, new_arc);
            if o.band == 2 {
                // L2 delay = (f1/f2)² × L1 delay.
                let l1 = epoch
                    .observations
                    .iter()
                    .find(|p| p.sat == o.sat && p.band == 1)
                    .unwrap();
                let ratio = (1575.42f64 / 1227.60).powi(2);
                assert!((o.truth_iono_m - ratio * l1.truth_iono_m).abs() < 1e-9);
            }
        }
    }
    // The ambiguity is constant over the arc.
    for o in &later.observations {
        let p = first
            .observations
            .iter()
            .find(|p| p.sat == o.sat && p.band == o.band)
            .unwrap();
        assert_eq!(o.truth_ambiguity_cycles, p.truth_ambiguity_cycles);
    }
}

#[test]
fn noise_sigmas_match_configuration() {
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut cfg = clean(&systems);
    cfg.code_sigma_m = 0.4;
    cfg.phase_sigma_m = 0.003;
    cfg.doppler_sigma_hz = 0.08;
    let mut sim = RawGnssSimulator::new(&eph, cfg, 5).unwrap();
    let (mut code, mut phase, mut doppler) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..300 {
        let e = sim
            .epoch(&t0().add_seconds(f64::from(k)), &rx, &Vector3::zeros())
            .unwrap();
        for o in &e.observations {
            let lambda = SPEED_OF_LIGHT_M_S / o.frequency_hz;
            let s = o.elevation_rad.sin();
            let clock_m = SPEED_OF_LIGHT_M_S * (e.truth_clock_bias_s - o.truth_sat_clock_s);
            let model = o.truth_range_m + clock_m;
            code.push((o.pseudorange_m - model - o.truth_group_delay_m) * s);
            phase.push((o.carrier_cycles * lambda - model - o.truth_ambiguity_cycles * lambda) * s);
            let d_model = -(o.truth_range_rate_m_s
                + SPEED_OF_LIGHT_M_S * (e.truth_clock_drift_s_s - o.truth_sat_clock_drift_s_s))
                / lambda;
            doppler.push((o.doppler_hz - d_model) * s);
        }
    }
    let sd = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    assert!(code.len() > 3000, "{}", code.len());
    for (name, v, sigma) in [
        ("code", &code, 0.4),
        ("phase", &phase, 0.003),
        ("doppler", &doppler, 0.08),
    ] {
        let s = sd(v);
        assert!((s / sigma - 1.0).abs() < 0.04, "{name}: {s} vs {sigma}");
    }
}

#[test]
fn multipath_is_gauss_markov_and_clock_walks() {
    let systems = [Constellation::Gps];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut cfg = clean(&systems);
    cfg.multipath_sigma_m = 1.0;
    cfg.multipath_tau_s = 10.0;
    cfg.clock.q_drift_s2_per_s3 = 1e-18;
    let mut sim = RawGnssSimulator::new(&eph, cfg, 6).unwrap();
    let mut series: std::collections::BTreeMap<SatId, Vec<f64>> = Default::default();
    let mut drift = Vec::new();
    for k in 0..600 {
        let e = sim
            .epoch(&t0().add_seconds(f64::from(k)), &rx, &Vector3::zeros())
            .unwrap();
        drift.push(e.truth_clock_drift_s_s);
        for o in &e.observations {
            series
                .entry(o.sat)
                .or_default()
                .push(o.truth_multipath_m * o.elevation_rad.sin());
        }
    }
    let (mut num, mut den) = (0.0, 0.0);
    let mut var = Vec::new();
    for v in series.values().filter(|v| v.len() == 600) {
        for w in v.windows(2) {
            num += w[0] * w[1];
            den += w[0] * w[0];
        }
        var.extend_from_slice(v);
    }
    let rho = num / den;
    assert!(
        (rho - (-0.1f64).exp()).abs() < 0.03,
        "lag-1 correlation {rho}"
    );
    let s = (var.iter().map(|x| x * x).sum::<f64>() / var.len() as f64).sqrt();
    assert!((s - 1.0).abs() < 0.25, "multipath σ {s}");
    // Drift random walk: increments of σ √(q₂ Δt) = 1e-9 s/s.
    let inc: Vec<f64> = drift.windows(2).map(|w| w[1] - w[0]).collect();
    let s = (inc.iter().map(|x| x * x).sum::<f64>() / inc.len() as f64).sqrt();
    assert!((s / 1e-9 - 1.0).abs() < 0.1, "drift increment σ {s}");
}

#[test]
fn elevation_mask_is_respected() {
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let count = |mask_deg: f64| {
        let mut cfg = clean(&systems);
        cfg.elevation_mask_rad = mask_deg.to_radians();
        let mut sim = RawGnssSimulator::new(&eph, cfg, 7).unwrap();
        let e = sim.epoch(&t0(), &rx, &Vector3::zeros()).unwrap();
        for o in &e.observations {
            assert!(o.elevation_rad >= mask_deg.to_radians());
            assert!(o.cn0_dbhz >= 35.0 && o.cn0_dbhz <= 48.0);
        }
        e.observations.len()
    };
    let (low, high) = (count(0.0), count(30.0));
    assert!(high < low && high >= 4, "{low} above 0°, {high} above 30°");
}

#[test]
fn epoch_outside_ephemeris_validity_is_an_error() {
    let systems = [Constellation::Gps];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let mut sim = RawGnssSimulator::new(&eph, clean(&systems), 8).unwrap();
    let e = sim
        .epoch(&t0().add_seconds(3.0 * 3600.0), &rx, &Vector3::zeros())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("outside the validity") && e.contains("week 1316 529200"),
        "{e}"
    );
    let mut cfg = clean(&systems);
    cfg.constellations = vec![Constellation::Glonass];
    assert!(RawGnssSimulator::new(&eph, cfg, 0).is_err());
    let mut cfg = clean(&systems);
    cfg.code_sigma_m = -1.0;
    assert!(RawGnssSimulator::new(&eph, cfg, 0).is_err());
    let mut cfg = clean(&systems);
    cfg.bands = vec![1, 9];
    let e = RawGnssSimulator::new(&eph, cfg, 0).unwrap_err().to_string();
    assert!(e.contains("band 9"), "{e}");
}

#[test]
fn pvt_receiver_with_ephemeris_sky_sees_the_same_satellites() {
    use sextant::sim::gnss_pvt::{EphemerisSky, GnssConfig, GnssReceiver};
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let lla = receiver();
    let mut cfg = clean(&systems);
    cfg.elevation_mask_rad = 10f64.to_radians();
    let mut sim = RawGnssSimulator::new(&eph, cfg, 9).unwrap();
    let e = sim
        .epoch(&t0().add_seconds(60.0), &lla.to_ecef(), &Vector3::zeros())
        .unwrap();
    let pvt = GnssReceiver::new(GnssConfig::default(), 9)
        .unwrap()
        .with_sky(EphemerisSky {
            eph: eph.clone(),
            start: t0(),
            constellations: systems.to_vec(),
        });
    assert_eq!(pvt.config().elevation_mask_rad, 10f64.to_radians());
    let dirs = pvt.visible(&lla, 60.0);
    assert_eq!(dirs.len(), e.observations.len());
    for o in &e.observations {
        let near = dirs.iter().any(|&(az, el)| {
            (el - o.elevation_rad).abs() < 1e-3 && (az - o.azimuth_rad).abs() < 1e-3
        });
        assert!(near, "{:?} not in the PVT sky", o.sat);
    }
    // Outside the ephemeris validity the sky is empty (no fix), not the synthetic one.
    assert!(pvt.visible(&lla, 5.0 * 3600.0).is_empty());
}

#[test]
fn default_errors_give_a_metre_level_spp_fix() {
    let systems = [Constellation::Gps, Constellation::Galileo];
    let eph = store(&systems);
    let rx = receiver().to_ecef();
    let cfg = RawConfig {
        constellations: systems.to_vec(),
        klobuchar: Some(KLOBUCHAR),
        troposphere: true,
        ..RawConfig::default()
    };
    let mut sim = RawGnssSimulator::new(&eph, cfg, 10).unwrap();
    let mut sq = 0.0;
    let n = 20;
    for k in 0..n {
        let e = sim
            .epoch(
                &t0().add_seconds(30.0 * f64::from(k)),
                &rx,
                &Vector3::zeros(),
            )
            .unwrap();
        let options = SppOptions {
            raim: None,
            ..spp_options(IonoModel::Klobuchar(KLOBUCHAR), true)
        };
        let sol = solve(&e.t_rx, &measurements(&e), &eph, &options, None).unwrap();
        sq += (sol.position.vector() - rx.vector()).norm_squared();
    }
    // Code noise 0.3 m and multipath 0.5 m at zenith (÷ sin E), PDOP ≈ 1.5 with two systems.
    let rms = (sq / f64::from(n)).sqrt();
    assert!(rms > 0.1 && rms < 3.0, "3-D RMS {rms} m");
}
