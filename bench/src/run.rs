//! Runs a child process with a time limit and measures the CPU time it used.
//!
//! CPU time (user + system) is what the targets are stated in, and unlike wall time it
//! hardly changes when other people's builds share the two cores. It is read as the growth of
//! `getrusage(RUSAGE_CHILDREN)` across one child's lifetime: the kernel adds a child's times
//! there when it is waited for, and we run one child at a time. `getrusage` is declared here
//! rather than taken from the `libc` crate (one C function, one struct layout: 64-bit Linux);
//! elsewhere the wall time stands in, and the report says so.
//!
//! The time limit is on CPU time too (read from `/proc/PID/stat` while the child runs), so a
//! loaded machine does not turn a slow run into a "timed out" one; wall time past
//! [`WALL_FACTOR`] times the limit also stops it.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The process exited with status 0.
    Done,
    /// It exited with a failure; the last line of its standard error says why.
    Failed(String),
    /// It ran past the time limit and was killed.
    TimedOut,
}

/// One measured run.
#[derive(Clone, Debug)]
pub struct Run {
    pub outcome: Outcome,
    /// CPU time, user + system [s] (the wall time where CPU time cannot be read; see
    /// [`cpu_time_available`]).
    pub cpu: f64,
    /// Everything the process wrote to its standard output.
    pub stdout: Vec<u8>,
}

/// Whether [`Run::cpu`] is CPU time on this platform (else it is wall time).
pub fn cpu_time_available() -> bool {
    children_cpu().is_some()
}

/// CPU time (user + system) this process has used so far [s], `None` where it cannot be read.
pub fn self_cpu() -> Option<f64> {
    rusage_cpu(RUSAGE_SELF)
}

fn children_cpu() -> Option<f64> {
    rusage_cpu(RUSAGE_CHILDREN)
}

const RUSAGE_SELF: i32 = 0;
const RUSAGE_CHILDREN: i32 = -1;

#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
fn rusage_cpu(who: i32) -> Option<f64> {
    /// `struct timeval` on 64-bit Linux.
    #[repr(C)]
    struct Timeval {
        sec: i64,
        usec: i64,
    }
    /// `struct rusage` on 64-bit Linux: two timevals and fourteen longs.
    #[repr(C)]
    struct Rusage {
        utime: Timeval,
        stime: Timeval,
        rest: [i64; 14],
    }
    extern "C" {
        fn getrusage(who: i32, usage: *mut Rusage) -> i32;
    }
    let mut u = Rusage {
        utime: Timeval { sec: 0, usec: 0 },
        stime: Timeval { sec: 0, usec: 0 },
        rest: [0; 14],
    };
    // SAFETY: `u` is a valid, writable `struct rusage` of the platform's layout, and `who` is
    // RUSAGE_SELF or RUSAGE_CHILDREN; getrusage writes only into `u`.
    let rc = unsafe { getrusage(who, &mut u) };
    let secs = |t: &Timeval| t.sec as f64 + t.usec as f64 * 1e-6;
    (rc == 0).then(|| secs(&u.utime) + secs(&u.stime))
}

#[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
fn rusage_cpu(_who: i32) -> Option<f64> {
    None
}

/// A run is also stopped when its wall time exceeds this many times the limit.
pub const WALL_FACTOR: f64 = 5.0;

/// CPU time [s] a running process has used so far: fields 14 and 15 (utime, stime) of
/// `/proc/PID/stat`, in clock ticks of 1/100 s (Linux's USER_HZ). `None` off Linux.
fn running_cpu(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the parenthesised command name start at field 3.
    let after = stat.get(stat.rfind(')')? + 1..)?;
    let f: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| f.get(i - 3)?.parse::<f64>().ok();
    Some((ticks(14)? + ticks(15)?) / 100.0)
}

/// Reads a pipe to its end on a thread, so a child writing a lot never blocks on it.
fn drain<R: Read + Send + 'static>(pipe: Option<R>) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut buf);
        }
        buf
    })
}

/// Runs `cmd` to its end or until it has used `limit` of CPU time (then kills it).
pub fn run(cmd: &mut Command, limit: Duration) -> std::io::Result<Run> {
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let cpu0 = children_cpu();
    let t0 = Instant::now();
    let mut child = cmd.spawn()?;
    let out = drain(child.stdout.take());
    let err = drain(child.stderr.take());
    let status = loop {
        if let Some(s) = child.try_wait()? {
            break Some(s);
        }
        let wall = t0.elapsed();
        let over = wall.as_secs_f64() > WALL_FACTOR * limit.as_secs_f64()
            || match running_cpu(child.id()) {
                Some(cpu) => cpu > limit.as_secs_f64(),
                None => wall > limit,
            };
        if over {
            child.kill()?;
            child.wait()?;
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let cpu = match (cpu0, children_cpu()) {
        (Some(a), Some(b)) => b - a,
        _ => t0.elapsed().as_secs_f64(),
    };
    let stdout = out.join().unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    let outcome = match status {
        None => Outcome::TimedOut,
        Some(s) if s.success() => Outcome::Done,
        Some(s) => {
            let text = String::from_utf8_lossy(&stderr);
            let last = text.lines().rev().find(|l| !l.trim().is_empty());
            Outcome::Failed(format!("{s}: {}", last.unwrap_or("no message")))
        }
    };
    Ok(Run {
        outcome,
        cpu,
        stdout,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_past_its_limit_is_killed_and_reported() {
        let r = run(
            Command::new("sh").args(["-c", "exec sleep 30"]),
            Duration::from_millis(100),
        )
        .unwrap();
        assert_eq!(r.outcome, Outcome::TimedOut);
    }

    #[test]
    fn a_busy_run_past_its_cpu_limit_is_killed() {
        let r = run(
            Command::new("sh").args(["-c", "while :; do :; done"]),
            Duration::from_millis(200),
        )
        .unwrap();
        assert_eq!(r.outcome, Outcome::TimedOut);
        assert!(r.cpu > 0.0);
    }

    #[test]
    fn output_and_failure_are_kept() {
        let r = run(
            Command::new("sh").args(["-c", "echo hello; echo oops >&2; exit 3"]),
            Duration::from_secs(20),
        )
        .unwrap();
        assert_eq!(r.stdout, b"hello\n");
        assert!(matches!(r.outcome, Outcome::Failed(ref m) if m.contains("oops")));
    }
}
