//! The tropospheric delay of the double differences: the Saastamoinen zenith hydrostatic
//! delay of the standard atmosphere without water vapour (Saastamoinen 1972; the pressure of
//! [`standard_atmosphere`]) mapped by the Niell (1996) hydrostatic mapping function with its
//! height correction (Niell, "Global mapping functions for the atmosphere delay at radio
//! wavelengths", JGR 101, Table 3). The wet part is left to the differencing: over short
//! baselines it cancels, and its model error at the rover would not.

use crate::earth::Lla;
use crate::gnss::atmosphere::standard_atmosphere;
use crate::gnss::time::GpsTime;
use crate::math::{abs, cos, sin};

/// Latitudes of the Niell tables, degrees.
const LATITUDES_DEG: [f64; 5] = [15.0, 30.0, 45.0, 60.0, 75.0];
/// Hydrostatic a, b, c: averages (rows) at the table latitudes.
const AVERAGE: [[f64; 5]; 3] = [
    [
        1.276_993_4e-3,
        1.268_323_0e-3,
        1.246_539_7e-3,
        1.219_604_9e-3,
        1.204_599_6e-3,
    ],
    [
        2.915_369_5e-3,
        2.915_229_9e-3,
        2.928_844_5e-3,
        2.902_256_5e-3,
        2.902_491_2e-3,
    ],
    [
        62.610_505e-3,
        62.837_393e-3,
        63.721_774e-3,
        63.824_265e-3,
        64.258_455e-3,
    ],
];
/// Hydrostatic a, b, c: seasonal amplitudes.
const AMPLITUDE: [[f64; 5]; 3] = [
    [
        0.0,
        1.270_962_6e-5,
        2.652_366_2e-5,
        3.400_045_2e-5,
        4.120_219_1e-5,
    ],
    [
        0.0,
        2.141_497_9e-5,
        3.016_077_9e-5,
        7.256_272_2e-5,
        11.723_375e-5,
    ],
    [
        0.0,
        9.012_840_0e-5,
        4.349_703_7e-5,
        84.795_348e-5,
        170.372_06e-5,
    ],
];
/// Height correction a, b, c.
const HEIGHT: [f64; 3] = [2.53e-5, 5.49e-3, 1.14e-3];

/// Marini's continued fraction normalized to 1 at the zenith.
fn marini(sin_el: f64, c: [f64; 3]) -> f64 {
    let top = 1.0 + c[0] / (1.0 + c[1] / (1.0 + c[2]));
    top / (sin_el + c[0] / (sin_el + c[1] / (sin_el + c[2])))
}

/// Linear interpolation of a table row at |latitude| (clamped to the table).
fn interpolate(row: &[f64; 5], lat_deg: f64) -> f64 {
    let l = abs(lat_deg);
    if l <= LATITUDES_DEG[0] {
        return row[0];
    }
    if l >= LATITUDES_DEG[4] {
        return row[4];
    }
    let i = ((l - 15.0) / 15.0) as usize;
    let f = (l - LATITUDES_DEG[i]) / 15.0;
    row[i] + f * (row[i + 1] - row[i])
}

/// Niell hydrostatic mapping at `rx` for elevation `el_rad` on day-of-year `doy` (southern
/// latitudes half a year shifted).
fn niell_hydrostatic(rx: &Lla, el_rad: f64, doy: f64) -> f64 {
    let lat_deg = rx.lat_rad().to_degrees();
    let phase = if lat_deg < 0.0 { doy + 182.625 } else { doy };
    let season = cos(2.0 * core::f64::consts::PI * (phase - 28.0) / 365.25);
    let mut c = [0.0; 3];
    for k in 0..3 {
        c[k] = interpolate(&AVERAGE[k], lat_deg) - interpolate(&AMPLITUDE[k], lat_deg) * season;
    }
    let s = sin(el_rad);
    marini(s, c) + (1.0 / s - marini(s, HEIGHT)) * rx.alt_m() / 1e3
}

/// Slant hydrostatic delay (m) at `rx` toward elevation `el_rad` at `t`; 0 at or below the
/// horizon and outside −100 m … 10 km.
pub fn hydrostatic_delay_m(rx: &Lla, el_rad: f64, t: &GpsTime) -> f64 {
    let h = rx.alt_m();
    if el_rad <= 0.0 || !(-100.0..=1e4).contains(&h) {
        return 0.0;
    }
    let (pressure_hpa, _, _) = standard_atmosphere(h, 0.0);
    let zenith = 0.002_276_8 * pressure_hpa
        / (1.0 - 0.002_66 * cos(2.0 * rx.lat_rad()) - 0.000_28 * h.max(0.0) / 1e3);
    let c = t.to_calendar();
    let doy = day_of_year(c.year, c.month, c.day) as f64;
    zenith * niell_hydrostatic(rx, el_rad, doy)
}

/// Day of the year (1 = 1 January).
fn day_of_year(year: i32, month: u32, day: u32) -> u32 {
    const BEFORE: [u32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let m = month.clamp(1, 12) as usize;
    BEFORE[m - 1] + day + u32::from(leap && m > 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapping_is_one_at_the_zenith_and_near_cosecant_above_30_degrees() {
        let rx = Lla::from_degrees(35.0, 139.0, 0.0).unwrap();
        let zenith = niell_hydrostatic(&rx, core::f64::consts::FRAC_PI_2, 100.0);
        assert!((zenith - 1.0).abs() < 1e-9, "{zenith}");
        for el_deg in [30.0f64, 45.0, 60.0] {
            let m = niell_hydrostatic(&rx, el_deg.to_radians(), 100.0);
            let csc = 1.0 / el_deg.to_radians().sin();
            assert!((m / csc - 1.0).abs() < 0.005, "{el_deg}: {m} vs {csc}");
        }
        // At 5° the mapping is well below the cosecant (11.47): about 10.15.
        let m5 = niell_hydrostatic(&rx, 5f64.to_radians(), 100.0);
        assert!((10.0..10.3).contains(&m5), "{m5}");
        // Zenith hydrostatic delay at sea level: 2.3 m.
        let t = GpsTime::new(1316, 518_400.0).unwrap();
        let z = hydrostatic_delay_m(&rx, core::f64::consts::FRAC_PI_2, &t);
        assert!((2.29..2.32).contains(&z), "{z}");
        assert_eq!(day_of_year(2005, 4, 2), 92);
        assert_eq!(day_of_year(2004, 3, 1), 61);
    }
}
