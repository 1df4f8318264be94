//! How deep below the ground a contact that the heel-strike rule lets through goes while it is
//! ahead of the stance contact, over the steps of a gait, from the samples of
//! [`super::sampled`].
//!
//! Why: with `scuffing = "ignore"` (the compass gait's swing foot at mid-stance) a contact that
//! passes under the ground at the stance contact stays below it, unwatched, until it comes back
//! up, even where it is ahead of the stance contact by then (docs/model-format.md). A gait found
//! that way can keep the swing foot under the ground well ahead of the stance foot (a reviewer's
//! compass gait with leg inertia at J = 0.4 kg m^2: 0.19 mm deep, up to t = 0.434 s of a 0.712 s
//! step). It is a fixed point of the map so defined, but a reader should see it: this is what
//! `walker cycle` prints of it. A contact below the ground behind the stance contact is the
//! scuff the rule is for, and is not reported.

use super::sampled::sample_steps;
use crate::hybrid::{Options, SCUFF_DISTANCE};
use crate::model::{State, Walker, MAX_CONTACTS};

/// A contact's deepest point below the ground ahead of the stance contact.
#[derive(Clone, Debug, PartialEq)]
pub struct LetThrough {
    /// The contact (a name of [`Walker::contact_names`]).
    pub contact: &'static str,
    /// How far below the ground it is there \[m\] (positive).
    pub depth: f64,
    /// How far ahead of the stance contact, along the slope \[m\].
    pub ahead: f64,
    /// When, from the start of the first step \[s\].
    pub t: f64,
    /// In which step (from 0).
    pub step: usize,
}

/// Below this depth \[m\] a contact counts as on the ground (rounding of its height).
const ON_GROUND: f64 = 1e-12;

/// The deepest point below the ground of any contact while it is ahead of the stance contact
/// (at the origin; ahead: x above [`SCUFF_DISTANCE`]), over `steps` steps from `x0`: `Some(None)` where none goes below
/// there, `None` when a step does not end in a heel strike. Only a model that lets contacts
/// through ([`Walker::ignore_scuffing`]) and measures its contacts from the stance contact
/// ([`Walker::origin_contact`]) is looked at; for the others this is `Some(None)` without a run.
pub fn let_through_ahead(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<Option<LetThrough>> {
    // (Ahead of the stance contact is x > 0 where the stance contact is the origin.)
    if !w.ignore_scuffing() || w.origin_contact().is_none() {
        return Some(None);
    }
    let names = w.contact_names();
    let n = names.len().min(MAX_CONTACTS);
    let mut points = [[0.0; 2]; MAX_CONTACTS];
    let mut deepest: Option<LetThrough> = None;
    let done = sample_steps(w, x0, steps, opts, &mut |s| {
        w.contact_positions(s.y.as_ref(), &mut points[..n]);
        for (k, p) in points[..n].iter().enumerate() {
            let depth = -p[1];
            // Ahead by more than the simulator's scuff distance: at the stance contact it is
            // the scuff the rule lets through.
            let ahead = p[0] > SCUFF_DISTANCE;
            if ahead && depth > ON_GROUND && deepest.as_ref().is_none_or(|d| depth > d.depth) {
                deepest = Some(LetThrough {
                    contact: names[k],
                    depth,
                    ahead: p[0],
                    t: s.t,
                    step: s.step,
                });
            }
        }
    });
    done.then_some(deepest)
}
