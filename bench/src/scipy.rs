//! The SciPy baseline of `walker-bench step` as a running script that times one round when asked
//! (`bench/scipy/crossed_frames_step.py`), so that its rounds and ours alternate every tenth of a
//! second and each ratio is taken from two rounds next to each other.
//!
//! Why rounds rather than whole runs: this machine's speed drifts over seconds (other tenants,
//! its clock), by 20 to 30 % for the same binary. With SciPy's whole run (a new process, a second
//! of rounds) followed by ours, a pair could see the machine in two states, and the pairs' ratios
//! of one run spread from 177x to 359x. Rounds of 0.1 s, SciPy's then ours, see the same state.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// The script, started and past its first line (the version, evaluation counts and strikes).
pub(crate) struct Scipy {
    child: Child,
    ask: ChildStdin,
    answers: BufReader<ChildStdout>,
    /// The script's first line: {"scipy": version, "runs": [{"rtol", "nfev", "t_strike", "pre"}]}.
    pub(crate) header: serde_json::Value,
}

impl Scipy {
    /// Starts `python script input` and reads its first line; why not, where it cannot.
    pub(crate) fn start(python: &str, input: &serde_json::Value) -> Result<Self, String> {
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scipy/crossed_frames_step.py");
        let mut child = Command::new(python)
            .arg(script)
            .arg(input.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot run {python}: {e}"))?;
        let (Some(ask), Some(out)) = (child.stdin.take(), child.stdout.take()) else {
            return Err("the SciPy script's pipes could not be opened".into());
        };
        let mut s = Scipy {
            child,
            ask,
            answers: BufReader::new(out),
            header: serde_json::Value::Null,
        };
        s.header = s.read_line()?;
        if let Some(e) = s.header.get("error").and_then(|e| e.as_str()) {
            return Err(format!("the SciPy script: {e}"));
        }
        Ok(s)
    }

    /// CPU seconds per step of SciPy's run `k` (the header's `runs[k]`), timed for at least
    /// `seconds`.
    pub(crate) fn round(&mut self, k: usize, seconds: f64) -> Result<f64, String> {
        let ask = serde_json::json!({ "run": k, "seconds": seconds });
        writeln!(self.ask, "{ask}")
            .and_then(|()| self.ask.flush())
            .map_err(|e| format!("the SciPy script stopped reading: {e}"))?;
        let v = self.read_line()?;
        v["cpu_s"]
            .as_f64()
            .filter(|c| c.is_finite() && *c > 0.0)
            .ok_or_else(|| format!("the SciPy script's round: {v}"))
    }

    /// One JSON line of the script's; at its end, the last line of what it wrote to stderr.
    fn read_line(&mut self) -> Result<serde_json::Value, String> {
        let mut line = String::new();
        let n = self
            .answers
            .read_line(&mut line)
            .map_err(|e| format!("reading the SciPy script: {e}"))?;
        if n == 0 {
            let mut err = String::new();
            if let Some(mut e) = self.child.stderr.take() {
                let _ = std::io::Read::read_to_string(&mut e, &mut err);
            }
            let last = err.lines().last().unwrap_or("it printed nothing");
            return Err(format!("the SciPy script ended: {last}"));
        }
        serde_json::from_str(&line).map_err(|e| format!("the SciPy script's output: {e}: {line}"))
    }
}

impl Drop for Scipy {
    /// The script is ended (it only waits for its next line) and waited for, not left behind.
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
