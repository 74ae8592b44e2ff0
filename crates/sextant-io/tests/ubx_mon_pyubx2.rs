//! MON-HW and MON-RF (the receiver's jamming indicators) against pyubx2:
//! `tests/data/protocols/ubx_mon_pyubx2.ubx` and `ubx_mon_pyubx2.json` were made by
//! `tools/gen_ubx_mon_vectors.py`, which builds each frame with pyubx2 1.4.0 from the u-blox
//! interface description's field tables and records what pyubx2 decodes from it. Every field
//! must agree, and every frame must re-encode byte for byte.

use serde_json::Value;
use sextant_io::stream::{FrameKind, Splitter};
use sextant_io::ubx::{JammingState, UbxMessage};

const STREAM: &[u8] = include_bytes!("data/protocols/ubx_mon_pyubx2.ubx");
const JSON: &str = include_str!("data/protocols/ubx_mon_pyubx2.json");

fn frames() -> Vec<Vec<u8>> {
    let mut s = Splitter::new();
    s.push(STREAM);
    s.finish();
    let mut out = vec![];
    while let Some(f) = s.next_frame() {
        assert_eq!(f.kind, FrameKind::Ubx);
        out.push(f.bytes.to_vec());
    }
    out
}

fn field(v: &Value, k: &str) -> i64 {
    v.get(k)
        .and_then(Value::as_i64)
        .unwrap_or_else(|| panic!("no {k} in {v}"))
}

fn state(bits: i64) -> JammingState {
    JammingState::from_bits(u8::try_from(bits).unwrap())
}

#[test]
fn mon_hw_and_mon_rf_match_pyubx2_field_for_field() {
    let expected: Vec<Value> = serde_json::from_str(JSON).unwrap();
    let frames = frames();
    assert_eq!(frames.len(), expected.len());
    let (mut hw, mut rf) = (0, 0);
    for (f, e) in frames.iter().zip(&expected) {
        let msg = UbxMessage::parse(f).unwrap();
        match (&msg, e["identity"].as_str().unwrap()) {
            (UbxMessage::MonHw(m), "MON-HW") => {
                hw += 1;
                assert_eq!(i64::from(m.pin_sel), field(e, "pinSel"));
                assert_eq!(i64::from(m.pin_val), field(e, "pinVal"));
                assert_eq!(i64::from(m.noise_per_ms), field(e, "noisePerMS"));
                assert_eq!(i64::from(m.agc_cnt), field(e, "agcCnt"));
                assert_eq!(i64::from(m.a_status), field(e, "aStatus"));
                assert_eq!(i64::from(m.a_power), field(e, "aPower"));
                assert_eq!(i64::from(m.flags & 1), field(e, "rtcCalib"));
                assert_eq!(i64::from((m.flags >> 1) & 1), field(e, "safeBoot"));
                assert_eq!(m.jamming_state(), state(field(e, "jammingState")));
                assert_eq!(i64::from((m.flags >> 4) & 1), field(e, "xtalAbsent"));
                assert_eq!(i64::from(m.used_mask), field(e, "usedMask"));
                for (k, vp) in m.vp.iter().enumerate() {
                    assert_eq!(i64::from(*vp), field(e, &format!("VP_{:02}", k + 1)));
                }
                assert_eq!(i64::from(m.jam_ind), field(e, "jamInd"));
                assert_eq!(i64::from(m.pin_irq), field(e, "pinIrq"));
                assert_eq!(i64::from(m.pull_h), field(e, "pullH"));
                assert_eq!(i64::from(m.pull_l), field(e, "pullL"));
            }
            (UbxMessage::MonRf(m), "MON-RF") => {
                rf += 1;
                assert_eq!(i64::from(m.version), field(e, "version"));
                assert_eq!(m.blocks.len() as i64, field(e, "nBlocks"));
                for (k, b) in m.blocks.iter().enumerate() {
                    let f = |name: &str| field(e, &format!("{name}_{:02}", k + 1));
                    assert_eq!(i64::from(b.block_id), f("blockId"));
                    assert_eq!(b.jamming_state(), state(f("jammingState")));
                    assert_eq!(i64::from(b.ant_status), f("antStatus"));
                    assert_eq!(i64::from(b.ant_power), f("antPower"));
                    assert_eq!(i64::from(b.post_status), f("postStatus"));
                    assert_eq!(i64::from(b.noise_per_ms), f("noisePerMS"));
                    assert_eq!(i64::from(b.agc_cnt), f("agcCnt"));
                    assert_eq!(i64::from(b.jam_ind), f("jamInd"));
                    assert_eq!(i64::from(b.ofs_i), f("ofsI"));
                    assert_eq!(i64::from(b.mag_i), f("magI"));
                    assert_eq!(i64::from(b.ofs_q), f("ofsQ"));
                    assert_eq!(i64::from(b.mag_q), f("magQ"));
                }
            }
            (m, id) => panic!("decoded {m:?}, pyubx2 says {id}"),
        }
        let mut out = Vec::new();
        msg.write(&mut out).unwrap();
        assert_eq!(&out, f, "re-encoding is bit-exact");
    }
    assert_eq!((hw, rf), (4, 4));
}

#[test]
fn jammed_receivers_say_so_and_bad_sizes_are_errors() {
    let frames = frames();
    let states: Vec<Vec<JammingState>> = frames
        .iter()
        .map(|f| match UbxMessage::parse(f).unwrap() {
            UbxMessage::MonHw(m) => vec![m.jamming_state()],
            UbxMessage::MonRf(m) => m.blocks.iter().map(|b| b.jamming_state()).collect(),
            m => panic!("{m:?}"),
        })
        .collect();
    // The generator's states: MON-HW 0, 1, 2, 3; MON-RF [1], [1, 1], [2, 3], [0, 1, 3].
    let jammed: Vec<bool> = states
        .iter()
        .map(|s| s.iter().any(|s| s.jammed()))
        .collect();
    assert_eq!(jammed, [false, false, true, true, false, false, true, true]);
    assert_eq!(states[3], [JammingState::Critical]);
    // A MON-RF whose nBlocks disagrees with its length, and a short MON-HW.
    let e = UbxMessage::from_payload(0x0A, 0x38, &[0, 2, 0, 0]).unwrap_err();
    assert!(e.to_string().contains("MON-RF"), "{e}");
    let e = UbxMessage::from_payload(0x0A, 0x09, &[0; 59]).unwrap_err();
    assert!(e.to_string().contains("MON-HW payload of 59 bytes"), "{e}");
}
