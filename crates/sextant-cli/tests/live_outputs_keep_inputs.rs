//! `sextant live` never writes over one of its input files: an `--out csv=FILE`, any other file
//! output or a `--record` path that is the `--replay` log or a `-i file:` input (directly,
//! through `./` or a link) is refused before anything is opened, and the input stays byte for
//! byte. Before, `live --replay X -o csv=X` truncated X before reading it.

mod common;

use common::{arg as s, stderr_of_failure};

#[test]
fn live_refuses_an_output_or_recording_that_is_its_input() {
    let dir = common::scratch("live_outputs", "keep");
    let log = dir.join("walk.ubx");
    let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx");
    std::fs::copy(shared, &log).expect("the shared walk log");
    let before = std::fs::read(&log).unwrap();
    let link = dir.join("link.ubx");
    std::os::unix::fs::symlink(&log, &link).unwrap();
    let via_dot = dir.join("./walk.ubx");
    let file_input = format!("file:{}", s(&log));
    let cases: Vec<Vec<String>> = vec![
        vec![
            "--replay".into(),
            s(&log).into(),
            "-o".into(),
            format!("csv={}", s(&log)),
        ],
        vec![
            "--replay".into(),
            s(&log).into(),
            "-o".into(),
            format!("nmea={}", s(&link)),
        ],
        vec![
            "-i".into(),
            file_input.clone(),
            "-o".into(),
            format!("csv={}", s(&via_dot)),
        ],
        vec![
            "-i".into(),
            file_input,
            "-o".into(),
            "nmea=-".into(),
            "--record".into(),
            s(&log).into(),
        ],
    ];
    for case in cases {
        let mut args = vec!["live"];
        args.extend(case.iter().map(String::as_str));
        let e = stderr_of_failure(&args);
        assert!(
            e.contains("refusing to overwrite an input"),
            "{args:?}: {e}"
        );
        assert_eq!(
            std::fs::read(&log).unwrap(),
            before,
            "{args:?} changed the input"
        );
    }
}
