//! The size of rayon's global pool, from `RAYON_NUM_THREADS`, checked before any command runs.
//!
//! Rayon reads the variable itself, but quietly: `abc` or `-3` fall back to every core without a
//! word, and `100000` starts a hundred thousand threads (the run never began: it hung spawning
//! them). Here a value that is not a count is an error naming it, 0 keeps rayon's meaning (every
//! core), and more than [`MAX_THREADS`] is refused.

use super::CliError;

/// Most threads a run may ask for: far above any node's cores (a Slurm node of 256 cores runs
/// 256), far below what stalls the machine starting them.
pub const MAX_THREADS: usize = 1024;

/// The thread count `value` (the variable's text) asks for: `Ok(0)` for every core.
pub fn parse(value: &str) -> Result<usize, CliError> {
    let n: usize = value.trim().parse().map_err(|_| {
        CliError::Usage(format!(
            "RAYON_NUM_THREADS={value:?} is not a number of threads: give a whole number from 1 to {MAX_THREADS}, or 0 (or leave it unset) for every core"
        ))
    })?;
    if n > MAX_THREADS {
        return Err(CliError::Usage(format!(
            "RAYON_NUM_THREADS={n} asks for more threads than a run takes (at most {MAX_THREADS}; this machine has {} cores)",
            std::thread::available_parallelism().map_or(1, |c| c.get())
        )));
    }
    Ok(n)
}

/// Builds rayon's global pool from `RAYON_NUM_THREADS` (unset: rayon's default, every core).
/// Called once, by the binary's `main`, before the command runs.
pub fn global_pool() -> Result<(), CliError> {
    // Empty (as `RAYON_NUM_THREADS= walker ...` or an unset shell variable exported) is unset,
    // as rayon and a shell's `${VAR:-default}` read it.
    let value = match std::env::var_os("RAYON_NUM_THREADS") {
        Some(v) if !v.to_string_lossy().trim().is_empty() => v,
        _ => return Ok(()),
    };
    let n = parse(&value.to_string_lossy())?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .map_err(|e| {
            CliError::NoResult(format!(
                "the thread pool of {n} threads could not be built: {e}"
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_every_core_and_bad_values() {
        assert_eq!(parse("4").unwrap(), 4);
        assert_eq!(parse(" 2 ").unwrap(), 2);
        assert_eq!(parse("0").unwrap(), 0);
        assert_eq!(parse("1024").unwrap(), 1024);
        for bad in ["abc", "-3", "2.5"] {
            let e = parse(bad).unwrap_err().to_string();
            assert!(e.contains("is not a number of threads"), "{bad}: {e}");
        }
        let e = parse("100000").unwrap_err().to_string();
        assert!(e.contains("at most 1024"), "{e}");
    }
}
