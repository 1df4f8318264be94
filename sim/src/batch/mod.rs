//! Many starts at once: each post-impact start walks for up to K steps, the starts in parallel.
//!
//! Basins of attraction and Monte-Carlo runs need thousands of independent walks, not one long
//! one. Each start runs the same loop over [`hybrid::step`] that [`hybrid::simulate`] runs (so a
//! start gives bit for bit the outcome and final state it gives alone), without recording steps:
//! the loop allocates nothing per step, so a start's memory does not grow with K. The starts are
//! spread over rayon's pool (the global one, sized by `RAYON_NUM_THREADS`, or one of a given size
//! with [`run_with_threads`]); results come back in input order whatever the scheduling.
//!
//! The library prints nothing: progress goes to a [`Progress`], and the caller decides what to
//! show.
//! Reading starts from a CSV file is in [`starts`]; a batch that keeps each finished start in a
//! points file, to resume after an interruption, is in [`kept`].

pub mod kept;
pub mod starts;

use crate::hybrid::{self, Options, Outcome, StepOutcome};
use crate::model::{State, Walker};
use crate::progress::Progress;
use rayon::prelude::*;

/// How one start ended.
#[derive(Clone, Debug, PartialEq)]
pub struct StartResult {
    /// [`Outcome::Walking`] if all K steps were taken, else how the walk ended.
    pub outcome: Outcome,
    /// Steps completed (heel strikes), at most K.
    pub steps: usize,
    /// The last post-impact state: after the last completed step, or the start itself if none.
    pub last: State,
}

/// Walks one start for up to `steps` steps; `on_step` is called after each heel strike.
/// Allocates nothing unless the walk ends in an outcome that names something (a contact, a
/// failure reason).
pub fn walk(
    w: &dyn Walker,
    start: &State,
    steps: usize,
    opts: &Options,
    on_step: &mut impl FnMut(),
) -> StartResult {
    walk_until(w, start, steps, opts, on_step, |_| false).0
}

/// [`walk`] that also stops (still [`Outcome::Walking`]) at the first post-impact state, the
/// start included, for which `stop` holds; the flag says whether it did. A basin of attraction
/// stops a start once it is at the cycle.
pub fn walk_until(
    w: &dyn Walker,
    start: &State,
    steps: usize,
    opts: &Options,
    on_step: &mut impl FnMut(),
    stop: impl Fn(&State) -> bool,
) -> (StartResult, bool) {
    let mut x = *start;
    for k in 0..steps {
        if stop(&x) {
            let r = StartResult {
                outcome: Outcome::Walking,
                steps: k,
                last: x,
            };
            return (r, true);
        }
        let out = hybrid::step(w, &x, opts);
        if let StepOutcome::Strike { post, .. } = out {
            x = post;
            on_step();
            continue;
        }
        let outcome = Outcome::of_step(w, k, &out).unwrap_or(Outcome::Walking);
        let r = StartResult {
            outcome,
            steps: k,
            last: x,
        };
        return (r, false);
    }
    let stopped = stop(&x);
    let r = StartResult {
        outcome: Outcome::Walking,
        steps,
        last: x,
    };
    (r, stopped)
}

/// Walks every start for up to `steps` steps in parallel on the current rayon pool; the results
/// are in the order of `starts`. `progress` counts the step budget (starts x `steps`), stage
/// "batch": one per heel strike, and a start that ends early adds the steps it did not walk.
pub fn run(
    w: &dyn Walker,
    starts: &[State],
    steps: usize,
    opts: &Options,
    progress: &dyn Progress,
) -> Vec<StartResult> {
    progress.start("batch", (steps as u64).saturating_mul(starts.len() as u64));
    let r = starts
        .par_iter()
        .map(|x0| {
            let r = walk(w, x0, steps, opts, &mut || progress.advance(1));
            progress.advance((steps - r.steps) as u64);
            r
        })
        .collect();
    progress.finish();
    r
}

/// [`run`] on a pool of its own with `threads` threads (0: rayon's default size), whatever the
/// global pool; fails only if the pool cannot be built.
pub fn run_with_threads(
    threads: usize,
    w: &dyn Walker,
    starts: &[State],
    steps: usize,
    opts: &Options,
    progress: &dyn Progress,
) -> Result<Vec<StartResult>, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    Ok(pool.install(|| run(w, starts, steps, opts, progress)))
}

/// Total steps over all results.
pub fn total_steps(results: &[StartResult]) -> usize {
    results.iter().map(|r| r.steps).sum()
}
