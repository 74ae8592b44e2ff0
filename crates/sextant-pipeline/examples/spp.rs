//! Single-point positioning of a RINEX observation file, epoch by epoch, as a library user
//! writes it: `cargo run -p sextant-pipeline --example spp [OBS NAV]` (default: the GSI 0759
//! test files of `sextant-io`).

use std::path::PathBuf;

use sextant_pipeline::spp::{Spp, SppConfig};

fn main() -> anyhow::Result<()> {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../sextant-io/tests/data");
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let obs = args.next().unwrap_or_else(|| data.join("07590920.05o"));
    let nav = args.next().unwrap_or_else(|| data.join("07590920.05n"));

    let mut config = SppConfig::new(obs, vec![nav]);
    config.elevation_mask_deg = 10.0;
    let mut run = Spp::open(&config, &mut |note| eprintln!("note: {note}"))?;
    while let Some(epoch) = run.next_epoch()? {
        match &epoch.fix {
            Some(fix) => println!(
                "{} lat {:.7}° lon {:.7}° h {:.2} m, {} satellites, PDOP {:.1}",
                epoch.row().t_utc,
                fix.lla.lat_deg(),
                fix.lla.lon_deg(),
                fix.lla.alt_m(),
                fix.n_used,
                fix.dop.pdop
            ),
            None => println!("{}: no fix", epoch.row().t_utc),
        }
    }
    let summary = run.summary();
    println!(
        "{} of {} epochs with a fix",
        summary.n_fix, summary.n_epochs
    );
    Ok(())
}
