//! The phases of a step in their own minimal coordinates, and the transitions between them.
//!
//! A phase locks some joints at their stops. A joint angle r(q) = angle(B) - angle(A) that is
//! linear in the coordinates with constant coefficients, r = sum_i a_i q_i + c, held at 0,
//! eliminates one coordinate: q_e = -(c + sum_{i != e} a_i q_i) / a_e (the last one r depends on).
//! The phase's configurations are then q = Z v + q0 with the free coordinates v and a constant Z
//! (n x m), and its Lagrangian L(Z v + q0, Z v') gives, by the chain rule (delta q = Z delta v),
//!
//! ```text
//! M_v = Z^T M(q) Z,   c_v = Z^T c(q, q'),   g_v = Z^T g(q),   S_v = Z^T S,   q' = Z v'
//! ```
//!
//! each entry with the eliminated coordinates substituted, so it is an expression of the phase's
//! own coordinates. The simulator keeps the full state `[q; q']` (the eliminated coordinates
//! follow the free ones), so a step is one state space from phase to phase; the energies of a
//! phase are the model's, evaluated where the locks hold, and its contact points are the model's
//! with the eliminated coordinates substituted (`PhaseEq::contact_points`, emitted in each locked
//! phase's module as `contact_positions` of its own coordinates).
//!
//! A transition (a joint reaching its stop) is a plastic impact from the extended-coordinate
//! form (`impact.rs`) with the stance contact kept pinned and the target phase's locks added.
//!
//! A rigid contact that lifts off into flight: a tree pinned at its stance foot has no flight
//! coordinates, so such a model floats its root (`attach = { ..., at = ["x", "z"] }`, as the
//! telescopic walker does) and pins the stance contact at the origin by two constraint rows,
//! its x and z (`pinned = ["CONTACT"]` in the phases that hold it): the constrained flow of
//! [`ConstraintEq`] with `C = (x_P, z_P)`, so `dC/dP = I` and the ground's force on the point is
//! `-lambda`. Its lift-off (`guard = { lift_off = "CONTACT" }`) is a transition whose guard is
//! that force's normal part falling through 0 ([`GuardEq::Unpin`]; the simulator takes its rate
//! by central differences, as it does the unilateral normal force's) and whose reset is
//! continuous (the rows are released). The heel strike may end several phases (`[impact] from =
//! ["stance", "flight"]`): the extended-coordinate impact pins the striking contact's x and z
//! and releases the old stance contact in either, so it is one map. A pin is engaged only by the
//! heel strike, whose relabel puts the striking contact at the origin.

use std::collections::BTreeMap;

use super::error::DeriveError;
use super::impact::{derive_impact, Impact, Plastic};
use super::kinematics::time_derivative;
use super::scope::{canon, velocity};
use super::stance::{potential_gradient, Equations};
use crate::expr::{Expr, Matrix};
use crate::model::{Guard, Model, Stop};

/// A joint: its angle in the coordinates and its stop.
#[derive(Clone, Debug)]
pub struct JointEq {
    /// Joint name, as in the model file.
    pub name: String,
    /// The joint angle r(q) \[rad\]: the second body's angle minus the first's.
    pub angle: Expr,
    /// The side of 0 the angle stays on.
    pub stop: Stop,
}

/// One continuous phase in its minimal coordinates.
#[derive(Clone, Debug)]
pub struct PhaseEq {
    /// Phase name, as in the model file (`stance` for a one-phase model).
    pub name: String,
    /// One-line description, from the model file.
    pub doc: String,
    /// Joints held at their stops.
    pub locked: Vec<String>,
    /// Indices (into the model's coordinates) of the phase's own coordinates v.
    pub free: Vec<usize>,
    /// The eliminated coordinates, each as an expression of the free ones: (index, q_e).
    pub slaved: Vec<(usize, Expr)>,
    /// Z (n x m), constant: q' = Z v'.
    pub basis: Matrix,
    /// M_v = Z^T M Z (m x m).
    pub mass_matrix: Matrix,
    /// c_v = Z^T c (m x 1).
    pub coriolis: Matrix,
    /// g_v = Z^T g (m x 1).
    pub gravity: Matrix,
    /// S_v = Z^T S (m x dampers).
    pub input: Matrix,
    /// Damper torques u with the eliminated coordinates substituted (dampers x 1) \[N m\].
    pub torque: Matrix,
    /// The springs acting in the phase, by name.
    pub springs: Vec<String>,
    /// The phase's potential energy P \[J\]: gravity and its springs, in the model's
    /// coordinates.
    pub potential: Expr,
    /// Indices (into the model's contacts) of the contacts watched in the phase.
    pub contacts: Vec<usize>,
    /// The constraints of the phase's loaded telescopic spokes (empty: a tree phase).
    pub constraints: Vec<ConstraintEq>,
    /// Every contact's point (x, z) \[m\] in the phase's own coordinates: the model's, with the
    /// eliminated coordinates substituted (the model's own without locks).
    pub contact_points: Vec<[Expr; 2]>,
}

