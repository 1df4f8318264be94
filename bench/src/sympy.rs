//! The SymPy baseline: bench/sympy/chain_lagrange.py, run per chain length when python3 with
//! sympy is present (the project never requires it).

use crate::run::{run, Outcome};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// The script, in the source tree.
pub fn script() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/sympy/chain_lagrange.py"
    ))
}

/// SymPy's version, if `python` can import it.
pub fn version(python: &str) -> Option<String> {
    let out = Command::new(python)
        .args(["-c", "import sympy; print(sympy.__version__)"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// SymPy's result for one chain.
#[derive(Clone, Debug, PartialEq)]
pub enum Baseline {
    /// CPU time of the derivation [s] (SymPy's import excluded), characters of str(M) +
    /// str(forcing), their count_ops, and whether our printed equations matched (when compared).
    Done {
        cpu: f64,
        bytes: usize,
        ops: usize,
        agrees: Option<bool>,
    },
    /// The script ran past the limit [s].
    TimedOut(f64),
    /// Not run, with the reason.
    Skipped(String),
    /// The script failed.
    Failed(String),
}

/// Runs the script for an `n`-link chain; `compare`: our text output to hold against SymPy's
/// mass matrix and forcing.
pub fn chain(python: &str, n: usize, limit: Duration, compare: Option<&Path>) -> Baseline {
    let mut cmd = Command::new(python);
    cmd.arg(script()).arg(n.to_string());
    if let Some(file) = compare {
        cmd.arg("--compare").arg(file);
    }
    let r = match run(&mut cmd, limit) {
        Ok(r) => r,
        Err(e) => return Baseline::Failed(format!("cannot run {python}: {e}")),
    };
    match r.outcome {
        Outcome::TimedOut => return Baseline::TimedOut(limit.as_secs_f64()),
        Outcome::Failed(why) => return Baseline::Failed(why),
        Outcome::Done => {}
    }
    let text = String::from_utf8_lossy(&r.stdout);
    let row: Option<serde_json::Value> = text.lines().find_map(|l| serde_json::from_str(l).ok());
    let field = |k: &str| row.as_ref().and_then(|v| v.get(k)).cloned();
    match (
        field("cpu_s").and_then(|v| v.as_f64()),
        field("bytes").and_then(|v| v.as_u64()),
        field("ops").and_then(|v| v.as_u64()),
    ) {
        (Some(cpu), Some(bytes), Some(ops)) => Baseline::Done {
            cpu,
            bytes: bytes as usize,
            ops: ops as usize,
            agrees: field("agrees").and_then(|v| v.as_bool()),
        },
        _ => Baseline::Failed(format!("unexpected output: {}", text.trim())),
    }
}
