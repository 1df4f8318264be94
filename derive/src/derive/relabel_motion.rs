//! The walker's motion through the heel strike's relabel, for the same-walker check
//! (`same_walker.rs`): its kinetic energy about its centre of mass before the relabel and after it.
//!
//! Why the kinetic energy: the mass distribution (mass, first moment, moment of inertia about the
//! new stance contact) does not tell which angle each body's inertia turns with. Two legs of equal
//! mass at mirrored places, one with a central inertia and one without, have the same
//! distribution after the legs are swapped, yet the walker after the strike is another one (the
//! inertia now turns with the other leg): its period-1 cycle is not the walker's, whose gait
//! alternates. Comparing which body has which inertia would refuse walkers that are right, since a
//! point mass at a joint may be written into either body it joins (the inertia it adds, about the
//! body's centre of mass, turns with that body). The kinetic energy of a motion is what both
//! writings share: a point mass at a joint moves with the joint whichever body carries it.
//!
//! The motion: coordinate rates `u` at configuration q (the old stance contact fixed) and, after
//! the relabel, the rates `dR/dq u` at R(q) (the new stance contact fixed). Where R is an
//! identity of configurations near the posture (what the place checks before this one test, at
//! the posture and beside it), R(q(t)) is the walker q(t) shifted so that the striking contact
//! is at the origin: each body's angle is the same, and its centre of mass is moved by the
//! striking contact's place. So the two motions differ by the striking contact's velocity in the
//! motion before, a uniform translation, and their angular rates are equal. The kinetic energy
//! about the centre of mass, T - |p|^2 / (2 M) for momentum p and mass M, does not see a
//! translation, so for the same walker it is the same before and after the relabel (to
//! rounding), for every u. With an inertia J on one leg alone it differs by J (w1^2 - w2^2) / 2
//! for the legs' angular rates w1, w2.

use super::at_posture::{Numbers, Point};
use super::Equations;
use crate::expr::Expr;

/// The derivatives that give the bodies' velocities: each body's centre of mass and angle, and
/// each relabel entry, by each coordinate (in the order of `Equations::coordinates`).
pub(super) struct Rates {
    /// d com_x / d q_k and d com_z / d q_k [m per unit of q_k], per body.
    com: Vec<[Vec<Expr>; 2]>,
    /// d angle / d q_k [rad per unit of q_k], per body.
    angle: Vec<Vec<Expr>>,
    /// d R_j / d q_k, per relabel entry j.
    relabel: Vec<Vec<Expr>>,
}

impl Rates {
    /// The derivatives of `eq`'s bodies and relabel.
    pub(super) fn of(eq: &Equations) -> Rates {
        let by_q = |e: &Expr| -> Vec<Expr> { eq.coordinates.iter().map(|c| e.diff(c)).collect() };
        let relabel = eq.impact.as_ref().map_or_else(Vec::new, |imp| {
            imp.relabel_stance.iter().map(by_q).collect()
        });
        Rates {
            com: eq
                .bodies
                .iter()
                .map(|b| [by_q(&b.com[0]), by_q(&b.com[1])])
                .collect(),
            angle: eq.bodies.iter().map(|b| by_q(&b.angle)).collect(),
            relabel,
        }
    }

    /// The rate of body `b`'s angle [rad/s] at `q` for coordinate rates `u`.
    pub(super) fn angle_rate(&self, num: &Numbers, b: usize, q: &Point, u: &[f64]) -> Option<f64> {
        along(num, self.angle.get(b)?, q, u)
    }

    /// The coordinate rates after the relabel, dR/dq u at `q`; `entry`: one relabel entry's row
    /// replaced by the given rate (a candidate entry in its place).
    pub(super) fn relabelled(
        &self,
        num: &Numbers,
        q: &Point,
        u: &[f64],
        entry: Option<(usize, f64)>,
    ) -> Option<Vec<f64>> {
        self.relabel
            .iter()
            .enumerate()
            .map(|(j, row)| match entry {
                Some((k, rate)) if k == j => Some(rate),
                _ => along(num, row, q, u),
            })
            .collect()
    }

    /// The walker's kinetic energy [J] about its centre of mass at `q` moving with coordinate
    /// rates `u`, and its whole kinetic energy (the scale its difference is measured against).
    pub(super) fn kinetic(&self, num: &Numbers, q: &Point, u: &[f64]) -> Option<(f64, f64)> {
        let (mut mass, mut p, mut whole) = (0.0, [0.0; 2], 0.0);
        for (b, body) in num.eq.bodies.iter().enumerate() {
            let (m, i) = (num.value(&body.mass, q)?, num.value(&body.inertia, q)?);
            let v = [
                along(num, &self.com.get(b)?[0], q, u)?,
                along(num, &self.com.get(b)?[1], q, u)?,
            ];
            let w = self.angle_rate(num, b, q, u)?;
            mass += m;
            p = [p[0] + m * v[0], p[1] + m * v[1]];
            // T = m |v|^2 / 2 + I w^2 / 2 (planar, v of the centre of mass).
            whole += 0.5 * (m * (v[0] * v[0] + v[1] * v[1]) + i * w * w);
        }
        let about = if mass > 0.0 {
            whole - 0.5 * (p[0] * p[0] + p[1] * p[1]) / mass
        } else {
            whole
        };
        Some((about, whole))
    }
}

/// Coordinate-rate vectors along the directions the striking phase moves in (`directions`, the
/// columns z_k of its basis): each z_k and each z_j + z_k (j < k). A quadratic form in the rates
/// is fixed by its values on these n (n + 1) / 2 vectors, so two forms that differ differ on one
/// of them.
pub(super) fn generic_rates(directions: &[(String, Vec<f64>)]) -> Vec<Vec<f64>> {
    let z: Vec<&[f64]> = directions.iter().map(|(_, z)| z.as_slice()).collect();
    let mut out: Vec<Vec<f64>> = z.iter().map(|zk| zk.to_vec()).collect();
    for k in 0..z.len() {
        for j in 0..k {
            out.push(z[j].iter().zip(z[k]).map(|(a, b)| a + b).collect());
        }
    }
    out
}

/// sum_k d_k(q) u_k.
fn along(num: &Numbers, d: &[Expr], q: &Point, u: &[f64]) -> Option<f64> {
    d.iter()
        .zip(u)
        .try_fold(0.0, |s, (e, uk)| Some(s + num.value(e, q)? * uk))
}
