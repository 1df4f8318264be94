//! The largest compression of each spring over the steps of a gait, where it acts (a spring leg
//! whose foot is down), from the samples of [`super::sampled`].

use super::sampled::sample_steps;
use crate::hybrid::Options;
use crate::model::{State, Walker};

/// A spring's largest compression over a run of steps.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringCompression {
    /// The spring (a name of [`Walker::spring_names`]).
    pub spring: &'static str,
    /// Its rest length L0 \[m\].
    pub rest_length: f64,
    /// The largest L0 - L while it acts \[m\] (negative: it was only ever stretched).
    pub max_compression: f64,
    /// When, from the start of the first step \[s\].
    pub t: f64,
    /// In which step (from 0).
    pub step: usize,
}

/// Each spring's largest compression over `steps` steps from `x0` (a spring that never acts is
/// left out); `None` when a step does not end in a heel strike.
pub fn spring_compressions(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
) -> Option<Vec<SpringCompression>> {
    let names = w.spring_names();
    let ns = names.len();
    let mut rest = vec![f64::NAN; ns];
    w.spring_rest_lengths(&mut rest);
    let mut best: Vec<Option<SpringCompression>> = vec![None; ns];
    let mut len = vec![f64::NAN; ns];
    let done = sample_steps(w, x0, steps, opts, &mut |s| {
        w.spring_lengths(s.y.as_ref(), &mut len);
        for (k, b) in best.iter_mut().enumerate() {
            let c = rest[k] - len[k];
            if w.spring_acts(s.phase, k) && b.as_ref().is_none_or(|b| c > b.max_compression) {
                *b = Some(SpringCompression {
                    spring: names[k],
                    rest_length: rest[k],
                    max_compression: c,
                    t: s.t,
                    step: s.step,
                });
            }
        }
    });
    done.then(|| best.into_iter().flatten().collect())
}
