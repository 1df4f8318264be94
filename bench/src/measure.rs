//! One model's measurement: the CPU time of the whole `walker derive FILE` process, repeated when
//! it is short (the median of the runs), and what it printed.

use crate::run::{run, Outcome};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// A measured time.
#[derive(Clone, Debug, PartialEq)]
pub enum Time {
    /// CPU time [s]: the median over the runs made.
    Done(f64),
    /// Ran past the limit [s] and was killed.
    TimedOut(f64),
    /// The process failed; its last error line.
    Failed(String),
    /// Not run, with the reason (a shorter one of the same family timed out).
    Skipped(String),
}

impl Time {
    /// The seconds, if the run finished.
    pub fn seconds(&self) -> Option<f64> {
        match self {
            Time::Done(s) => Some(*s),
            _ => None,
        }
    }

    /// The limit [s] a timed-out run hit.
    pub fn limit(&self) -> Option<f64> {
        match self {
            Time::TimedOut(l) => Some(*l),
            _ => None,
        }
    }

    /// Whether the run hit the limit or was not run because a smaller one did.
    pub fn too_slow(&self) -> bool {
        matches!(self, Time::TimedOut(_) | Time::Skipped(_))
    }
}

/// Runs shorter than this [s] are repeated, to take the median of `repeat` runs.
const REPEAT_BELOW: f64 = 2.0;

/// Runs of a few milliseconds are repeated further, until the runs add up to this much CPU
/// time [s] (or [`MOST_RUNS`] runs): the process's own start-up (about 1 ms) and the clock's
/// granularity make one or three such runs a noisy sample.
const SHORT_TOTAL: f64 = 0.5;

/// Most runs of one model.
const MOST_RUNS: usize = 60;

/// Times `walker derive FILE` (text output); returns the time and the first run's output.
pub fn derive(
    walker: &Path,
    file: &Path,
    limit: Duration,
    repeat: usize,
) -> (Time, Option<String>) {
    let mut cpus = Vec::new();
    let mut output = None;
    while cpus.len() < repeat.max(1)
        || (cpus.iter().sum::<f64>() < SHORT_TOTAL && cpus.len() < MOST_RUNS)
    {
        let mut cmd = Command::new(walker);
        cmd.arg("derive").arg(file);
        let r = match run(&mut cmd, limit) {
            Ok(r) => r,
            Err(e) => {
                return (
                    Time::Failed(format!("cannot run {}: {e}", walker.display())),
                    None,
                )
            }
        };
        match r.outcome {
            Outcome::Done => {}
            Outcome::TimedOut => return (Time::TimedOut(limit.as_secs_f64()), None),
            Outcome::Failed(why) => return (Time::Failed(why), None),
        }
        cpus.push(r.cpu);
        output.get_or_insert_with(|| String::from_utf8_lossy(&r.stdout).into_owned());
        if r.cpu >= REPEAT_BELOW {
            break;
        }
    }
    cpus.sort_by(f64::total_cmp);
    (Time::Done(cpus[cpus.len() / 2]), output)
}
