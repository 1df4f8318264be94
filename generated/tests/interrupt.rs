//! The `walker` binary interrupted during a long run (Ctrl-C's SIGINT, a cluster's SIGTERM):
//! it says where the run was and how many of its points are kept where, and ends by the signal
//! (as a program without the report does); the points file holds whole lines the run wrote. A
//! command without a report ends by the signal, and one started with the signal ignored ignores
//! it.
#![cfg(unix)]

use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Lines in `path` (0 if it does not exist yet).
fn lines(path: &Path) -> usize {
    std::fs::read(path).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
}

/// Runs `walker ARGS`, sends `signal` (a `kill` option) once `points` holds two lines (the run
/// is under way), and returns the signal that ended it and its stderr.
fn interrupted(args: &[&str], points: &Path, signal: &str) -> (Option<i32>, String) {
    let child = Command::new(env!("CARGO_BIN_EXE_walker"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the walker binary runs");
    let t0 = Instant::now();
    while lines(points) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(120), "no point in 120 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let out = child.wait_with_output().expect("walker ends");
    (
        out.status.signal(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh folder for one test's output.
fn out_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("walker-interrupt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The number in ": N points finished in this run" of the report.
fn reported_points(stderr: &str) -> usize {
    let after = stderr.split("jsonl: ").nth(1).expect("a count");
    after.split(' ').next().unwrap().parse().expect("a number")
}

#[test]
fn an_interrupted_atlas_says_what_it_kept_and_where() {
    let dir = out_dir("atlas");
    let points = dir.join("crossed_frames_atlas_r_eta_phi.points.jsonl");
    let d = dir.to_str().unwrap();
    // 72,000 points: minutes of work, interrupted after the first.
    let args = [
        "atlas",
        "crossed_frames",
        "--param",
        "r=0.05:0.6:60",
        "--param",
        "eta=0:0.5:60",
        "--param",
        "phi=0.2:0.4:20",
        "--out",
        d,
    ];
    let (signal, stderr) = interrupted(&args, &points, "-INT");
    assert_eq!(signal, Some(2), "stderr: {stderr}");
    assert!(
        stderr.starts_with("walker: interrupted (SIGINT) in atlas at "),
        "{stderr}"
    );
    assert!(stderr.contains("/72000 points."), "{stderr}");
    assert!(
        stderr.contains(&format!("Kept in {}: ", points.display())),
        "{stderr}"
    );
    assert!(
        stderr.contains(
            "points finished in this run (besides any it read back); the same command again \
             continues from them."
        ),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // Each point counted was appended before it was counted; more may follow until the end.
    let (said, kept) = (reported_points(&stderr), lines(&points));
    assert!(
        said >= 1 && said <= kept,
        "said {said}, the file has {kept}"
    );
    // Every line but possibly a last one cut short by the exit is a whole JSON record.
    let text = std::fs::read_to_string(&points).unwrap();
    let whole = text
        .split_terminator('\n')
        .filter(|l| l.ends_with('}'))
        .count();
    assert!(whole + 1 >= kept, "{whole} whole lines of {kept}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_terminated_sweep_says_so_and_ends_by_sigterm() {
    let dir = out_dir("sweep");
    let points = dir.join("crossed_frames_r.points.jsonl");
    let d = dir.to_str().unwrap();
    let args = [
        "sweep",
        "crossed_frames",
        "--param",
        "r",
        "--from",
        "0.05",
        "--to",
        "0.6",
        "--steps",
        "100000",
        "--out",
        d,
    ];
    let (signal, stderr) = interrupted(&args, &points, "-TERM");
    assert_eq!(signal, Some(15), "stderr: {stderr}");
    assert!(
        stderr.starts_with("walker: interrupted (SIGTERM) in sweep at "),
        "{stderr}"
    );
    assert!(
        stderr.contains("the same command again continues"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `walker simulate` (a run with no points file) started through `sh` with `trap` (`""`: the
/// signal ignored, as a shell's background job starts), SIGINT sent once it runs: the signal
/// that ended it, if it ended within 0.5 s (it is then killed), and its stderr.
fn simulate_interrupted(trap: &str) -> (Option<i32>, String) {
    let walker = env!("CARGO_BIN_EXE_walker");
    let script = format!("{trap} exec \"{walker}\" simulate compass_gait --steps 1000000 --quiet");
    let mut child = Command::new("sh")
        .args(["-c", &script])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    // Past the exec and the start of the run (the signal would end sh just as well).
    std::thread::sleep(Duration::from_millis(300));
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let t0 = Instant::now();
    let ended = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if t0.elapsed() > Duration::from_millis(500) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    if ended.is_none() {
        child.kill().unwrap();
    }
    let status = ended.unwrap_or_else(|| child.wait().unwrap());
    let mut stderr = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    (ended.and(status.signal()), stderr)
}

#[test]
fn a_command_that_keeps_nothing_ends_by_the_signal_without_a_report() {
    let (signal, stderr) = simulate_interrupted("");
    assert_eq!(signal, Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("interrupted"), "{stderr}");
}

#[test]
fn a_signal_the_process_was_started_ignoring_stays_ignored() {
    // Ended by the kill after 0.5 s, not by the SIGINT.
    let (signal, stderr) = simulate_interrupted("trap '' INT;");
    assert_eq!(signal, None, "stderr: {stderr}");
}
