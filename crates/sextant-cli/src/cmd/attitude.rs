//! `sextant attitude`: converts one attitude between 3-2-1 Euler angles, the DCM C_BN, the
//! quaternion q_nb (both component orders) and the principal axis/angle.

use anyhow::{bail, Context};
use sextant_pipeline::calc::attitude::{convert, AttitudeInput, AttitudeReport};

/// Arguments of `sextant attitude`.
///
/// Give exactly one of `--ypr-deg`, `--quat`, `--dcm`. Frames: NED navigation frame, body x
/// forward, y right, z down. The DCM C_BN maps NED vectors into the body frame; the quaternion
/// q_nb is Hamilton and rotates body vectors into NED (its rotation matrix is C_BNᵀ). Outputs
/// are printed with the canonical quaternion sign w ≥ 0.
#[derive(clap::Args, Debug)]
#[command(
    group(
        clap::ArgGroup::new("input")
            .required(true)
            .args(["ypr_deg", "quat", "dcm"])
    ),
    after_help = "Frames: NED navigation frame; body x forward, y right, z down. The DCM C_BN maps \
                  NED vectors into the body frame (v_b = C_BN v_n). The quaternion q_nb is \
                  Hamilton and rotates body vectors into NED (its matrix is C_BN transposed); \
                  it is printed with the sign w >= 0. At pitch = ±90° (gimbal lock) roll = 0 \
                  is reported and yaw carries the rotation about the vertical."
)]
pub struct Args {
    /// 3-2-1 Euler angles yaw,pitch,roll in degrees, e.g. `--ypr-deg 102,20,14`.
    #[arg(long, value_name = "YAW,PITCH,ROLL", allow_hyphen_values = true)]
    ypr_deg: Option<String>,

    /// Quaternion q_nb (body → NED), Hamilton, scalar first: w,x,y,z. Norms within 1e-3 of 1
    /// are normalized; others are rejected.
    #[arg(long, value_name = "W,X,Y,Z", allow_hyphen_values = true)]
    quat: Option<String>,

    /// Read `--quat` in the primer/VectorNav scalar-last order q1,q2,q3,q4 (= x,y,z,w).
    #[arg(long)]
    scalar_last: bool,

    /// DCM C_BN (NED → body), nine numbers row-major: r11,r12,r13,r21,...,r33. Must be
    /// orthonormal within ‖C·Cᵀ − I‖_F ≤ 1e-3 with det +1; it is then projected onto the
    /// nearest rotation.
    #[arg(long, value_name = "R11,...,R33", allow_hyphen_values = true)]
    dcm: Option<String>,

    /// Print machine-readable JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `sextant attitude`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let attitude = parse_input(args)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&to_json(&attitude))?);
    } else {
        print!("{}", to_text(&attitude));
    }
    Ok(())
}

fn parse_input(args: &Args) -> anyhow::Result<AttitudeReport> {
    if args.scalar_last && args.quat.is_none() {
        bail!("--scalar-last only applies to --quat");
    }
    if let Some(text) = &args.ypr_deg {
        let ypr = parse_numbers("--ypr-deg", "yaw,pitch,roll", text)?;
        return convert(&AttitudeInput::YprDeg(ypr)).context("invalid --ypr-deg");
    }
    if let Some(text) = &args.quat {
        let input = if args.scalar_last {
            AttitudeInput::QuatScalarLast(parse_numbers(
                "--quat",
                "q1,q2,q3,q4, scalar last",
                text,
            )?)
        } else {
            AttitudeInput::QuatScalarFirst(parse_numbers("--quat", "w,x,y,z, scalar first", text)?)
        };
        return convert(&input).context("invalid --quat");
    }
    if let Some(text) = &args.dcm {
        let r = parse_numbers::<9>("--dcm", "r11,...,r33", text)?;
        return convert(&AttitudeInput::DcmRowMajor(r)).context("invalid --dcm");
    }
    bail!("give one of --ypr-deg, --quat or --dcm")
}

/// Parses exactly `N` comma-separated numbers.
fn parse_numbers<const N: usize>(
    option: &str,
    expected: &str,
    text: &str,
) -> anyhow::Result<[f64; N]> {
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    if items.len() != N {
        bail!(
            "{option} expects {N} comma-separated numbers ({expected}), got {} in {text:?}",
            items.len()
        );
    }
    let mut values = [0.0; N];
    for (k, (value, item)) in values.iter_mut().zip(&items).enumerate() {
        *value = item.parse().map_err(|_| {
            anyhow::anyhow!(
                "{option}: item {} of {N} ({expected}) is {item:?}, not a number",
                k + 1
            )
        })?;
    }
    Ok(values)
}

