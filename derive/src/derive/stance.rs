//! Stance-phase dynamics by Lagrange's equations (eq. 1-4):
//! `M(q) q'' + c(q, q') + g(q) = S u`, with
//! `M_ij = d2K/dq'_i dq'_j`, `c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k`, `g_i = dP/dq_i`,
//! and the damper forces from the Rayleigh function `R = sum 1/2 c_d w_d^2` with relative rates
//! `w_d`: `-dR/dq' = S u`, `S_id = dw_d/dq'_i`, `u_d = -c_d w_d`. Then `dE/dt = q'^T S u`.

use super::error::DeriveError;
use super::impact::{derive_impact, Impact, Plastic};
use super::kinematics::{stance_kinematics, time_derivative, BodyKinematics};
use super::limit::{take_limit, Limit};
use super::phase::{falls, joints, phases, transitions, JointEq, PhaseEq, TransitionEq};
use super::reaction::stance_reaction;
use super::scope::{canon, velocity};
use crate::expr::{Expr, Matrix};
use crate::model::{Model, ParameterValue, SpringLength};

/// A parameter with its default and, for a derived one, its expression.
#[derive(Clone, Debug)]
pub struct ParameterEq {
    /// Parameter name, as in the model file.
    pub name: String,
    /// Unit, as written in the model file (`kg`, `N m s/rad`).
    pub unit: String,
    /// One-line description, from the model file.
    pub doc: String,
    /// Default value (base parameters) in the parameter's unit.
    pub value: Option<f64>,
    /// Expression in other parameters (derived parameters).
    pub derived: Option<Expr>,
    /// The values the model file allows, in the parameter's unit (its `range`).
    pub range: Option<crate::model::Range>,
}

/// A ground contact point's position in the stance coordinates.
#[derive(Clone, Debug)]
pub struct ContactEq {
    /// Contact name, as in the model file.
    pub name: String,
    /// The body the contact point belongs to.
    pub body: String,
    /// Distance along the slope from the stance contact \[m\], positive downhill.
    pub x: Expr,
    /// Height above the slope surface \[m\].
    pub z: Expr,
}

impl ContactEq {
    /// The contact's Jacobian, rows d x/dq and d z/dq over `coordinates` (all of the model's,
    /// anchors included): its velocity is J q' \[m/s\]. Derived from `x` and `z` when asked, so it
    /// always belongs to them (a limit taken on the model rewrites them).
    pub fn jacobian(&self, coordinates: &[String]) -> [Vec<Expr>; 2] {
        [&self.x, &self.z].map(|p| coordinates.iter().map(|q| p.diff(q)).collect())
    }

    /// J' q' \[m/s^2\]: the contact's acceleration at q'' = 0, the part a contact constraint's
    /// acceleration row `J q'' + J' q' = 0` does not take from q'' (`sum_k d(J q')/dq_k q'_k`).
    pub fn bias(&self, coordinates: &[String]) -> [Expr; 2] {
        [&self.x, &self.z].map(|p| {
            let velocity = super::kinematics::time_derivative(p, coordinates);
            super::kinematics::time_derivative(&velocity, coordinates)
        })
    }
}

/// A gait descriptor (eq. 7) in the coordinates.
#[derive(Clone, Debug)]
pub struct DescriptorEq {
    /// Descriptor name, as in the model file.
    pub name: String,
    /// Unit, as written in the model file (`rad`).
    pub unit: String,
    /// One-line description, from the model file.
    pub doc: String,
    /// The descriptor as an expression of the coordinates and parameters.
    pub expr: Expr,
}

/// A linear spring's length and potential in the coordinates.
#[derive(Clone, Debug)]
pub struct SpringEq {
    /// Spring name, as in the model file.
    pub name: String,
    /// Its length L(q) \[m\].
    pub length: Expr,
    /// Its rest length L0 \[m\], in the parameters.
    pub rest_length: Expr,
    /// Its stiffness k \[N/m\], in the parameters.
    pub stiffness: Expr,
    /// A telescopic spoke's damping coefficient c \[N s/m\] along it (0: undamped): the
    /// Rayleigh function `c L'^2 / 2` while it acts.
    pub damping: Expr,
    /// Its potential k (L - L0)^2 / 2 \[J\].
    pub potential: Expr,
    /// A telescopic spoke's constraint and directions; `None` for another spring.
    pub spoke: Option<SpokeEq>,
    /// A spring leg's ground force on the walker (x, z) \[N\] while it acts, `k (L0 - L) (P -
    /// F) / L` for the attachment point P and the foot F (z > 0: the ground pushes); `None` for
    /// another spring.
    pub leg_force: Option<[Expr; 2]>,
}

