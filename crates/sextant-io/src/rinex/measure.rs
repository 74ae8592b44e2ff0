//! Turning an observation epoch into pseudorange [`Measurement`]s for
//! [`sextant::gnss::spp`]: per constellation, the primary band's pseudorange with the best
//! tracking attribute (GPS/QZSS L1 C/A first, Galileo E1 C, BeiDou B1I), its Doppler, and
//! optionally the ionosphere-free combination with the secondary band; and the C/N0 of every
//! signal ([`signal_cn0`]).

use sextant::gnss::atmosphere::iono_free;
use sextant::gnss::spp::{Measurement, SignalKind};
use sextant::gnss::{Constellation, ObsCode, ObsKind};

use super::obs::{ObsEpoch, ObsHeader, SatObs};
use crate::nav_input::SignalCn0;

/// Pseudorange tracking attributes in order of preference, per constellation and band.
fn attribute_priority(system: Constellation, band: u8) -> &'static str {
    match (system, band) {
        (Constellation::Gps | Constellation::Qzss, 1) => "CWPYSLXMN",
        (Constellation::Gps | Constellation::Qzss, 2) => "WPYCSLXMND",
        (Constellation::Galileo, 1) => "CXBAZ",
        (Constellation::Beidou, _) => "IXQDPZ",
        _ => "CXIQWPSLDABZ",
    }
}

/// The best value of `kind` on `band` for satellite entry `s`, with the code used.
pub(super) fn find(
    header: &ObsHeader,
    epoch: &ObsEpoch,
    s: &SatObs,
    kind: ObsKind,
    band: u8,
    attribute: Option<char>,
) -> Option<(f64, ObsCode)> {
    let codes = header.codes_for(s.sat.system);
    let order = attribute_priority(s.sat.system, band);
    let mut best: Option<(usize, f64, ObsCode)> = None;
    for code in codes.iter().filter(|c| c.kind == kind && c.band == band) {
        if attribute.is_some_and(|a| a != code.attribute) {
            continue;
        }
        let Some(v) = epoch.value(header, s, code) else {
            continue;
        };
        if v == 0.0 {
            continue;
        }
        let rank = order.find(code.attribute).unwrap_or(order.len());
        if best.as_ref().is_none_or(|b| rank < b.0) {
            best = Some((rank, v, *code));
        }
    }
    best.map(|(_, v, c)| (v, c))
}

/// The measurements of `epoch` for the constellations in `systems`: single-frequency on each
/// system's primary band (BeiDou B1I is band 2 in RINEX 3.03+, `C1I`/`C1Q` in 3.02), or, with
/// `dual_frequency`, the ionosphere-free combination with the secondary band (satellites
/// without both are left out). Zero values count as missing. GLONASS satellites whose
/// frequency channel is unknown (see [`ObsHeader::glonass_channels`]) are left out.
pub fn measurements(
    header: &ObsHeader,
    epoch: &ObsEpoch,
    systems: &[Constellation],
    dual_frequency: bool,
) -> Vec<Measurement> {
    let mut out = Vec::with_capacity(epoch.sats.len());
    for s in &epoch.sats {
        let system = s.sat.system;
        if !systems.contains(&system) {
            continue;
        }
        let band = system.primary_band();
        let primary = find(header, epoch, s, ObsKind::Pseudorange, band, None).or_else(|| {
            // RINEX 3.02 BeiDou B1I: C1I / C1Q.
            (system == Constellation::Beidou)
                .then(|| {
                    find(header, epoch, s, ObsKind::Pseudorange, 1, Some('I'))
                        .or_else(|| find(header, epoch, s, ObsKind::Pseudorange, 1, Some('Q')))
                })
                .flatten()
        });
        let Some((p1, code1)) = primary else { continue };
        let channel = header.glonass_channels.get(&s.sat.prn).copied();
        let channel = if system == Constellation::Glonass {
            channel
        } else {
            None
        };
        let Some(f1) = system.band_frequency_hz(band, channel) else {
            continue;
        };
        let (phase_cycles, loss_of_lock) = phase(header, s, code1);
        let doppler = find(
            header,
            epoch,
            s,
            ObsKind::Doppler,
            code1.band,
            Some(code1.attribute),
        )
        .or_else(|| find(header, epoch, s, ObsKind::Doppler, code1.band, None))
        .map(|(d, _)| d);
        let m = match dual_frequency {
            true => {
                let band2 = system.secondary_band();
                let Some((p2, _)) = find(header, epoch, s, ObsKind::Pseudorange, band2, None)
                else {
                    continue;
                };
                let Some(f2) = system.band_frequency_hz(band2, channel) else {
                    continue;
                };
                Measurement {
                    sat: s.sat,
                    pseudorange_m: iono_free(p1, f1, p2, f2),
                    signal: SignalKind::IonoFree {
                        band1: band,
                        band2,
                        frequency2_hz: f2,
                    },
                    frequency_hz: f1,
                    doppler_hz: doppler,
                    phase_cycles: None,
                    loss_of_lock: false,
                }
            }
            false => Measurement {
                sat: s.sat,
                pseudorange_m: p1,
                signal: SignalKind::Single { band },
                frequency_hz: f1,
                doppler_hz: doppler,
                phase_cycles,
                loss_of_lock,
            },
        };
        out.push(m);
    }
    out
}

/// The carrier phase (cycles) on the band and tracking attribute of `code` (any attribute of
/// the band as a fallback) and its loss-of-lock flag (LLI bit 0).
fn phase(header: &ObsHeader, s: &SatObs, code: ObsCode) -> (Option<f64>, bool) {
    let codes = header.codes_for(s.sat.system);
    let index = codes
        .iter()
        .position(|c| {
            c.kind == ObsKind::Phase && c.band == code.band && c.attribute == code.attribute
        })
        .or_else(|| {
            codes
                .iter()
                .position(|c| c.kind == ObsKind::Phase && c.band == code.band)
        });
    match index {
        Some(i) => match s.values.get(i).copied().flatten() {
            Some(v) if v != 0.0 => (Some(v), s.lli.get(i).is_some_and(|l| l & 1 == 1)),
            _ => (None, false),
        },
        None => (None, false),
    }
}

/// The C/N0 of every signal of `epoch` for the constellations in `systems`: each `S`
/// observation with a positive value (blank and zero count as missing).
pub fn signal_cn0(
    header: &ObsHeader,
    epoch: &ObsEpoch,
    systems: &[Constellation],
) -> Vec<SignalCn0> {
    let mut out = Vec::new();
    for s in epoch
        .sats
        .iter()
        .filter(|s| systems.contains(&s.sat.system))
    {
        let codes = header.codes_for(s.sat.system);
        for (code, value) in codes.iter().zip(&s.values) {
            match value {
                Some(v) if code.kind == ObsKind::Snr && *v > 0.0 => out.push(SignalCn0 {
                    sat: s.sat,
                    band: code.band,
                    attribute: Some(code.attribute),
                    cn0_dbhz: *v,
                }),
                _ => {}
            }
        }
    }
    out
}
