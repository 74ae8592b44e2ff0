//! Memory that does not grow with the log: the peak resident set (`wait4`'s `ru_maxrss` of the
//! child process, the smaller of two runs side by side) of the streaming commands on the same drive
//! simulated for two lengths (2 and 32 minutes at 100 Hz, 1 Hz GNSS). The growth per IMU
//! sample, (peak_long − peak_short) / (samples_long − samples_short), must stay below
//! [`MAX_GROWTH_B_PER_SAMPLE`] for the real-time `ahrs`, the forward `ins` and `ins --smooth`
//! with `smoother_store = "file"`. Before the smoother kept its smoothed corrections in the
//! file store, the last grew by 376 B per 0.1 s node (38 B per sample at 100 Hz); the forward
//! `ins` keeps one record per GNSS fix for its report (about 150 B per fix, 1.5 B per sample
//! here). The peak resident set is not the heap: it also holds the pages of the binary and of
//! libc that the run touched and the allocator's free pages, and two runs of the same command
//! differ by up to about 1.4 MB (heaptrack puts the smoother's heap growth at 120 kB over
//! 84 000 samples). Hence the smaller of two runs, lengths far enough apart that 1.4 MB is
//! 8 B per sample, and transparent huge pages turned off for the child (`PR_SET_THP_DISABLE`),
//! whose 2 MB pages would otherwise make the figure depend on the machine's setting.
#![cfg(target_os = "linux")]

mod common;

use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};

use common::arg as s;

/// The bound on the growth per IMU sample, bytes.
const MAX_GROWTH_B_PER_SAMPLE: f64 = 16.0;

/// The drive of `bench/memory.sh` at 100 Hz and 1 Hz GNSS, with `cruise_s` of straight driving.
fn scenario(cruise_s: f64) -> String {
    format!(
        "seed = 5\n[trajectory]\nstart_lat_deg = 47.3769\nstart_lon_deg = 8.5417\n\
         start_alt_m = 410.0\n[imu]\ngrade = \"industrial\"\nrate_hz = 100.0\n[gnss]\n\
         rate_hz = 1.0\n[[segment]]\ntype = \"hold\"\nduration_s = 3.0\n[[segment]]\n\
         type = \"accelerate\"\nspeed_m_s = 10.0\n[[segment]]\ntype = \"turn\"\nby_deg = 90.0\n\
         radius_m = 60.0\n[[segment]]\ntype = \"hold\"\nduration_s = {cruise_s:?}\n"
    )
}

/// The arguments of run `name` on the drive simulated in `sim`.
fn command(name: &str, sim: &Path, file_store: &Path) -> Vec<String> {
    let file = |f: &str| sim.join(f).display().to_string();
    let mut ins = [
        "ins",
        "--imu",
        &file("imu.csv"),
        "--gnss",
        &file("gnss.csv"),
    ]
    .map(String::from)
    .to_vec();
    ins.extend(["-o", &file("nav.csv"), "--quiet"].map(String::from));
    match name {
        "ahrs (real time)" => ["ahrs", &file("imu.csv"), "-o", &file("att.csv"), "--no-mag"]
            .map(String::from)
            .to_vec(),
        "ins (forward filter)" => ins,
        _ => {
            ins.extend(["--smooth", "--config", s(file_store)].map(String::from));
            ins
        }
    }
}

/// Peak resident set of `sextant args`, kB, which must succeed.
// The child is reaped by `wait4` (which gives its rusage), not by `Child::wait`.
#[allow(clippy::zombie_processes)]
fn peak_kb(args: &[&str]) -> i64 {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sextant"));
    command
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    // SAFETY: `prctl` is async-signal-safe and touches only the calling (child) process.
    unsafe {
        command.pre_exec(|| {
            if libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0) == 0 {
                Ok(())
            } else {
                Err(std::io::Error::last_os_error())
            }
        });
    }
    let child = command.spawn().expect("the sextant binary runs");
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: `rusage` is plain data, valid when zeroed; `wait4` writes it and the status of
    // our own child, which nothing else waits for (`child` is dropped without waiting).
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4 on sextant {args:?}");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "sextant {args:?} failed (status {status})"
    );
    usage.ru_maxrss // kB on Linux
}

#[test]
fn streaming_commands_do_not_grow_with_the_log() {
    let dir = common::scratch("memory", "growth");
    let file_store = dir.join("file.toml");
    std::fs::write(&file_store, "smoother_store = \"file\"\n").unwrap();
    let mut sims = Vec::new();
    for cruise_s in [120.0, 1920.0] {
        let d = dir.join(format!("d{cruise_s}"));
        std::fs::create_dir_all(&d).unwrap();
        let sim = common::simulate_into(&d, &scenario(cruise_s));
        let rows = std::fs::read_to_string(sim.join("imu.csv"))
            .unwrap()
            .lines()
            .count()
            - 1;
        sims.push((sim, rows));
    }
    let runs = [
        "ahrs (real time)",
        "ins (forward filter)",
        "ins --smooth (file store)",
    ];
    let mut failures = Vec::new();
    for name in runs {
        let peaks: Vec<i64> = sims
            .iter()
            .map(|(sim, _)| {
                let a = command(name, sim, &file_store);
                let a: Vec<&str> = a.iter().map(String::as_str).collect();
                // The two runs side by side: the peak of one process does not depend on the other.
                std::thread::scope(|scope| {
                    let one = scope.spawn(|| peak_kb(&a));
                    let two = peak_kb(&a);
                    one.join().expect("the first run is measured").min(two)
                })
            })
            .collect();
        let samples = (sims[1].1 - sims[0].1) as f64;
        let per_sample = (peaks[1] - peaks[0]) as f64 * 1024.0 / samples;
        eprintln!(
            "{name}: {} kB at {} samples, {} kB at {} samples: {per_sample:.1} B per sample",
            peaks[0], sims[0].1, peaks[1], sims[1].1
        );
        if per_sample >= MAX_GROWTH_B_PER_SAMPLE {
            failures.push(format!("{name}: {per_sample:.1} B per sample"));
        }
    }
    assert!(
        failures.is_empty(),
        "growth at or above {MAX_GROWTH_B_PER_SAMPLE} B per sample: {failures:?}"
    );
}