/// A telescopic spoke: the spoke of `body` from its centre of mass c towards its tip point p
/// (at rest length L0), its tip held at the anchor A = (a, 0) while the spring acts.
///
/// With u = R(theta) p the spoke's world offset (|u| = L0), the spring's length is the hub's
/// distance from the anchor along the spoke, `L = (A - c) . u / L0`, and the tip does not slip:
/// the hub stays on the spoke's line through A, `C = ((c_x - a) u_z - c_z u_x) / L0 = 0` (the
/// hub's distance from that line \[m\], one constraint across the spoke; nothing along it, the
/// spring takes that).
#[derive(Clone, Debug)]
pub struct SpokeEq {
    /// The body the spoke belongs to.
    pub body: String,
    /// Its tip at rest length, a point of `body`.
    pub point: String,
    /// The tip's place a on the ground \[m\] while it is down.
    pub anchor: Expr,
    /// The constraint C(q) across the spoke \[m\].
    pub constraint: Expr,
    /// The unit vector u / L0 from the hub towards the tip (x, z).
    pub along: [Expr; 2],
    /// Index into the model's contacts of the contact at the tip, if one is declared there.
    pub contact: Option<usize>,
}

impl SpokeEq {
    /// dC/dc: the unit vector across the spoke (x, z) along which the constraint's force acts
    /// on the body (`(u_z, -u_x) / L0`).
    pub fn across(&self) -> [Expr; 2] {
        [self.along[1].clone(), self.along[0].neg()]
    }
}

/// A guard that ends the step as a named fall.
#[derive(Clone, Debug)]
pub struct FallEq {
    /// Fall name, as in the model file.
    pub name: String,
    /// One-line description, from the model file.
    pub doc: String,
    /// Indices of the phases it is watched in.
    pub phases: Vec<usize>,
    /// The guard function of the coordinates (descriptors substituted).
    pub expr: Expr,
    /// Fires rising through 0, or falling.
    pub rising: bool,
}

impl FallEq {
    /// The fall's guard as a transition's expression guard.
    pub fn guard(&self) -> super::phase::GuardEq {
        super::phase::GuardEq::Expr {
            expr: self.expr.clone(),
            rising: self.rising,
        }
    }
}

/// The damper part of eq. (3): `S u_H`.
#[derive(Clone, Debug)]
pub struct Damping {
    /// Input matrix S (n x dampers), dimensionless.
    pub input: Matrix,
    /// Damper torques u_H (dampers x 1) [N m].
    pub torque: Matrix,
    /// Damper names, one per column of S.
    pub names: Vec<String>,
}

