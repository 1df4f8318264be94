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
//! with `q'- = J_phi theta'-` from the stance kinematics `q = phi(theta)`. The relabelling
//! `theta+ = R(q)` (eq. 5-6) is written in the extended coordinates, so `theta'+ = dR/dq q'+` and
//! `Xi = dR/dq (J_phi - M-bar^-1 J_I^T (J_I M-bar^-1 J_I^T)^-1 J_I J_phi)` (eq. 14). Substituting
//! the impact posture `theta = theta(alpha)` gives `Xi(alpha)` (eq. 15).

use super::error::DeriveError;
use super::kinematics::{local_points, time_derivative, Frame2d};
use super::scope::{canon, velocity};
use super::stance::Equations;
use crate::expr::{Expr, Matrix};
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
    /// d phi / d theta (N x n).
    pub stance_jacobian: Matrix,
    /// M-bar(phi(theta)).
    pub mass_matrix_stance: Matrix,
    /// J_I(phi(theta)).
    pub constraint_jacobian_stance: Matrix,
    /// R(q) in the extended coordinates (eq. 5-6).
    pub relabel: Vec<Expr>,
    /// dR/dq at phi(theta) (n x N).
    pub relabel_jacobian_stance: Matrix,
    /// Rows of lambda that belong to the striking contact (x, z).
    pub strike_rows: [usize; 2],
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
    pub numerator: Expr,
    pub denominator: Expr,
}

