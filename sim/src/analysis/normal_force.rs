//! The smallest normal force of the stance contact over the steps of a gait: whether the gait
//! is feasible without the ground pulling.
//!
//! The force is the generated [`Walker::stance_reaction`] (the balance of linear momentum of the
//! whole walker, derive's `reaction.rs`), evaluated at the samples of [`super::sampled`] (every
//! accepted integrator point, the dense output every [`SAMPLE`] seconds of each stance, and each
//! pre-impact state). A walker with no contact pinned at the origin (spring legs on ground
//! anchors, telescopic spokes) has no one stance contact: the same balance is then the ground's
//! total force on it, reported as [`TOTAL`] (its feet's forces one by one are
//! [`super::spoke_forces`]' for telescopic spokes). A model whose phases pin contacts
//! ([`Walker::pins_contacts`]) reports each pinned contact's force from its phase's solve
//! ([`Walker::pin_forces`]), and none in a phase that pins nothing (flight).

use super::sampled::sample_steps;
pub use super::sampled::SAMPLE;
use crate::hybrid::{self, Options};
use crate::model::{State, Walker};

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

/// The name [`NormalForceMin::contact`] gives the ground's total normal force on a walker with
/// no contact at the origin.
pub const TOTAL: &str = "all ground contacts";

/// The smallest stance normal force over `steps` steps from the post-impact state `x0` (the
/// total where no contact is at the origin); `None` when a step does not end in a heel strike or
/// the model gives no force (NaN).
pub fn min_normal_force(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<NormalForceMin> {
    let mut best: Option<NormalForceMin> = None;
    // The stance contact of the step being sampled (None: a step without one).
    let mut contact: Option<(usize, Option<&'static str>)> = None;
    let mut no_force = false;
    let pins = w.pins_contacts();
    let n = w.contact_names().len().min(crate::model::MAX_CONTACTS);
    let done = sample_steps(w, x0, steps, opts, &mut |s| {
        if pins {
            // Each contact the phase pins, from its solve; a phase that pins none (flight)
            // has no ground force.
            let mut f = [[f64::NAN; 2]; crate::model::MAX_CONTACTS];
            w.pin_forces(s.phase, s.y.as_ref(), &mut f[..n]);
            for c in (0..n).filter(|&c| w.pinned(s.phase, c)) {
                no_force |= !f[c][1].is_finite();
                if best.as_ref().is_none_or(|b| f[c][1] < b.value) {
                    best = Some(NormalForceMin {
                        value: f[c][1],
                        t: s.t,
                        step: s.step,
                        contact: w.contact_names()[c],
                    });
                }
            }
            return;
        }
        if contact.is_none_or(|(k, _)| k != s.step) {
            let c = hybrid::stance_contact(w, s.start).map_or(TOTAL, |i| w.contact_names()[i]);
            contact = Some((s.step, Some(c)));
        }
        // The force at the accelerations of the phase whose flow produced the point.
        let fz = w.stance_reaction_in(s.phase, s.y.as_ref())[1];
        no_force |= !fz.is_finite();
        let Some((_, Some(name))) = contact else {
            return;
        };
        if best.as_ref().is_none_or(|b| fz < b.value) {
            best = Some(NormalForceMin {
                value: fz,
                t: s.t,
                step: s.step,
                contact: name,
            });
        }
    });
    (done && !no_force).then_some(best).flatten()
}