/// Everything derived from one model.
#[derive(Clone, Debug)]
pub struct Equations {
    /// Model name (the model file's stem).
    pub name: String,
    /// The file name the model was read from, as given.
    pub file: String,
    /// Content hash of the model file (see [`crate::model::Model::source_hash`]).
    pub source_hash: u64,
    /// One-line description of the model, from the model file.
    pub doc: String,
    /// Every parameter, base and derived, in the model file's order.
    pub parameters: Vec<ParameterEq>,
    /// Generalized coordinate names q, in the model file's order.
    pub coordinates: Vec<String>,
    /// Unit of each coordinate, as written in the model file (e.g. `rad`).
    pub coordinate_units: Vec<String>,
    /// One-line description of each coordinate, from the model file.
    pub coordinate_docs: Vec<String>,
    /// Kinetic energy K \[J\] (eq. 1).
    pub kinetic: Expr,
    /// Potential energy P \[J\] (eq. 2), zero at the stance contact's height.
    pub potential: Expr,
    /// The gravitational part of P \[J\] (P without the springs).
    pub gravity_potential: Expr,
    /// Each spring's potential, in the model file's order.
    pub springs: Vec<SpringEq>,
    /// Guards that end the step as named falls.
    pub falls: Vec<FallEq>,
    /// The total energy \[J\] the cycle search holds (`[cycle] energy`), in the parameters.
    pub cycle_energy: Option<Expr>,
    /// Whether the ground may pull on a contact (`[ground] contact = "bilateral"`).
    pub bilateral_ground: bool,
    /// Per coordinate: whether it is a ground anchor (held by the flow, `q_a'' = 0`).
    pub anchors: Vec<bool>,
    /// Mass matrix M (n x n) [kg m^2 for angles] (eq. 3).
    pub mass_matrix: Matrix,
    /// Coriolis and centrifugal terms c(q, q') (n x 1).
    pub coriolis: Matrix,
    /// Gravity vector g(q, phi) (n x 1) (eq. 3).
    pub gravity: Matrix,
    /// Damper inputs and torques.
    pub damping: Damping,
    /// dE/dt = q'^T S u \[W\].
    pub energy_rate: Expr,
    /// Ground contact points, in the model file's order.
    pub contacts: Vec<ContactEq>,
    /// Gait descriptors, in the model file's order.
    pub descriptors: Vec<DescriptorEq>,
    /// Pose of every body in the stance coordinates.
    pub bodies: Vec<BodyKinematics>,
    /// The impact map, when the model has an `[impact]`.
    pub impact: Option<Impact>,
    /// Joints that phases lock, with their angles in the coordinates.
    pub joints: Vec<JointEq>,
    /// The phases of a step, each in its minimal coordinates (one, `stance`, for a one-phase
    /// model).
    pub phases: Vec<PhaseEq>,
    /// Transitions inside the step, each with its plastic reset.
    pub transitions: Vec<TransitionEq>,
    /// Every phase the heel strike ends, indices in `phases` (the model file's `[impact] from`
    /// first; `from` may be a list); `[0]` for a model without an impact.
    pub strike_phases: Vec<usize>,
    /// Index in `phases` of the phase whose start is the Poincare section.
    pub section_phase: usize,
    /// Initial guess for a limit cycle (state name, value), from the model file.
    pub guess: Option<Vec<(String, f64)>>,
    /// The ground's force on the stance contact (along the slope, normal to it) \[N\], an
    /// expression of q, q' and the accelerations q'' (symbols `NAME_ddot`, see
    /// [`super::acceleration`]); z > 0 pushes. From the balance of linear momentum (`reaction.rs`).
    pub stance_reaction: [Expr; 2],
    /// The limit the equations were taken to, when a parameter is declared `limit = 0`: then
    /// every equation above is its leading order (see [`Limit`]).
    pub limit: Option<Limit>,
    /// The quantities that keep a sign at every parameter value (masses, inertias, damper
    /// coefficients, stiffnesses...; `model::physical`), which the generated `set` checks.
    pub physical: Vec<PhysicalEq>,
}

/// A quantity that keeps a sign (`model::physical`), in the parameters.
#[derive(Clone, Debug)]
pub struct PhysicalEq {
    /// Whose it is: ``body `leg1` ``, ``damper `hip` ``.
    pub owner: String,
    /// Its rule: name, unit, whether zero is allowed.
    pub rule: crate::model::physical::Rule,
    /// Its value, an expression of parameters.
    pub value: Expr,
}

