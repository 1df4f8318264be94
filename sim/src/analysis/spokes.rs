//! The ground's force on each loaded telescopic spoke tip, and through each spring leg, over the
//! steps of a gait: its smallest normal force (below 0 the ground would have to pull) and the
//! largest friction ratio |F_t / F_n| the foot needs not to slip, from the samples of
//! [`super::sampled`] and [`Walker::spoke_forces`] (the spring's and damper's force along the
//! spoke plus the no-slip constraint's across it, from the phase's constrained solve) or
//! [`Walker::leg_forces`] (a massless spring leg's push along itself), and on each pinned
//! contact from [`Walker::pin_forces`] (its phase's constrained solve).

use super::sampled::sample_steps;
use crate::hybrid::Options;
use crate::model::{State, Walker, MAX_CONTACTS};

/// A value at a time of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtTime {
    /// The value (in the unit of what it measures).
    pub value: f64,
    /// When, from the start of the first step \[s\].
    pub t: f64,
    /// In which step (from 0).
    pub step: usize,
}

/// One spoke's or leg's ground force extremes over a run of steps, while it is loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct SpokeForces {
    /// The spoke or leg (a name of [`Walker::spring_names`]).
    pub spoke: &'static str,
    /// The smallest normal force \[N\] (z > 0: the ground pushes).
    pub min_normal: AtTime,
    /// The largest friction ratio |F_x / F_z| (dimensionless) where F_z > 0.
    pub max_friction_ratio: AtTime,
}

/// Each loaded spoke's ground force extremes over `steps` steps from `x0` (a spring that is never
/// a loaded spoke is left out); `None` when a step does not end in a heel strike.
pub fn spoke_forces(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<Vec<SpokeForces>> {
    ground_forces(w, x0, steps, opts).map(|g| g.spokes)
}

/// Each spring leg's ground force extremes over `steps` steps from `x0`, while it acts
/// ([`Walker::leg_forces`]: a spring-mass walker's legs; a spring that is no leg is left out);
/// `None` when a step does not end in a heel strike.
pub fn leg_forces(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<Vec<SpokeForces>> {
    ground_forces(w, x0, steps, opts).map(|g| g.legs)
}

/// The ground force extremes of the loaded spokes' tips and of the spring legs' feet, from one
/// sampled run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroundForces {
    /// Per loaded telescopic spoke ([`Walker::spoke_forces`]).
    pub spokes: Vec<SpokeForces>,
    /// Per spring leg ([`Walker::leg_forces`]).
    pub legs: Vec<SpokeForces>,
    /// Per pinned contact, while it is pinned ([`Walker::pin_forces`]; `spoke` is the contact's
    /// name).
    pub pins: Vec<SpokeForces>,
}

/// [`spoke_forces`], [`leg_forces`] and the pinned contacts' extremes from one sampled run of
/// `steps` steps from `x0`; `None` when a step does not end in a heel strike.
pub fn ground_forces(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<GroundForces> {
    let springs = w.spring_names();
    let ns = springs.len().min(MAX_CONTACTS);
    // Pinned contacts are reported per contact.
    let contacts = w.contact_names();
    let np = if w.pins_contacts() {
        contacts.len().min(MAX_CONTACTS)
    } else {
        0
    };
    if ns == 0 && np == 0 {
        // No springs, no pins: nothing to sample (a run of the gait would find no force).
        return Some(GroundForces::default());
    }
    // Per kind (spokes, legs, pins), per spring or contact: the extremes so far.
    let mut best: [Vec<Option<SpokeForces>>; 3] = [vec![None; ns], vec![None; ns], vec![None; np]];
    let mut f = [[f64::NAN; 2]; MAX_CONTACTS];
    let done = sample_steps(w, x0, steps, opts, &mut |s| {
        for (kind, best) in best.iter_mut().enumerate() {
            let names = match kind {
                0 => {
                    w.spoke_forces(s.phase, s.y.as_ref(), &mut f[..ns]);
                    springs
                }
                1 => {
                    w.leg_forces(s.phase, s.y.as_ref(), &mut f[..ns]);
                    springs
                }
                _ => {
                    w.pin_forces(s.phase, s.y.as_ref(), &mut f[..np]);
                    contacts
                }
            };
            for (k, b) in best.iter_mut().enumerate() {
                let [fx, fz] = f[k];
                if !fz.is_finite() {
                    continue;
                }
                let at = |value| AtTime {
                    value,
                    t: s.t,
                    step: s.step,
                };
                let ratio = if fz > 0.0 { (fx / fz).abs() } else { f64::NAN };
                let b = b.get_or_insert(SpokeForces {
                    spoke: names[k],
                    min_normal: at(fz),
                    max_friction_ratio: at(ratio),
                });
                if fz < b.min_normal.value {
                    b.min_normal = at(fz);
                }
                if ratio > b.max_friction_ratio.value || b.max_friction_ratio.value.is_nan() {
                    b.max_friction_ratio = at(ratio);
                }
            }
        }
    });
    let [spokes, legs, pins] = best.map(|b| b.into_iter().flatten().collect());
    done.then_some(GroundForces { spokes, legs, pins })
}
