//! Running the `walker` command in-process over the workspace's models, as the CLI tests do.

use serde_json::Value;
use walker_cli::cli::{run, CliError};

/// `walker ARGS...` over `walker_generated::MODELS`: what it would print, or its error.
pub fn walker(args: &[&str]) -> Result<String, CliError> {
    run(
        walker_generated::MODELS,
        std::iter::once("walker").chain(args.iter().copied()),
    )
}

/// A command's `--json` output, parsed (a test failure naming the text if it is not JSON).
pub fn json(out: &str) -> Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

/// crossed_frames' state names, in state order.
pub const NAMES: [&str; 4] = ["theta1", "theta2", "theta1_dot", "theta2_dot"];

/// The period-1 cycle's section as `walker cycle crossed_frames --json` prints it.
pub fn cycle_section() -> [f64; 4] {
    let v = json(&walker(&["cycle", "crossed_frames", "--json"]).unwrap());
    NAMES.map(|n| v["section"][n].as_f64().expect(n))
}
