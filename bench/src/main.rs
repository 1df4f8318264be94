//! Benchmarks, reported as ratios against a baseline measured in the same run (never as absolute
//! timed assertions).
//!
//! - `walker-bench` (or `walker-bench kernels`): the generated code against interpreted
//!   expressions and a run-time solve, in one process.
//! - `walker-bench step`: one walker step against SciPy's DOP853 (bench/scipy), the generated
//!   flow against a hand-written one, Fig. 10's sweep at 300 points.
//! - `walker-bench chains`: the `walker derive` process on N-link chains against SymPy's
//!   LagrangesMethod on the same chains (docs/performance.md).

mod chain;
mod chains;
mod figure;
mod growth;
mod hand;
mod kernels;
mod measure;
mod model_file;
mod output;
mod rename;
mod report;
mod run;
mod scipy;
mod step;
mod step_parts;
mod sympy;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "walker-bench",
    about = "Benchmarks, as ratios against a baseline in the same run."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generated code against interpreted expressions and a run-time solve (the default).
    Kernels,
    /// `walker derive` on N-link chains against SymPy's LagrangesMethod.
    Chains(chains::ChainsArgs),
    /// One walker step against SciPy's DOP853, the generated flow against a hand-written one,
    /// and Fig. 10's 300-point sweep.
    Step(step::StepArgs),
}

/// Days since 1970-01-01 to a (year, month, day) of the proleptic Gregorian calendar.
fn civil(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// The date and time now, UTC.
fn now_utc() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    let (y, m, d) = civil(secs.div_euclid(86_400));
    let s = secs.rem_euclid(86_400);
    format!("{y}-{m:02}-{d:02} {:02}:{:02} UTC", s / 3600, s / 60 % 60)
}

/// The source tree's commit, with `+dirty` when it has changes.
fn commit() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let head = git(&["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    if dirty {
        format!("{head}+dirty")
    } else {
        head
    }
}

fn chains(a: &chains::ChainsArgs) -> Result<(), String> {
    // When and on what the run started (the tree may change while it runs).
    let (started, source) = (now_utc(), commit());
    let Some(res) = chains::measure_all(a)? else {
        return Ok(());
    };
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let header = format!(
        "Measured {started} on commit {source} ({cores} cores), walker binary {}.\n",
        res.walker.display()
    );
    let md = report::markdown(&res, &header);
    let write = |name: &str, text: &str| {
        let p = a.out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))
    };
    write("chains.md", &md)?;
    write(
        "chains.json",
        &(serde_json::to_string_pretty(&report::json(&res)).expect("JSON of plain data") + "\n"),
    )?;
    let fig = figure::write(&res, "chain_growth", &a.out)?;
    println!("{md}");
    eprintln!(
        "written: {}, {}, {}",
        a.out.join("chains.md").display(),
        a.out.join("chains.json").display(),
        fig.files
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        None | Some(Command::Kernels) => {
            kernels::run();
            ExitCode::SUCCESS
        }
        Some(Command::Step(a)) => match step::run(&a) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Some(Command::Chains(a)) => match chains(&a) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn civil_dates() {
        assert_eq!(super::civil(0), (1970, 1, 1));
        assert_eq!(super::civil(20_802), (2026, 12, 15));
        assert_eq!(super::civil(11_016), (2000, 2, 29));
    }
}
