//! The derived equations evaluated at the parameters' defaults, before any code is emitted.
//!
//! A model can be well formed and still have equations that are no numbers: a descriptor
//! `sqrt(-1)`, or a coordinate that no body moves with, whose row of the mass matrix is zero
//! (then M q'' = f has no solution). Compiled, such a model simulates into NaN or a solver
//! failure far from its cause; refused here, the message names the cause.
//!
//! The equations are evaluated at fifteen states in three groups of five: the model's cycle
//! guess (0 for a component it does not give), its mirror image (every component negated: for
//! a symmetric gait, near the pre-impact state at which descriptors are evaluated), and the
//! zero state; each group's first state as it is, the other four moved from it by fixed
//! pseudo-random offsets (small around the guess and its mirror, wide around zero). An equation
//! is refused only if it fails at every one of them, since a square root or a quotient may fail
//! at one state and be fine at the states a walk visits. An equation with a symbol that has no
//! value here (a parameter whose limit was taken, an acceleration) is not checked.

use std::collections::HashMap;

use super::{DeriveError, Equations};
use crate::expr::{Expr, Matrix};
use crate::model::Model;

/// States in each group: the group's base state and four moved from it.
pub(super) const PER_GROUP: usize = 5;

/// The states tried: three groups (around the guess, its mirror image, and zero).
const SAMPLES: usize = 3 * PER_GROUP;

/// The states around the guess and its mirror image: the first this many.
pub(super) const NEAR_GUESS: usize = 2 * PER_GROUP;

/// A mass matrix counts as singular at a state when a pivot of its elimination (with row
/// exchanges) is below this fraction of its largest entry.
const SINGULAR: f64 = 1e-12;

/// Offsets of the states moved from the guess and its mirror image: up to this much in a
/// coordinate (its unit: rad or m) and ten times as much in a velocity.
const SPREAD: f64 = 0.2;

/// Offsets of the states moved from zero: up to this much in a coordinate (rad or m; just
/// under a quarter turn) and 5 rad/s or m/s in a velocity.
const WIDE: [f64; 2] = [1.5, 5.0];

/// Refuses a model whose derived equations are no numbers at its defaults (see the module doc).
pub(crate) fn check(model: &Model, eq: &Equations) -> Result<(), DeriveError> {
    let at = Values::new(model, eq);
    for (d, m) in eq.descriptors.iter().zip(&model.descriptors) {
        if at.fails_everywhere(&d.expr) {
            return Err(DeriveError::Expression {
                file: model.file.clone(),
                position: m.expr.position,
                message: format!(
                    "descriptor `{}` = `{}` is not a finite number at the parameters' defaults \
                     (at any of the {} states tried, around the cycle guess, its mirror image \
                     and zero)",
                    d.name, m.expr.source, SAMPLES
                ),
                help: "write an expression that is a number where the walker walks (no square \
                       root of a negative number, no division by zero)"
                    .into(),
            });
        }
    }
    let mut named: Vec<(String, &Expr)> = vec![
        ("the kinetic energy K".into(), &eq.kinetic),
        ("the potential energy P".into(), &eq.potential),
    ];
    let entries = |name: &str, m: &'_ Matrix| -> Vec<(String, Expr)> {
        let mut out = Vec::new();
        for i in 0..m.rows {
            for j in 0..m.cols {
                let at = if m.cols == 1 {
                    format!("{name}[{}]", i + 1)
                } else {
                    format!("{name}[{}][{}]", i + 1, j + 1)
                };
                out.push((at, m.get(i, j).clone()));
            }
        }
        out
    };
    let matrices: Vec<(String, Expr)> = [
        entries("the mass matrix M", &eq.mass_matrix),
        entries("the Coriolis terms c", &eq.coriolis),
        entries("the gravity vector g", &eq.gravity),
    ]
    .concat();
    named.extend(matrices.iter().map(|(n, e)| (n.clone(), e)));
    for c in &eq.contacts {
        named.push((format!("contact `{}`'s height z", c.name), &c.z));
        named.push((format!("contact `{}`'s position x", c.name), &c.x));
    }
    if let Some((what, _)) = named.iter().find(|(_, e)| at.fails_everywhere(e)) {
        return Err(DeriveError::AtDefaults {
            file: model.file.clone(),
            message: format!(
                "{what} is not a finite number at the parameters' defaults (at any of the \
                 {SAMPLES} states tried, around the cycle guess, its mirror image and zero)"
            ),
            help: "check the masses, lengths and the gravity's expressions for a square root of \
                   a negative number or a division by zero at the defaults"
                .into(),
        });
    }
    for phase in &eq.phases {
        let what = if eq.phases.len() > 1 {
            format!("the stance mass matrix of phase `{}`", phase.name)
        } else {
            "the stance mass matrix".to_string()
        };
        singular(model, eq, &phase.mass_matrix, &phase.free, &what, &at)?;
    }
    Ok(())
}