/// A loaded telescopic spoke's constraint in a phase, for the run-time constrained dynamics
///
/// ```text
/// [M J^T; J 0] [q''; lambda] = [f; -J' q' - 2 w J q' - w^2 C]
/// ```
///
/// (`f = S u - c - g`, `w` the drift control's rate): J is dC/dq with the anchors' columns zero
/// (an anchor is no degree of freedom), `J' q' = sum_j d(J q')/dq_j q'_j`.
#[derive(Clone, Debug)]
pub struct ConstraintEq {
    /// What the row holds.
    pub held: Held,
    /// C(q) \[m\].
    pub value: Expr,
    /// dC/dq (n entries; 0 at anchors).
    pub jacobian: Vec<Expr>,
    /// J' q' \[m/s^2\], an expression of q and q'.
    pub bias: Expr,
}

/// What a constraint row of a phase holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// A loaded telescopic spoke (index into the model's springs): its hub on the line through
    /// its anchored tip.
    Spoke(usize),
    /// A pinned contact (index into the model's contacts) at the origin: its `axis` coordinate
    /// (0: x along the slope, 1: z normal to it) held at 0.
    Pin {
        /// Index into the model's contacts.
        contact: usize,
        /// 0: x, 1: z.
        axis: usize,
    },
}

impl ConstraintEq {
    /// The spring of a spoke's row.
    pub fn spoke(&self) -> Option<usize> {
        match self.held {
            Held::Spoke(s) => Some(s),
            Held::Pin { .. } => None,
        }
    }
}

impl PhaseEq {
    /// Indices (into the model's contacts) of the contacts the phase pins, in row order.
    pub fn pinned(&self) -> Vec<usize> {
        self.constraints
            .iter()
            .filter_map(|c| match c.held {
                Held::Pin { contact, axis: 0 } => Some(contact),
                _ => None,
            })
            .collect()
    }

    /// Whether the phase locks nothing.
    pub fn is_free(&self) -> bool {
        self.slaved.is_empty()
    }
    /// Whether only some of the model's springs act in the phase (its potential and g are then
    /// its own).
    pub fn has_own_springs(&self, eq: &Equations) -> bool {
        self.springs.len() != eq.springs.len()
    }
    /// Whether the phase's flow is the model's: it locks nothing, every spring acts and no
    /// spoke is loaded.
    pub fn has_model_flow(&self, eq: &Equations) -> bool {
        self.is_free() && !self.has_own_springs(eq) && self.constraints.is_empty()
    }
}

/// A transition inside the step.
#[derive(Clone, Debug)]
pub struct TransitionEq {
    /// Transition name, as in the model file.
    pub name: String,
    /// Index of the phase it ends.
    pub from: usize,
    /// Index of the phase it starts.
    pub to: usize,
    /// What fires it.
    pub guard: GuardEq,
    /// The plastic impact adding the target phase's new locks (identity relabel, the stance
    /// contact pinned); `None` when the target locks nothing new: the transition only releases
    /// constraints, and the state goes on continuously.
    pub reset: Option<Impact>,
}

/// A transition's guard.
#[derive(Clone, Debug)]
pub enum GuardEq {
    /// Index of the joint reaching its stop.
    Joint(usize),
    /// A pinned contact (index into the model's contacts) lifts off: the ground's normal force
    /// on it, from the phase's run-time solve, falls through 0.
    Unpin(usize),
    /// An expression of the coordinates crossing 0 (descriptors substituted).
    Expr {
        /// The guard function.
        expr: Expr,
        /// Fires rising through 0, or falling.
        rising: bool,
    },
}

