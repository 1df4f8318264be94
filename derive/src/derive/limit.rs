//! The limit of a parameter declared `limit = 0` in the model file, taken in the derivation (Garcia
//! et al. 1998's simplest walker: foot mass `m = beta*M`, beta -> 0).
//!
//! Setting beta = 0 in `M(q) q'' + c + g = S u` would not do: the swing leg's whole equation is of
//! order beta, so at beta = 0 its row is identically zero and M is singular. The limit of the
//! motion is the leading order of each equation instead. Each row i of the equations of motion (M's
//! row, c_i, g_i and (S u)_i together) is a rational function of beta; with k_i its lowest order in
//! beta, the row divided by beta^k_i has a finite, nonzero limit at beta = 0, and those rows are
//! the limit equations (for the simplest walker: the stance row at order beta^0, the swing row at
//! order beta^1: Garcia et al.'s equations of motion). Dividing a row by a nonzero factor does not
//! change the solutions for beta > 0, and the accelerations of the limit rows are the limit of the
//! accelerations whenever the leading-order mass matrix is non-singular, which is checked here
//! (exactly, by symbolic elimination): otherwise the limit is singular (a massless body with
//! nothing to set its acceleration) and the derivation says so. The scaled M is no longer
//! symmetric; the generated code solves it by LU, as any non-diagonal M.
//!
//! Everything else is the plain limit at beta = 0 of the finite-beta result, each entry a rational
//! function of beta (an infinite limit is an error): the kinetic and potential energies and the
//! power (so the energy of the limit is that of the bodies that keep their mass: the swing foot's
//! kinetic energy vanishes), and the impact map Xi, the impulse and eps, derived at finite beta
//! from the extended-coordinate form and then taken to the limit (the limit of the map, which for
//! the simplest walker is Garcia et al.'s jump conditions). The extended-form matrices are taken to
//! the limit too (a foot of mass 0): their run-time solve (`impact_numeric`) is singular there, so
//! a model with a limit needs the symbolic impact map (no step may be skipped past the derivation
//! budget). The limit parameter and the derived parameters that depend on it are substituted away
//! and do not exist at run time.

use super::error::DeriveError;
use super::stance::Equations;
use crate::expr::{Expr, Matrix};
use crate::model::{Model, Parameter, ParameterValue};
use std::collections::BTreeMap;

/// The limit a model's equations were taken to.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The parameter declared `limit = 0`, as named in the model file.
    pub parameter: String,
    /// Its limit value, in the parameter's unit (always 0).
    pub value: f64,
    /// Derived parameters that depended on it, substituted before the limit (`m = beta*M`).
    pub eliminated: Vec<String>,
    /// k_i: each equation of motion was divided by `parameter^k_i` before the limit.
    pub row_orders: Vec<i32>,
}

