//! The heel strike's posture and relabel checked with numbers at the parameters' defaults.
//!
//! The impact posture theta(alpha) is where a heel strike happens, so the striking contact is on
//! the ground there; Xi(alpha) and eps are evaluated at it. After the strike the relabel R
//! renames the coordinates, and the walker is the same physical object: seen from the new stance
//! contact, its mass distribution at `R(theta)` is the one at `theta` seen from the striking
//! contact, as each contact is one before it (`relabel.rs`). The distribution is compared by its
//! mass, first moment and moment of inertia about that contact (sum of I + m |com|^2), which
//! do not change when rigidly joined bodies are written as one. A relabel that makes a leg of
//! mass 2 m the new swing leg while the stance equations keep that mass on the stance leg
//! simulates another walker after every strike: its eps was 0.699 where the walker's kinetic
//! energies give 0.753, and its centre of mass moves through the relabel.
//!
//! The relabel's identity holds at every posture, so it is tried at the postures of the
//! descriptor values that the states near the cycle guess and its mirror image give
//! (`at_defaults.rs`), to a billionth of the walker's size. The posture is asked to strike at
//! the guess's descriptors or its mirror image's; without a guess, at some value of its one
//! descriptor (an angle) from -pi/2 to pi/2 rad, found by a scan and bisection (the rimless
//! wheel strikes at alpha = pi/8 alone). A model is refused at the first failure; where a value
//! is missing (a parameter whose limit was taken) or not finite, nothing is checked.
//!
//! Not seen: a relabel that swaps two bodies of equal mass at mirrored places whose central
//! inertias differ (an inertia on one leg of the compass gait alone). The mass distribution is
//! the same, and what would tell them apart (which angle each inertia turns with) changes when a
//! point mass at a joint is written into either body it joins, which must not be refused.

use std::collections::HashMap;

use super::at_defaults::{Values, NEAR_GUESS, PER_GROUP};
use super::{DeriveError, Equations};
use crate::expr::Expr;
use crate::model::Model;

/// An expression's value at a posture (coordinates by name; parameters at their defaults),
/// `None` where a symbol has no value or the value is not finite.
type Value<'a> = dyn Fn(&Expr, &HashMap<String, f64>) -> Option<f64> + 'a;

/// Agreement asked of lengths (a fraction of the walker's size at the posture) and of masses and
/// inertias (a fraction of the larger of the two).
const TOL: f64 = 1e-9;

