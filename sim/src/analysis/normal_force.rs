//! The smallest normal force of the stance contact over the steps of a gait: whether the gait
//! is feasible without the ground pulling.
//!
//! The force is the generated [`Walker::stance_reaction`] (the balance of linear momentum of the
//! whole walker, derive's `reaction.rs`), evaluated at every accepted integrator point and on the
//! dense output every [`SAMPLE`] seconds of each stance, and at its pre-impact state. Between
//! samples the minimum of a smooth force is missed by at most about F'' SAMPLE^2 / 8.

use crate::hybrid::{self, Options, StepOutcome};
use crate::model::{State, Walker};

/// Sampling interval on the dense output \[s\].
pub const SAMPLE: f64 = 1e-4;

/// The smallest normal force over a run of steps.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalForceMin {
    /// The smallest normal force \[N\] (z > 0: the ground pushes).
    pub value: f64,
    /// When, from the start of the first step \[s\].
    pub t: f64,
    /// In which step (from 0).
    pub step: usize,
    /// The stance contact carrying it (a name of [`Walker::contact_names`]).
    pub contact: &'static str,
}

/// The smallest stance normal force over `steps` steps from the post-impact state `x0`;
/// `None` when a step does not end in a heel strike or the model gives no force (NaN).
pub fn min_normal_force(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<NormalForceMin> {
    let opts = Options {
        record_every: opts.record_every.min(SAMPLE),
        ..*opts
    };
    let mut best: Option<NormalForceMin> = None;
    let (mut x, mut t0) = (*x0, 0.0);
    for step in 0..steps {
        let contact = w.contact_names()[hybrid::stance_contact(w, &x)?];
        let mut low = (f64::INFINITY, 0.0);
        // The force at the accelerations of the phase whose flow produced the point.
        let mut watch = |phase: usize, t: f64, y: &State| {
            let fz = w.stance_reaction_in(phase, y.as_ref())[1];
            // A NaN force stays the minimum: the step then has no force to report.
            if fz.is_nan() || fz < low.0 {
                low = (fz, t);
            }
        };
        let StepOutcome::Strike { t, pre, post, .. } =
            hybrid::step_observed_phases(w, &x, &opts, &mut watch)
        else {
            return None;
        };
        watch(w.strike_phase(), t, &pre);
        if !low.0.is_finite() {
            return None;
        }
        if best.as_ref().is_none_or(|b| low.0 < b.value) {
            best = Some(NormalForceMin {
                value: low.0,
                t: t0 + low.1,
                step,
                contact,
            });
        }
        (x, t0) = (post, t0 + t);
    }
    best
}
