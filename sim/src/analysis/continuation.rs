//! A cycle at new parameter values, continued from the model's own values.
//!
//! A multi-start search looks for a walking run at the target parameters; past a period doubling
//! (the compass gait above gamma = 0.07) no run settles and the search finds nothing, although the
//! period-1 cycle still exists: it is unstable, and Newton finds an unstable fixed point as well
//! as a stable one when it starts close. So the cycle is first found where the model file says
//! the walker walks (its [cycle] guess, or the posture search at its own parameter values), and
//! then followed along the straight line from those values to the target, every base parameter
//! that differs moving together: p(s) = p_model + s (p_target - p_model), s from 0 to 1, Newton
//! at each s from the previous fixed point. The step in s starts at `first_step`, doubles after
//! a success and halves after a failure, down to `min_step`.

use super::{find_cycle, posture_start, search_cycle, CycleError, CycleOptions, CycleResult};
use crate::model::{State, Walker};
use crate::progress::{NoProgress, Progress};

/// The stage name and resolution of the continuation's progress: s in thousandths.
const STAGE: &str = "continuation from the model file's values";
const PER_MILLE: u64 = 1000;

/// Settings of the continuation in s in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// First step in s.
    pub first_step: f64,
    /// Smallest step in s before giving up.
    pub min_step: f64,
    /// Largest step in s.
    pub max_step: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            first_step: 0.25,
            min_step: 1.0 / 1024.0,
            max_step: 0.5,
        }
    }
}

/// The base parameters whose values differ between `from` and `to`: (name, from, to).
fn differing(from: &dyn Walker, to: &dyn Walker) -> Vec<(&'static str, f64, f64)> {
    from.parameters()
        .iter()
        .filter(|p| p.derived.is_empty())
        .filter_map(|p| {
            let (a, b) = (from.get(p.name)?, to.get(p.name)?);
            (a != b).then_some((p.name, a, b))
        })
        .collect()
}

/// The model at s on the line from `from` to `to` (s = 1 gives `to`'s values exactly).
fn at(
    to: &dyn Walker,
    diff: &[(&'static str, f64, f64)],
    s: f64,
) -> Result<Box<dyn Walker>, CycleError> {
    let mut w = to.boxed();
    if s < 1.0 {
        // All at once: a point of the line is checked with all its values in.
        let settings: Vec<(&str, f64)> = diff
            .iter()
            .map(|&(name, a, b)| (name, a + s * (b - a)))
            .collect();
        w.set_all(&settings).map_err(|e| CycleError::Continuation {
            fraction: s,
            reason: e.to_string(),
        })?;
    }
    Ok(w)
}

/// A cycle of the model at its own parameter values (`from`): from its guess, else the posture
/// search.
pub fn cycle_at_model_values(
    from: &dyn Walker,
    opts: &CycleOptions,
) -> Result<CycleResult, CycleError> {
    if let Some(g) = from.guess().and_then(State::from_slice) {
        if let Ok(c) = search_cycle(from, &g, opts) {
            return Ok(c);
        }
    }
    let x = posture_start(from, &opts.sim)?;
    search_cycle(from, &x, opts)
}

/// The cycle of `to`, continued from the cycle `start` of `from` (the same model at other
/// parameter values). On failure the error says how far along the line it got. `progress` hears
/// how far along the line the last fixed point is (s in thousandths): near a stiff end of the line
/// (a frame's inertia going to 0) one Newton solve can take seconds.
pub fn continue_cycle(
    from: &dyn Walker,
    start: &CycleResult,
    to: &dyn Walker,
    opts: &CycleOptions,
    c: &ContinuationOptions,
    progress: &dyn Progress,
) -> Result<CycleResult, CycleError> {
    let diff = differing(from, to);
    if diff.is_empty() {
        return find_cycle(to, &start.section, opts);
    }
    let (mut s, mut ds, mut x) = (0.0_f64, c.first_step.min(c.max_step), start.section);
    loop {
        progress.at(STAGE, (s * PER_MILLE as f64) as u64, PER_MILLE);
        let s1 = (s + ds).min(1.0);
        let w = at(to, &diff, s1)?;
        match find_cycle(&*w, &x, opts) {
            Ok(cyc) if s1 >= 1.0 => return Ok(cyc),
            Ok(cyc) => {
                (s, x) = (s1, cyc.section);
                ds = (2.0 * ds).min(c.max_step);
            }
            Err(e) => {
                ds *= 0.5;
                if ds < c.min_step {
                    return Err(CycleError::Continuation {
                        fraction: s,
                        reason: e.to_string(),
                    });
                }
            }
        }
    }
}

/// The cycle of `to` by continuation from the model's own values `from`: see the module doc.
pub fn cycle_by_continuation(
    from: &dyn Walker,
    to: &dyn Walker,
    opts: &CycleOptions,
) -> Result<CycleResult, CycleError> {
    cycle_by_continuation_reporting(from, to, opts, &NoProgress)
}

/// [`cycle_by_continuation`], telling `progress` how far along the line it is.
pub fn cycle_by_continuation_reporting(
    from: &dyn Walker,
    to: &dyn Walker,
    opts: &CycleOptions,
    progress: &dyn Progress,
) -> Result<CycleResult, CycleError> {
    progress.at(STAGE, 0, PER_MILLE);
    let start = cycle_at_model_values(from, opts)?;
    continue_cycle(
        from,
        &start,
        to,
        opts,
        &ContinuationOptions::default(),
        progress,
    )
}
