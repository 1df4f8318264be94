//! The `walker` binary itself: a reader that closes the pipe early (`walker ... | head -1`) ends
//! the run quietly with exit code 0, not with a panic.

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