impl Equations {
    /// Velocity names `NAME_dot`, one per coordinate.
    pub fn velocities(&self) -> Vec<String> {
        self.coordinates.iter().map(|q| velocity(q)).collect()
    }
    /// State names in state order: the coordinates, then their velocities.
    pub fn state_names(&self) -> Vec<String> {
        self.coordinates
            .iter()
            .cloned()
            .chain(self.velocities())
            .collect()
    }
    /// Whether the model has more than its one stance phase (phases, joints or transitions):
    /// then the generated code and `walker derive` carry its phase graph.
    pub fn has_phase_graph(&self) -> bool {
        // A single phase holding constraints (pinned contacts, loaded spokes) has its own flow.
        self.phases.len() > 1
            || !self.joints.is_empty()
            || !self.transitions.is_empty()
            || self.phases.iter().any(|p| !p.constraints.is_empty())
    }
    /// Index in `phases` of the phase the heel strike ends (the first of `strike_phases`).
    pub fn strike_phase(&self) -> usize {
        self.strike_phases.first().copied().unwrap_or(0)
    }
    /// The names of the phases the heel strike ends ([`Equations::strike_phases`]).
    pub fn strike_phase_names(&self) -> Vec<&str> {
        self.strike_phases
            .iter()
            .map(|&p| self.phases[p].name.as_str())
            .collect()
    }
    /// Whether M is diagonal (then the accelerations are emitted in closed form).
    pub fn mass_matrix_is_diagonal(&self) -> bool {
        let n = self.coordinates.len();
        (0..n).all(|i| (0..n).all(|j| i == j || self.mass_matrix.get(i, j).is_zero()))
    }
}

/// How many times `[limits] derivation_budget` (its default at least: a file that lowers it to
/// have its impact solved at run time does not lower this) the derivation as a whole may use:
/// the stance equations, every phase, and the impact steps (each of which also has the budget
/// itself).
/// The shipped models use at most 19.3 million term operations (kneed_walker, 0.5 s), about a
/// fifth of the default's 100 million.
pub const WHOLE_BUDGETS: u64 = 20;

/// Derives the stance dynamics and, if the model has one, the impact map, within a work budget
/// ([`WHOLE_BUDGETS`] times `[limits] derivation_budget`, or its default where the file lowers
/// it, in term operations). The impact steps had
/// one of their own (past it, a step is solved at run time); the stance equations had none, and
/// a compass gait whose leg point is `b*(1 + (four sines and cosines)^8)` ran 94 s (a kinetic
/// energy of some 10^4 terms, every expression of the file within its limits) before it was
/// refused for another reason. Past the budget the derivation is refused.
pub fn derive(model: &Model) -> Result<Equations, DeriveError> {
    let per_step = model
        .limits
        .derivation_budget
        .max(crate::model::Limits::default().derivation_budget) as u64;
    derive_with_budget(model, per_step.saturating_mul(WHOLE_BUDGETS))
}

/// [`derive`] within `limit` term operations.
pub(crate) fn derive_with_budget(model: &Model, limit: u64) -> Result<Equations, DeriveError> {
    crate::expr::budget::within(limit, || derive_within_budget(model)).unwrap_or_else(|| {
        Err(DeriveError::Budget {
            file: model.file.clone(),
            message: format!(
                "the derivation needs more than its work budget of {limit} term operations \
                 ({WHOLE_BUDGETS} times `[limits] derivation_budget`, or its default where the \
                 file lowers it): the expressions of the file are each within their limits, but \
                 the equations they make are too large to derive in reasonable time"
            ),
            help: "write the bodies' points, masses and angles in fewer terms (a power of a sum \
                   expands into every product of its terms), or raise `[limits] \
                   derivation_budget` to derive it anyway"
                .into(),
        })
    })
}

