//! A period doubling located inside the grid interval where a sweep sees it.
//!
//! The sweep finds the interval from its grid points: the most negative real multiplier is above
//! -1 at one end and below it at the other. Interpolating that multiplier linearly between the
//! two is a poor estimate where the flip multiplier is still one of a complex pair at the
//! interval's start: the smallest real multiplier there is another one (a structurally zero one
//! of the section), and the compass gait's flip, at gamma = 0.076636 rad, read 0.07845 on a grid
//! of 0.01 (an independent check found it). Here the interval is bisected instead: the cycle at
//! the midpoint is continued from the nearest cycle found on the interval's first side, and the
//! half where the multiplier crosses -1 kept, until the interval is `2^-BISECTIONS` of the grid's. Each
//! bisection is one fixed point with its multipliers (Newton from a neighbour a few steps away).

use super::{continue_to, min_real, Crossing, Curve};
use crate::analysis::CycleOptions;
use crate::model::{State, Walker};

/// Halvings of the grid interval: to about 1e-9 of it.
const BISECTIONS: usize = 30;

/// `crossing` with its `at` located by bisection from the cycle `start` at the interval's first
/// end (`between[0]`); where a midpoint's cycle cannot be continued to, the linear
/// interpolation between the last two ends reached, with `located` false.
pub(crate) fn locate(
    w: &dyn Walker,
    curve: &Curve,
    crossing: Crossing,
    start: &State,
    ends: [f64; 2],
    opts: &CycleOptions,
) -> Crossing {
    // The bracket [a, b] in the parameter, the most negative real multiplier plus 1 at each end
    // (of opposite signs), and the cycle at a to continue from.
    let [mut a, mut b] = crossing.between;
    let [mut fa, mut fb] = ends;
    let mut x = *start;
    let mut located = true;
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            break;
        }
        let Ok((c, _)) = continue_to(w, curve, &x, a, m, 2, opts) else {
            located = false;
            break;
        };
        let Some(fm) = min_real(&c.multipliers).map(|r| r + 1.0) else {
            located = false;
            break;
        };
        if fm == 0.0 {
            return Crossing {
                at: m,
                located: true,
                ..crossing
            };
        }
        if (fm < 0.0) == (fa < 0.0) {
            (a, fa, x) = (m, fm, c.section);
        } else {
            (b, fb) = (m, fm);
        }
    }
    let s = if fa == fb { 0.5 } else { fa / (fa - fb) };
    Crossing {
        at: a + s * (b - a),
        located,
        ..crossing
    }
}