/// Refuses a posture whose striking contact is off the ground, and a relabel after which some
/// body is not a body of the same mass and inertia before it (see the module doc).
pub(crate) fn check(model: &Model, eq: &Equations) -> Result<(), DeriveError> {
    let (Some(imp), Some(spec)) = (&eq.impact, &model.impact) else {
        return Ok(());
    };
    let n = eq.coordinates.len();
    if imp.posture.len() != n || imp.relabel_stance.len() != n || spec.posture.is_empty() {
        return Ok(());
    }
    let Some(strike) = eq.contacts.iter().find(|c| c.name == imp.strike) else {
        return Ok(());
    };
    let at = Values::new(model, eq);
    let value = |e: &Expr, q: &HashMap<String, f64>| {
        e.eval(&|n| q.get(n).or_else(|| at.parameters.get(n)).copied())
            .filter(|v| v.is_finite())
    };
    let located =
        |e: &crate::model::Expression, message: String, help: String| DeriveError::Expression {
            file: model.file.clone(),
            position: e.position,
            message,
            help,
        };
    // The posture at the guess's descriptors or its mirror image's (near the states before and
    // after the cycle's strike): a posture may hold at one value alone (the rimless wheel's
    // theta = alpha strikes at alpha = pi/8 only), so one of the two, not every sample, must put
    // the striking contact on the ground, apart from the stance contact at the origin.
    if eq.guess.is_some() {
        let bases = [0, PER_GROUP];
        let tried: Vec<(usize, HashMap<String, f64>, f64, f64)> = bases
            .iter()
            .filter_map(|&s| {
                let q = posture(eq, &at, s)?;
                let size = walker_size(eq, &q, &value);
                let (x, z) = (value(&strike.x, &q)?, value(&strike.z, &q)?);
                Some((s, q, x / size, z / size))
            })
            .collect();
        let on_ground = |&(_, _, x, z): &(usize, HashMap<String, f64>, f64, f64)| {
            z.abs() <= TOL && x.abs() > TOL
        };
        if let Some((s, q, _, _)) = tried.last().filter(|_| !tried.iter().any(on_ground)) {
            let (x, z) = (
                value(&strike.x, q).unwrap_or(f64::NAN),
                value(&strike.z, q).unwrap_or(f64::NAN),
            );
            let (first, e) = &spec.posture[0];
            return Err(located(
                e,
                format!(
                    "the impact posture does not put the striking contact `{}` on the ground \
                     ahead of the stance contact: at {} it is at x = {} m, z = {} m (posture {}), \
                     and no better at the cycle guess's descriptors",
                    imp.strike,
                    descriptors_at(eq, &at, *s),
                    short(x),
                    short(z),
                    shown(q, &eq.coordinates)
                ),
                format!(
                    "write the posture (`{first}` = ... and the other coordinates) as the state in \
                     which `{}` strikes the ground, in terms of the descriptors",
                    imp.strike
                ),
            ));
        }
    } else if let [d] = eq.descriptors.as_slice() {
        // No guess: some value of the one descriptor (an angle) must put the striking contact
        // on the ground apart from the origin.
        if d.unit == "rad" && !strikes_somewhere(eq, &at, &d.name, strike, &value) {
            let (first, e) = &spec.posture[0];
            let mid = HashMap::from([(d.name.clone(), 0.3)]);
            let q = posture_at(eq, &at, &mid).unwrap_or_default();
            let (x, z) = (
                value(&strike.x, &q).unwrap_or(f64::NAN),
                value(&strike.z, &q).unwrap_or(f64::NAN),
            );
            return Err(located(
                e,
                format!(
                    "the impact posture does not put the striking contact `{}` on the ground \
                     apart from the stance contact at any {} from -pi/2 to pi/2 rad: at {} = 0.3 \
                     it is at x = {} m, z = {} m (posture {})",
                    imp.strike,
                    d.name,
                    d.name,
                    short(x),
                    short(z),
                    shown(&q, &eq.coordinates)
                ),
                format!(
                    "write the posture (`{first}` = ... and the other coordinates) as the state in \
                     which `{}` strikes the ground, in terms of `{}`",
                    imp.strike, d.name
                ),
            ));
        }
    }
    for s in 0..NEAR_GUESS {
        let Some(q) = posture(eq, &at, s) else {
            continue;
        };
        let size = walker_size(eq, &q, &value);
        // The coordinates after the relabel, and each body's mass, inertia and centre of mass
        // after it (at R(theta)) and before it (from the new origin).
        let after: Option<HashMap<String, f64>> = eq
            .coordinates
            .iter()
            .zip(&imp.relabel_stance)
            .map(|(n, r)| Some((n.clone(), value(r, &q)?)))
            .collect();
        let Some(after) = after else { continue };
        let (Some(sx), Some(sz)) = (value(&strike.x, &q), value(&strike.z, &q)) else {
            continue;
        };
        let moments = |q: &HashMap<String, f64>, origin: [f64; 2]| -> Option<Moments> {
            eq.bodies.iter().try_fold(Moments::default(), |m, b| {
                Some(m.add(
                    value(&b.mass, q)?,
                    value(&b.inertia, q)?,
                    [
                        value(&b.com[0], q)? - origin[0],
                        value(&b.com[1], q)? - origin[1],
                    ],
                ))
            })
        };
        let (Some(before), Some(after)) = (moments(&q, [sx, sz]), moments(&after, [0.0, 0.0]))
        else {
            continue;
        };
        if !before.agrees(&after, size) {
            let (first, e) = &spec.relabel[0];
            return Err(located(
                e,
                format!(
                    "after the heel strike the walker is not the walker before it: seen from the \
                     new stance contact, its mass is {} kg, its centre of mass at x = {} m, \
                     z = {} m and its moment of inertia {} kg m^2 before the relabel, but {} kg, \
                     x = {} m, z = {} m and {} kg m^2 after it (at {}, posture {})",
                    short(before.mass),
                    short(before.com()[0]),
                    short(before.com()[1]),
                    short(before.polar),
                    short(after.mass),
                    short(after.com()[0]),
                    short(after.com()[1]),
                    short(after.polar),
                    descriptors_at(eq, &at, s),
                    shown(&q, &eq.coordinates)
                ),
                format!(
                    "the relabel (`{first}` = ...) must rename the coordinates so that each body \
                     takes the place of one of the same mass and inertia: the stance equations are \
                     the same after every strike, so a walker whose legs differ cannot swap them \
                     (give both legs the same mass and inertia)"
                ),
            ));
        }
    }
    Ok(())
}

