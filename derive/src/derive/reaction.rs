//! The ground's force on the stance contact, from the balance of linear momentum.
//!
//! In stance the walker is pinned to the ground at one contact; every other force on it is
//! gravity or internal (joint dampers, springs between its bodies). Newton's second law for the
//! whole walker then gives the contact force without the constraint multipliers:
//!
//!   F = sum_i m_i (a_i - g_vec),   g_vec = g (sin slope, -cos slope)   (x down the slope, z up
//!   from it: the gravity of P = sum m g (z cos slope - x sin slope)),
//!
//! with a_i = d/dt v_i = (dv_i/dq) q' + (dc_i/dq) q'' the acceleration of body i's centre of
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

/// d^2/dt^2 of an expression `f` of q alone, along q' and q'': with v = sum_j (df/dq_j) q'_j,
/// its rate is sum_j dv/dq_j q'_j + sum_j (df/dq_j) q''_j (dv/dq'_j is df/dq_j, taken from the
/// gradient rather than differentiated again).
fn second_rate(f: &Expr, coordinates: &[String]) -> Expr {
    let gradient: Vec<Expr> = coordinates.iter().map(|q| f.diff(q)).collect();
    let along = |rates: &dyn Fn(&str) -> String| -> Vec<Expr> {
        gradient
            .iter()
            .zip(coordinates)
            .filter(|(d, _)| !d.is_zero())
            .map(|(d, q)| d.mul(&Expr::symbol(&rates(q))))
            .collect()
    };
    let v = Expr::sum(&along(&|q: &str| velocity(q)));
    let mut terms = vec![time_derivative(&v, coordinates)];
    terms.extend(along(&|q: &str| acceleration(q)));
    Expr::sum(&terms)
}

/// The ground's force (along the slope, normal to it) \[N\] on the stance contact.
///
/// The sum over the bodies is taken before differentiating: F = d^2/dt^2 (sum_i m_i c_i) -
/// (sum_i m_i) g_vec is the same force as the sum of each body's m_i (a_i - g_vec), with one
/// pair of time derivatives for the whole walker instead of one per body.
pub fn stance_reaction(
    bodies: &[BodyKinematics],
    coordinates: &[String],
    g: &Expr,
    sin_slope: &Expr,
    cos_slope: &Expr,
) -> [Expr; 2] {
    let gravity = [g.mul(sin_slope), g.mul(cos_slope).neg()];
    let massive: Vec<&BodyKinematics> = bodies.iter().filter(|b| !b.mass.is_zero()).collect();
    let total_mass = Expr::sum(
        massive
            .iter()
            .map(|b| b.mass.clone())
            .collect::<Vec<_>>()
            .iter(),
    );
    [0, 1].map(|k| {
        // The first moment of mass, sum_i m_i c_i [kg m].
        let moment: Vec<Expr> = massive.iter().map(|b| b.mass.mul(&b.com[k])).collect();
        let a = second_rate(&Expr::sum(moment.iter()), coordinates);
        a.sub(&total_mass.mul(&gravity[k])).reduced()
    })
}
