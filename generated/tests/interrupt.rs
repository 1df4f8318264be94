//! The `walker` binary interrupted during a long run (Ctrl-C's SIGINT, a cluster's SIGTERM):
//! it says where the run was and where its finished points are kept, and exits with 128 + the
//! signal's number; the points file holds whole lines the run wrote.
#![cfg(unix)]

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Lines in `path` (0 if it does not exist yet).
fn lines(path: &Path) -> usize {
    std::fs::read(path).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
}

/// Runs `walker ARGS`, sends `signal` (a `kill` option) once `points` holds two lines (a point
/// after the file's header: the run is under way), and returns the exit code and stderr.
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
        out.status.code(),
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

/// The number in "(at least N lines)" of the report.
fn reported_lines(stderr: &str) -> usize {
    let after = stderr.split("(at least ").nth(1).expect("a line count");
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
    let (code, stderr) = interrupted(&args, &points, "-INT");
    assert_eq!(code, Some(130), "stderr: {stderr}");
    assert!(
        stderr.starts_with("walker: interrupted (SIGINT) in atlas at "),
        "{stderr}"
    );
    assert!(stderr.contains("/72000 points."), "{stderr}");
    assert!(
        stderr.contains(&format!("kept in {} (at least", points.display())),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let (said, kept) = (reported_lines(&stderr), lines(&points));
    assert!(
        said >= 2 && said <= kept,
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
fn a_terminated_sweep_says_so_with_sigterm_s_exit_code() {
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
    let (code, stderr) = interrupted(&args, &points, "-TERM");
    assert_eq!(code, Some(143), "stderr: {stderr}");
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
