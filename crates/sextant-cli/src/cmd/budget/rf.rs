//! `sextant budget rf`: the GNSS antenna RF chain (primer section 4.5.2): splitter, cable and
//! connector losses against the LNA gain, and the margin.

use anyhow::{bail, Result};
use sextant_pipeline::budget::rf::{
    rf_budget, RfConfig, DEFAULT_MIN_NET_GAIN_DB, DEFAULT_SPLITTER_OUTPUTS, GPS_L1_MHZ,
};

use sextant_pipeline::budget::json::rf_json;

use super::print_json;

/// Arguments of `sextant budget rf`.
#[derive(clap::Args, Debug)]
pub struct RfArgs {
    /// Active-antenna LNA gain, dB (0 for a passive antenna).
    #[arg(long, allow_hyphen_values = true)]
    pub lna_gain_db: f64,
    /// Cable runs TYPE:LENGTH_M, comma-separated; TYPE is lmr400, lmr240 or a loss in dB/m.
    #[arg(long, value_delimiter = ',')]
    pub cable: Vec<String>,
    /// Connectors (mated pairs), comma-separated: sma, mmcx, or a loss in dB.
    #[arg(long, value_delimiter = ',')]
    pub connectors: Vec<String>,
    /// Splitter outputs (1 = no splitter).
    #[arg(long, default_value_t = DEFAULT_SPLITTER_OUTPUTS)]
    pub splitter_outputs: u32,
    /// Signal frequency, MHz.
    #[arg(long, default_value_t = GPS_L1_MHZ)]
    pub freq_mhz: f64,
    /// Minimum net gain the receiver needs at its input, dB.
    #[arg(long, default_value_t = DEFAULT_MIN_NET_GAIN_DB, allow_hyphen_values = true)]
    pub min_net_gain_db: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl RfArgs {
    fn config(&self) -> RfConfig {
        RfConfig {
            lna_gain_db: self.lna_gain_db,
            cables: self.cable.clone(),
            connectors: self.connectors.clone(),
            splitter_outputs: self.splitter_outputs,
            freq_mhz: self.freq_mhz,
            min_net_gain_db: self.min_net_gain_db,
        }
    }
}

/// Runs `sextant budget rf`; a negative margin is an error after the table.
pub fn run_rf(args: &RfArgs) -> Result<()> {
    let b = rf_budget(&args.config())?;
    let v = rf_json(&b);
    let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    if args.json {
        print_json(&v)?;
    } else {
        println!("RF chain at {} MHz (primer section 4.5)", f("freq_mhz"));
        println!("  LNA gain        {:>7.2} dB", f("lna_gain_db"));
        println!("  splitter loss   {:>7.2} dB", -f("splitter_loss_db"));
        println!("  cable loss      {:>7.2} dB", -f("cable_loss_db"));
        println!("  connector loss  {:>7.2} dB", -f("connector_loss_db"));
        println!("  net gain        {:>7.2} dB", f("net_gain_db"));
        println!(
            "  margin          {:>7.2} dB over the required {} dB",
            f("margin_db"),
            f("min_net_gain_db")
        );
    }
    if let Some(advice) = b.shortfall() {
        bail!("{advice}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_margin_is_an_error() {
        let a = RfArgs {
            lna_gain_db: 5.0,
            cable: vec!["lmr240:20".into()],
            connectors: vec!["sma".into(), "sma".into()],
            splitter_outputs: 4,
            freq_mhz: GPS_L1_MHZ,
            min_net_gain_db: 0.0,
            json: true,
        };
        assert_eq!(
            rf_json(&rf_budget(&a.config()).unwrap())["splitter_loss_db"],
            6.0
        );
        assert!(run_rf(&a)
            .unwrap_err()
            .to_string()
            .contains("negative margin"));
    }
}