/// Refuses a model whose stance mass matrix is singular at every state tried: asked when the
/// impact's constraint form is singular (which a zero row of M makes it too, with a message
/// about the impact that does not name the cause).
pub(crate) fn check_mass_matrix(model: &Model, eq: &Equations) -> Result<(), DeriveError> {
    let all: Vec<usize> = (0..eq.coordinates.len()).collect();
    let at = Values::new(model, eq);
    singular(
        model,
        eq,
        &eq.mass_matrix,
        &all,
        "the stance mass matrix",
        &at,
    )
}

/// Refuses a mass matrix `mass` (over the model's coordinates `free`; the rows of those that
/// are ground anchors left out) that is singular at every state tried.
fn singular(
    model: &Model,
    eq: &Equations,
    mass: &Matrix,
    free: &[usize],
    what: &str,
    at: &Values,
) -> Result<(), DeriveError> {
    let rows: Vec<usize> = (0..free.len()).filter(|&k| !eq.anchors[free[k]]).collect();
    let mut zero_row = vec![true; rows.len()];
    let mut singular_everywhere = true;
    for s in 0..SAMPLES {
        let mut m = Vec::with_capacity(rows.len() * rows.len());
        for &i in &rows {
            for &j in &rows {
                match at.eval(mass.get(i, j), s) {
                    Some(v) => m.push(v),
                    // A symbol without a value: nothing to check.
                    None => return Ok(()),
                }
            }
        }
        for (r, zero) in zero_row.iter_mut().enumerate() {
            *zero &= m[r * rows.len()..(r + 1) * rows.len()]
                .iter()
                .all(|&v| v == 0.0);
        }
        singular_everywhere &= is_singular(&mut m, rows.len());
    }
    if !singular_everywhere {
        return Ok(());
    }
    let help = match zero_row.iter().position(|&z| z) {
        Some(r) => format!(
            "no body moves with the coordinate `{}` (its row of the mass matrix is zero, so \
             its acceleration is undefined): remove it, or use it in a body's angle or position",
            eq.coordinates[free[rows[r]]]
        ),
        None => format!(
            "at all {SAMPLES} states tried (around the cycle guess, its mirror image and zero): \
             check that every coordinate moves a body with mass, and that no two coordinates \
             move the bodies the same way"
        ),
    };
    Err(DeriveError::Singular {
        file: model.file.clone(),
        what: what.to_string(),
        help,
    })
}

