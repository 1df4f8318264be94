//! The heel-strike impact map from the extended-coordinate constraint form (eq. 8-22).
//!
//! Every body gets free planar coordinates `q_b = (x_b, z_b, theta_b)`: the position of its
//! reference point (its centre of mass, or the point the model names, as the paper's spoke tip in
//! eq. 12) and its angle; a point mass whose points all sit at its centre of mass gets no angle.
//! With `M-bar` the block-diagonal mass matrix of these coordinates (eq. 11-12) and `J_I` the
//! Jacobian of the constraints that hold through the impact (every joint of the tree, and the
//! striking contact at rest), the inelastic impact (eq. 8-9) is
//!
//! ```text
//! M-bar q'+ = M-bar q'- - J_I^T lambda,   J_I q'+ = 0
//! => lambda = (J_I M-bar^-1 J_I^T)^-1 J_I q'-,   q'+ = q'- - M-bar^-1 J_I^T lambda,
//! ```
//!
//! with `q'- = J_phi theta'-` from the stance kinematics `q = phi(theta)` (every body rigid at its
//! current shape through the impact: a point whose local coordinates depend on the coordinates,
//! a telescopic spoke's tip, is frozen where it is). The relabelling
//! `theta+ = R(q)` (eq. 5-6) is written in the extended coordinates, so `theta'+ = dR/dq q'+` and
//! `Xi = dR/dq (J_phi - M-bar^-1 J_I^T (J_I M-bar^-1 J_I^T)^-1 J_I J_phi)` (eq. 14). Substituting
//! the impact posture `theta = theta(alpha)` gives `Xi(alpha)` (eq. 15).

use super::error::DeriveError;
use super::floating_base::FloatingBase;
use super::kinematics::{local_points, time_derivative, Frame2d};
use super::scope::{canon, velocity};
use super::stance::Equations;
use crate::expr::{budget, Expr, Matrix};
use crate::model::{AttachTo, Impact as ImpactSpec, Model};
use std::collections::BTreeMap;

/// The extended-coordinate form of the impact, as functions of the stance coordinates.
#[derive(Clone, Debug)]
pub struct ExtendedImpact {
    /// Extended coordinate names (`frame1.x`, `frame1.z`, `frame1.theta`, ...).
    pub coordinates: Vec<String>,
    /// M-bar in the extended coordinates themselves (eq. 11-12).
    pub mass_matrix: Matrix,
    /// J_I in the extended coordinates (eq. 13, corrected: see ERRATA).
    pub constraint_jacobian: Matrix,
    /// What each constraint row holds (`joint frame2.hub = frame1.hub (x)`, ...).
    pub constraint_rows: Vec<String>,
    /// phi(theta): the extended coordinates in the stance coordinates.
    pub stance_map: Vec<Expr>,
    /// J_phi (N x n): `q'- = J_phi theta'-`, each body moving rigidly at its current shape. Equal
    /// to d phi / d theta unless a reference point's local coordinates depend on the coordinates.
    pub stance_jacobian: Matrix,
    /// M-bar(phi(theta)).
    pub mass_matrix_stance: Matrix,
    /// J_I(phi(theta)).
    pub constraint_jacobian_stance: Matrix,
    /// R(q) in the extended coordinates (eq. 5-6).
    pub relabel: Vec<Expr>,
    /// dR/dq at phi(theta) (n x N).
    pub relabel_jacobian_stance: Matrix,
    /// Rows of lambda that belong to the striking contact (x, z); for a telescopic strike both
    /// are its one row across the spoke.
    pub strike_rows: [usize; 2],
    /// A telescopic strike: the gradient `(u_z, -u_x)` of its row with respect to the contact
    /// point at the stance (the ground's impulse on the tip is `-lambda` times it); `None`: the
    /// rows are the contact's x and z.
    pub strike_across: Option<[Expr; 2]>,
}

/// The energy-loss coefficient (eq. 18-22), for two coordinates with `nu = theta2'/theta1'`.
#[derive(Clone, Debug)]
pub struct EnergyLoss {
    /// `2 K- / theta1'^2 = [1 nu] M [1 nu]^T` (eq. 18).
    pub kinetic_before: Expr,
    /// `2 K+ / theta1'^2 = [1 nu] Xi^T M+ Xi [1 nu]^T` (eq. 19).
    pub kinetic_after: Expr,
    /// eps = N_eps / D_eps (eq. 20).
    pub epsilon: Expr,
    /// N_eps, the numerator of eps (eq. 20).
    pub numerator: Expr,
    /// D_eps, the denominator of eps (eq. 20).
    pub denominator: Expr,
}

/// Xi in its null-space form `M+ Xi = B` (see `null_space_form`), kept where the flat Xi runs
/// past the derivation budget: both factors are the size of the stance mass matrix and about as
/// long, while the entries of `Xi = M+^-1 B` carry det M+ in every denominator and grow with the
/// number of links as that determinant does (a 4-link chain's flat Xi(alpha) prints 367 KB).
#[derive(Clone, Debug)]
pub struct NullSpaceForm {
    /// `M+ = Z^T M-bar Z` (n x n): the mass matrix of the post-impact stance in the post-impact
    /// rates, `2 K+ = theta'+^T M+ theta'+` [kg m^2 where both coordinates are angles].
    pub mass_after: Matrix,
    /// `B = Z^T M-bar J_phi` (n x n): the generalised momentum the impact keeps, per unit
    /// `theta'-` (`M+ theta'+ = B theta'-`) [kg m^2 where both coordinates are angles].
    pub momentum: Matrix,
}

impl NullSpaceForm {
    /// Both factors with `f` applied to each entry.
    pub fn try_map<E>(&self, f: impl Fn(&Expr) -> Result<Expr, E>) -> Result<NullSpaceForm, E> {
        Ok(NullSpaceForm {
            mass_after: self.mass_after.try_map(&f)?,
            momentum: self.momentum.try_map(&f)?,
        })
    }
}