fn to_text(a: &AttitudeReport) -> String {
    let (yaw, pitch, roll) = (a.yaw_deg, a.pitch_deg, a.roll_deg);
    let c = &a.dcm_c_bn_row_major;
    let [w, x, y, z] = a.quat_nb_scalar_first_wxyz;
    let [q1, q2, q3, q4] = a.quat_nb_scalar_last_q1q2q3q4;
    let e = a.principal_axis;
    let mut out = String::new();
    out += &format!("Euler 3-2-1 (deg):      yaw {yaw:.6}  pitch {pitch:.6}  roll {roll:.6}\n");
    if a.gimbal_lock {
        out += "  note: pitch is at (or within 1e-6 rad of) ±90°, gimbal lock: yaw and roll turn \
                about the same axis and only their sum/difference is defined; roll = 0 is \
                reported at lock\n";
    }
    out += "DCM C_BN (NED → body):\n";
    for row in c.chunks(3) {
        out += &format!("  [ {:12.9}  {:12.9}  {:12.9} ]\n", row[0], row[1], row[2]);
    }
    out += "Quaternion q_nb (body → NED):\n";
    out += &format!(
        "  Hamilton q_nb scalar-first (w,x,y,z):         {w:12.9}  {x:12.9}  {y:12.9}  {z:12.9}\n"
    );
    out += &format!(
        "  primer/VectorNav scalar-last (q1,q2,q3,q4):   {q1:12.9}  {q2:12.9}  {q3:12.9}  {q4:12.9}\n"
    );
    out += &format!(
        "Principal rotation:     axis ({:.9}, {:.9}, {:.9})  angle {:.6} deg\n",
        e[0], e[1], e[2], a.principal_angle_deg
    );
    out
}

fn to_json(a: &AttitudeReport) -> serde_json::Value {
    serde_json::json!({
        "euler_321_deg": { "yaw_deg": a.yaw_deg, "pitch_deg": a.pitch_deg, "roll_deg": a.roll_deg },
        "gimbal_lock": a.gimbal_lock,
        "dcm_c_bn_row_major": a.dcm_c_bn_row_major,
        "quat_nb_hamilton_scalar_first_wxyz": a.quat_nb_scalar_first_wxyz,
        "quat_nb_primer_scalar_last_q1q2q3q4": a.quat_nb_scalar_last_q1q2q3q4,
        "principal_axis": a.principal_axis,
        "principal_angle_deg": a.principal_angle_deg,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    fn parse(argv: &[&str]) -> anyhow::Result<AttitudeReport> {
        parse_input(&crate::cmd::try_parse_args::<Args>("attitude", argv)?)
    }

    fn assert_primer_a1(a: &AttitudeReport) {
        let q = a.quat_nb_scalar_last_q1q2q3q4;
        for (got, want) in q.iter().zip([-0.0584, 0.2017, 0.7463, 0.6316]) {
            assert!((got - want).abs() < 1e-4, "{q:?}");
        }
    }

    #[test]
    fn all_three_inputs_give_the_primer_example() {
        assert_primer_a1(&parse(&["--ypr-deg", "102,20,14"]).unwrap());
        assert_primer_a1(&parse(&["--quat", "0.6316,-0.0584,0.2017,0.7463"]).unwrap());
        assert_primer_a1(
            &parse(&["--quat", "-0.0584,0.2017,0.7463,0.6316", "--scalar-last"]).unwrap(),
        );
        let a2 = "-0.1954,0.9192,-0.3420,-0.9663,-0.1208,0.2273,0.1676,0.3749,0.9118";
        assert_primer_a1(&parse(&["--dcm", a2]).unwrap());
        let text = to_text(&parse(&["--ypr-deg", "102,20,14"]).unwrap());
        assert!(
            text.contains("yaw 102.000000  pitch 20.000000  roll 14.000000"),
            "{text}"
        );
        assert!(text.contains("Hamilton q_nb scalar-first (w,x,y,z)"));
        assert!(text.contains("primer/VectorNav scalar-last (q1,q2,q3,q4)"));
    }

    #[test]
    fn negative_numbers_parse_and_json_is_complete() {
        let a = parse(&["--ypr-deg", "-30,-10,-5"]).unwrap();
        let (yaw, pitch, roll) = (a.yaw_deg, a.pitch_deg, a.roll_deg);
        assert!(
            (yaw + 30.0).abs() < 1e-9 && (pitch + 10.0).abs() < 1e-9 && (roll + 5.0).abs() < 1e-9
        );
        let json = to_json(&a);
        assert_eq!(json["dcm_c_bn_row_major"].as_array().unwrap().len(), 9);
        assert!(
            json["quat_nb_hamilton_scalar_first_wxyz"][0]
                .as_f64()
                .unwrap()
                > 0.0
        );
        assert_eq!(json["gimbal_lock"], false);
    }

    #[test]
    fn bad_input_is_explained() {
        let msg = |argv: &[&str]| format!("{:#}", parse(argv).err().unwrap());
        assert!(msg(&["--ypr-deg", "1,2"]).contains("expects 3 comma-separated numbers"));
        assert!(msg(&["--ypr-deg", "1,x,3"]).contains("item 2 of 3"));
        assert!(msg(&["--ypr-deg", "1,nan,3"]).contains("pitch_deg is NaN"));
        assert!(msg(&["--quat", "2,0,0,0"]).contains("quaternion norm is 2"));
        assert!(msg(&["--quat", "0,0,0,0"]).contains("quaternion norm is 0"));
        assert!(msg(&["--dcm", "1,0,0,0,1,0,0,0,-1"]).contains("determinant is -1"));
        assert!(msg(&["--dcm", "1,0,0,0,1,0,0,0,1.1"]).contains("not orthonormal"));
        assert!(msg(&["--dcm", "1,0,0,0,1,0,0,0"]).contains("expects 9"));
        assert!(parse(&[]).is_err());
        assert!(parse(&["--ypr-deg", "1,2,3", "--quat", "1,0,0,0"]).is_err());
        assert!(msg(&["--ypr-deg", "1,2,3", "--scalar-last"]).contains("only applies to --quat"));
    }
}
