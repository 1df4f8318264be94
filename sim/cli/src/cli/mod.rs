//! The `walker` command line: argument parsing and dispatch; every subcommand is a function that
//! returns its output or a typed error, and only `main` prints and sets the exit code.
//!
//! The compiled models come in as an argument ([`Models`]): this crate does not know them, so
//! the command is compiled once; the `walker` binary (in walker-generated) passes its registry,
//! `walker_cli::cli::main(walker_generated::MODELS)`, and so can a crate generating its own.

mod atlas;
mod basin;
mod batch;
mod bifurcation;
mod bifurcation_shard;
mod cycle;
pub mod derive_cmd;
mod derive_phases;
mod error;
mod grid_common;
mod interrupt;
mod limits;
mod merge;
mod models;
mod progress;
mod reproduce;
mod simulate;
mod start;
mod surface;
mod sweep;
mod threads;
mod tolerance;

pub use error::CliError;
pub use models::{model_path, models_dir, ModelArg};

/// The compiled walkers a command can run, found by [`walker_sim::model::Walker::name`].
pub type Models<'a> = &'a [&'a dyn walker_sim::model::Walker];

use clap::{Parser, Subcommand};

/// Derive, simulate and analyse passive-dynamic walkers described by model files.
#[derive(Parser, Debug)]
#[command(name = "walker", version, about)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `walker`.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print the derived equations of a model (mass matrix, gravity, input, energy, impact map).
    Derive(derive_cmd::DeriveArgs),
    /// Simulate a number of steps and print a table per step and the outcome.
    Simulate(simulate::SimulateArgs),
    /// Find a limit cycle (fixed point of the Poincare map) and its multipliers.
    Cycle(cycle::CycleArgs),
    /// Sweep one parameter: period-1 cycles by continuation, stability, period-2 checks.
    Sweep(sweep::SweepArgs),
    /// Walk many starts (a CSV file, one post-impact state a row) for up to K steps, in parallel.
    Batch(batch::BatchArgs),
    /// The energy-loss coefficient eps over a parameter (default r; the paper's Fig. 9 has I) and
    /// nu, as a heatmap.
    Surface(surface::SurfaceArgs),
    /// The period-1 cycle over a 2-D or 3-D parameter grid: multipliers, stability, typed failures.
    Atlas(atlas::AtlasArgs),
    /// The basin of attraction of the period-1 cycle on a 2-D slice of the Poincare section.
    Basin(basin::BasinArgs),
    /// Merge the shard files of a sharded atlas, basin or bifurcation diagram into the unsharded
    /// run's files.
    Merge(merge::MergeArgs),
    /// Bifurcation diagram along one parameter: simulated steady states, the continued period-1,
    /// 2 and 4 branches, flips and folds located.
    Bifurcation(bifurcation::BifurcationArgs),
    /// Reproduce the crossed-frames paper's figures 6, 7, 9, 10, 11 and write a report.
    Reproduce(reproduce::ReproduceArgs),
}

/// Runs one command line (`args[0]` is the program name) and returns what it would print.
/// Bad arguments are a `CliError::Usage` with clap's message; nothing panics.
pub fn run<I, T>(models: Models, args: I) -> Result<String, CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).map_err(|e| CliError::Usage(e.to_string()))?;
    dispatch(models, cli.command)
}

/// Runs the command line; errors go to stderr with exit code 2 (usage) or 1 (failure).
pub fn main(models: Models) -> std::process::ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => e.exit(),
    };
    interrupt::install();
    match threads::global_pool().and_then(|()| dispatch(models, cli.command)) {
        Ok(out) => print_output(&out).unwrap_or(std::process::ExitCode::SUCCESS),
        Err(e) => {
            // A command whose output reports a failure prints it all the same.
            if let CliError::Failed { output, .. } = &e {
                // (A failure to print it is said by print_output; the run's failure follows.)
                let _ = print_output(output);
            }
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}

/// `out` on stdout; `Some(1)` when that fails. A reader that stops early (`walker ... | head`)
/// closes the pipe: that is not an error of the run (print! would panic on it).
fn print_output(out: &str) -> Option<std::process::ExitCode> {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(out.as_bytes()) {
        Ok(()) => None,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => None,
        Err(e) => {
            eprintln!("error: writing the output: {e}");
            Some(std::process::ExitCode::from(1))
        }
    }
}

fn dispatch(models: Models, command: Command) -> Result<String, CliError> {
    match command {
        Command::Derive(a) => derive_cmd::run(&a),
        Command::Simulate(a) => simulate::run(models, &a),
        Command::Cycle(a) => cycle::run(models, &a),
        Command::Sweep(a) => sweep::run(models, &a),
        Command::Batch(a) => batch::run(models, &a),
        Command::Surface(a) => surface::run(models, &a),
        Command::Atlas(a) => atlas::run(models, &a),
        Command::Basin(a) => basin::run(models, &a),
        Command::Merge(a) => merge::run(models, &a),
        Command::Reproduce(a) => reproduce::run(models, &a),
        Command::Bifurcation(a) => bifurcation::run(models, &a),
    }
}

/// ` UNIT` after a value, or nothing for a quantity without a unit.
pub(crate) fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// `v` to `digits` significant digits, in fixed notation where |v| is in [1e-3, 1e7) (exponent
/// form otherwise).
pub(crate) fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-3..7).contains(&magnitude) {
        let decimals = (digits - 1 - magnitude).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.*e}", (digits - 1) as usize)
    }
}

/// A number printed to fixed decimals without the sign of a value that rounds to zero
/// (`-0.000000` is `0.000000`: a multiplier of -1e-10 is not negative in a table of six digits).
pub(crate) fn unsigned_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

#[cfg(test)]
mod significant_tests {
    use super::significant;

    #[test]
    fn seven_significant_digits() {
        assert_eq!(significant(0.07663563150635623, 7), "0.07663563");
        assert_eq!(significant(4.3909, 7), "4.390900");
        assert_eq!(significant(1234.5678, 7), "1234.568");
        assert_eq!(significant(-2.5e-5, 3), "-2.50e-5");
        assert_eq!(significant(0.0, 7), "0");
    }
}
