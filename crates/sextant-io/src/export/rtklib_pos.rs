//! Writer of RTKLIB solution files (`.pos`, ECEF form, as `rnx2rtkp -e` writes them; RTKLIB
//! 2.4.3 manual, appendix B.6): a `%` header naming the program, inputs and columns, then one
//! line per epoch — GPST as `yyyy/mm/dd hh:mm:ss.sss`, x/y/z (m, 4 decimals), Q (1 fix,
//! 2 float, 4 DGPS, 5 single), the satellite count, the standard deviations sdx, sdy, sdz and
//! the signed square roots of the covariances sdxy, sdyz, sdzx (m), the age of differential
//! (s) and the ratio-test statistic — so that rtkplot and scripts for RTKLIB read it.

use std::io::{self, Write};

use sextant::gnss::GpsTime;

/// One epoch of a `.pos` file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosRecord {
    /// The epoch (GPST).
    pub time: GpsTime,
    /// Position, ECEF m.
    pub position_ecef_m: [f64; 3],
    /// Covariance of the position, ECEF m².
    pub covariance_ecef_m2: [[f64; 3]; 3],
    /// Solution quality (1 fix, 2 float, 4 DGPS, 5 single).
    pub quality: u8,
    /// Satellites used.
    pub n_sat: usize,
    /// Age of the differential corrections, s.
    pub age_s: f64,
    /// Ratio-test statistic (0 when none).
    pub ratio: f64,
}

/// Signed square root of a covariance term, as RTKLIB writes the off-diagonals.
fn signed_sqrt(v: f64) -> f64 {
    v.signum() * v.abs().sqrt()
}

/// Writes the header: `program`, the input files, the base position (ECEF m, if any) and the
/// column line.
pub fn write_header(
    w: &mut dyn Write,
    program: &str,
    inputs: &[String],
    base_ecef_m: Option<[f64; 3]>,
) -> io::Result<()> {
    writeln!(w, "% program   : {program}")?;
    for input in inputs {
        writeln!(w, "% inp file  : {input}")?;
    }
    if let Some([x, y, z]) = base_ecef_m {
        writeln!(w, "% ref pos   : {x:14.4} {y:14.4} {z:14.4}")?;
    }
    writeln!(w, "%")?;
    writeln!(
        w,
        "% (x/y/z-ecef=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)"
    )?;
    writeln!(
        w,
        "%  GPST                      x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   \
         sdy(m)   sdz(m)  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio"
    )
}

/// Writes one epoch's line. Errors on a non-finite position (a `.pos` file has no blank
/// epochs: leave epochs without a solution out).
pub fn write_record(w: &mut dyn Write, r: &PosRecord) -> io::Result<()> {
    if !r.position_ecef_m.iter().all(|v| v.is_finite()) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "non-finite position {:?} at {}",
                r.position_ecef_m,
                r.time.to_calendar()
            ),
        ));
    }
    let t = r
        .time
        .to_calendar()
        .to_string()
        .replace('-', "/")
        .replace('T', " ");
    let [x, y, z] = r.position_ecef_m;
    let c = &r.covariance_ecef_m2;
    writeln!(
        w,
        "{t} {x:14.4} {y:14.4} {z:14.4} {:3} {:3} {:8.4} {:8.4} {:8.4} {:8.4} {:8.4} {:8.4} {:6.2} {:6.1}",
        r.quality,
        r.n_sat,
        c[0][0].max(0.0).sqrt(),
        c[1][1].max(0.0).sqrt(),
        c[2][2].max(0.0).sqrt(),
        signed_sqrt(c[0][1]),
        signed_sqrt(c[1][2]),
        signed_sqrt(c[2][0]),
        r.age_s,
        r.ratio.min(999.9),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_matches_rnx2rtkp_layout() {
        // The first line of RTKLIB 2.4.3's A_kin_0759_3040.pos (shared GSI data), rebuilt
        // from its own numbers.
        let expected = "2005/04/02 00:00:00.000  -3976219.1840   3382371.6041   3652511.1389   1   7   0.0091   0.0100   0.0074  -0.0086   0.0068  -0.0064   0.00   24.9\n";
        let sq = |v: f64| v * v;
        let r = PosRecord {
            time: GpsTime::new(1316, 518_400.0).unwrap(),
            position_ecef_m: [-3976219.1840, 3382371.6041, 3652511.1389],
            covariance_ecef_m2: [
                [sq(0.0091), -sq(0.0086), -sq(0.0064)],
                [-sq(0.0086), sq(0.0100), sq(0.0068)],
                [-sq(0.0064), sq(0.0068), sq(0.0074)],
            ],
            quality: 1,
            n_sat: 7,
            age_s: 0.0,
            ratio: 24.9,
        };
        let mut out = Vec::new();
        write_record(&mut out, &r).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), expected);
        let mut bad = r;
        bad.position_ecef_m[0] = f64::NAN;
        assert!(write_record(&mut Vec::new(), &bad).is_err());
    }
}