impl GuardEq {
    /// The guard function g(q) (a joint's angle, or the expression) and whether it fires rising;
    /// `None` for a lift-off of a pinned contact (its guard is a force of the run-time solve).
    pub fn function(&self, joints: &[JointEq]) -> Option<(Expr, bool)> {
        match self {
            GuardEq::Joint(j) => Some((joints[*j].angle.clone(), joints[*j].stop == Stop::Max)),
            GuardEq::Expr { expr, rising } => Some((expr.clone(), *rising)),
            GuardEq::Unpin(_) => None,
        }
    }
}

fn graph_err(model: &Model, message: String, help: &str) -> DeriveError {
    DeriveError::Graph {
        file: model.file.clone(),
        message,
        help: help.into(),
    }
}

/// Each joint's angle in the stance coordinates.
pub(crate) fn joints(model: &Model, eq: &Equations) -> Vec<JointEq> {
    let angle = |b: &str| {
        eq.bodies
            .iter()
            .find(|k| k.name == b)
            .map(|k| k.angle.clone())
            .expect("validated: joint bodies exist")
    };
    model
        .joints
        .iter()
        .map(|j| JointEq {
            name: j.name.clone(),
            angle: angle(&j.between[1]).sub(&angle(&j.between[0])),
            stop: j.stop,
        })
        .collect()
}

