//! A run of steps seen point by point, for quantities whose extremes along a gait are reported
//! (the stance normal force, spring compressions): every accepted integrator point and the dense
//! output every [`SAMPLE`] seconds, each with the phase whose flow produced it, and each step's
//! pre-impact state in the heel strike's phase. Between samples the extreme of a smooth quantity
//! f is missed by at most about f'' SAMPLE^2 / 8.

use crate::hybrid::{self, Options, StepOutcome};
use crate::model::{State, Walker};

/// Sampling interval on the dense output \[s\].
pub const SAMPLE: f64 = 1e-4;

/// One sampled point of a run.
pub(crate) struct Sample<'a> {
    /// The step, from 0.
    pub step: usize,
    /// The state the step started from.
    pub start: &'a State,
    /// The phase whose flow produced the point (an index of [`Walker::phase_names`]).
    pub phase: usize,
    /// Time from the start of the first step \[s\].
    pub t: f64,
    /// The state.
    pub y: &'a State,
}

/// Calls `see` at every sample of `steps` steps from `x0`; `false` when a step does not end in a
/// heel strike.
pub(crate) fn sample_steps(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
    see: &mut dyn FnMut(&Sample),
) -> bool {
    let opts = Options {
        record_every: opts.record_every.min(SAMPLE),
        ..*opts
    };
    let (mut x, mut t0) = (*x0, 0.0);
    for step in 0..steps {
        let start = x;
        let mut watch = |phase: usize, t: f64, y: &State| {
            see(&Sample {
                step,
                start: &start,
                phase,
                t: t0 + t,
                y,
            })
        };
        let StepOutcome::Strike {
            t,
            pre,
            post,
            phases,
            ..
        } = hybrid::step_observed_phases(w, &x, &opts, &mut watch)
        else {
            return false;
        };
        // The pre-impact state, at the heel strike (before the step's end when the section is
        // inside the step).
        watch(
            hybrid::strike_phase(w, &phases),
            phases.strike_time().unwrap_or(t),
            &pre,
        );
        (x, t0) = (post, t0 + t);
    }
    true
}