/// [`derive`], without the budget around it.
fn derive_within_budget(model: &Model) -> Result<Equations, DeriveError> {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.clone()).collect();
    let velocities: Vec<String> = coordinates.iter().map(|q| velocity(q)).collect();
    let n = coordinates.len();
    let bodies = stance_kinematics(model)?;

    // K = sum 1/2 m |v_com|^2 + 1/2 I w^2   (eq. 1)
    let half = Expr::ratio(1, 2);
    let body_kinetic: Vec<Expr> = bodies
        .iter()
        .map(|b| {
            let vx = time_derivative(&b.com[0], &coordinates);
            let vz = time_derivative(&b.com[1], &coordinates);
            let w = time_derivative(&b.angle, &coordinates);
            let trans = vx.mul(&vx).add(&vz.mul(&vz)).mul(&b.mass);
            trans.add(&w.mul(&w).mul(&b.inertia)).mul(&half)
        })
        .collect();
    let kinetic = Expr::sum(&body_kinetic);
    // P = sum m g h_com + springs; h = z cos(slope) - x sin(slope) with x downhill   (eq. 2)
    let g = canon(model, &model.gravity.g)?;
    let slope = canon(model, &model.gravity.slope)?;
    let (ss, cs) = (
        crate::expr::trig::sin(&slope).map_err(|m| slope_err(model, m))?,
        crate::expr::trig::cos(&slope).map_err(|m| slope_err(model, m))?,
    );
    let mut potential = Expr::zero();
    for b in &bodies {
        let h = b.com[1].mul(&cs).sub(&b.com[0].mul(&ss));
        potential = potential.add(&b.mass.mul(&g).mul(&h));
    }
    let gravity_potential = potential.clone();
    let mut springs = Vec::new();
    for s in &model.springs {
        let k = canon(model, &s.stiffness)?;
        let l0 = canon(model, &s.rest_length)?;
        let mut spoke = None;
        let mut leg_force = None;
        // A place on the ground that stays where it was put: it moves with no degree of freedom.
        let fixed = |place: &crate::model::Expression, what: &str| -> Result<Expr, DeriveError> {
            let a = canon(model, place)?;
            let moving = model
                .coordinates
                .iter()
                .find(|q| !q.anchor && a.symbols().contains(&q.name));
            match moving {
                Some(q) => Err(DeriveError::Expression {
                    file: model.file.clone(),
                    position: place.position,
                    message: format!(
                        "spring `{}`: the {what} moves with the coordinate `{}`",
                        s.name, q.name
                    ),
                    help: "a foot on the ground stays where it touched down: write its place in \
                           parameters and anchors (`[[coordinate]] anchor = true`, set by the relabel)"
                        .into(),
                }),
                None => Ok(a),
            }
        };
        let len = match &s.length {
            SpringLength::Expression(e) => canon(model, e)?,
            SpringLength::Leg { body, point, foot } => {
                let p = point_of(&bodies, body, point);
                let a = fixed(foot, "leg's foot")?;
                let (dx, dz) = (p[0].sub(&a), p[1].clone());
                let len = Expr::sqrt(dx.mul(&dx).add(&dz.mul(&dz)));
                // F = -dV/dP = k (L0 - L) (P - F) / L: the spring's push along the leg, which
                // the massless leg passes from the ground to the walker.
                let per_length =
                    l0.sub(&len)
                        .mul(&k)
                        .div(&len)
                        .ok_or_else(|| DeriveError::Expression {
                            file: model.file.clone(),
                            position: foot.position,
                            message: format!(
                                "spring `{}`: the leg's length is identically 0",
                                s.name
                            ),
                            help: "attach the leg at a point away from its foot".into(),
                        })?;
                leg_force = Some([per_length.mul(&dx), per_length.mul(&dz)]);
                len
            }
            SpringLength::Spoke {
                body,
                point,
                anchor,
            } => {
                let kin = bodies.iter().find(|b| &b.name == body).expect("validated");
                let u = kin.frame.rotate(&kin.local[point]);
                let a = fixed(anchor, "spoke's anchor")?;
                let inv = Expr::int(1)
                    .div(&l0)
                    .ok_or_else(|| DeriveError::Expression {
                        file: model.file.clone(),
                        position: s.rest_length.position,
                        message: format!("spring `{}`: the spoke's rest length is 0", s.name),
                        help: "a telescopic spoke's rest length is its hub-to-tip length".into(),
                    })?;
                // u / L0 is the spoke's unit vector only if the tip sits at the rest length from
                // the hub: |p|^2 = L0^2 for its local point p, identically in the parameters.
                let p = &kin.local[point];
                let off = p[0].mul(&p[0]).add(&p[1].mul(&p[1])).sub(&l0.mul(&l0));
                if !off.is_zero() {
                    return Err(DeriveError::Expression {
                        file: model.file.clone(),
                        position: s.rest_length.position,
                        message: format!(
                            "spring `{}`: the spoke's tip `{body}.{point}` is not at the rest length from the hub (({})^2 + ({})^2 - ({})^2 = {off}, not 0)",
                            s.name, p[0], p[1], l0
                        ),
                        help: "a telescopic spoke's rest length is its hub-to-tip length: write the \
                               tip's point at that distance from the body's centre of mass"
                            .into(),
                    });
                }
                let along = [u[0].mul(&inv), u[1].mul(&inv)];
                let (cx, cz) = (&kin.com[0], &kin.com[1]);
                // L = (A - c) . u / L0,  C = ((c_x - a) u_z - c_z u_x) / L0
                let len = a.sub(cx).mul(&along[0]).sub(&cz.mul(&along[1]));
                let constraint = cx.sub(&a).mul(&along[1]).sub(&cz.mul(&along[0]));
                spoke = Some(SpokeEq {
                    contact: model
                        .contacts
                        .iter()
                        .position(|c| &c.body == body && &c.point == point),
                    body: body.clone(),
                    point: point.clone(),
                    anchor: a,
                    constraint,
                    along,
                });
                len
            }
            SpringLength::Between([(b1, p1), (b2, p2)]) => {
                let pa = point_of(&bodies, b1, p1);
                let pb = point_of(&bodies, b2, p2);
                let dx = pa[0].sub(&pb[0]);
                let dz = pa[1].sub(&pb[1]);
                Expr::sqrt(dx.mul(&dx).add(&dz.mul(&dz)))
            }
        };
        let stretch = len.sub(&l0);
        let v = k.mul(&stretch).mul(&stretch).mul(&Expr::ratio(1, 2));
        potential = potential.add(&v);
        springs.push(SpringEq {
            name: s.name.clone(),
            length: len,
            rest_length: l0,
            stiffness: k,
            damping: match &s.damping {
                Some(c) => canon(model, c)?,
                None => Expr::zero(),
            },
            potential: v,
            spoke,
            leg_force,
        });
    }
    let anchor: Vec<bool> = model.coordinates.iter().map(|c| c.anchor).collect();

    // Generalized momenta p_i = dK/dq'_i, each differentiated once per coordinate.
    let momenta: Vec<Expr> = velocities.iter().map(|v| kinetic.diff(v)).collect();
    // M_ij = dp_i/dq'_j (symmetric: computed once per pair)
    let mut mass_matrix = Matrix::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            let m = momenta[i].diff(&velocities[j]);
            mass_matrix.set(j, i, m.clone());
            mass_matrix.set(i, j, m);
        }
    }
    // Lagrange: d/dt p_i - dK/dq_i = M_ij q''_j + c_i with c_i = sum_k dp_i/dq_k q'_k - dK/dq_i
    // (the same c as the Christoffel form sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k, at n^2
    // derivatives of the momenta instead of 2 n^3 of M's entries).
    let mut coriolis = Matrix::zeros(n, 1);
    for i in 0..n {
        let mut terms: Vec<Expr> = coordinates
            .iter()
            .zip(&velocities)
            .map(|(q, v)| momenta[i].diff(q).mul(&Expr::symbol(v)))
            .collect();
        terms.push(kinetic.diff(&coordinates[i]).neg());
        coriolis.set(i, 0, Expr::sum(&terms));
    }
    let gravity = potential_gradient(&potential, &coordinates, &anchor);
    // Anchors: q_a'' = 0 (a unit row of M; nothing else acts on them).
    for i in (0..n).filter(|&i| anchor[i]) {
        for j in 0..n {
            mass_matrix.set(i, j, Expr::zero());
            mass_matrix.set(j, i, Expr::zero());
        }
        mass_matrix.set(i, i, Expr::int(1));
        coriolis.set(i, 0, Expr::zero());
    }
    // Dampers: w_d = angle rate of body a minus that of body b.
    let mut input = Matrix::zeros(n, model.dampers.len());
    let mut torque = Matrix::zeros(model.dampers.len(), 1);
    for (d, damper) in model.dampers.iter().enumerate() {
        let angle = |name: &str| {
            bodies
                .iter()
                .find(|b| b.name == name)
                .map(|b| b.angle.clone())
                .expect("validated: damper bodies exist")
        };
        let rel = angle(&damper.between[0]).sub(&angle(&damper.between[1]));
        let rate = time_derivative(&rel, &coordinates);
        for i in (0..n).filter(|&i| !anchor[i]) {
            input.set(i, d, rate.diff(&velocities[i]));
        }
        torque.set(d, 0, canon(model, &damper.coefficient)?.mul(&rate).neg());
    }
    let qd = Matrix::column(velocities.iter().map(|v| Expr::symbol(v)).collect());
    let energy_rate = qd.transpose().mul(&input).mul(&torque).get(0, 0).clone();

    let mut contacts = Vec::new();
    for c in &model.contacts {
        let p = point_of(&bodies, &c.body, &c.point);
        contacts.push(ContactEq {
            name: c.name.clone(),
            body: c.body.clone(),
            x: p[0].clone(),
            z: p[1].clone(),
        });
    }
    let mut descriptors = Vec::new();
    for d in &model.descriptors {
        descriptors.push(DescriptorEq {
            name: d.name.clone(),
            unit: d.unit.clone(),
            doc: d.doc.clone(),
            expr: canon(model, &d.expr)?,
        });
    }
    let mut parameters = Vec::new();
    for p in &model.parameters {
        let (value, derived) = match &p.value {
            ParameterValue::Value(v) => (Some(*v), None),
            ParameterValue::Derived(e) => (None, Some(canon(model, e)?)),
            // Substituted away by `take_limit`, with the derived parameters that use it.
            ParameterValue::Limit(v) => (Some(*v), None),
        };
        parameters.push(ParameterEq {
            name: p.name.clone(),
            unit: p.unit.clone(),
            doc: p.doc.clone(),
            value,
            derived,
            range: p.range.clone(),
        });
    }
    // Every result with every common factor cancelled (a gcd, beyond the tracked factors).
    let reduce = |m: Matrix| m.map(Expr::reduced);
    let (mass_matrix, coriolis, gravity) = (reduce(mass_matrix), reduce(coriolis), reduce(gravity));
    let mut eq = Equations {
        name: model.name.clone(),
        file: model.file.clone(),
        source_hash: model.source_hash,
        doc: model.doc.clone(),
        parameters,
        coordinates,
        coordinate_units: model.coordinates.iter().map(|c| c.unit.clone()).collect(),
        coordinate_docs: model.coordinates.iter().map(|c| c.doc.clone()).collect(),
        kinetic,
        potential,
        gravity_potential,
        springs,
        falls: Vec::new(),
        cycle_energy: match &model.cycle_energy {
            Some(e) => Some(canon(model, e)?),
            None => None,
        },
        bilateral_ground: model.bilateral_ground,
        anchors: anchor,
        mass_matrix,
        coriolis,
        gravity,
        damping: Damping {
            input,
            torque,
            names: model.dampers.iter().map(|d| d.name.clone()).collect(),
        },
        energy_rate,
        contacts,
        descriptors,
        bodies,
        impact: None,
        joints: Vec::new(),
        phases: Vec::new(),
        transitions: Vec::new(),
        strike_phases: match &model.impact {
            Some(i) => std::iter::once(&i.from)
                .chain(&i.also_from)
                .map(|f| model.phases.iter().position(|p| &p.name == f))
                .collect::<Option<Vec<usize>>>()
                .unwrap_or_else(|| vec![0]),
            None => vec![0],
        },
        section_phase: model.section,
        guess: model.guess.clone(),
        stance_reaction: [Expr::zero(), Expr::zero()],
        limit: None,
        physical: model
            .physical_quantities()
            .into_iter()
            .map(|q| {
                Ok(PhysicalEq {
                    owner: q.owner,
                    rule: q.rule,
                    value: canon(model, q.value)?,
                })
            })
            .collect::<Result<_, DeriveError>>()?,
    };
    if let Some(imp) = &model.impact {
        // The `from` phase's loaded spokes keep their tips through the heel strike.
        let loaded = |p: &crate::model::Phase| -> Vec<(&str, &SpokeEq)> {
            eq.springs
                .iter()
                .filter(|s| p.springs.contains(&s.name))
                .filter_map(|s| Some((s.name.as_str(), s.spoke.as_ref()?)))
                .collect()
        };
        let from = model.phases.iter().find(|p| p.name == imp.from);
        let kept = from.map(loaded).unwrap_or_default();
        let names =
            |k: &[(&str, &SpokeEq)]| k.iter().map(|(n, _)| n.to_string()).collect::<Vec<_>>();
        // One map from every `from` phase: each must load the same spokes.
        for other in model
            .phases
            .iter()
            .filter(|p| imp.also_from.contains(&p.name))
        {
            if names(&kept) != names(&loaded(other)) {
                return Err(DeriveError::Graph {
                    file: model.file.clone(),
                    message: format!(
                        "the impact ends phases `{}` and `{}`, which load different telescopic spokes",
                        imp.from, other.name
                    ),
                    help: "the heel strike is one map: list in `from` only phases whose loaded spokes are the same".into(),
                });
            }
        }
        // A singular stance mass matrix makes the impact's constraint form singular too: then
        // the mass matrix's own error, which names a coordinate no body moves with, is the one
        // to report.
        let impact =
            derive_impact(model, &eq, &Plastic::heel_strike(imp, kept)).map_err(|e| match e {
                DeriveError::Singular { .. } => super::at_defaults::check_mass_matrix(model, &eq)
                    .err()
                    .unwrap_or(e),
                e => e,
            })?;
        eq.impact = Some(impact);
    }
    eq.transitions = transitions(model, &eq)?;
    eq.falls = falls(model, &eq)?;
    take_limit(model, &mut eq)?;
    eq.joints = joints(model, &eq);
    eq.phases = phases(model, &eq, &eq.joints)?;
    // After the limit: the bodies' masses and positions are then their limits.
    eq.stance_reaction = stance_reaction(&eq.bodies, &eq.coordinates, &g, &ss, &cs);
    super::at_defaults::check(model, &eq)?;
    super::same_walker::check(model, &eq)?;
    Ok(eq)
}