/// Takes the model's limit, if it declares one, in place; `eq` is the finite-parameter
/// derivation (stance and impact).
pub(crate) fn take_limit(model: &Model, eq: &mut Equations) -> Result<(), DeriveError> {
    let declared: Vec<&Parameter> = model
        .parameters
        .iter()
        .filter(|p| matches!(p.value, ParameterValue::Limit(_)))
        .collect();
    let Some(first) = declared.first() else {
        return Ok(());
    };
    let lim = Taker::new(model, first, eq);
    if let Some(second) = declared.get(1) {
        return Err(lim.error(
            format!(
                "parameters `{}` and `{}` are both declared as limits; only one limit per model is supported",
                first.name, second.name
            ),
            "keep `limit = 0` on one parameter (the limits of two parameters depend on how they tend to 0 together)",
        ));
    }
    if !eq.transitions.is_empty() {
        return Err(lim.error(
            format!(
                "parameter `{}` is declared as a limit in a model with transitions between phases; the limit of a phase graph is not supported yet",
                first.name
            ),
            "give the parameter a small value instead of `limit = 0`, or use one phase",
        ));
    }
    let n = eq.coordinates.len();
    let ndamp = eq.damping.names.len();
    let beta = &first.name;

    // The equations of motion row by row: M_i., c_i, g_i, (S u)_i.
    let mut mass = Matrix::zeros(n, n);
    let mut coriolis = Matrix::zeros(n, 1);
    let mut gravity = Matrix::zeros(n, 1);
    let mut input = Matrix::zeros(n, ndamp);
    let torque = eq
        .damping
        .torque
        .try_map(|e| lim.limit(e, "a damper torque"))?;
    let mut row_orders = Vec::new();
    for i in 0..n {
        let row: Vec<Expr> =
            (0..n)
                .map(|j| lim.expand(eq.mass_matrix.get(i, j)))
                .chain([
                    lim.expand(eq.coriolis.get(i, 0)),
                    lim.expand(eq.gravity.get(i, 0)),
                ])
                .chain((0..ndamp).map(|d| {
                    lim.expand(&eq.damping.input.get(i, d).mul(eq.damping.torque.get(d, 0)))
                }))
                .collect::<Result<_, _>>()?;
        let Some(k) = row.iter().filter_map(|e| e.order_in(beta)).min() else {
            return Err(lim.error(
                format!(
                    "the equation of motion of `{}` is identically zero",
                    eq.coordinates[i]
                ),
                "every coordinate needs a mass that moves with it",
            ));
        };
        row_orders.push(k);
        let scale = Expr::symbol(beta)
            .pow(-k)
            .expect("a power of a symbol is never a reciprocal of zero");
        let what = format!("the equation of motion of `{}`", eq.coordinates[i]);
        let lead = |e: &Expr| lim.limit(&e.mul(&scale), &what);
        for j in 0..n {
            mass.set(i, j, lead(eq.mass_matrix.get(i, j))?);
        }
        coriolis.set(i, 0, lead(eq.coriolis.get(i, 0))?);
        gravity.set(i, 0, lead(eq.gravity.get(i, 0))?);
        for d in 0..ndamp {
            input.set(i, d, lead(eq.damping.input.get(i, d))?);
        }
    }
    if mass.inverse().is_none() {
        return Err(lim.error(
            format!(
                "limit {beta} -> 0 leaves a singular mass matrix (each equation of motion at its \
                 lowest order in {beta}: orders {row_orders:?} for {:?})",
                eq.coordinates
            ),
            "the limit has no second-order dynamics: a body whose mass vanishes must still be \
             moved by the inertia of the others (check which masses scale with the limit \
             parameter, and that no damper or spring acts on a massless body alone)",
        ));
    }
    eq.mass_matrix = mass;
    eq.coriolis = coriolis;
    eq.gravity = gravity;
    eq.damping.input = input;
    eq.damping.torque = torque;

    // Everything else: the plain limit.
    eq.kinetic = lim.limit(&eq.kinetic, "the kinetic energy")?;
    eq.potential = lim.limit(&eq.potential, "the potential energy")?;
    eq.energy_rate = lim.limit(&eq.energy_rate, "the damper power")?;
    for c in &mut eq.contacts {
        c.x = lim.limit(&c.x, "a contact position")?;
        c.z = lim.limit(&c.z, "a contact position")?;
    }
    for d in &mut eq.descriptors {
        d.expr = lim.limit(&d.expr, "a descriptor")?;
    }
    for b in &mut eq.bodies {
        let what = format!("body `{}`", b.name);
        let l = |e: &Expr| lim.limit(e, &what);
        b.mass = l(&b.mass)?;
        b.inertia = l(&b.inertia)?;
        b.angle = l(&b.angle)?;
        b.com = [l(&b.com[0])?, l(&b.com[1])?];
        for p in b.local.values_mut() {
            *p = [l(&p[0])?, l(&p[1])?];
        }
        for v in b.frame.e.iter_mut().chain(b.frame.f.iter_mut()) {
            *v = l(v)?;
        }
    }
    if let Some(imp) = &mut eq.impact {
        // (Factors of Xi exist only where Xi was skipped, so a limit model never has them.)
        if let Some(s) = imp.skipped.first() {
            return Err(lim.error(
                format!(
                    "the limit {beta} -> 0 needs the symbolic impact, but the {} was skipped past \
                     the derivation budget (the run-time solve of the constraint form is singular \
                     at the limit)",
                    s.step
                ),
                "raise `[limits] derivation_budget` in the model file",
            ));
        }
        let m = |x: &Matrix, what: &str| x.try_map(|e| lim.limit(e, what));
        let v = |x: &[Expr], what: &str| -> Result<Vec<Expr>, DeriveError> {
            x.iter().map(|e| lim.limit(e, what)).collect()
        };
        let ext = &mut imp.extended;
        ext.mass_matrix = m(&ext.mass_matrix, "the extended mass matrix")?;
        ext.constraint_jacobian = m(&ext.constraint_jacobian, "the constraint Jacobian")?;
        ext.stance_map = v(&ext.stance_map, "the extended coordinates")?;
        ext.stance_jacobian = m(&ext.stance_jacobian, "the stance Jacobian")?;
        ext.mass_matrix_stance = m(&ext.mass_matrix_stance, "the extended mass matrix")?;
        ext.constraint_jacobian_stance =
            m(&ext.constraint_jacobian_stance, "the constraint Jacobian")?;
        ext.relabel = v(&ext.relabel, "the relabelling")?;
        ext.relabel_jacobian_stance = m(&ext.relabel_jacobian_stance, "the relabelling")?;
        imp.relabel_stance = v(&imp.relabel_stance, "the relabelling")?;
        imp.xi = imp
            .xi
            .as_ref()
            .map(|x| m(x, "the impact map Xi"))
            .transpose()?;
        imp.impulse = imp
            .impulse
            .as_ref()
            .map(|x| m(x, "the impulse"))
            .transpose()?;
        imp.xi_posture = imp
            .xi_posture
            .as_ref()
            .map(|x| m(x, "the impact map at the posture"))
            .transpose()?;
        for (_, x) in &mut imp.xi_limits {
            *x = m(x, "a limit of the impact map")?;
        }
        for (_, e) in &mut imp.posture {
            *e = lim.limit(e, "the impact posture")?;
        }
        if let Some(el) = &mut imp.energy_loss {
            el.kinetic_before =
                lim.limit(&el.kinetic_before, "the kinetic energy before impact")?;
            el.kinetic_after = lim.limit(&el.kinetic_after, "the kinetic energy after impact")?;
            el.epsilon = lim.limit(&el.epsilon, "the energy-loss coefficient")?;
            (el.numerator, el.denominator) = el.epsilon.numer_denom();
        }
    }
    let eliminated: Vec<String> = lim.map.keys().cloned().collect();
    eq.parameters
        .retain(|p| p.name != *beta && !lim.map.contains_key(&p.name));
    eq.limit = Some(Limit {
        parameter: beta.clone(),
        value: 0.0,
        eliminated,
        row_orders,
    });
    Ok(())
}

