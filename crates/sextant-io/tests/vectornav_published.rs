//! VectorNav ASCII number formats against published device output
//! (`tests/data/vectornav/published_lines.txt`, sources listed in its header): every async
//! line and every register read response (whose fields the async message of that register
//! repeats) decodes, and our writer prints it back byte for byte from the decoded values.

use sextant_io::vectornav::{AsciiMessage, AsyncMessage, Checksum};

const LINES: &str = include_str!("data/vectornav/published_lines.txt");

fn lines() -> impl Iterator<Item = &'static str> {
    LINES
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
}

/// The fields between the message name and the checksum.
fn fields(line: &str) -> &str {
    let body = &line[1..line.rfind('*').unwrap()];
    body.split_once(',').unwrap().1
}

/// `$VNRRG,<reg>,rest` → `$VNRRG,rest` (drops the register id field).
fn fields_line(line: &str) -> String {
    let (head, rest) = line.split_once(',').unwrap();
    format!("{head},{}", rest.split_once(',').unwrap().1)
}

/// Register id → the async message that carries the same fields.
fn async_name(reg: u8) -> &'static str {
    match reg {
        58 => "GPS",
        59 => "GPE",
        64 => "INE",
        80 => "DTV",
        8 => "YPR",
        9 => "QTN",
        18 => "ACC",
        r => panic!("no async message for register {r} in this test"),
    }
}

#[test]
fn async_lines_write_back_byte_for_byte() {
    let mut n = 0;
    for line in lines().filter(|l| {
        !l.starts_with("$VNRRG") && !l.starts_with("$VNWRG") && !l.starts_with("$VNISE")
    }) {
        let msg = AsciiMessage::parse(line.as_bytes()).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert!(matches!(msg, AsciiMessage::Async(_)));
        assert_eq!(msg.to_line(Checksum::Xor8), format!("{line}\r\n"));
        n += 1;
    }
    assert_eq!(n, 3);
}

#[test]
fn register_commands_and_replies_write_back_byte_for_byte() {
    let mut n = 0;
    for line in lines().filter(|l| l.starts_with("$VNRRG") || l.starts_with("$VNWRG")) {
        let msg = AsciiMessage::parse(line.as_bytes()).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert_eq!(msg.to_line(Checksum::Xor8), format!("{line}\r\n"));
        n += 1;
    }
    assert_eq!(n, 10);
}

#[test]
fn register_responses_write_back_as_their_async_messages() {
    let mut names = vec![];
    for line in lines().filter(|l| l.starts_with("$VNRRG")) {
        let Ok(AsciiMessage::ReadRegister { reg, values }) = AsciiMessage::parse(line.as_bytes())
        else {
            panic!("{line}")
        };
        if reg == 5 {
            continue; // baud rate: a configuration register, no async message
        }
        let name = async_name(reg);
        let as_async = format!("$VN{name},{}*XX", values.join(","));
        let msg =
            AsciiMessage::parse(as_async.as_bytes()).unwrap_or_else(|e| panic!("{line}: {e}"));
        let AsciiMessage::Async(m) = &msg else {
            panic!("{line}")
        };
        assert_eq!(m.name(), name);
        let ours = msg.to_line(Checksum::Xor8);
        // The register reply is `$VNRRG,<reg>,<the async message's fields>`.
        assert_eq!(fields(&fields_line(line)), values.join(","));
        assert_eq!(
            fields(&ours),
            values.join(","),
            "register {reg} as $VN{name}"
        );
        names.push(name);
    }
    assert_eq!(names, ["GPS", "GPE", "INE", "DTV", "YPR", "QTN", "ACC"]);
}

#[test]
fn ise_fields_other_than_the_hidden_position_match() {
    let line = lines().find(|l| l.starts_with("$VNISE")).unwrap();
    let unchecked = format!("{}*XX", &line[..line.rfind('*').unwrap()]);
    let Ok(AsciiMessage::Async(AsyncMessage::Ise(m))) = AsciiMessage::parse(unchecked.as_bytes())
    else {
        panic!("{line}")
    };
    assert_eq!(m.pos_ecef_m, [0.0; 3]);
    let ours = AsciiMessage::Async(AsyncMessage::Ise(m)).to_line(Checksum::Xor8);
    let a: Vec<&str> = fields(&ours).split(',').collect();
    let b: Vec<&str> = fields(line).split(',').collect();
    assert_eq!(a.len(), 15);
    for i in (0..15).filter(|i| !(3..6).contains(i)) {
        assert_eq!(a[i], b[i], "field {i}");
    }
    // The hidden position prints in the ECEF format of GPE and INE.
    assert_eq!(&a[3..6], ["+0000000.000"; 3]);
}
