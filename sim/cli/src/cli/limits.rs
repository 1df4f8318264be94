//! Upper bounds on the counts a command line gives (steps, periods, grid points), each checked
//! before a run starts: a count past them is a usage error saying why, not a run that never
//! ends or that asks for more memory than the machine has. (Without them `--keep 2^64 - 1`
//! wrapped `--transient + --keep` to a small number and a diagram came out empty.)

use super::CliError;

/// Most steps a start of `walker batch` takes (a billion steps take about an hour of one core for
/// the crossed frames, 275,000 steps a second on the 2-core test machine of 2026-12-25, and some
/// eight hours for the compass gait, 36,000 a second).
pub const MAX_BATCH_STEPS: usize = 1_000_000_000;
/// Most steps a start of `walker basin` may take to reach the cycle.
pub const MAX_BASIN_STEPS: usize = 1_000_000;
/// Most steps at each value of a `walker bifurcation` diagram, transient and kept together (the
/// kept ones are held in memory, as `walker simulate` holds its steps).
pub const MAX_DIAGRAM_STEPS: usize = 1_000_000;
/// Largest k of a period-k cycle `walker cycle` solves for (Newton on P^k: each iteration
/// takes k steps for each of the 2n + 1 columns of its differences).
pub const MAX_PERIOD: usize = 1000;

/// `Ok` when `count` (the value of `flag`) is at most `max`; otherwise a usage error that gives
/// the bound and `why`.
pub fn at_most(flag: &str, count: usize, max: usize, why: &str) -> Result<(), CliError> {
    if count <= max {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "{flag} {count} is more than this command takes (at most {max}: {why})"
        )))
    }
}

/// `Ok` when `steps`, the most steps a start may take (`--steps` of `walker batch` and
/// `walker basin`), is at least 1 and at most `max`; otherwise a usage error saying why.
pub fn steps_per_start(steps: usize, max: usize, why: &str) -> Result<(), CliError> {
    if steps == 0 {
        return Err(CliError::Usage(
            "--steps 0 takes no step: give the most steps a start may take (at least 1)".into(),
        ));
    }
    at_most("--steps", steps, max, why)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_past_its_bound_is_a_usage_error_naming_both() {
        assert!(at_most("--steps", 10, 10, "").is_ok());
        let e = at_most("--steps", 11, 10, "why").unwrap_err().to_string();
        assert!(
            e.contains("--steps 11") && e.contains("at most 10: why"),
            "{e}"
        );
    }
}
