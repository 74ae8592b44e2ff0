//! The GNSS antenna RF chain budget (primer section 4.5.2): splitter, cable and connector
//! losses against the active antenna's LNA gain, and the margin over the gain the receiver
//! needs.

use anyhow::{anyhow, Context, Result};
use sextant::budget::rf::{Cable, CableRun, Connector, RfChain};

pub use sextant::budget::rf::GPS_L1_MHZ;

/// Splitter outputs unless others are given (1 = no splitter).
pub const DEFAULT_SPLITTER_OUTPUTS: u32 = 1;

/// Net gain the receiver needs unless another is given, dB.
pub const DEFAULT_MIN_NET_GAIN_DB: f64 = 0.0;

/// An RF chain run.
#[derive(Debug, Clone, PartialEq)]
pub struct RfConfig {
    /// Active-antenna LNA gain, dB (0 for a passive antenna).
    pub lna_gain_db: f64,
    /// Cable runs `TYPE:LENGTH_M`; TYPE is lmr400, lmr240 or a loss in dB/m.
    pub cables: Vec<String>,
    /// Connectors (mated pairs): sma, mmcx, or a loss in dB.
    pub connectors: Vec<String>,
    /// Splitter outputs (1 = no splitter).
    pub splitter_outputs: u32,
    /// Signal frequency, MHz.
    pub freq_mhz: f64,
    /// Minimum net gain the receiver needs at its input, dB.
    pub min_net_gain_db: f64,
}

impl RfConfig {
    /// The defaults for an LNA gain: no cables or connectors, [`DEFAULT_SPLITTER_OUTPUTS`],
    /// GPS L1, no required gain.
    pub fn new(lna_gain_db: f64) -> Self {
        Self {
            lna_gain_db,
            cables: Vec::new(),
            connectors: Vec::new(),
            splitter_outputs: DEFAULT_SPLITTER_OUTPUTS,
            freq_mhz: GPS_L1_MHZ,
            min_net_gain_db: DEFAULT_MIN_NET_GAIN_DB,
        }
    }
}

/// The evaluated chain, dB (losses positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RfReport {
    /// LNA gain, dB.
    pub lna_gain_db: f64,
    /// Signal frequency, MHz.
    pub freq_mhz: f64,
    /// Splitter loss, dB.
    pub splitter_loss_db: f64,
    /// Total cable loss, dB.
    pub cable_loss_db: f64,
    /// Total connector loss, dB.
    pub connector_loss_db: f64,
    /// LNA gain − all losses, dB.
    pub net_gain_db: f64,
    /// The required minimum, dB.
    pub min_net_gain_db: f64,
    /// Net gain − required minimum, dB.
    pub margin_db: f64,
}

impl RfReport {
    /// With a negative margin, what to change.
    pub fn shortfall(&self) -> Option<String> {
        (self.margin_db < 0.0).then(|| {
            format!(
                "negative margin {:.2} dB: shorten or upgrade the cable, use fewer splitter \
                 outputs or a higher-gain antenna",
                self.margin_db
            )
        })
    }
}

/// Adds up the chain.
pub fn rf_budget(config: &RfConfig) -> Result<RfReport> {
    let cables = config
        .cables
        .iter()
        .map(|c| {
            let (t, l) = c
                .rsplit_once(':')
                .ok_or_else(|| anyhow!("--cable '{c}': expected TYPE:LENGTH_M, e.g. lmr240:10"))?;
            let length_m: f64 = l
                .trim()
                .parse()
                .map_err(|_| anyhow!("--cable '{c}': '{l}' is not a length in m"))?;
            Ok(CableRun {
                cable: Cable::from_name(t).with_context(|| format!("--cable '{c}'"))?,
                length_m,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let connectors = config
        .connectors
        .iter()
        .map(|c| Connector::from_name(c).with_context(|| format!("--connectors '{c}'")))
        .collect::<Result<Vec<_>>>()?;
    let b = RfChain {
        lna_gain_db: config.lna_gain_db,
        cables: &cables,
        connectors: &connectors,
        splitter_outputs: config.splitter_outputs,
        freq_mhz: config.freq_mhz,
        min_net_gain_db: config.min_net_gain_db,
    }
    .evaluate()?;
    Ok(RfReport {
        lna_gain_db: config.lna_gain_db,
        freq_mhz: config.freq_mhz,
        splitter_loss_db: b.splitter_loss_db,
        cable_loss_db: b.cable_loss_db,
        connector_loss_db: b.connector_loss_db,
        net_gain_db: b.net_gain_db,
        min_net_gain_db: config.min_net_gain_db,
        margin_db: b.margin_db,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_and_errors() {
        let c = RfConfig {
            cables: vec!["lmr240:20".into()],
            connectors: vec!["sma".into(), "sma".into()],
            splitter_outputs: 4,
            ..RfConfig::new(5.0)
        };
        let r = rf_budget(&c).unwrap();
        assert_eq!(r.splitter_loss_db, 6.0);
        assert!(r.margin_db < 0.0);
        assert!(r.shortfall().unwrap().contains("negative margin"));
        let mut b = c;
        b.cables = vec!["lmr240".into()];
        assert!(format!("{:#}", rf_budget(&b).unwrap_err()).contains("TYPE:LENGTH_M"));
        assert!(rf_budget(&RfConfig::new(30.0))
            .unwrap()
            .shortfall()
            .is_none());
    }
}