/// `g = dP/dq` (n x 1) \[N or N m\]: zero in an anchor's row, which the ground holds (its
/// equation is `q_a'' = 0`), so no potential force acts along it.
pub(crate) fn potential_gradient(
    potential: &Expr,
    coordinates: &[String],
    anchors: &[bool],
) -> Matrix {
    let mut g = Matrix::zeros(coordinates.len(), 1);
    for (i, q) in coordinates.iter().enumerate().filter(|(i, _)| !anchors[*i]) {
        g.set(i, 0, potential.diff(q));
    }
    g
}

fn point_of(bodies: &[BodyKinematics], body: &str, point: &str) -> [Expr; 2] {
    bodies
        .iter()
        .find(|b| b.name == body)
        .and_then(|b| b.point(point))
        .expect("validated: body and point exist")
}

fn slope_err(model: &Model, m: String) -> DeriveError {
    // The number it stands for, where it is one (`pi/60` is 0.05235987755982988).
    let constant = canon(model, &model.gravity.slope)
        .ok()
        .and_then(|e| e.eval(&|n| (n == "pi").then_some(std::f64::consts::PI)))
        .filter(|v| v.is_finite());
    let value = constant.map_or_else(|| "its value in rad".to_string(), |v| format!("{v}"));
    DeriveError::Expression {
        file: model.file.clone(),
        position: model.gravity.slope.position,
        message: format!("slope: {m}"),
        help: format!(
            "the equations keep the slope as a symbol inside sines (a sum of angle parameters, \
             or a multiple of pi/2 such as 0), never as a number: declare it as a parameter, \
             `[[parameter]]` with `name = \"gamma\"`, `value = {value}`, `unit = \"rad\"`, and write \
             `slope = \"gamma\"` (`walker ... --set gamma=...` then changes it)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::{derive_with_budget, DeriveError};

    /// Past its whole budget the derivation is refused, naming the budget and what to do.
    #[test]
    fn a_derivation_past_its_whole_budget_is_refused_with_what_to_do() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
        let m = crate::model::load(std::path::Path::new(path)).expect("model");
        match derive_with_budget(&m, 1000) {
            Err(e @ DeriveError::Budget { .. }) => {
                let e = e.to_string();
                assert!(
                    e.contains("needs more than its work budget of 1000 term operations")
                        && e.contains("raise `[limits] derivation_budget`"),
                    "{e}"
                );
            }
            other => panic!("{:?}", other.map(|eq| eq.coordinates)),
        }
        // The default's budget derives it, as without one.
        assert!(super::derive(&m).is_ok());
    }
}
