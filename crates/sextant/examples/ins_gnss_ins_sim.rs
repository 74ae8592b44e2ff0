//! Runs the GNSS/INS filter on a gnss-ins-sim output folder (as in
//! `/work/shared/data/gnss-ins-sim/`), self-aligned, and prints the error against the truth
//! (RMS over all IMU epochs, as in that folder's README).
//!
//! `cargo run --release -p sextant --example ins_gnss_ins_sim -- DIR [--no-vel] [--no-mag] [--nhc] [--trace] [--align-s S]`

use nalgebra::Vector3;
use sextant::earth::Radii;
use sextant::fusion::ins::{GnssIns15, GnssMeasurement, InsParams};
use sextant::ins::ImuIncrement;
use std::time::Instant;

fn read(dir: &str, name: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(format!("{dir}/{name}"))
        .unwrap_or_else(|e| panic!("{dir}/{name}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = args
        .get(1)
        .expect("usage: ins_gnss_ins_sim DIR [--no-vel] [--no-mag] [--nhc] [--trace] [--align-s S]")
        .clone();
    let no_vel = args.iter().any(|a| a == "--no-vel");
    let no_mag = args.iter().any(|a| a == "--no-mag");
    let nhc = args.iter().any(|a| a == "--nhc");
    let trace = args.iter().any(|a| a == "--trace");
    let align_s: f64 = args
        .iter()
        .position(|a| a == "--align-s")
        .and_then(|i| args.get(i + 1))
        .map_or(InsParams::default().align_static_time_s, |s| {
            s.parse().unwrap()
        });
    let d2r = std::f64::consts::PI / 180.0;
    let time = read(&dir, "time.csv");
    let gyro = read(&dir, "gyro-0.csv");
    let accel = read(&dir, "accel-0.csv");
    let mag = read(&dir, "mag-0.csv");
    let gps_t = read(&dir, "gps_time.csv");
    let gps = read(&dir, "gps-0.csv");
    let vis = read(&dir, "gps_visibility.csv");
    let ref_pos = read(&dir, "ref_pos.csv");
    let ref_att = read(&dir, "ref_att_euler.csv");

    let params = InsParams {
        gyro_arw_deg_per_sqrt_hr: 0.25,
        accel_vrw_m_s_per_sqrt_hr: 0.03,
        gyro_bias_instability_deg_per_hr: 3.5,
        gyro_bias_corr_time_s: 100.0,
        accel_bias_instability_mg: 5e-5 / 9.80665 * 1e3,
        accel_bias_corr_time_s: 100.0,
        nhc_enabled: nhc,
        align_static_time_s: align_s,
        ..InsParams::default()
    };
    let mut f = GnssIns15::new(params).expect("params");
    let mut outage_h: Vec<f64> = vec![];
    let (mut eh, mut ev, mut eyaw, mut epitch, mut eroll) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut max_h: f64 = 0.0;
    let mut g = 0usize;
    let (mut rejected, mut used) = (0usize, 0usize);
    let start = Instant::now();
    for k in 1..time.len() {
        let t = time[k][0];
        let dt = t - time[k - 1][0];
        let w = (Vector3::new(gyro[k][0], gyro[k][1], gyro[k][2])
            + Vector3::new(gyro[k - 1][0], gyro[k - 1][1], gyro[k - 1][2]))
            * 0.5
            * d2r;
        let a = (Vector3::new(accel[k][0], accel[k][1], accel[k][2])
            + Vector3::new(accel[k - 1][0], accel[k - 1][1], accel[k - 1][2]))
            * 0.5;
        f.imu(t, &ImuIncrement::from_rates(&w, &a, dt))
            .expect("imu");
        if !no_mag {
            f.magnetometer(t, &Vector3::new(mag[k][0], mag[k][1], mag[k][2]));
        }
        while g < gps_t.len() && gps_t[g][0] <= t + 1e-9 {
            if vis[g][0] > 0.5 {
                let r = &gps[g];
                let m = GnssMeasurement {
                    t_s: gps_t[g][0],
                    lat_rad: r[0] * d2r,
                    lon_rad: r[1] * d2r,
                    alt_m: r[2],
                    sigma_ned_m: Vector3::new(5.0, 5.0, 7.0),
                    v_ned_m_s: (!no_vel).then(|| Vector3::new(r[3], r[4], r[5])),
                    sigma_v_ned_m_s: Vector3::repeat(0.05),
                };
                let o = f.gnss(&m);
                if o.rejected() {
                    rejected += 1;
                }
                if o.used() {
                    used += 1;
                }
            }
            g += 1;
        }
        let s = f.solution();
        if !s.flags.aligned {
            continue;
        }
        let lla = s.state.lla;
        let rr = Radii::at(&lla);
        let dn = (lla.lat_rad() - ref_pos[k][0] * d2r) * (rr.meridian_m + lla.alt_m());
        let de = (lla.lon_rad() - ref_pos[k][1] * d2r)
            * (rr.transverse_m + lla.alt_m())
            * lla.lat_rad().cos();
        let h = dn.hypot(de);
        max_h = max_h.max(h);
        if s.flags.gnss_outage {
            outage_h.push(h);
        }
        eh.push(h);
        ev.push(lla.alt_m() - ref_pos[k][2]);
        let [yaw, pitch, roll] = s.euler.to_deg();
        let wrap = |x: f64| (x + 180.0).rem_euclid(360.0) - 180.0;
        eyaw.push(wrap(yaw - ref_att[k][0]));
        epitch.push(wrap(pitch - ref_att[k][1]));
        eroll.push(wrap(roll - ref_att[k][2]));
        if trace && (k % 2000 == 0 || (k < 2000 && k % 100 == 0)) {
            let ba = s.state.accel_bias_m_s2 * 1e3 / 9.80665;
            let bg = s.state.gyro_bias_rad_s / d2r * 3600.0;
            println!(
                "t {t:6.1} h {h:6.2} m  roll {:7.4} pitch {:7.4} yaw {:7.4} °  ba [{:.3} {:.3} {:.3}] mg  bg [{:.2} {:.2} {:.2}] °/h  σroll {:.3}°",
                eroll.last().unwrap(), epitch.last().unwrap(), eyaw.last().unwrap(), ba.x, ba.y, ba.z, bg.x, bg.y, bg.z, s.sigma_att_ned_rad.x / d2r
            );
        }
    }
    let el = start.elapsed().as_secs_f64();
    let out_max = outage_h.iter().cloned().fold(0.0, f64::max);
    println!(
        "in GNSS outage: {} epochs, horizontal RMS {:.2} m, max {out_max:.2} m",
        outage_h.len(),
        if outage_h.is_empty() {
            0.0
        } else {
            rms(&outage_h)
        }
    );
    println!(
        "{dir}: {} of {} IMU epochs aligned; GNSS used {used}, rejected {rejected}",
        eh.len(),
        time.len() - 1
    );
    println!(
        "horizontal RMS {:.3} m, max {:.2} m; vertical RMS {:.3} m; roll {:.4}° pitch {:.4}° yaw {:.4}° RMS",
        rms(&eh), max_h, rms(&ev), rms(&eroll), rms(&epitch), rms(&eyaw)
    );
    let s = f.solution();
    println!(
        "final σ yaw {:.3}°, gyro bias {:?} °/h",
        s.sigma_att_ned_rad.z / d2r,
        s.state.gyro_bias_rad_s / d2r * 3600.0
    );
    println!("run time {:.3} s for {} IMU samples ({:.0} samples/s incl. solution and error bookkeeping)", el, time.len() - 1, (time.len() - 1) as f64 / el);
}
