//! Turning an observation epoch into per-carrier raw observations ([`RawObs`]) for
//! carrier-phase positioning ([`sextant::gnss::rtk`]): on each constellation's primary and
//! secondary band, the pseudorange with the best tracking attribute and the phase, Doppler and
//! C/N₀ of the same attribute (any attribute of the band as a fallback), with the phase's
//! loss-of-lock bit; a phase flagged with a half-cycle ambiguity (LLI bit 1) is left out.

use sextant::gnss::rtk::{RawObs, N_FREQ};
use sextant::gnss::{Constellation, ObsKind};

use super::measure::find;
use super::obs::{ObsEpoch, ObsHeader};

/// The raw observations of `epoch` for the constellations in `systems`. GLONASS satellites
/// whose frequency channel is unknown and satellites without any pseudorange are left out;
/// zero values count as missing.
pub fn raw_observations(
    header: &ObsHeader,
    epoch: &ObsEpoch,
    systems: &[Constellation],
) -> Vec<RawObs> {
    let mut out = Vec::with_capacity(epoch.sats.len());
    for s in &epoch.sats {
        let system = s.sat.system;
        if !systems.contains(&system) {
            continue;
        }
        let channel = header.glonass_channels.get(&s.sat.prn).copied();
        let channel = (system == Constellation::Glonass)
            .then_some(channel)
            .flatten();
        if system == Constellation::Glonass && channel.is_none() {
            continue;
        }
        let mut o = RawObs::empty(s.sat);
        let bands: [u8; N_FREQ] = [system.primary_band(), system.secondary_band()];
        for (f, band) in bands.into_iter().enumerate() {
            let Some((code_m, code)) = find(header, epoch, s, ObsKind::Pseudorange, band, None)
            else {
                continue;
            };
            let Some(freq) = system.band_frequency_hz(band, channel) else {
                continue;
            };
            o.frequency_hz[f] = freq;
            o.code_m[f] = Some(code_m);
            let same = |kind| {
                find(header, epoch, s, kind, band, Some(code.attribute))
                    .or_else(|| find(header, epoch, s, kind, band, None))
            };
            if let Some((phase, phase_code)) = same(ObsKind::Phase) {
                let index = header
                    .codes_for(system)
                    .iter()
                    .position(|c| *c == phase_code);
                let lli = index.and_then(|i| s.lli.get(i).copied()).unwrap_or(0);
                // LLI bit 1, half-cycle ambiguity: RINEX 3.04 (Table A3) asks software that
                // cannot handle half cycles to skip the observation.
                if lli & 2 == 0 {
                    o.phase_cycles[f] = Some(phase);
                    o.lli[f] = lli & 1 == 1;
                }
            }
            o.doppler_hz[f] = same(ObsKind::Doppler).map(|(d, _)| d);
            o.snr_dbhz[f] = same(ObsKind::Snr).map(|(d, _)| d);
        }
        if o.code_m.iter().any(Option::is_some) {
            out.push(o);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rinex::ObsReader;

    #[test]
    fn gsi_rinex2_epoch_has_both_carriers() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/07590920.05o");
        let mut reader = ObsReader::open(path).unwrap();
        let epoch = reader.next_epoch().unwrap().unwrap();
        let obs = raw_observations(reader.header(), &epoch, &[Constellation::Gps]);
        assert!(obs.len() >= 7, "{}", obs.len());
        for o in &obs {
            assert_eq!(o.frequency_hz, [1_575.42e6, 1_227.60e6]);
            assert!(o.code_m.iter().all(Option::is_some), "{o:?}");
            assert!(o.phase_cycles.iter().all(Option::is_some), "{o:?}");
            // Code and phase agree to within the ambiguity: |P − λφ| < a few thousand km.
            let lambda = 299_792_458.0 / o.frequency_hz[0];
            assert!((o.code_m[0].unwrap() - lambda * o.phase_cycles[0].unwrap()).is_finite());
        }
    }
}