/// The limit parameter, the derived parameters that depend on it, and the limit of one
/// expression.
struct Taker<'a> {
    model: &'a Model,
    parameter: &'a Parameter,
    /// Each derived parameter that depends on the limit parameter, by its expression.
    map: BTreeMap<String, Expr>,
}

impl<'a> Taker<'a> {
    fn new(model: &'a Model, parameter: &'a Parameter, eq: &Equations) -> Self {
        let derived: Vec<(&String, &Expr)> = eq
            .parameters
            .iter()
            .filter_map(|p| p.derived.as_ref().map(|e| (&p.name, e)))
            .collect();
        // The derived parameters that depend, directly or through others, on the limit.
        let mut map = BTreeMap::new();
        let mut dependent = vec![parameter.name.clone()];
        loop {
            let before = map.len();
            for (name, e) in &derived {
                if !map.contains_key(*name) && e.symbols().iter().any(|s| dependent.contains(s)) {
                    map.insert((*name).clone(), (*e).clone());
                    dependent.push((*name).clone());
                }
            }
            if map.len() == before {
                break;
            }
        }
        Taker {
            model,
            parameter,
            map,
        }
    }

    fn error(&self, message: String, help: &str) -> DeriveError {
        DeriveError::Limit {
            file: self.model.file.clone(),
            position: self.parameter.position,
            message,
            help: help.into(),
        }
    }

    /// `e` with every dependent derived parameter written out in the limit parameter.
    fn expand(&self, e: &Expr) -> Result<Expr, DeriveError> {
        let mut e = e.clone();
        // Derived parameters form no cycle: each pass removes one level of them.
        for _ in 0..=self.map.len() {
            if !e.symbols().iter().any(|s| self.map.contains_key(s)) {
                return Ok(e);
            }
            e = e.subst(&self.map).map_err(|m| {
                self.error(
                    format!(
                        "writing out the parameters that depend on `{}`: {m}",
                        self.parameter.name
                    ),
                    "derived parameters of the limit parameter must be rational in it",
                )
            })?;
        }
        Ok(e)
    }

    /// `lim_{beta -> 0} e`, finite, with no trace of the limit parameter left.
    fn limit(&self, e: &Expr, what: &str) -> Result<Expr, DeriveError> {
        let beta = &self.parameter.name;
        let x = self.expand(e)?;
        if !x.symbols().contains(beta) {
            return Ok(x);
        }
        let l = x.limit_zero(beta).map_err(|m| {
            self.error(
                format!("the limit {beta} -> 0 of {what} does not exist: {m}"),
                "only quantities that stay finite as the limit parameter tends to 0 can be taken to the limit",
            )
        })?;
        if l.symbols().contains(beta) {
            return Err(self.error(
                format!("{what} depends on `{beta}` inside a sine, cosine or square root"),
                "use the limit parameter only as a factor or in rational expressions (masses, ratios)",
            ));
        }
        Ok(l.reduced())
    }
}