/// The posture at the descriptor values of state `s` near the guess or its mirror image;
/// `None` where a value is missing or not finite.
fn posture(eq: &Equations, at: &Values, s: usize) -> Option<HashMap<String, f64>> {
    posture_at(eq, at, &descriptor_values(eq, at, s)?)
}

/// The posture at descriptor values `d`; `None` where a value is missing or not finite.
fn posture_at(
    eq: &Equations,
    at: &Values,
    d: &HashMap<String, f64>,
) -> Option<HashMap<String, f64>> {
    let imp = eq.impact.as_ref()?;
    imp.posture
        .iter()
        .map(|(n, e)| {
            let v = e.eval(&|x| d.get(x).or_else(|| at.parameters.get(x)).copied())?;
            v.is_finite().then(|| (n.clone(), v))
        })
        .collect()
}

/// Angles of the one descriptor scanned for a strike, from -pi/2 to pi/2 rad.
const SCAN: usize = 720;

/// Whether some value of descriptor `name` from -pi/2 to pi/2 rad puts the striking contact on
/// the ground (within a billionth of the walker's size) apart from the origin: at a scanned
/// value, or at a root of its height between two (bisection), such as the rimless wheel's
/// alpha = pi/8. A posture whose values are missing everywhere counts as striking (nothing to
/// check).
fn strikes_somewhere(
    eq: &Equations,
    at: &Values,
    name: &str,
    strike: &super::ContactEq,
    value: &Value<'_>,
) -> bool {
    let point = |alpha: f64| -> Option<(f64, f64)> {
        let q = posture_at(eq, at, &HashMap::from([(name.to_string(), alpha)]))?;
        let size = walker_size(eq, &q, value);
        Some((value(&strike.x, &q)? / size, value(&strike.z, &q)? / size))
    };
    let strikes = |p: Option<(f64, f64)>| p.is_some_and(|(x, z)| z.abs() <= TOL && x.abs() > TOL);
    let half = std::f64::consts::FRAC_PI_2;
    let alphas: Vec<f64> = (0..=SCAN)
        .map(|k| -half + 2.0 * half * k as f64 / SCAN as f64)
        .collect();
    let points: Vec<Option<(f64, f64)>> = alphas.iter().map(|&a| point(a)).collect();
    if points.iter().all(Option::is_none) || points.iter().any(|&p| strikes(p)) {
        return true;
    }
    (0..SCAN).any(|k| {
        let (Some((_, z0)), Some((_, z1))) = (points[k], points[k + 1]) else {
            return false;
        };
        if z0.signum() == z1.signum() {
            return false;
        }
        let (mut lo, mut hi, mut z_lo) = (alphas[k], alphas[k + 1], z0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let Some((_, z)) = point(mid) else {
                return false;
            };
            if z.signum() == z_lo.signum() {
                (lo, z_lo) = (mid, z);
            } else {
                hi = mid;
            }
        }
        strikes(point(0.5 * (lo + hi)))
    })
}

/// Each descriptor's value at state `s` (`None` where one is missing or not finite).
fn descriptor_values(eq: &Equations, at: &Values, s: usize) -> Option<HashMap<String, f64>> {
    eq.descriptors
        .iter()
        .map(|d| {
            let v = at.eval(&d.expr, s)?;
            v.is_finite().then(|| (d.name.clone(), v))
        })
        .collect()
}

/// The walker's size at posture `q` [m]: the largest distance of a contact or a centre of mass
/// from the origin, along either axis (at least 1e-300).
fn walker_size(eq: &Equations, q: &HashMap<String, f64>, value: &Value) -> f64 {
    let points = eq
        .contacts
        .iter()
        .flat_map(|c| [&c.x, &c.z])
        .chain(eq.bodies.iter().flat_map(|b| &b.com));
    points
        .filter_map(|e| value(e, q))
        .fold(1e-300, |m, v| m.max(v.abs()))
}

