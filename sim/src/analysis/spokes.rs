//! The ground's force on each loaded telescopic spoke tip, and through each spring leg, over the
//! steps of a gait: its smallest normal force (below 0 the ground would have to pull) and the
//! largest friction ratio |F_t / F_n| the foot needs not to slip, from the samples of
//! [`super::sampled`] and [`Walker::spoke_forces`] (the spring's and damper's force along the
//! spoke plus the no-slip constraint's across it, from the phase's constrained solve) or
//! [`Walker::leg_forces`] (a massless spring leg's push along itself).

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
    extremes(w, x0, steps, opts, &|phase, y, out| {
        w.spoke_forces(phase, y, out)
    })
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
    extremes(w, x0, steps, opts, &|phase, y, out| {
        w.leg_forces(phase, y, out)
    })
}

/// Per-spring ground forces (x, z) \[N\] of phase `phase` at the state into `out` (NaN: none).
type ForcesIn<'a> = &'a dyn Fn(usize, &[f64], &mut [[f64; 2]]);

/// The extremes of the per-spring ground forces `forces(phase, y, out)` gives (NaN: none there)
/// over the samples of `steps` steps.
fn extremes(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
    forces: ForcesIn<'_>,
) -> Option<Vec<SpokeForces>> {
    let names = w.spring_names();
    let ns = names.len().min(MAX_CONTACTS);
    if ns == 0 {
        // No springs: nothing to sample (a run of the gait would find no force).
        return Some(Vec::new());
    }
    let mut best: Vec<Option<SpokeForces>> = vec![None; ns];
    let mut f = [[f64::NAN; 2]; MAX_CONTACTS];
    let done = sample_steps(w, x0, steps, opts, &mut |s| {
        forces(s.phase, s.y.as_ref(), &mut f[..ns]);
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
    });
    done.then(|| best.into_iter().flatten().collect())
}