/// The impact map.
#[derive(Clone, Debug)]
pub struct Impact {
    /// The striking contact.
    pub strike: String,
    /// The impact in the extended coordinates, from which Xi is reduced.
    pub extended: ExtendedImpact,
    /// Xi(theta-): theta'+ = Xi theta'- (eq. 14), as a function of the pre-impact coordinates;
    /// `None` when skipped (see `skipped`).
    pub xi: Option<Matrix>,
    /// Post-impact coordinates theta+ = R(phi(theta-)) (eq. 5-6).
    pub relabel_stance: Vec<Expr>,
    /// Impulse lambda = L(theta-) theta'- (constraint rows x n) [N s per rad/s].
    pub impulse: Option<Matrix>,
    /// Xi at the impact posture theta(alpha) (eq. 15).
    pub xi_posture: Option<Matrix>,
    /// Where Xi(theta-) is past the budget: its factors `M+ Xi = B` in every pre-impact state,
    /// when they are within it (the generated code solves the n x n system at run time).
    pub xi_factors: Option<NullSpaceForm>,
    /// The same factors at the impact posture, where Xi(alpha) is past the budget.
    pub xi_posture_factors: Option<NullSpaceForm>,
    /// lim Xi as each body inertia parameter -> 0 (eq. 16), by parameter.
    pub xi_limits: Vec<(String, Matrix)>,
    /// The posture: each coordinate in terms of the descriptors.
    pub posture: Vec<(String, Expr)>,
    /// Whether a strike behind the stance contact is ignored (see the model's `scuffing`).
    pub ignore_scuffing: bool,
    /// The energy-loss coefficient eps(nu) (eq. 18-22), derived only when the model file
    /// declares its velocity ratio (`[impact] energy_loss`); `None` also when skipped.
    pub energy_loss: Option<EnergyLoss>,
    /// The declared velocity ratio of eps (heel strike only), kept for the emitter also when eps
    /// was skipped (the generated code then computes eps from the run-time impact).
    pub velocity_ratio: Option<crate::model::VelocityRatio>,
    /// Symbolic steps abandoned past the derivation budget; the generated code solves them
    /// numerically at run time instead.
    pub skipped: Vec<Skipped>,
    /// No impulse: the map is the relabel alone, `Xi = dR/dq J_phi`.
    pub continuous: bool,
}

/// A symbolic step skipped because it needed more than the model's derivation budget.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// What was skipped.
    pub step: &'static str,
    /// The budget it exceeded [term operations] (`[limits] derivation_budget` in the model file).
    pub budget: u64,
}

/// The skipped step of Xi(theta-) (with the impulse).
const XI_STEP: &str = "impact map Xi(theta-) and impulse";
/// The skipped step of Xi(alpha).
const XI_POSTURE_STEP: &str = "impact map at the posture Xi(alpha)";

impl Impact {
    /// Whether the generated code solves the skipped step `k` from the symbolic factors
    /// `M+ Xi = B` (not the whole constraint form): both Xi(theta-) and Xi(alpha) come from
    /// the generated `impact_map`, which solves `xi_factors` where they exist (Xi(alpha) is
    /// `impact_map` at the posture's state).
    pub fn solved_from_factors(&self, k: &Skipped) -> bool {
        matches!(k.step, XI_STEP | XI_POSTURE_STEP) && self.xi_factors.is_some()
    }

    /// Each skipped step by name, with how the generated code stands in for it where that is
    /// not the whole constraint form's solve: Xi from its symbolic factors `M+ Xi = B`.
    pub fn skipped_steps(&self) -> Vec<String> {
        self.skipped
            .iter()
            .map(|k| {
                if self.solved_from_factors(k) {
                    format!("{} (Xi solved from its symbolic factors M+ Xi = B)", k.step)
                } else {
                    k.step.to_string()
                }
            })
            .collect()
    }
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} not derived symbolically (past the derivation budget of {} term operations; \
             solved at run time; raise `[limits] derivation_budget` to derive it)",
            self.step, self.budget
        )
    }
}

fn subst_err(model: &Model, what: &str, m: String) -> DeriveError {
    DeriveError::Substitution {
        file: model.file.clone(),
        message: format!("{what}: {m}"),
    }
}

fn singular(model: &Model, what: &str) -> DeriveError {
    DeriveError::Singular {
        file: model.file.clone(),
        what: what.into(),
        help: "check that the impact constraints are independent (each joint and the striking contact once) and every body has mass".into(),
    }
}

/// M-bar^-1 block by block, `None` if a block is singular.
fn block_inverse(mbar: &Matrix, blocks: &[(usize, usize)]) -> Option<Matrix> {
    let big_n = mbar.rows;
    let mut minv = Matrix::zeros(big_n, big_n);
    for &(a, b) in blocks {
        let mut blk = Matrix::zeros(b - a, b - a);
        for i in a..b {
            for j in a..b {
                blk.set(i - a, j - a, mbar.get(i, j).clone());
            }
        }
        let inv = blk.inverse()?;
        for i in a..b {
            for j in a..b {
                minv.set(i, j, inv.get(i - a, j - a).clone());
            }
        }
    }
    Some(minv)
}

/// What a plastic impact holds: the heel strike of `[impact]` (a new contact pinned, the old
/// stance contact released, a relabel) or a transition inside the step (the stance contact stays
/// pinned, joints lock, the coordinates keep their meaning).
pub(crate) struct Plastic<'a> {
    /// The contact the impact pins (heel strike), or `None`: the stance contact stays pinned.
    pub strike: Option<&'a str>,
    /// Joints held at their stops through the impact (their relative angle rate 0 after it).
    pub locks: &'a [String],
    /// theta+ = R(q), or `None`: each coordinate stays the angle it is.
    pub relabel: Option<&'a [(String, crate::model::Expression)]>,
    /// The impact posture (empty: none; then no Xi(alpha) and no eps).
    pub posture: &'a [(String, crate::model::Expression)],
    /// Whether a strike behind the stance contact is ignored.
    pub ignore_scuffing: bool,
    /// No impulse: the map is the relabel alone (`[impact] reset = "continuous"`).
    pub continuous: bool,
    /// The striking contact engages across its spoke only (`reset = "telescopic"`).
    pub telescopic: bool,
    /// Loaded telescopic spokes that keep their constraint through the impact (the `from`
    /// phase's).
    pub kept: Vec<(&'a str, &'a super::stance::SpokeEq)>,
}

