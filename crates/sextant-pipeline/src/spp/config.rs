//! The configuration of an SPP or DGPS run, with its defaults.

use std::path::PathBuf;

use anyhow::{Context, Result};
use sextant::gnss::Constellation;

/// Default constellations, as RINEX letters (every one with an orbit model).
pub const DEFAULT_CONSTELLATIONS: &str = "G,R,E,C,J,I";
/// Default elevation mask, degrees.
pub const DEFAULT_ELEVATION_MASK_DEG: f64 = 15.0;
/// Default RAIM false-alarm probability.
pub const DEFAULT_RAIM_PFA: f64 = 1e-3;
/// Default GDOP above which a fix is rejected.
pub const DEFAULT_MAX_GDOP: f64 = 30.0;

/// Ionosphere handling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Iono {
    /// Broadcast Klobuchar model on single-frequency pseudoranges.
    #[default]
    Klobuchar,
    /// Dual-frequency ionosphere-free combination.
    Iflc,
    /// No ionosphere correction.
    Off,
}

/// A base station for DGPS.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseStation {
    /// Its RINEX observation file or UBX log.
    pub obs: PathBuf,
    /// Its known position, ECEF metres.
    pub position_ecef_m: [f64; 3],
}

/// An SPP or DGPS run.
#[derive(Clone, Debug, PartialEq)]
pub struct SppConfig {
    /// Rover RINEX observation file (2.10/2.11 or 3.0x; gzip accepted) or UBX log.
    pub obs: PathBuf,
    /// RINEX navigation files; empty: the broadcast ephemerides of the UBX log(s).
    pub nav: Vec<PathBuf>,
    /// Constellations to use (see [`constellations_from_letters`]).
    pub constellations: Vec<Constellation>,
    /// Base station: DGPS instead of single point.
    pub base: Option<BaseStation>,
    /// Elevation mask, degrees, in [0, 90).
    pub elevation_mask_deg: f64,
    /// Ionosphere correction.
    pub iono: Iono,
    /// Saastamoinen troposphere.
    pub troposphere: bool,
    /// RAIM fault detection and exclusion.
    pub raim: bool,
    /// RAIM false-alarm probability.
    pub raim_pfa: f64,
    /// Fixes with a larger GDOP are rejected.
    pub max_gdop: f64,
    /// Carrier smoothing over this many epochs (0 = off); `None`: off for SPP (as RTKLIB),
    /// 100 s worth of epochs for DGPS (from the header INTERVAL, else 10 epochs), applied to
    /// base and rover alike.
    pub smooth_window: Option<usize>,
}

impl SppConfig {
    /// The files the run reads.
    pub fn inputs(&self) -> Vec<&std::path::Path> {
        let mut v = vec![self.obs.as_path()];
        v.extend(self.nav.iter().map(PathBuf::as_path));
        v.extend(self.base.as_ref().map(|b| b.obs.as_path()));
        v
    }

    /// Single point positioning of `obs` with the defaults: every constellation of
    /// [`DEFAULT_CONSTELLATIONS`], Klobuchar, troposphere and RAIM on, default smoothing.
    pub fn new(obs: impl Into<PathBuf>, nav: Vec<PathBuf>) -> Self {
        Self {
            obs: obs.into(),
            nav,
            constellations: DEFAULT_CONSTELLATIONS
                .chars()
                .filter_map(Constellation::from_letter)
                .collect(),
            base: None,
            elevation_mask_deg: DEFAULT_ELEVATION_MASK_DEG,
            iono: Iono::default(),
            troposphere: true,
            raim: true,
            raim_pfa: DEFAULT_RAIM_PFA,
            max_gdop: DEFAULT_MAX_GDOP,
            smooth_window: None,
        }
    }
}

/// The constellations named by RINEX letters (G GPS, R GLONASS, E Galileo, C BeiDou, J QZSS,
/// I IRNSS; case-insensitive). SBAS (S) has no orbit model yet: it is left out with a note.
pub fn constellations_from_letters(
    letters: &[char],
    note: &mut dyn FnMut(String),
) -> Result<Vec<Constellation>> {
    let mut systems = Vec::new();
    for &c in letters {
        let system = Constellation::from_letter(c.to_ascii_uppercase()).with_context(|| {
            format!("unknown constellation letter '{c}'; expected G, R, E, C, J, I or S")
        })?;
        if system == Constellation::Sbas {
            note(format!(
                "{} is not supported yet (no orbit model); ignored",
                system.name()
            ));
            continue;
        }
        systems.push(system);
    }
    Ok(systems)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_constellations_are_every_one_with_an_orbit_model() {
        let config = SppConfig::new("rover.obs", Vec::new());
        let expected: Vec<Constellation> = Constellation::ALL
            .into_iter()
            .filter(|c| *c != Constellation::Sbas)
            .collect();
        assert_eq!(config.constellations, expected);
    }

    #[test]
    fn letters_name_constellations_and_sbas_is_left_out_with_a_note() {
        let mut notes = Vec::new();
        let systems = constellations_from_letters(&['g', 'S', 'E'], &mut |n| notes.push(n))
            .expect("known letters");
        assert_eq!(systems, [Constellation::Gps, Constellation::Galileo]);
        assert_eq!(notes.len(), 1);
        assert!(notes[0].contains("not supported"), "{notes:?}");
        let err = constellations_from_letters(&['X'], &mut |_| {}).unwrap_err();
        assert!(err.to_string().contains("'X'"), "{err}");
    }
}
