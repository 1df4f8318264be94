//! The `walker` binary itself: a reader that closes the pipe early (`walker ... | head -1`) ends
//! the run quietly with exit code 0, not with a panic; a RAYON_NUM_THREADS that is no thread count
//! is a usage error before the command runs.

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn a_closed_stdout_is_not_a_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_walker"))
        .args(["derive", "crossed_frames", "--format", "json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the walker binary runs");
    // Close our end of stdout before the binary writes its output.
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert!(status.success(), "exit {status:?}, stderr: {stderr}");
}

#[test]
fn a_thread_count_that_is_no_count_is_an_error_before_the_run() {
    // (100000 threads hung the run starting them; `abc` fell back to every core unsaid.)
    for (value, says) in [
        ("abc", "is not a number of threads"),
        ("100000", "at most 1024"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_walker"))
            .args(["cycle", "compass_gait"])
            .env("RAYON_NUM_THREADS", value)
            .output()
            .expect("the walker binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{value}: {stderr}");
        assert!(stderr.contains(says), "{value}: {stderr}");
        assert!(out.stdout.is_empty(), "{value}");
    }
    // A count, and an empty value (unset, as rayon and `${VAR:-default}` read it), run.
    for value in ["1", ""] {
        let out = Command::new(env!("CARGO_BIN_EXE_walker"))
            .args(["cycle", "compass_gait", "--json"])
            .env("RAYON_NUM_THREADS", value)
            .output()
            .expect("the walker binary runs");
        assert!(
            out.status.success(),
            "{value:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
