//! An AHRS run as a library user writes it: a sensor CSV (a BROAD trial as it is) through the
//! real-time filter and the offline smoother, with true heading from WMM2025 at the site.
//!
//! `cargo run --release -p sextant-pipeline --example ahrs -- \
//!     ../shared/data/broad/01_undisturbed_slow_rotation_A.csv att.csv`

use sextant_pipeline::ahrs::{self, load_params, Mode, Run, WmmSite};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args_os().skip(1);
    let (Some(input), Some(output)) = (args.next(), args.next()) else {
        anyhow::bail!("usage: ahrs SENSOR.csv OUTPUT.csv");
    };
    // Defaults, then the declination at the site (Braunschweig, where BROAD was recorded).
    let site = WmmSite {
        lat_deg: 52.27,
        lon_deg: 10.53,
        height_m: WmmSite::DEFAULT_HEIGHT_M,
        year: 2026.0,
    };
    let params = load_params(None, None, Some(site))?;
    for mode in [Mode::RealTime, Mode::Offline] {
        let run = Run {
            mode,
            timing: true,
            ..Run::new(&input, &output, params)
        };
        let report = ahrs::run(&run)?;
        println!(
            "{mode:?}: {} samples, {:.2} M samples/s",
            report.samples,
            report.samples_per_s() / 1e6
        );
    }
    Ok(())
}
