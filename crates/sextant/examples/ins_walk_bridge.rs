//! GNSS-outage bridging on real data: the rtklibexplorer walk (consumer MEMS IMU, RTK
//! receiver; Sextant CSV schema, see /work/shared/data/real/README.md). GNSS is dropped in
//! 15 s windows and the INS bridge is compared with the RTK fixes inside each window.
//!
//! `cargo run --release -p sextant --example ins_walk_bridge -- DIR [--window-s 15] [--mounting-rpy-deg R,P,Y]`

use nalgebra::Vector3;
use sextant::earth::{Lla, Radii};
use sextant::fusion::ins::{GnssIns15, GnssMeasurement, InsParams};
use sextant::ins::ImuIncrement;

fn read(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = args
        .get(1)
        .expect("usage: ins_walk_bridge DIR [--window-s S] [--mounting-rpy-deg R,P,Y]")
        .clone();
    let window = args
        .iter()
        .position(|a| a == "--window-s")
        .and_then(|i| args.get(i + 1))
        .map_or(15.0, |s| s.parse().unwrap());
    // The README's mounting (180, 0, −90) puts the body x axis 90° off the walking direction
    // of this handheld recording; the in-motion alignment takes the course as the heading of x,
    // so `--mounting-rpy-deg 180,0,180` (x along the walk) is what aligns.
    let mounting: [f64; 3] = args
        .iter()
        .position(|a| a == "--mounting-rpy-deg")
        .and_then(|i| args.get(i + 1))
        .map_or([180.0, 0.0, -90.0], |s| {
            let v: Vec<f64> = s.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        });
    let imu = read(&format!("{dir}/imu.csv"));
    let gnss = read(&format!("{dir}/gnss.csv"));
    let d2r = std::f64::consts::PI / 180.0;
    let g0 = 9.80665;
    let t0 = imu[0][0];
    let t_end = imu.last().unwrap()[0];
    // Outage windows: every other window after the first 30 s (GNSS between them to re-converge).
    let mut windows = vec![];
    let mut w0 = t0 + 30.0;
    while w0 + window < t_end - 5.0 {
        windows.push((w0, w0 + window));
        w0 += 2.0 * window;
    }
    let in_window = |t: f64| windows.iter().position(|(a, b)| t >= *a && t < *b);
    let params = InsParams {
        gyro_arw_deg_per_sqrt_hr: 0.6,
        accel_vrw_m_s_per_sqrt_hr: 0.15,
        gyro_bias_instability_deg_per_hr: 20.0,
        gyro_bias_init_deg_per_hr: 500.0,
        accel_bias_instability_mg: 0.5,
        accel_bias_init_mg: 10.0,
        imu_mounting_rpy_deg: mounting,
        align_min_speed_m_s: 0.7,
        align_course_sigma_deg: 20.0,
        initial_tilt_sigma_deg: 3.0,
        ..InsParams::default()
    };
    let mut f = GnssIns15::new(params).unwrap();
    let mut g = 0;
    let mut stats = vec![(0.0f64, 0.0f64, 0usize, 0.0f64); windows.len()];
    let mut last_t = t0;
    for r in imu.iter().skip(1) {
        let t = r[0];
        let dt = t - last_t;
        last_t = t;
        if dt.is_nan() || dt <= 0.0 {
            continue;
        }
        let acc = Vector3::new(r[1], r[2], r[3]) * g0;
        let gyr = Vector3::new(r[4], r[5], r[6]) * d2r;
        if f.imu(t, &ImuIncrement::from_rates(&gyr, &acc, dt)).is_err() {
            continue;
        }
        while g < gnss.len() && gnss[g][0] <= t {
            let q = &gnss[g];
            let k = in_window(q[0]);
            if let (Some(k), true) = (k, q[13] == 1.0) {
                // Reference: the RTK fix we are not giving the filter.
                let s = f.solution();
                if s.flags.aligned {
                    let ref_lla = Lla::from_degrees(q[1], q[2], q[3]).unwrap();
                    let rr = Radii::at(&ref_lla);
                    let dn = (s.state.lla.lat_rad() - ref_lla.lat_rad()) * rr.meridian_m;
                    let de = (s.state.lla.lon_rad() - ref_lla.lon_rad())
                        * rr.transverse_m
                        * ref_lla.lat_rad().cos();
                    let e = dn.hypot(de);
                    let st = &mut stats[k];
                    st.0 = st.0.max(e);
                    st.1 += e * e;
                    st.2 += 1;
                    st.3 = e;
                }
            } else if k.is_none() {
                f.gnss(&GnssMeasurement {
                    t_s: q[0],
                    lat_rad: q[1] * d2r,
                    lon_rad: q[2] * d2r,
                    alt_m: q[3],
                    sigma_ned_m: Vector3::new(q[7], q[8], q[9]).map(|s| s.max(0.02)),
                    v_ned_m_s: Some(Vector3::new(q[4], q[5], q[6])),
                    sigma_v_ned_m_s: Vector3::new(q[10], q[11], q[12]).map(|s| s.max(0.05)),
                });
            }
            g += 1;
        }
    }
    println!("{} windows of {window} s without GNSS; horizontal error of the INS bridge against the RTK fixes:", windows.len());
    for ((a, b), (max, sum2, n, last)) in windows.iter().zip(&stats) {
        println!(
            "  {:6.1}–{:6.1} s: max {:.2} m, RMS {:.2} m, at window end {:.2} m ({} fixes)",
            a - t0,
            b - t0,
            max,
            (sum2 / (*n).max(1) as f64).sqrt(),
            last,
            n
        );
    }
    println!("heading source {:?}", f.solution().heading_source);
}