impl<'a> Plastic<'a> {
    /// The heel strike of the model's `[impact]`.
    pub fn heel_strike(
        spec: &'a ImpactSpec,
        kept: Vec<(&'a str, &'a super::stance::SpokeEq)>,
    ) -> Self {
        Plastic {
            telescopic: spec.telescopic,
            kept,
            strike: Some(&spec.strike),
            locks: &spec.hold,
            relabel: Some(&spec.relabel),
            posture: &spec.posture,
            ignore_scuffing: spec.ignore_scuffing,
            continuous: spec.continuous,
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

pub(crate) fn derive_impact(
    model: &Model,
    eq: &Equations,
    spec: &Plastic,
) -> Result<Impact, DeriveError> {
    let n = eq.coordinates.len();
    // Each body's extended angle symbol, where it has one.
    let mut angle_of: BTreeMap<String, String> = BTreeMap::new();
    // Extended coordinates and the body points in them.
    let mut names: Vec<String> = Vec::new();
    let mut stance_map: Vec<Expr> = Vec::new();
    let mut stance_rates: Vec<Vec<Expr>> = Vec::new();
    let mut blocks: Vec<(usize, usize)> = Vec::new();
    let mut ext_points: BTreeMap<(String, String), [Expr; 2]> = BTreeMap::new();
    let mut kinetic = Expr::zero();
    for (body, kin) in model.bodies.iter().zip(&eq.bodies) {
        let local = local_points(model, body)?;
        let has_angle =
            !kin.inertia.is_zero() || local.values().any(|p| !p[0].is_zero() || !p[1].is_zero());
        let reference = body
            .extended_reference
            .clone()
            .unwrap_or_else(|| "com".into());
        let start = names.len();
        let (x, z, t) = (
            format!("{}.x", body.name),
            format!("{}.z", body.name),
            format!("{}.theta", body.name),
        );
        let ref_stance = kin
            .point(&reference)
            .expect("validated: reference point exists");
        // Rates of the extended coordinates in the stance motion, q'- = J_phi theta'-: the body
        // moves rigidly at its current shape, x_ref' = v_com + d(R p)/d theta_b theta_b' with the
        // reference point's local p held fixed (d(R [u, w])/d theta = R [-w, u]), because M-bar
        // reads v_com back as x_ref' - d(R p)/d theta_b theta_b'. For a constant p this is
        // d phi / d theta. For a p that depends on the coordinates (a telescopic spoke's tip
        // [-L1, 0]) d phi / d theta adds R dp/dL1 L1', and M-bar would lose the centre of
        // mass's velocity along the spoke from the pre-impact momentum.
        let p = &kin.local[&reference];
        let turn = kin.frame.rotate(&[p[1].neg(), p[0].clone()]);
        let rate = |k: usize| -> Vec<Expr> {
            eq.coordinates
                .iter()
                .map(|q| kin.com[k].diff(q).add(&turn[k].mul(&kin.angle.diff(q))))
                .collect()
        };
        names.push(x.clone());
        stance_map.push(ref_stance[0].clone());
        stance_rates.push(rate(0));
        names.push(z.clone());
        stance_map.push(ref_stance[1].clone());
        stance_rates.push(rate(1));
        let angle = if has_angle {
            angle_of.insert(body.name.clone(), t.clone());
            names.push(t.clone());
            stance_map.push(kin.angle.clone());
            stance_rates.push(eq.coordinates.iter().map(|q| kin.angle.diff(q)).collect());
            Expr::symbol(&t)
        } else {
            Expr::zero()
        };
        blocks.push((start, names.len()));
        let frame = Frame2d::new(&angle).map_err(|m| subst_err(model, &body.name, m))?;
        let r_ref = frame.rotate(&local[&reference]);
        let com = [
            Expr::symbol(&x).sub(&r_ref[0]),
            Expr::symbol(&z).sub(&r_ref[1]),
        ];
        for (pname, p) in &local {
            let d = frame.rotate(p);
            ext_points.insert(
                (body.name.clone(), pname.clone()),
                [com[0].add(&d[0]), com[1].add(&d[1])],
            );
        }
        // Kinetic energy in the extended velocities.
        let own: Vec<String> = names[start..].to_vec();
        let vx = time_derivative(&com[0], &own);
        let vz = time_derivative(&com[1], &own);
        let w = if has_angle {
            Expr::symbol(&velocity(&t))
        } else {
            Expr::zero()
        };
        kinetic = kinetic.add(
            &vx.mul(&vx)
                .add(&vz.mul(&vz))
                .mul(&kin.mass)
                .add(&w.mul(&w).mul(&kin.inertia))
                .mul(&Expr::ratio(1, 2)),
        );
    }
    let big_n = names.len();
    // M-bar = d2 K / dq' dq'   (eq. 11-12)
    let mut mbar = Matrix::zeros(big_n, big_n);
    for i in 0..big_n {
        let dk = kinetic.diff(&velocity(&names[i]));
        for j in 0..big_n {
            mbar.set(i, j, dk.diff(&velocity(&names[j])));
        }
    }
    // Constraints that hold through the impact: joints, then the striking contact.
    let mut rows: Vec<(String, Expr)> = Vec::new();
    for body in &model.bodies {
        if let AttachTo::Point {
            body: pb,
            point: pp,
        } = &body.attach.to
        {
            let a = &ext_points[&(body.name.clone(), body.attach.point.clone())];
            let b = &ext_points[&(pb.clone(), pp.clone())];
            for (k, axis) in ["x", "z"].iter().enumerate() {
                rows.push((
                    format!(
                        "joint {}.{} = {}.{} ({axis})",
                        body.name, body.attach.point, pb, pp
                    ),
                    a[k].sub(&b[k]),
                ));
            }
        }
    }
    // Welds: a body whose angle differs from its parent's by a constant (no coordinate between
    // them) turns with it through the impact, as it does in the stance kinematics.
    for (body, kin) in model.bodies.iter().zip(&eq.bodies) {
        let AttachTo::Point { body: pb, .. } = &body.attach.to else {
            continue;
        };
        let parent = eq.bodies.iter().find(|b| &b.name == pb).expect("validated");
        let rel = kin.angle.sub(&parent.angle);
        let constant = !rel.symbols().iter().any(|s| eq.coordinates.contains(s));
        if let (true, Some(a), Some(b)) = (constant, angle_of.get(&body.name), angle_of.get(pb)) {
            rows.push((
                format!("weld {} turns with {}", body.name, pb),
                Expr::symbol(a).sub(&Expr::symbol(b)),
            ));
        }
    }
    // Locked joints: the relative angle's rate is 0 after the impact.
    for lock in spec.locks {
        let joint = model
            .joints
            .iter()
            .find(|j| &j.name == lock)
            .expect("validated");
        let ends: Vec<&String> = joint
            .between
            .iter()
            .map(|b| {
                angle_of.get(b).ok_or_else(|| {
                    graph_err(
                        model,
                        format!("joint `{lock}`: body `{b}` has no angle of its own in the impact (a point mass)"),
                        "a joint locks the relative angle of two bodies that turn: give the body a point away from its centre of mass or an inertia",
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        rows.push((
            format!("lock {lock}"),
            Expr::symbol(ends[1]).sub(&Expr::symbol(ends[0])),
        ));
    }
    let root = model
        .bodies
        .iter()
        .find(|b| b.attach.to == AttachTo::Ground)
        .expect("validated: a root body");
    let contact = match spec.strike {
        Some(strike) => model
            .contacts
            .iter()
            .find(|c| c.name == strike)
            .expect("validated: strike contact exists"),
        None => model
            .contacts
            .iter()
            .find(|c| c.body == root.name && c.point == root.attach.point)
            .ok_or_else(|| {
                graph_err(
                    model,
                    format!(
                        "a transition keeps the stance contact {}.{} pinned, but no contact is declared there",
                        root.name, root.attach.point
                    ),
                    "declare the stance foot as a `[[contact]]` (its impulse is reported)",
                )
            })?,
    };
    // A loaded telescopic spoke: the hub c stays on the spoke's line through the anchor A,
    // `(c - A) x u = 0` with u = R(theta) p the spoke's offset (`stance.rs`), A held through the
    // impact (a constant of the extended coordinates).
    let across = |body: &str, point: &str, anchor: [Expr; 2]| {
        let c = &ext_points[&(body.to_string(), "com".to_string())];
        let tip = &ext_points[&(body.to_string(), point.to_string())];
        let u = [tip[0].sub(&c[0]), tip[1].sub(&c[1])];
        let row = c[0]
            .sub(&anchor[0])
            .mul(&u[1])
            .sub(&c[1].sub(&anchor[1]).mul(&u[0]));
        (row, [u[1].clone(), u[0].neg()])
    };
    for (name, sp) in &spec.kept {
        let (row, _) = across(&sp.body, &sp.point, [sp.anchor.clone(), Expr::zero()]);
        rows.push((format!("spoke {name} keeps its tip (across)"), row));
    }
    let strike_rows;
    let mut strike_anchor = BTreeMap::new();
    let mut strike_across = None;
    let tip = &ext_points[&(contact.body.clone(), contact.point.clone())];
    if spec.telescopic {
        // Across the striking spoke only, its anchor the tip's place at the impact: written
        // with stand-ins `__ax`, `__az` held constant, then put at the tip after the Jacobian.
        strike_rows = [rows.len(), rows.len()];
        let (row, dir) = across(
            &contact.body,
            &contact.point,
            [Expr::symbol("__ax"), Expr::symbol("__az")],
        );
        strike_anchor.insert("__ax".to_string(), tip[0].clone());
        strike_anchor.insert("__az".to_string(), tip[1].clone());
        rows.push((format!("spoke {} at rest (across)", contact.name), row));
        strike_across = Some(dir);
    } else {
        strike_rows = [rows.len(), rows.len() + 1];
        let held = if spec.strike.is_some() {
            "at rest"
        } else {
            "stays"
        };
        for (k, axis) in ["x", "z"].iter().enumerate() {
            rows.push((
                format!("contact {} {held} ({axis})", contact.name),
                tip[k].clone(),
            ));
        }
    }
    let m_rows = rows.len();
    let mut jac = Matrix::zeros(m_rows, big_n);
    for (r, (_, c)) in rows.iter().enumerate() {
        for (j, q) in names.iter().enumerate() {
            let d = c
                .diff(q)
                .subst(&strike_anchor)
                .map_err(|x| subst_err(model, "spoke constraint", x))?;
            jac.set(r, j, d);
        }
    }
    // Substitute the stance kinematics q = phi(theta).
    let phi: BTreeMap<String, Expr> = names
        .iter()
        .cloned()
        .zip(stance_map.iter().cloned())
        .collect();
    let at_stance = |m: &Matrix, what: &str| {
        m.try_map(|e| e.subst(&phi))
            .map_err(|x| subst_err(model, what, x))
    };
    let mbar_s = at_stance(&mbar, "extended mass matrix")?;
    let jac_s = at_stance(&jac, "constraint Jacobian")?;
    let jphi = Matrix::from_rows(stance_rates);
    // Relabelling theta+ = R(q) and theta'+ = dR/dq q'+.
    let mut relabel = Vec::new();
    match spec.relabel {
        Some(r) => {
            for (_, e) in r {
                relabel.push(canon(model, e)?);
            }
        }
        // Each coordinate is the extended angle of the body that turns with exactly it.
        None => {
            for q in &eq.coordinates {
                let body = model
                    .bodies
                    .iter()
                    .zip(&eq.bodies)
                    .find(|(b, k)| k.angle == Expr::symbol(q) && angle_of.contains_key(&b.name))
                    .ok_or_else(|| {
                        graph_err(
                            model,
                            format!("coordinate `{q}` is not the angle of one body, so a transition cannot map it through the impact"),
                            "make each coordinate the `angle` of some body (a relative angle as the difference of two bodies' angles)",
                        )
                    })?;
                relabel.push(Expr::symbol(&angle_of[&body.0.name]));
            }
        }
    }
    let mut drdq = Matrix::zeros(n, big_n);
    for (i, r) in relabel.iter().enumerate() {
        for (j, q) in names.iter().enumerate() {
            drdq.set(i, j, r.diff(q));
        }
    }
    let drdq_s = at_stance(&drdq, "relabelling Jacobian")?;
    // `strike.x`, `strike.z`: the striking contact's place, the new origin. Held through the
    // event, it is a constant of dR/dq; in the positions it is the contact's place before it.
    let strike_at = match spec.strike {
        Some(s) => {
            let c = eq.contacts.iter().find(|c| c.name == s).expect("validated");
            BTreeMap::from([
                ("strike.x".to_string(), c.x.clone()),
                ("strike.z".to_string(), c.z.clone()),
            ])
        }
        None => BTreeMap::new(),
    };
    let relabel_stance: Vec<Expr> = relabel
        .iter()
        .map(|r| {
            r.subst(&phi)
                .and_then(|r| r.subst(&strike_at))
                .map_err(|x| subst_err(model, "relabelling", x))
        })
        .collect::<Result<_, _>>()?;
    let extended = ExtendedImpact {
        coordinates: names,
        mass_matrix: mbar,
        constraint_jacobian: jac,
        constraint_rows: rows.into_iter().map(|(s, _)| s).collect(),
        stance_map,
        stance_jacobian: jphi,
        mass_matrix_stance: mbar_s,
        constraint_jacobian_stance: jac_s,
        relabel,
        relabel_jacobian_stance: drdq_s,
        strike_rows,
        strike_across: match strike_across {
            Some([a, b]) => Some([
                a.subst(&phi)
                    .map_err(|x| subst_err(model, "spoke direction", x))?,
                b.subst(&phi)
                    .map_err(|x| subst_err(model, "spoke direction", x))?,
            ]),
            None => None,
        },
    };
    // The impact posture theta = theta(alpha)   (eq. 15)
    let mut posture = Vec::new();
    let mut post: BTreeMap<String, Expr> = BTreeMap::new();
    for (name, e) in spec.posture {
        let v = canon(model, e)?;
        post.insert(name.clone(), v.clone());
        posture.push((name.clone(), v));
    }
    if spec.continuous {
        let strike = contact.name.clone();
        return continuous_impact(
            strike,
            extended,
            relabel_stance,
            posture,
            &post,
            spec,
            model,
        );
    }
    let (mbar_s, jac_s, jphi, drdq_s) = (
        &extended.mass_matrix_stance,
        &extended.constraint_jacobian_stance,
        &extended.stance_jacobian,
        &extended.relabel_jacobian_stance,
    );
    // A posture entry that cannot go into a sine (`0.1 - alpha`, `alpha/2`) fails here, at the
    // first matrix it enters: the error is located at that entry of `posture`.
    let at_posture = |m: &Matrix, what: &str| {
        m.try_map(|e| e.subst(&post)).map_err(|x| {
            let entry = spec.posture.iter().find(|(n, _)| {
                x.contains(&format!("substituting `{n}`:"))
                    && post
                        .get(n)
                        .is_some_and(|v| crate::expr::trig::cos(v).is_err())
            });
            match entry {
                Some((n, e)) => DeriveError::Expression {
                    file: model.file.clone(),
                    position: e.position,
                    message: format!(
                        "the posture's `{n}` cannot be put into the equations ({what}): {x}"
                    ),
                    help: "an angle of the posture enters sines and cosines: write it as a sum of \
                           integer multiples of the descriptors and a multiple of pi/2 \
                           (`-alpha`, `2*alpha`, `pi/2 - alpha`)"
                        .into(),
                },
                None => subst_err(model, what, x),
            }
        })
    };
    let translational: Vec<usize> = blocks.iter().flat_map(|&(a, _)| [a, a + 1]).collect();
    let budget = model.limits.derivation_budget as u64;
    let mut skipped = Vec::new();
    let skip =
        |skipped: &mut Vec<Skipped>, step: &'static str| skipped.push(Skipped { step, budget });
    // The same impact in the tree's own coordinates with a floating base (floating_base.rs), a
    // much smaller system, used where the per-body form runs past the budget.
    let fb = FloatingBase {
        coordinates: &eq.coordinates,
        bodies: &eq.bodies,
        contact: (&contact.body, &contact.point),
        locks: spec
            .locks
            .iter()
            .map(|lock| {
                let j = model.joints.iter().find(|j| &j.name == lock);
                let j = j.expect("validated");
                (j.between[0].as_str(), j.between[1].as_str())
            })
            .collect(),
        relabel_jacobian: drdq_s,
        stance_jacobian: jphi,
        x_rows: blocks.iter().map(|&(a, _)| a).collect(),
    };
    // Xi(theta-) and the impulse, in every pre-impact state (eq. 14).
    let general = budget::within(budget, || {
        solve_impact(model, mbar_s, jac_s, jphi, drdq_s, &translational, &blocks)
            .map(|(xi, impulse)| (xi.map(Expr::reduced), impulse.map(Expr::reduced)))
    })
    .transpose()
    .map_err(|e| locate_singular(model, eq, e))?;
    let (xi, impulse) = match general {
        Some((xi, impulse)) => (Some(xi), Some(impulse)),
        // Past the budget in the per-body form: the same map in the tree's own coordinates with
        // a floating base (floating_base.rs), a much smaller system, where the forms agree.
        None => {
            // Where the per-body solve is the null-space one (no welds, no locks) it already
            // solves the post-impact mass matrix M+ = Z^T M-bar Z, the same n x n system this
            // form would solve: only where it needs the projector form does this one gain.
            let null_space_shaped =
                jac_s.rows + n == mbar_s.rows && translational.len() == jac_s.rows;
            let solved =
                if fb.rigid() && !null_space_shaped && spec.kept.is_empty() && !spec.telescopic {
                    budget::within(budget, || fb.solve(None)).flatten()
                } else {
                    None
                };
            match solved {
                // The impulse stays with the run-time solve (see floating_base.rs).
                Some(xi) => {
                    skip(&mut skipped, "impulse");
                    (Some(xi), None)
                }
                None => {
                    skip(&mut skipped, XI_STEP);
                    (None, None)
                }
            }
        }
    };
    // Past the budget, Xi keeps its null-space factors M+ Xi = B where they fit within it: the
    // generated code solves that n x n system at run time.
    let factors = |m: &Matrix, j: &Matrix, p: &Matrix, r: &Matrix| {
        budget::within(budget, || {
            null_space_form(m, j, p, r, &translational).map(|(_, f)| NullSpaceForm {
                mass_after: f.mass_after.map(Expr::reduced),
                momentum: f.momentum.map(Expr::reduced),
            })
        })
        .flatten()
    };
    let xi_factors = match xi {
        Some(_) => None,
        None => factors(mbar_s, jac_s, jphi, drdq_s),
    };
    // Xi at the posture (eq. 15): from Xi(theta-), or solved at the posture (one angle, smaller).
    let has_posture = !spec.posture.is_empty();
    let per_body_at_posture = || {
        let (m, j, p, r) = (
            at_posture(mbar_s, "M-bar at the impact posture")?,
            at_posture(jac_s, "J_I at the impact posture")?,
            at_posture(jphi, "J_phi at the impact posture")?,
            at_posture(drdq_s, "dR/dq at the impact posture")?,
        );
        solve_impact(model, &m, &j, &p, &r, &translational, &blocks)
            .map(|(xi, _)| xi.map(Expr::reduced))
    };
    let xi_posture = if !has_posture {
        None
    } else {
        budget::within(budget, || match &xi {
            Some(xi) => at_posture(xi, "Xi at the impact posture").map(|m| m.map(Expr::reduced)),
            None if fb.rigid() && spec.kept.is_empty() && !spec.telescopic => {
                match fb.solve(Some(&post)) {
                    Some(xi) => Ok(xi),
                    None => per_body_at_posture(),
                }
            }
            None => per_body_at_posture(),
        })
        .transpose()?
    };
    if xi_posture.is_none() && has_posture {
        skip(&mut skipped, XI_POSTURE_STEP);
    }
    let xi_posture_factors = match (&xi_posture, &xi_factors) {
        (Some(_), _) => None,
        _ if !has_posture => None,
        (None, Some(f)) => budget::within(budget, || {
            f.try_map(|e| e.subst(&post).map(|e| e.reduced()))
                .map_err(|x| subst_err(model, "M+ and B at the impact posture", x))
        })
        .transpose()?,
        (None, None) => factors(
            &at_posture(mbar_s, "M-bar at the impact posture")?,
            &at_posture(jac_s, "J_I at the impact posture")?,
            &at_posture(jphi, "J_phi at the impact posture")?,
            &at_posture(drdq_s, "dR/dq at the impact posture")?,
        ),
    };
    let mut xi_limits = Vec::new();
    for kin in xi_posture.iter().flat_map(|_| &eq.bodies) {
        let syms = kin.inertia.symbols();
        if syms.len() == 1
            && kin.inertia == Expr::symbol(&syms[0])
            && !xi_limits.iter().any(|(s, _)| s == &syms[0])
        {
            let xp = xi_posture.as_ref().expect("iterated only when present");
            let lim = budget::within(budget, || {
                xp.try_map(|e| e.limit_zero(&syms[0]))
                    .map_err(|x| subst_err(model, "limit of Xi", x))
            })
            .transpose()?;
            match lim {
                Some(lim) => xi_limits.push((syms[0].clone(), lim)),
                None => skip(&mut skipped, "limit of Xi(alpha) as an inertia vanishes"),
            }
        }
    }
    // Energy-loss coefficient (eq. 18-22): only for the heel strike of a model that declares
    // its velocity ratio (validation checked it names the model's two coordinates).
    let velocity_ratio = match spec.strike {
        Some(_) => model.impact.as_ref().and_then(|i| i.energy_loss.clone()),
        None => None,
    };
    let energy_loss = match (&xi_posture, &velocity_ratio) {
        (Some(xi_posture), Some(vr)) => {
            let el = budget::within(budget, || {
                energy_loss(model, eq, xi_posture, &relabel_stance, &post, vr)
            })
            .transpose()?;
            if el.is_none() {
                skip(&mut skipped, "energy-loss coefficient eps");
            }
            el
        }
        (None, Some(_)) if has_posture => {
            skip(&mut skipped, "energy-loss coefficient eps");
            None
        }
        _ => None,
    };
    Ok(Impact {
        strike: contact.name.clone(),
        extended,
        xi,
        relabel_stance,
        impulse,
        xi_posture,
        xi_factors,
        xi_posture_factors,
        xi_limits,
        posture,
        ignore_scuffing: spec.ignore_scuffing,
        energy_loss,
        velocity_ratio,
        skipped,
        continuous: false,
    })
}

/// An event without impulse: the extended velocities go through unchanged, `theta'+ = dR/dq
/// J_phi theta'-`, so `Xi = dR/dq J_phi`; the impulse is zero.
/// `posture` and `post` are the impact posture as a list and as a substitution.
fn continuous_impact(
    strike: String,
    extended: ExtendedImpact,
    relabel_stance: Vec<Expr>,
    posture: Vec<(String, Expr)>,
    post: &BTreeMap<String, Expr>,
    spec: &Plastic,
    model: &Model,
) -> Result<Impact, DeriveError> {
    let xi = extended
        .relabel_jacobian_stance
        .mul(&extended.stance_jacobian)
        .map(Expr::reduced);
    let n = xi.cols;
    let xi_posture = if posture.is_empty() {
        None
    } else {
        Some(
            xi.try_map(|e| e.subst(post))
                .map_err(|x| subst_err(model, "Xi at the impact posture", x))?
                .map(Expr::reduced),
        )
    };
    Ok(Impact {
        strike,
        impulse: Some(Matrix::zeros(extended.constraint_rows.len(), n)),
        extended,
        xi: Some(xi),
        relabel_stance,
        xi_posture,
        xi_factors: None,
        xi_posture_factors: None,
        xi_limits: Vec::new(),
        posture,
        ignore_scuffing: spec.ignore_scuffing,
        energy_loss: None,
        velocity_ratio: None,
        skipped: Vec::new(),
        continuous: true,
    })
}

/// The impact from the projector form (eq. 8-9): `lambda = (J M^-1 J^T)^-1 J q'-`,
/// `q'+ = q'- - M^-1 J^T lambda`, with `q'- = J_phi theta'-`; when a block of M-bar is singular
/// (a body with a massless angle) the whole constraint form `[M J^T; J 0]` is solved instead.
/// Returns the impulse and `q'+` per unit `theta'-`.
fn projector_solve(
    model: &Model,
    mbar_s: &Matrix,
    jac_s: &Matrix,
    jphi: &Matrix,
    blocks: &[(usize, usize)],
) -> Result<(Matrix, Matrix), DeriveError> {
    let big_n = mbar_s.rows;
    let m_rows = jac_s.rows;
    let n = jphi.cols;
    Ok(match block_inverse(mbar_s, blocks) {
        // lambda = (J M^-1 J^T)^-1 J J_phi theta'-;  q'+ = (J_phi - M^-1 J^T L) theta'-
        Some(minv) => {
            let minv_jt = minv.mul(&jac_s.transpose());
            let a = jac_s.mul(&minv_jt);
            let impulse = a
                .solve(&jac_s.mul(jphi))
                .ok_or_else(|| singular(model, "the impact constraint system J M^-1 J^T"))?;
            let qplus = jphi.sub(&minv_jt.mul(&impulse));
            (impulse, qplus)
        }
        // A body with a massless angle (a point mass on spokes): solve the whole constraint form
        // [M J^T; J 0] [q'+; lambda] = [M q'-; 0] instead (eq. 8-9 as written).
        None => {
            let size = big_n + m_rows;
            let mut kkt = Matrix::zeros(size, size);
            for i in 0..big_n {
                for j in 0..big_n {
                    kkt.set(i, j, mbar_s.get(i, j).clone());
                }
            }
            for r in 0..m_rows {
                for j in 0..big_n {
                    kkt.set(big_n + r, j, jac_s.get(r, j).clone());
                    kkt.set(j, big_n + r, jac_s.get(r, j).clone());
                }
            }
            let mq = mbar_s.mul(jphi);
            let mut rhs = Matrix::zeros(size, n);
            for i in 0..big_n {
                for j in 0..n {
                    rhs.set(i, j, mq.get(i, j).clone());
                }
            }
            let sol = kkt
                .solve(&rhs)
                .ok_or_else(|| singular(model, "the impact constraint form [M J^T; J 0]"))?;
            (sol.rows_range(big_n, size), sol.rows_range(0, big_n))
        }
    })
}

/// The impact on the null space of the constraints (the same solution, in a form that stays
/// small): the velocities that satisfy every impact constraint `J q' = 0` are `q' = Z theta'+`
/// with `[J; dR/dq] Z = [0; I]`, the post-impact stance kinematics (for a tree, `[J; dR/dq]` is
/// triangular up to signs and `Z` is polynomial). Projecting the momentum balance
/// `M (q'+ - q'-) = J^T lambda` onto them removes the impulse, since `J Z = 0`:
///
/// ```text
/// Z^T M Z theta'+ = Z^T M J_phi theta'-   =>   Xi = M+^-1 Z^T M J_phi,  M+ = Z^T M Z,
/// ```
///
/// one n x n solve whose denominator is det M+ (the projector form inverts `J M^-1 J^T`, as large
/// as the constraints, and its entries carry every body's mass and inertia in denominators).
/// The impulse follows from the translational rows of `J^T lambda = M (q'- - q'+)`: the x and
/// z columns of J hold only +-1 (each joint row is a difference of two bodies' points, the
/// strike row one body's point), a tree's incidence matrix, so that square system is solved
/// with unit pivots. `None` where the shapes do not allow it (a relabelling with constant rows,
/// more impact constraints than the tree has joints); the caller then uses the projector form.
fn null_space_solve(
    mbar_s: &Matrix,
    jac_s: &Matrix,
    jphi: &Matrix,
    drdq_s: &Matrix,
    translational: &[usize],
) -> Option<(Matrix, Matrix)> {
    let (z, form) = null_space_form(mbar_s, jac_s, jphi, drdq_s, translational)?;
    let (y, det) = form.mass_after.solve_fraction_free(&form.momentum)?;
    let xi = y.try_map(|e| e.div(&det).ok_or(())).ok()?;
    let impulse = tree_impulse(mbar_s, jac_s, jphi, &z.mul(&xi), translational)?;
    Some((xi, impulse))
}

/// The null space `Z` of the impact constraints (see [`null_space_solve`]) and the factors of
/// `M+ Xi = B`: `M+ = Z^T M Z`, `B = Z^T M J_phi`. `None` where the shapes do not allow it.
fn null_space_form(
    mbar_s: &Matrix,
    jac_s: &Matrix,
    jphi: &Matrix,
    drdq_s: &Matrix,
    translational: &[usize],
) -> Option<(Matrix, NullSpaceForm)> {
    let (big_n, m_rows, n) = (mbar_s.rows, jac_s.rows, jphi.cols);
    if m_rows + n != big_n || translational.len() != m_rows {
        return None;
    }
    let mut square = Matrix::zeros(big_n, big_n);
    let mut rhs = Matrix::zeros(big_n, n);
    for j in 0..big_n {
        for r in 0..m_rows {
            square.set(r, j, jac_s.get(r, j).clone());
        }
        for i in 0..n {
            square.set(m_rows + i, j, drdq_s.get(i, j).clone());
        }
    }
    for i in 0..n {
        rhs.set(m_rows + i, i, Expr::one());
    }
    let z = square.solve(&rhs)?;
    let mz = mbar_s.mul(&z);
    let mass_after = z.transpose().mul(&mz);
    let momentum = mz.transpose().mul(jphi);
    Some((
        z,
        NullSpaceForm {
            mass_after,
            momentum,
        },
    ))
}

/// The impulse per unit `theta'-` from `q'+` (per unit `theta'-`): the translational rows of
/// `J^T lambda = M (q'- - q'+)`, whose x and z columns of J hold only +-1 (each joint row a
/// difference of two bodies' points, the strike row one body's point: a tree's incidence
/// matrix), a square system solved with unit pivots. `None` where J has other rows than the
/// translational coordinates (welds, locks).
fn tree_impulse(
    mbar_s: &Matrix,
    jac_s: &Matrix,
    jphi: &Matrix,
    qplus: &Matrix,
    translational: &[usize],
) -> Option<Matrix> {
    let m_rows = jac_s.rows;
    if translational.len() != m_rows {
        return None;
    }
    // J_t^T lambda = [M (J_phi - Z Xi)]_t on the translational coordinates t.
    let momentum_change = mbar_s.mul(&jphi.sub(qplus));
    let n = jphi.cols;
    let mut jt_t = Matrix::zeros(m_rows, m_rows);
    let mut rhs_t = Matrix::zeros(m_rows, n);
    for (row, &c) in translational.iter().enumerate() {
        for r in 0..m_rows {
            jt_t.set(row, r, jac_s.get(r, c).clone());
        }
        for j in 0..n {
            rhs_t.set(row, j, momentum_change.get(c, j).clone());
        }
    }
    jt_t.solve(&rhs_t)
}

/// A singular impact system located at its cause when it is the common one: a body with no
/// inertia whose points lie off its centre of mass (so it has an angle among the extended
/// coordinates) while every point of it that a constraint holds (its attachment, a child's
/// attachment, the strike) is its centre of mass, so nothing sets its spin.
fn locate_singular(model: &Model, eq: &Equations, e: DeriveError) -> DeriveError {
    let DeriveError::Singular { file, what, .. } = &e else {
        return e;
    };
    let strike = model
        .impact
        .as_ref()
        .and_then(|i| model.contacts.iter().find(|c| c.name == i.strike));
    let at_com = |k: &super::kinematics::BodyKinematics, point: &str| {
        k.local
            .get(point)
            .is_none_or(|p| p[0].is_zero() && p[1].is_zero())
    };
    let suspect = model.bodies.iter().zip(&eq.bodies).find(|(b, k)| {
        let held = std::iter::once(b.attach.point.as_str())
            .chain(model.bodies.iter().filter_map(|c| match &c.attach.to {
                AttachTo::Point { body, point } if *body == b.name => Some(point.as_str()),
                _ => None,
            }))
            .chain(
                strike
                    .filter(|c| c.body == b.name)
                    .map(|c| c.point.as_str()),
            );
        k.inertia.is_zero()
            && k.local.values().any(|p| !p[0].is_zero() || !p[1].is_zero())
            && held.into_iter().all(|p| at_com(k, p))
    });
    match suspect {
        Some((body, _)) => DeriveError::Expression {
            file: file.clone(),
            position: body.inertia.position,
            message: format!(
                "{what} is singular: body `{}` has no inertia but points away from its centre of mass, and the impact constraints do not fix its rotation",
                body.name
            ),
            help: format!(
                "give `{}` an inertia, or put its points at its centre of mass (a point mass has no angle)",
                body.name
            ),
        },
        None => e,
    }
}

/// Xi and the impulse per unit `theta'-`: the null-space form where its shapes allow, the
/// projector form otherwise.
fn solve_impact(
    model: &Model,
    mbar_s: &Matrix,
    jac_s: &Matrix,
    jphi: &Matrix,
    drdq_s: &Matrix,
    translational: &[usize],
    blocks: &[(usize, usize)],
) -> Result<(Matrix, Matrix), DeriveError> {
    if let Some(r) = null_space_solve(mbar_s, jac_s, jphi, drdq_s, translational) {
        return Ok(r);
    }
    let (impulse, qplus) = projector_solve(model, mbar_s, jac_s, jphi, blocks)?;
    Ok((drdq_s.mul(&qplus), impulse))
}

/// eps = K+ / K- at the posture for the declared ratio `nu = q_b'/q_a'` (eq. 18-22): the
/// pre-impact velocities are `q_a' = 1, q_b' = nu` (eps does not depend on their scale).
fn energy_loss(
    model: &Model,
    eq: &Equations,
    xi_posture: &Matrix,
    relabel_stance: &[Expr],
    post: &BTreeMap<String, Expr>,
    ratio: &crate::model::VelocityRatio,
) -> Result<EnergyLoss, DeriveError> {
    let m_before = eq
        .mass_matrix
        .try_map(|e| e.subst(post))
        .map_err(|x| subst_err(model, "M at the impact posture", x))?;
    let after: BTreeMap<String, Expr> = eq
        .coordinates
        .iter()
        .cloned()
        .zip(relabel_stance.iter().map(|r| r.subst(post)))
        .map(|(k, v)| v.map(|v| (k, v)))
        .collect::<Result<_, _>>()
        .map_err(|x| subst_err(model, "post-impact posture", x))?;
    let m_after = eq
        .mass_matrix
        .try_map(|e| e.subst(&after))
        .map_err(|x| subst_err(model, "M after impact", x))?;
    let mut v = vec![Expr::zero(); eq.coordinates.len()];
    v[ratio.rates[0]] = Expr::one();
    v[ratio.rates[1]] = Expr::symbol(&ratio.ratio);
    let v = Matrix::column(v);
    let before = v.transpose().mul(&m_before).mul(&v).get(0, 0).clone();
    let xv = xi_posture.mul(&v);
    let after_k = xv.transpose().mul(&m_after).mul(&xv).get(0, 0).clone();
    let epsilon = after_k
        .div(&before)
        .ok_or_else(|| singular(model, "the pre-impact kinetic energy form"))?
        .reduced();
    let (numerator, denominator) = epsilon.numer_denom();
    Ok(EnergyLoss {
        kinetic_before: before,
        kinetic_after: after_k,
        epsilon,
        numerator,
        denominator,
    })
}
