//! Criterion benchmark of `sextant::fusion::ins`: the 15-state GNSS/INS filter per IMU sample
//! (100 Hz, covariance propagated every 0.1 s) without and with 10 Hz GNSS position and
//! velocity updates, and one GNSS epoch alone.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use nalgebra::{UnitQuaternion, Vector3};
use sextant::earth::Lla;
use sextant::fusion::ins::{GnssIns15, GnssMeasurement, InsParams, NominalState, StateLayout};
use sextant::ins::ImuIncrement;

const SAMPLES: u64 = 1000;
const DT: f64 = 0.01;

fn filter() -> GnssIns15 {
    let mut p = InsParams::default();
    let lla = Lla::from_degrees(47.0, 8.0, 500.0).unwrap();
    p.initial_state = Some(NominalState::new(
        0.0,
        lla,
        Vector3::new(10.0, 5.0, 0.0),
        UnitQuaternion::from_euler_angles(0.01, 0.02, 0.46),
        StateLayout::from_params(&p),
    ));
    GnssIns15::new(p).unwrap()
}

fn fix_near(f: &GnssIns15, t_s: f64) -> GnssMeasurement {
    let s = f.solution().state;
    GnssMeasurement {
        t_s,
        lat_rad: s.lla.lat_rad() + 5e-8,
        lon_rad: s.lla.lon_rad() - 5e-8,
        alt_m: s.lla.alt_m() + 0.3,
        sigma_ned_m: Vector3::new(1.0, 1.0, 2.0),
        v_ned_m_s: Some(s.v_ned_m_s + Vector3::new(0.01, -0.01, 0.0)),
        sigma_v_ned_m_s: Vector3::repeat(0.05),
    }
}

fn run(f: &mut GnssIns15, t0: f64, gnss: bool) -> f64 {
    let inc = ImuIncrement::from_rates(
        &Vector3::new(1e-3, -2e-3, 0.02),
        &Vector3::new(0.2, 0.1, -9.81),
        DT,
    );
    let mut t = t0;
    for k in 0..SAMPLES {
        t += DT;
        f.imu(t, black_box(&inc)).unwrap();
        if gnss && k % 10 == 9 {
            let m = fix_near(f, t);
            black_box(f.gnss(&m));
        }
    }
    t
}

fn ins_ekf(c: &mut Criterion) {
    let mut group = c.benchmark_group("ins_ekf");
    group.throughput(Throughput::Elements(SAMPLES));
    for (name, gnss) in [
        ("imu_sample_15_states", false),
        ("imu_sample_15_states_gnss_10hz", true),
    ] {
        let mut f = filter();
        let mut t = 0.0;
        group.bench_function(name, |b| b.iter(|| t = run(&mut f, t, gnss)));
    }
    group.finish();

    let mut group = c.benchmark_group("ins_ekf_epoch");
    let mut f = filter();
    let t = run(&mut f, 0.0, true);
    let inc = ImuIncrement::from_rates(
        &Vector3::new(1e-3, -2e-3, 0.02),
        &Vector3::new(0.2, 0.1, -9.81),
        DT,
    );
    group.bench_function("gnss_pos_vel_update_15_states", |b| {
        b.iter_batched(
            || {
                let mut g = f.clone();
                g.imu(t + DT, &inc).unwrap();
                (g, fix_near(&f, t + DT))
            },
            |(mut g, m)| black_box(g.gnss(&m)),
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, ins_ekf);
criterion_main!(benches);
