//! The ground's force on the stance contact, from the balance of linear momentum.
//!
//! In stance the walker is pinned to the ground at one contact; every other force on it is
//! gravity or internal (joint dampers, springs between its bodies). Newton's second law for the
//! whole walker then gives the contact force without the constraint multipliers:
//!
//!   F = sum_i m_i (a_i - g_vec),   g_vec = g (sin slope, -cos slope)   (x down the slope, z up
//!   from it: the gravity of P = sum m g (z cos slope - x sin slope)),
//!
//! with a_i = d/dt v_i = (dv_i/dq) q' + (dv_i/dq') q'' the acceleration of body i's centre of
//! mass, v_i = (dc_i/dq) q'. F is an expression in q, q' and q'' (symbols `NAME_ddot`); at run
//! time q'' is the flow's. Its z component is the normal force (positive: the ground pushes),
//! the one that may not turn negative for a gait to be feasible without the ground pulling. A
//! force that is not internal and not gravity (none of the models has one) would be missing here.

use super::kinematics::{time_derivative, BodyKinematics};
use super::scope::velocity;
use crate::expr::Expr;

/// Name of the acceleration symbol of coordinate `q`.
pub fn acceleration(q: &str) -> String {
    format!("{q}_ddot")
}

/// d/dt of an expression of q and q', along q' and q''.
fn rate_with_accelerations(f: &Expr, coordinates: &[String]) -> Expr {
    let mut terms = vec![time_derivative(f, coordinates)];
    for q in coordinates {
        let d = f.diff(&velocity(q));
        if !d.is_zero() {
            terms.push(d.mul(&Expr::symbol(&acceleration(q))));
        }
    }
    Expr::sum(&terms)
}

/// The ground's force (along the slope, normal to it) \[N\] on the stance contact.
pub fn stance_reaction(
    bodies: &[BodyKinematics],
    coordinates: &[String],
    g: &Expr,
    sin_slope: &Expr,
    cos_slope: &Expr,
) -> [Expr; 2] {
    let gravity = [g.mul(sin_slope), g.mul(cos_slope).neg()];
    let mut force = [Expr::zero(), Expr::zero()];
    for b in bodies.iter().filter(|b| !b.mass.is_zero()) {
        for (k, f) in force.iter_mut().enumerate() {
            let v = time_derivative(&b.com[k], coordinates);
            let a = rate_with_accelerations(&v, coordinates);
            *f = f.add(&b.mass.mul(&a.sub(&gravity[k])));
        }
    }
    force.map(|f| f.reduced())
}