/// Whether the n x n matrix `m` (row-major; overwritten) is singular or not finite: Gaussian
/// elimination with row exchanges, a pivot below `SINGULAR` times the largest entry.
fn is_singular(m: &mut [f64], n: usize) -> bool {
    let scale = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if !scale.is_finite() || scale == 0.0 {
        return true;
    }
    for col in 0..n {
        let (pivot, size) = (col..n)
            .map(|r| (r, m[r * n + col].abs()))
            .fold((col, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        if size <= SINGULAR * scale {
            return true;
        }
        for j in 0..n {
            m.swap(col * n + j, pivot * n + j);
        }
        for r in col + 1..n {
            let f = m[r * n + col] / m[col * n + col];
            for j in col..n {
                m[r * n + j] -= f * m[col * n + j];
            }
        }
    }
    false
}

/// The parameters' defaults and the states tried, by name.
pub(super) struct Values {
    pub(super) parameters: HashMap<String, f64>,
    states: Vec<HashMap<String, f64>>,
}

impl Values {
    pub(super) fn new(model: &Model, eq: &Equations) -> Self {
        let parameters = crate::model::default_values(&model.parameters)
            .into_iter()
            .map(|(n, v)| (n.to_string(), v))
            .collect();
        let names: Vec<String> = eq.state_names();
        let guess: HashMap<&str, f64> = eq
            .guess
            .iter()
            .flatten()
            .map(|(n, v)| (n.as_str(), *v))
            .collect();
        let n = eq.coordinates.len();
        let states = (0..SAMPLES)
            .map(|s| {
                names
                    .iter()
                    .enumerate()
                    .map(|(j, name)| {
                        let guessed = guess.get(name.as_str()).copied().unwrap_or(0.0);
                        let near = [SPREAD, 10.0 * SPREAD];
                        let (base, spread) = match s / PER_GROUP {
                            0 => (guessed, near),
                            1 => (-guessed, near),
                            _ => (0.0, WIDE),
                        };
                        let spread = spread[usize::from(j >= n)];
                        (name.clone(), base + spread * offset(j, s))
                    })
                    .collect()
            })
            .collect();
        Values { parameters, states }
    }

    /// `e` at state `s`; `None` if a symbol has no value.
    pub(super) fn eval(&self, e: &Expr, s: usize) -> Option<f64> {
        e.eval(&|name| {
            self.states[s]
                .get(name)
                .or_else(|| self.parameters.get(name))
                .copied()
        })
    }

    /// Whether `e` is infinite or NaN at every state tried (false if a symbol has no value).
    fn fails_everywhere(&self, e: &Expr) -> bool {
        (0..SAMPLES).all(|s| matches!(self.eval(e, s), Some(v) if !v.is_finite()))
    }
}

/// Offset in [-1, 1) of state component `j` in sample `s` (0 for each group's first sample):
/// the fractional parts of multiples of the golden ratio, which no two components of a sample
/// share.
fn offset(j: usize, s: usize) -> f64 {
    if s.is_multiple_of(PER_GROUP) {
        return 0.0;
    }
    let x = ((j + 1) * 7 + s * 3) as f64 * 0.618_033_988_749_895;
    2.0 * (x - x.floor()) - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_matrix_with_a_zero_row_or_two_equal_rows_is_singular_and_a_rotation_is_not() {
        assert!(is_singular(&mut [1.0, 2.0, 0.0, 0.0], 2));
        assert!(is_singular(&mut [1.0, 2.0, 2.0, 4.0], 2));
        assert!(is_singular(&mut [f64::NAN, 0.0, 0.0, 1.0], 2));
        let (s, c) = 0.3f64.sin_cos();
        assert!(!is_singular(&mut [c, -s, s, c], 2));
        // Row exchanges: a zero first pivot is not singular.
        assert!(!is_singular(&mut [0.0, 1.0, 1.0, 0.0], 2));
    }

    #[test]
    fn the_offsets_are_spread_over_minus_one_to_one_and_each_group_starts_at_its_base() {
        assert!((0..8).all(|j| (0..SAMPLES).step_by(PER_GROUP).all(|s| offset(j, s) == 0.0)));
        let all: Vec<f64> = (0..8)
            .flat_map(|j| {
                (0..SAMPLES)
                    .filter(|s| s % PER_GROUP != 0)
                    .map(move |s| offset(j, s))
            })
            .collect();
        assert!(all.iter().all(|v| (-1.0..1.0).contains(v)));
        assert!(all.iter().any(|&v| v < -0.5) && all.iter().any(|&v| v > 0.5));
    }
}