/// The impact map.
#[derive(Clone, Debug)]
pub struct Impact {
    /// The striking contact.
    pub strike: String,
    pub extended: ExtendedImpact,
    /// Xi(theta-): theta'+ = Xi theta'- (eq. 14), as a function of the pre-impact coordinates.
    pub xi: Matrix,
    /// Post-impact coordinates theta+ = R(phi(theta-)) (eq. 5-6).
    pub relabel_stance: Vec<Expr>,
    /// Impulse lambda = L(theta-) theta'- (constraint rows x n) [N s per rad/s].
    pub impulse: Matrix,
    /// Xi at the impact posture theta(alpha) (eq. 15).
    pub xi_posture: Matrix,
    /// lim Xi as each body inertia parameter -> 0 (eq. 16), by parameter.
    pub xi_limits: Vec<(String, Matrix)>,
    /// The posture: each coordinate in terms of the descriptors.
    pub posture: Vec<(String, Expr)>,
    /// Whether a strike behind the stance contact is ignored (see the model's `scuffing`).
    pub ignore_scuffing: bool,
    pub energy_loss: Option<EnergyLoss>,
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

pub(crate) fn derive_impact(
    model: &Model,
    eq: &Equations,
    spec: &ImpactSpec,
) -> Result<Impact, DeriveError> {
    let n = eq.coordinates.len();
    // Extended coordinates and the body points in them.
    let mut names: Vec<String> = Vec::new();
    let mut stance_map: Vec<Expr> = Vec::new();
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
        names.push(x.clone());
        stance_map.push(ref_stance[0].clone());
        names.push(z.clone());
        stance_map.push(ref_stance[1].clone());
        let angle = if has_angle {
            names.push(t.clone());
            stance_map.push(kin.angle.clone());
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
    let contact = model
        .contacts
        .iter()
        .find(|c| c.name == spec.strike)
        .expect("validated: strike contact exists");
    let strike_rows = [rows.len(), rows.len() + 1];
    let tip = &ext_points[&(contact.body.clone(), contact.point.clone())];
    for (k, axis) in ["x", "z"].iter().enumerate() {
        rows.push((
            format!("contact {} at rest ({axis})", contact.name),
            tip[k].clone(),
        ));
    }
    let m_rows = rows.len();
    let mut jac = Matrix::zeros(m_rows, big_n);
    for (r, (_, c)) in rows.iter().enumerate() {
        for (j, q) in names.iter().enumerate() {
            jac.set(r, j, c.diff(q));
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
    let mut jphi = Matrix::zeros(big_n, n);
    for i in 0..big_n {
        for j in 0..n {
            jphi.set(i, j, stance_map[i].diff(&eq.coordinates[j]));
        }
    }
    let (impulse, qplus) = match block_inverse(&mbar_s, &blocks) {
        // lambda = (J M^-1 J^T)^-1 J J_phi theta'-;  q'+ = (J_phi - M^-1 J^T L) theta'-
        Some(minv) => {
            let minv_jt = minv.mul(&jac_s.transpose());
            let a = jac_s.mul(&minv_jt);
            let impulse = a
                .solve(&jac_s.mul(&jphi))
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
            let mq = mbar_s.mul(&jphi);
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
    };
    // Relabelling theta+ = R(q) and theta'+ = dR/dq q'+.
    let mut relabel = Vec::new();
    for (name, e) in &spec.relabel {
        let _ = name;
        relabel.push(canon(model, e)?);
    }
    let mut drdq = Matrix::zeros(n, big_n);
    for (i, r) in relabel.iter().enumerate() {
        for (j, q) in names.iter().enumerate() {
            drdq.set(i, j, r.diff(q));
        }
    }
    let drdq_s = at_stance(&drdq, "relabelling Jacobian")?;
    let relabel_stance: Vec<Expr> = relabel
        .iter()
        .map(|r| {
            r.subst(&phi)
                .map_err(|x| subst_err(model, "relabelling", x))
        })
        .collect::<Result<_, _>>()?;
    let xi = drdq_s.mul(&qplus).map(Expr::reduced);
    let impulse = impulse.map(Expr::reduced);

    // The impact posture theta = theta(alpha)   (eq. 15)
    let mut posture = Vec::new();
    let mut post: BTreeMap<String, Expr> = BTreeMap::new();
    for (name, e) in &spec.posture {
        let v = canon(model, e)?;
        post.insert(name.clone(), v.clone());
        posture.push((name.clone(), v));
    }
    let at_posture = |m: &Matrix, what: &str| {
        m.try_map(|e| e.subst(&post))
            .map_err(|x| subst_err(model, what, x))
    };
    let xi_posture = at_posture(&xi, "Xi at the impact posture")?.map(Expr::reduced);
    let mut xi_limits = Vec::new();
    for kin in &eq.bodies {
        let syms = kin.inertia.symbols();
        if syms.len() == 1
            && kin.inertia == Expr::symbol(&syms[0])
            && !xi_limits.iter().any(|(s, _)| s == &syms[0])
        {
            let lim = xi_posture
                .try_map(|e| e.limit_zero(&syms[0]))
                .map_err(|x| subst_err(model, "limit of Xi", x))?;
            xi_limits.push((syms[0].clone(), lim));
        }
    }
    // Energy-loss coefficient (eq. 18-22) for two coordinates.
    let energy_loss = if n == 2 {
        let m_before = at_posture(&eq.mass_matrix, "M at the impact posture")?;
        let after: BTreeMap<String, Expr> = eq
            .coordinates
            .iter()
            .cloned()
            .zip(relabel_stance.iter().map(|r| r.subst(&post)))
            .map(|(k, v)| v.map(|v| (k, v)))
            .collect::<Result<_, _>>()
            .map_err(|x| subst_err(model, "post-impact posture", x))?;
        let m_after = eq
            .mass_matrix
            .try_map(|e| e.subst(&after))
            .map_err(|x| subst_err(model, "M after impact", x))?;
        let v = Matrix::column(vec![Expr::one(), Expr::symbol("nu")]);
        let before = v.transpose().mul(&m_before).mul(&v).get(0, 0).clone();
        let xv = xi_posture.mul(&v);
        let after_k = xv.transpose().mul(&m_after).mul(&xv).get(0, 0).clone();
        let epsilon = after_k
            .div(&before)
            .ok_or_else(|| singular(model, "the pre-impact kinetic energy form"))?
            .reduced();
        let (numerator, denominator) = epsilon.numer_denom();
        Some(EnergyLoss {
            kinetic_before: before,
            kinetic_after: after_k,
            epsilon,
            numerator,
            denominator,
        })
    } else {
        None
    };
    Ok(Impact {
        strike: spec.strike.clone(),
        extended: ExtendedImpact {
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
        },
        xi,
        relabel_stance,
        impulse,
        xi_posture,
        xi_limits,
        posture,
        ignore_scuffing: spec.ignore_scuffing,
        energy_loss,
    })
}