/// The phase `p` of the model in its minimal coordinates.
fn phase(
    model: &Model,
    eq: &Equations,
    joints: &[JointEq],
    p: &crate::model::Phase,
) -> Result<PhaseEq, DeriveError> {
    let coords = &eq.coordinates;
    let n = coords.len();
    // Each eliminated coordinate q_e and its rate, in the coordinates still free.
    let mut sub: BTreeMap<String, Expr> = BTreeMap::new();
    for lock in &p.locked {
        let j = joints.iter().find(|j| &j.name == lock).expect("validated");
        let r = j.angle.subst(&sub).map_err(|m| graph_err(model, m, ""))?;
        let not_linear = || {
            graph_err(
                model,
                format!(
                    "phase `{}` locks joint `{lock}`, whose angle {} is not linear in the coordinates with constant coefficients",
                    p.name, j.angle
                ),
                "a lock eliminates one coordinate: make the joint angle a difference of coordinates (each body's `angle` a coordinate)",
            )
        };
        let Some((coeff, rest)) = linear_in(&r, coords).filter(|(_, c)| c.as_rational().is_some())
        else {
            return Err(not_linear());
        };
        let Some(e) = (0..n).rev().find(|&i| !coeff[i].is_zero()) else {
            return Err(graph_err(
                model,
                format!(
                    "phase `{}` locks joint `{lock}`, whose angle no longer depends on a free coordinate (locked twice?)",
                    p.name
                ),
                "lock joints whose angles are independent",
            ));
        };
        // q_e = -(rest + sum_{i != e} a_i q_i) / a_e
        let mut num = rest;
        for (i, q) in coords.iter().enumerate() {
            if i != e {
                num = num.add(&coeff[i].mul(&Expr::symbol(q)));
            }
        }
        let qe = num
            .neg()
            .div(&coeff[e])
            .expect("a nonzero rational coefficient");
        // The earlier eliminations' positions and rates in the coordinates still free.
        let one = BTreeMap::from([
            (coords[e].clone(), qe.clone()),
            (velocity(&coords[e]), time_derivative(&qe, coords)),
        ]);
        for s in sub.values_mut() {
            *s = s.subst(&one).map_err(|m| graph_err(model, m, ""))?;
        }
        sub.extend(one);
    }
    let slaved: Vec<(usize, Expr)> = (0..n)
        .filter_map(|i| Some((i, sub.get(&coords[i])?.clone())))
        .collect();
    let free: Vec<usize> = (0..n)
        .filter(|i| !slaved.iter().any(|(e, _)| e == i))
        .collect();
    let m = free.len();
    // Z: column k is d q / d v_k.
    let mut basis = Matrix::zeros(n, m);
    for i in 0..n {
        for (k, &f) in free.iter().enumerate() {
            let entry = match slaved.iter().find(|(e, _)| *e == i) {
                Some((_, qe)) => qe.diff(&coords[f]),
                None => Expr::int(i64::from(i == f)),
            };
            basis.set(i, k, entry);
        }
    }
    let at = |mat: &Matrix| {
        mat.try_map(|e| e.subst(&sub))
            .map_err(|m| graph_err(model, m, ""))
    };
    let zt = basis.transpose();
    let reduce = |mat: Matrix| mat.map(Expr::reduced);
    // The phase's own springs: P = P_gravity + theirs, g = dP/dq (the model's P and g when
    // every spring acts).
    let own_springs = p.springs.len() != eq.springs.len();
    if own_springs && eq.limit.is_some() {
        return Err(graph_err(
            model,
            format!(
                "phase `{}` has its own springs in a model declared as a limit (`limit = 0`)",
                p.name
            ),
            "the limit is taken of the model's equations, not of a phase's own potential: \
             let every spring act in every phase, or give the parameter a small value",
        ));
    }
    let (gravity, potential) = if own_springs {
        let mut v = eq.gravity_potential.clone();
        for s in eq.springs.iter().filter(|s| p.springs.contains(&s.name)) {
            v = v.add(&s.potential);
        }
        (potential_gradient(&v, coords, &eq.anchors), v)
    } else {
        (eq.gravity.clone(), eq.potential.clone())
    };
    // The loaded spokes: their constraints, and their tips are not watched (a loaded tip is
    // on the ground; its rest-length point is below it while the spring is compressed).
    let spokes: Vec<(usize, &super::stance::SpokeEq)> = eq
        .springs
        .iter()
        .enumerate()
        .filter(|(_, s)| p.springs.contains(&s.name))
        .filter_map(|(i, s)| Some((i, s.spoke.as_ref()?)))
        .collect();
    let pins: Vec<usize> = p
        .pinned
        .iter()
        .map(|c| {
            eq.contacts
                .iter()
                .position(|k| &k.name == c)
                .expect("validated")
        })
        .collect();
    // The root floats when its ground point's Jacobian d(at)/dq has rank 2 (some 2 x 2 minor is
    // not identically 0): it moves freely in x and z.
    let mut floats = false;
    if !pins.is_empty() {
        for at in model.bodies.iter().filter_map(|b| b.ground_at.as_ref()) {
            let (a, b) = (canon(model, &at[0])?, canon(model, &at[1])?);
            let (da, db): (Vec<Expr>, Vec<Expr>) =
                coords.iter().map(|q| (a.diff(q), b.diff(q))).unzip();
            floats |= (0..n)
                .any(|i| (i + 1..n).any(|j| !da[i].mul(&db[j]).sub(&da[j].mul(&db[i])).is_zero()));
        }
    }
    if pins.len() > 1 {
        return Err(graph_err(
            model,
            format!(
                "phase `{}` pins {} contacts, but each pinned contact is held at the origin",
                p.name,
                pins.len()
            ),
            "pin one contact per phase (the stance foot the heel strike's relabel puts at the origin)",
        ));
    }
    if !pins.is_empty() && !floats {
        return Err(graph_err(
            model,
            format!(
                "phase `{}` pins a contact, but the model's root does not float (its attach point is not at two coordinates)",
                p.name
            ),
            "a pinned contact holds a walker whose root floats: give the root body \
             `attach = { point = \"P\", to = \"ground\", at = [\"x\", \"z\"] }` (two coordinates)",
        ));
    }
    if !spokes.is_empty() && !p.locked.is_empty() {
        return Err(graph_err(
            model,
            format!(
                "phase `{}` locks joints and loads a telescopic spoke",
                p.name
            ),
            "a phase is either a tree with locks or a closed loop of loaded spokes; lock the \
             joints in a phase without spokes",
        ));
    }
    let free_coords: Vec<String> = coords
        .iter()
        .zip(&eq.anchors)
        .filter(|(_, a)| !**a)
        .map(|(q, _)| q.clone())
        .collect();
    let row = |held: Held, value: &Expr| {
        let jacobian: Vec<Expr> = coords
            .iter()
            .zip(&eq.anchors)
            .map(|(q, &a)| if a { Expr::zero() } else { value.diff(q) })
            .collect();
        // J q' = dC/dt; J' q' = its derivative along q at fixed q'.
        let jq = time_derivative(value, &free_coords);
        ConstraintEq {
            held,
            value: value.clone(),
            jacobian,
            bias: time_derivative(&jq, &free_coords),
        }
    };
    let mut constraints: Vec<ConstraintEq> = spokes
        .iter()
        .map(|&(i, sp)| row(Held::Spoke(i), &sp.constraint))
        .collect();
    // A pinned contact at the origin: its x and z, each held at 0.
    for &c in &pins {
        let k = &eq.contacts[c];
        constraints.push(row(
            Held::Pin {
                contact: c,
                axis: 0,
            },
            &k.x,
        ));
        constraints.push(row(
            Held::Pin {
                contact: c,
                axis: 1,
            },
            &k.z,
        ));
    }
    let contacts = eq
        .contacts
        .iter()
        .enumerate()
        .filter(|(_, c)| p.contacts.contains(&c.name) && !p.pinned.contains(&c.name))
        .filter(|(_, c)| {
            !spokes.iter().any(|(_, sp)| {
                let k = model.contacts.iter().find(|k| k.name == c.name);
                k.is_some_and(|k| k.body == sp.body && k.point == sp.point)
            })
        })
        .map(|(i, _)| i)
        .collect();
    // Without locks Z = I and nothing is substituted: the phase's M and c are the model's own
    // (reduced already), and so is g with every spring acting; S and u are reduced as the
    // projection reduced them.
    let project = |mat: &Matrix| -> Result<Matrix, DeriveError> {
        if sub.is_empty() {
            Ok(mat.clone())
        } else {
            Ok(reduce(zt.mul(&at(mat)?)))
        }
    };
    let mass_matrix = if sub.is_empty() {
        eq.mass_matrix.clone()
    } else {
        reduce(zt.mul(&at(&eq.mass_matrix)?).mul(&basis))
    };
    let gravity = if sub.is_empty() && own_springs {
        reduce(gravity)
    } else {
        project(&gravity)?
    };
    let contact_points = eq
        .contacts
        .iter()
        .map(|c| -> Result<[Expr; 2], DeriveError> {
            if sub.is_empty() {
                return Ok([c.x.clone(), c.z.clone()]);
            }
            let on = |e: &Expr| {
                e.subst(&sub)
                    .map(|e| e.reduced())
                    .map_err(|m| graph_err(model, m, ""))
            };
            Ok([on(&c.x)?, on(&c.z)?])
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PhaseEq {
        contact_points,
        name: p.name.clone(),
        doc: p.doc.clone(),
        locked: p.locked.clone(),
        mass_matrix,
        coriolis: project(&eq.coriolis)?,
        gravity,
        springs: p.springs.clone(),
        potential,
        contacts,
        constraints,
        input: if sub.is_empty() {
            reduce(eq.damping.input.clone())
        } else {
            project(&eq.damping.input)?
        },
        torque: reduce(at(&eq.damping.torque)?),
        free,
        slaved,
        basis,
    })
}

/// `e = sum_i a_i q_i + c` with rational constants a_i and a c free of the coordinates `coords`:
/// `Some((a, c))`, or `None` when `e` is not linear in them with constant coefficients.
pub(crate) fn linear_in(e: &Expr, coords: &[String]) -> Option<(Vec<Expr>, Expr)> {
    let mut rest = e.clone();
    let mut a = Vec::with_capacity(coords.len());
    for q in coords {
        let d = e.diff(q);
        d.as_rational()?;
        rest = rest.sub(&d.mul(&Expr::symbol(q)));
        a.push(d);
    }
    (!rest.symbols().iter().any(|s| coords.contains(s))).then_some((a, rest))
}

/// Every phase of the model.
pub(crate) fn phases(
    model: &Model,
    eq: &Equations,
    joints: &[JointEq],
) -> Result<Vec<PhaseEq>, DeriveError> {
    model
        .phases
        .iter()
        .map(|p| phase(model, eq, joints, p))
        .collect()
}

/// The index of the (validated) phase `name`.
fn phase_index(model: &Model, name: &str) -> usize {
    model
        .phases
        .iter()
        .position(|p| p.name == name)
        .expect("validated")
}

/// Every `[[fall]]` guard, descriptors substituted.
pub(crate) fn falls(
    model: &Model,
    eq: &Equations,
) -> Result<Vec<super::stance::FallEq>, DeriveError> {
    let index = |name: &str| phase_index(model, name);
    let mut out = Vec::new();
    for f in &model.falls {
        let GuardEq::Expr { expr, rising } = guard_eq(model, eq, &f.guard)? else {
            unreachable!("validated: a fall's guard is an expression or a lift-off");
        };
        out.push(super::stance::FallEq {
            name: f.name.clone(),
            doc: f.doc.clone(),
            phases: f.phases.iter().map(|p| index(p)).collect(),
            expr,
            rising,
        });
    }
    Ok(out)
}

/// A guard in the coordinates: a joint's stop, an expression (descriptors substituted), or a
/// spoke's lift-off `L - L0` rising through 0.
fn guard_eq(model: &Model, eq: &Equations, g: &Guard) -> Result<GuardEq, DeriveError> {
    Ok(match g {
        Guard::Joint(j) => GuardEq::Joint(
            model
                .joints
                .iter()
                .position(|k| &k.name == j)
                .expect("validated"),
        ),
        Guard::Expr { expr, rising } => GuardEq::Expr {
            expr: guard_expr(model, expr)?,
            rising: *rising,
        },
        Guard::Unpin(c) => GuardEq::Unpin(
            eq.contacts
                .iter()
                .position(|k| &k.name == c)
                .expect("validated"),
        ),
        Guard::LiftOff(s) => {
            let s = eq.springs.iter().find(|k| &k.name == s).expect("validated");
            GuardEq::Expr {
                expr: s.length.sub(&s.rest_length),
                rising: true,
            }
        }
    })
}

/// An expression guard in the coordinates: the descriptors by their expressions.
fn guard_expr(model: &Model, expr: &crate::model::Expression) -> Result<Expr, DeriveError> {
    let d: BTreeMap<String, Expr> = model
        .descriptors
        .iter()
        .map(|d| Ok((d.name.clone(), canon(model, &d.expr)?)))
        .collect::<Result<_, DeriveError>>()?;
    canon(model, expr)?
        .subst(&d)
        .map_err(|m| graph_err(model, m, ""))
}

/// Every transition inside the step, each with its plastic reset.
pub(crate) fn transitions(model: &Model, eq: &Equations) -> Result<Vec<TransitionEq>, DeriveError> {
    let index = |name: &str| phase_index(model, name);
    let mut out = Vec::new();
    for t in &model.transitions {
        let (from, to) = (index(&t.from), index(&t.to));
        let is_spoke = |name: &String| {
            eq.springs
                .iter()
                .any(|s| &s.name == name && s.spoke.is_some())
        };
        let loads = model.phases[to]
            .springs
            .iter()
            .find(|s| is_spoke(s) && !model.phases[from].springs.contains(s));
        if let Some(s) = loads {
            return Err(graph_err(
                model,
                format!(
                    "transition `{}` loads the telescopic spoke `{s}`, which phase `{}` does not",
                    t.name, t.from
                ),
                "a spoke is loaded by the heel strike (`[impact] reset = \"telescopic\"`) and \
                 released by a transition (`guard = { lift_off = \"SPOKE\" }`)",
            ));
        }
        if let Guard::LiftOff(s) = &t.guard {
            if model.phases[to].springs.contains(s) || !model.phases[from].springs.contains(s) {
                return Err(graph_err(
                    model,
                    format!(
                        "transition `{}` lifts off `{s}`: it must be loaded in `{}` and not in `{}`",
                        t.name, t.from, t.to
                    ),
                    "list the spoke in the `springs` of the phase it lifts off from only",
                ));
            }
        }
        let adds = model.phases[to]
            .locked
            .iter()
            .any(|l| !model.phases[from].locked.contains(l));
        let reset = if adds {
            Some(derive_impact(
                model,
                eq,
                &Plastic {
                    strike: None,
                    locks: &model.phases[to].locked,
                    relabel: None,
                    posture: &[],
                    ignore_scuffing: false,
                    continuous: false,
                    telescopic: false,
                    kept: Vec::new(),
                },
            )?)
        } else {
            None
        };
        let guard = guard_eq(model, eq, &t.guard)?;
        out.push(TransitionEq {
            name: t.name.clone(),
            from,
            to,
            guard,
            reset,
        });
    }
    Ok(out)
}