/// A walker's mass distribution seen from a point: its mass [kg], first moment [kg m] and
/// moment of inertia about the point [kg m^2]. These are what lumping rigidly joined bodies into
/// one (a straight kneed leg written as one body) leaves unchanged, so comparing them refuses
/// no walker for how its bodies are split.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Moments {
    mass: f64,
    first: [f64; 2],
    polar: f64,
}

impl Moments {
    /// With a body of mass `m` [kg] and central inertia `i` [kg m^2] at `c` [m] added:
    /// the parallel-axis theorem, J = I + m |c|^2.
    fn add(self, m: f64, i: f64, c: [f64; 2]) -> Self {
        Moments {
            mass: self.mass + m,
            first: [self.first[0] + m * c[0], self.first[1] + m * c[1]],
            polar: self.polar + i + m * (c[0] * c[0] + c[1] * c[1]),
        }
    }

    /// The centre of mass [m] (the origin for a massless walker).
    fn com(&self) -> [f64; 2] {
        if self.mass == 0.0 {
            [0.0; 2]
        } else {
            [self.first[0] / self.mass, self.first[1] / self.mass]
        }
    }

    /// Equal to a billionth: the mass of the larger mass, the first moment of it times `size`
    /// [m], the inertia of it times `size`^2 (or of the larger inertia, for massless bodies).
    fn agrees(&self, other: &Moments, size: f64) -> bool {
        let m = self.mass.abs().max(other.mass.abs());
        let j = (m * size * size)
            .max(self.polar.abs())
            .max(other.polar.abs());
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= TOL * scale;
        close(self.mass, other.mass, m)
            && close(self.first[0], other.first[0], m * size)
            && close(self.first[1], other.first[1], m * size)
            && close(self.polar, other.polar, j)
    }
}

/// `name = value` of each descriptor at state `s`, for a message.
fn descriptors_at(eq: &Equations, at: &Values, s: usize) -> String {
    let d = descriptor_values(eq, at, s).unwrap_or_default();
    let shown: Vec<String> = eq
        .descriptors
        .iter()
        .filter_map(|x| {
            d.get(&x.name)
                .map(|v| format!("{} = {}", x.name, short(*v)))
        })
        .collect();
    shown.join(", ")
}

/// `name = value` of each coordinate, for a message.
fn shown(q: &HashMap<String, f64>, names: &[String]) -> String {
    let s: Vec<String> = names
        .iter()
        .filter_map(|n| q.get(n).map(|v| format!("{n} = {}", short(*v))))
        .collect();
    s.join(", ")
}

/// A value to six decimals, or three significant digits in exponent form below 1e-4.
fn short(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-4 {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::Moments;

    #[test]
    fn moments_see_swapped_legs_of_different_mass_but_not_a_lumped_leg() {
        let at = |parts: &[(f64, f64, [f64; 2])]| {
            parts
                .iter()
                .fold(Moments::default(), |m, &(mass, i, c)| m.add(mass, i, c))
        };
        // Two legs of 1 kg and 2 kg, their centres at x = -0.3 and 0.3: swapped, the centre of
        // mass moves.
        let before = at(&[(1.0, 0.1, [-0.3, 0.5]), (2.0, 0.1, [0.3, 0.5])]);
        let swapped = at(&[(2.0, 0.1, [-0.3, 0.5]), (1.0, 0.1, [0.3, 0.5])]);
        assert!(!before.agrees(&swapped, 1.0));
        // Equal legs swapped: the same.
        let equal = at(&[(1.0, 0.1, [-0.3, 0.5]), (1.0, 0.1, [0.3, 0.5])]);
        let equal_swapped = at(&[(1.0, 0.1, [0.3, 0.5]), (1.0, 0.1, [-0.3, 0.5])]);
        assert!(equal.agrees(&equal_swapped, 1.0));
        // Two point masses of 1 kg at z = 0.2 and 0.6 lumped into one body of 2 kg at z = 0.4
        // with their inertia about it, 2 * 0.2^2: the same distribution.
        let parts = at(&[(1.0, 0.0, [0.1, 0.2]), (1.0, 0.0, [0.1, 0.6])]);
        let lumped = at(&[(2.0, 2.0 * 0.04, [0.1, 0.4])]);
        assert!(parts.agrees(&lumped, 1.0));
        // The same lump with its inertia left out: not.
        assert!(!parts.agrees(&at(&[(2.0, 0.0, [0.1, 0.4])]), 1.0));
    }
}
