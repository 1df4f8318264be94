//! Planar kinematics of the body tree: positions of centres of mass and points, in the ground
//! frame (x down the slope, z normal to it, origin at the stance contact).
//!
//! A body's local point `[u, w]` sits at `com + u*e(theta) + w*f(theta)` with the body axis
//! `e(theta) = (sin theta, cos theta)` (up the body, tip to hub, when `theta = 0`) and
//! `f(theta) = (cos theta, -sin theta)` (forward, +x, when `theta = 0`).

use super::error::DeriveError;
use super::scope::canon;
use crate::expr::{trig, Expr};
use crate::model::{AttachTo, Body, Model};
use std::collections::BTreeMap;

/// `e(theta)` and `f(theta)` of one body angle.
#[derive(Clone, Debug)]
pub struct Frame2d {
    /// `e(theta) = (sin theta, cos theta)`: the body axis, up the body, when theta = 0.
    pub e: [Expr; 2],
    /// `f(theta) = (cos theta, -sin theta)`: forward, +x, when theta = 0.
    pub f: [Expr; 2],
}

impl Frame2d {
    /// The frame of `angle` \[rad\]; `Err` when its sine or cosine cannot be taken symbolically.
    pub fn new(angle: &Expr) -> Result<Self, String> {
        let (s, c) = (trig::sin(angle)?, trig::cos(angle)?);
        Ok(Frame2d {
            e: [s.clone(), c.clone()],
            f: [c, s.neg()],
        })
    }
    /// World offset of a local `[u, w]`.
    pub fn rotate(&self, p: &[Expr; 2]) -> [Expr; 2] {
        [
            p[0].mul(&self.e[0]).add(&p[1].mul(&self.f[0])),
            p[0].mul(&self.e[1]).add(&p[1].mul(&self.f[1])),
        ]
    }
}

/// A body's pose as functions of the generalized coordinates (or of extended coordinates).
#[derive(Clone, Debug)]
pub struct BodyKinematics {
    /// Body name, as in the model file.
    pub name: String,
    /// Mass \[kg\], an expression of parameters.
    pub mass: Expr,
    /// Moment of inertia about the centre of mass [kg m^2], an expression of parameters.
    pub inertia: Expr,
    /// Body angle \[rad\] from the slope normal.
    pub angle: Expr,
    /// Centre of mass (x, z) \[m\].
    pub com: [Expr; 2],
    /// Local coordinates `[u, w]` \[m\] of the named points (`com` included).
    pub local: BTreeMap<String, [Expr; 2]>,
    /// `e(angle)` and `f(angle)` of the body angle.
    pub frame: Frame2d,
}

impl BodyKinematics {
    /// World position of a named point.
    pub fn point(&self, name: &str) -> Option<[Expr; 2]> {
        let p = self.local.get(name)?;
        let d = self.frame.rotate(p);
        Some([self.com[0].add(&d[0]), self.com[1].add(&d[1])])
    }
}

fn err(model: &Model, body: &Body, message: String) -> DeriveError {
    DeriveError::Expression {
        file: model.file.clone(),
        position: body.angle.position,
        message: format!("body `{}`: {message}", body.name),
        help: "a body angle must be a linear combination of coordinates and angle parameters"
            .into(),
    }
}

/// Local points of a body, canonical.
pub(crate) fn local_points(
    model: &Model,
    body: &Body,
) -> Result<BTreeMap<String, [Expr; 2]>, DeriveError> {
    let mut local = BTreeMap::new();
    local.insert("com".to_string(), [Expr::zero(), Expr::zero()]);
    for (name, [u, w]) in &body.points {
        local.insert(name.clone(), [canon(model, u)?, canon(model, w)?]);
    }
    Ok(local)
}

/// Stance kinematics: every body placed through the tree from the ground contact.
pub fn stance_kinematics(model: &Model) -> Result<Vec<BodyKinematics>, DeriveError> {
    let mut out: Vec<BodyKinematics> = Vec::new();
    for body in &model.bodies {
        let angle = canon(model, &body.angle)?;
        let frame = Frame2d::new(&angle).map_err(|m| err(model, body, m))?;
        let local = local_points(model, body)?;
        let own = local
            .get(&body.attach.point)
            .cloned()
            .unwrap_or([Expr::zero(), Expr::zero()]);
        let own_world = frame.rotate(&own);
        // The attach point sits at `anchor`; the centre of mass is `anchor - R(theta) own`.
        let anchor = match &body.attach.to {
            // The root's attach point at the origin, or where `at` puts it (a floating base).
            AttachTo::Ground => match &body.ground_at {
                Some([x, z]) => [canon(model, x)?, canon(model, z)?],
                None => [Expr::zero(), Expr::zero()],
            },
            AttachTo::Point { body: b, point } => {
                let parent = out
                    .iter()
                    .find(|k| &k.name == b)
                    .expect("validated: parent declared earlier");
                parent.point(point).expect("validated: parent point exists")
            }
        };
        let com = [anchor[0].sub(&own_world[0]), anchor[1].sub(&own_world[1])];
        out.push(BodyKinematics {
            name: body.name.clone(),
            mass: canon(model, &body.mass)?,
            inertia: canon(model, &body.inertia)?,
            angle,
            com,
            local,
            frame,
        });
    }
    Ok(out)
}

/// Total time derivative of `f(q)` along the velocities `q_dot`.
pub fn time_derivative(f: &Expr, coordinates: &[String]) -> Expr {
    let terms: Vec<Expr> = coordinates
        .iter()
        .map(|q| f.diff(q))
        .zip(coordinates)
        .filter(|(d, _)| !d.is_zero())
        .map(|(d, q)| d.mul(&Expr::symbol(&super::scope::velocity(q))))
        .collect();
    Expr::sum(&terms)
}
