//! `walker derive MODEL [--format text|latex|json|rust]`: the derived equations of a model.

use super::{model_path, CliError, ModelArg};
use serde_json::{json, Value};
use walker_derive::expr::{Expr, Matrix, Style};
use walker_derive::Equations;

/// Output format of `walker derive`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Plain infix text in SymPy's syntax (read it back with every model name given as a symbol: README).
    Text,
    /// LaTeX.
    Latex,
    /// One JSON object, every expression as plain infix text.
    Json,
    /// The generated Rust module.
    Rust,
}

/// Arguments of `walker derive`.
#[derive(clap::Args, Debug)]
pub struct DeriveArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// the path of any model file (NAME.toml), which is derived as it is.
    pub model: ModelArg,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
}

/// Loads and derives a model.
pub fn equations(model: &str) -> Result<Equations, CliError> {
    let path = model_path(model)?;
    let m = walker_derive::model::load(&path).map_err(walker_derive::GenerateError::from)?;
    Ok(walker_derive::derive_equations(&m).map_err(walker_derive::GenerateError::from)?)
}

/// `walker derive`: the derived equations of the model in the requested format.
pub fn run(a: &DeriveArgs) -> Result<String, CliError> {
    let eq = equations(&a.model)?;
    Ok(match a.format {
        Format::Json => {
            serde_json::to_string_pretty(&to_json(&eq)).expect("JSON of strings") + "\n"
        }
        Format::Text => to_text(&eq),
        Format::Latex => to_latex(&eq),
        Format::Rust => walker_derive::emit::emit(&eq)
            .map_err(|e| CliError::NoResult(format!("emitter: {e}")))?,
    })
}

/// A matrix printed entry by entry with one common base angle, so equal polynomials read alike.
fn entries_in(m: &Matrix, st: Style) -> Vec<Vec<String>> {
    let all: Vec<&Expr> = m.data.iter().collect();
    let base = Expr::print_base(&all);
    (0..m.rows)
        .map(|i| {
            (0..m.cols)
                .map(|j| m.get(i, j).to_string_in(st, base.as_ref()))
                .collect()
        })
        .collect()
}

/// `"skipped"`: the symbolic steps of an impact abandoned past the derivation budget, if any.
pub(crate) fn add_skipped(o: &mut Value, imp: &walker_derive::derive::Impact) {
    if !imp.skipped.is_empty() {
        o["skipped"] = imp
            .skipped
            .iter()
            .map(|k| Value::String(k.to_string()))
            .collect();
    }
}

pub(crate) fn mat_text(m: &Matrix) -> Value {
    serde_json::to_value(entries_in(m, Style::Text)).expect("JSON of strings")
}

fn col_text(m: &Matrix) -> Value {
    Value::Array(m.data.iter().map(|e| Value::String(e.to_text())).collect())
}

/// Default value of every parameter, derived ones evaluated from the base ones.
pub fn parameter_values(eq: &Equations) -> Vec<(String, f64)> {
    let mut vals: Vec<(String, f64)> = Vec::new();
    for _ in 0..eq.parameters.len() {
        for p in &eq.parameters {
            if vals.iter().any(|(n, _)| n == &p.name) {
                continue;
            }
            let v = match (&p.value, &p.derived) {
                (Some(v), _) => Some(*v),
                (None, Some(e)) => e.eval(&|s| vals.iter().find(|(n, _)| n == s).map(|(_, v)| *v)),
                _ => None,
            };
            if let Some(v) = v {
                vals.push((p.name.clone(), v));
            }
        }
    }
    vals
}

/// The parameters as `--set` takes them: each with its default and unit, a derived one with its
/// expression (it cannot be set), then its doc.
fn parameters_text(eq: &Equations) -> String {
    let values = parameter_values(eq);
    let mut s = String::from("parameters (--set NAME=VALUE, in these units):\n");
    for p in &eq.parameters {
        let v = values
            .iter()
            .find(|(n, _)| n == &p.name)
            .map_or("-".to_string(), |(_, v)| format!("{v}"));
        let unit = super::unit_suffix(&p.unit);
        let what = match &p.derived {
            Some(d) => format!("{} = {} = {v}{unit}, derived", p.name, d.to_text()),
            None => format!("{} = {v}{unit}", p.name),
        };
        s.push_str(&format!("  {what}: {}\n", p.doc));
    }
    s
}

/// The JSON object of `walker derive --format json`.
pub fn to_json(eq: &Equations) -> Value {
    let values = parameter_values(eq);
    let mut params = serde_json::Map::new();
    for p in &eq.parameters {
        let v = values.iter().find(|(n, _)| n == &p.name).map(|(_, v)| *v);
        let mut o = json!({ "value": v, "unit": p.unit, "doc": p.doc });
        if let Some(d) = &p.derived {
            o["expression"] = Value::String(d.to_text());
        }
        params.insert(p.name.clone(), o);
    }
    let mut out = json!({
        "model": eq.name,
        "parameters": params,
        "coordinates": eq.coordinates,
        "velocities": eq.velocities(),
        "mass_matrix": mat_text(&eq.mass_matrix),
        "coriolis": col_text(&eq.coriolis),
        "gravity": col_text(&eq.gravity),
        "input": mat_text(&eq.damping.input),
        "damper_torque": col_text(&eq.damping.torque),
        "energy": { "kinetic": eq.kinetic.to_text(), "potential": eq.potential.to_text() },
        "energy_rate": eq.energy_rate.to_text(),
        "stance_reaction": { "x": eq.stance_reaction[0].to_text(), "z": eq.stance_reaction[1].to_text() },
        "contacts": eq.contacts.iter().map(|c| {
            let j = c.jacobian(&eq.coordinates);
            let b = c.bias(&eq.coordinates);
            let row = |r: &[Expr]| r.iter().map(|e| e.to_text()).collect::<Vec<_>>();
            json!({"name": c.name, "x": c.x.to_text(), "z": c.z.to_text(),
                   "jacobian": [row(&j[0]), row(&j[1])],
                   "bias": [b[0].to_text(), b[1].to_text()]})
        }).collect::<Vec<_>>(),
        "descriptors": eq.descriptors.iter().map(|d| json!({"name": d.name, "unit": d.unit, "expression": d.expr.to_text()})).collect::<Vec<_>>(),
    });
    let legs = legs(eq);
    if !legs.is_empty() {
        out["legs"] = json!(legs
            .iter()
            .map(|(name, f)| json!({"name": name, "force": [f[0].to_text(), f[1].to_text()]}))
            .collect::<Vec<_>>());
    }
    if let Some(l) = &eq.limit {
        out["limit"] = json!({
            "parameter": l.parameter,
            "value": l.value,
            "eliminated": l.eliminated,
            "row_orders": l.row_orders,
        });
    }
    if let Some(imp) = &eq.impact {
        let mut o = json!({
            "strike": imp.strike,
            "posture": imp.posture.iter().map(|(n, e)| (n.clone(), Value::String(e.to_text()))).collect::<serde_json::Map<_, _>>(),
            "xi": imp.xi_posture.as_ref().map(mat_text),
            "xi_pre_impact_state": imp.xi.as_ref().map(mat_text),
            "relabel": imp.relabel_stance.iter().map(|e| e.to_text()).collect::<Vec<_>>(),
            // Contact name after the strike -> the contact before it it is (proved), or null.
            "relabel_partners": eq.relabel_partners().map(|k| k.iter().enumerate().map(|(j, &k)| (eq.contacts[j].name.clone(), Value::String(eq.contacts[k].name.clone()))).collect::<serde_json::Map<_, _>>()),
            "extended_coordinates": imp.extended.coordinates,
            "extended_mass_matrix": mat_text(&imp.extended.mass_matrix),
            "constraint_jacobian": mat_text(&imp.extended.constraint_jacobian),
            "constraint_rows": imp.extended.constraint_rows,
            "xi_limits": imp.xi_limits.iter().map(|(s, m)| (s.clone(), mat_text(m))).collect::<serde_json::Map<_, _>>(),
        });
        add_skipped(&mut o, imp);
        let factors = |f: &walker_derive::derive::NullSpaceForm| json!({"M_plus": mat_text(&f.mass_after), "B": mat_text(&f.momentum)});
        if let Some(f) = &imp.xi_factors {
            o["xi_pre_impact_state_factors"] = factors(f);
        }
        if let Some(f) = &imp.xi_posture_factors {
            o["xi_factors"] = factors(f);
        }
        if let Some(el) = &imp.energy_loss {
            o["epsilon"] = json!({
                "numerator": el.epsilon.numerator_string(Style::Text),
                "denominator": el.epsilon.denominator_string(Style::Text),
                "kinetic_before": el.kinetic_before.to_text(),
                "kinetic_after": el.kinetic_after.to_text(),
            });
        }
        out["impacts"] = Value::Array(vec![o]);
    }
    if eq.has_phase_graph() {
        let (phases, transitions) = super::derive_phases::to_json(eq);
        out["phases"] = phases;
        out["transitions"] = transitions;
    }
    out
}

/// What the factors of Xi are, before they are printed (after "Xi at the posture" or "Xi in
/// every pre-impact state").
const FACTORS_TEXT: &str = " (theta'+ = Xi theta'-) as its null-space factors, M_plus Xi = B: M_plus = Z^T M_bar Z, the post-impact mass matrix (2 K+ = theta'+^T M_plus theta'+), and B = Z^T M_bar J_phi, the momentum the impact keeps, where Z ([J_I; dR/dq] Z = [0; I]) gives the extended velocities the impact constraints allow from theta'+ and J_phi the stance's extended velocities from theta'-; the n x n solve is made at run time:\n";

/// The factors of Xi to print: at the posture, or in every pre-impact state where the model has
/// no posture factors; with the words for which.
fn factors_to_print(
    imp: &walker_derive::derive::Impact,
) -> Option<(&'static str, &walker_derive::derive::NullSpaceForm)> {
    match (&imp.xi_posture_factors, &imp.xi_factors) {
        (Some(f), _) => Some(("at the posture", f)),
        (None, Some(f)) if imp.xi_posture.is_none() && imp.xi.is_none() => {
            Some(("in every pre-impact state", f))
        }
        _ => None,
    }
}

/// After a skipped step that the generated code solves from symbolic factors, where factors are
/// printed: which (at the posture, or in every pre-impact state).
fn factored_note(
    imp: &walker_derive::derive::Impact,
    k: &walker_derive::derive::Skipped,
) -> String {
    match factors_to_print(imp) {
        Some((at, _)) if imp.solved_from_factors(k) => format!(
            " The generated code solves Xi from its symbolic factors M_plus Xi = B; they are printed below {at}."
        ),
        _ => String::new(),
    }
}

pub(crate) fn text_matrix(name: &str, m: &Matrix) -> String {
    let mut s = format!("{name} =\n");
    for row in entries_in(m, Style::Text) {
        s.push_str(&format!("  [{}]\n", row.join(",  ")));
    }
    s
}

/// The limit a model's equations were taken to, in one paragraph.
fn limit_text(l: &walker_derive::derive::Limit) -> String {
    let orders: Vec<String> = l.row_orders.iter().map(|k| k.to_string()).collect();
    let eliminated = if l.eliminated.is_empty() {
        String::new()
    } else {
        format!(" ({} written out in it)", l.eliminated.join(", "))
    };
    format!(
        "limit: {p} -> {v}{eliminated}: each equation of motion divided by {p}^k at its lowest \
         order k = [{}], then {p} = {v}; K, P, the impact map and eps are their limits\n\n",
        orders.join(", "),
        p = l.parameter,
        v = l.value,
    )
}

/// Human-readable equations, one block per quantity.
pub fn to_text(eq: &Equations) -> String {
    let mut s = format!(
        "model {}: {}\ncoordinates: {}\n{}\n",
        eq.name,
        eq.doc,
        eq.coordinates.join(", "),
        parameters_text(eq)
    );
    if let Some(l) = &eq.limit {
        s.push_str(&limit_text(l));
    }
    s.push_str(&format!(
        "K = {}\nP = {}\n\n",
        eq.kinetic.to_text(),
        eq.potential.to_text()
    ));
    s.push_str(&text_matrix("M", &eq.mass_matrix));
    s.push_str(&text_matrix("c", &eq.coriolis));
    s.push_str(&text_matrix("g", &eq.gravity));
    // Dampers along telescopic spokes act in the phases that load them (their Rayleigh terms
    // are printed with each loaded spoke, c below): S, u and dE/dt here are the joints'.
    let spoke_dampers = eq
        .springs
        .iter()
        .any(|sp| sp.spoke.is_some() && !sp.damping.is_zero());
    let also = if spoke_dampers {
        "; the spokes' dampers act in the phases that load them (c, below)"
    } else {
        ""
    };
    if eq.damping.names.is_empty() {
        s.push_str(&format!(
            "S, u: none (the model has no joint dampers{also})\n"
        ));
    } else {
        s.push_str(&text_matrix("S", &eq.damping.input));
        s.push_str(&text_matrix("u", &eq.damping.torque));
    }
    let rate = if spoke_dampers {
        "dE/dt (the joint dampers'; each loaded spoke's damper adds -c L'^2)"
    } else {
        "dE/dt"
    };
    s.push_str(&format!("{rate} = {}\n", eq.energy_rate.to_text()));
    s.push_str(&contacts_text(eq));
    s.push_str(&legs_text(eq));
    s.push_str(&format!(
        "ground force on the stance contact, sum m (a - g) (x along, z normal to the slope; NAME_ddot = q''):\n  F_x = {}\n  F_z = {}\n",
        eq.stance_reaction[0].to_text(),
        eq.stance_reaction[1].to_text()
    ));
    if let Some(imp) = &eq.impact {
        s.push_str(&format!(
            "\nimpact: {} strikes{}{}\n",
            imp.strike,
            if imp.continuous {
                " (continuous: no impulse, the relabel alone)"
            } else {
                ""
            },
            if eq.strike_phases.len() > 1 {
                format!(
                    ", the same map from {}",
                    eq.strike_phase_names().join(" or ")
                )
            } else {
                String::new()
            }
        ));
        s.push_str(&text_matrix("M_bar", &imp.extended.mass_matrix));
        s.push_str(&text_matrix("J_I", &imp.extended.constraint_jacobian));
        let posture: Vec<String> = imp
            .posture
            .iter()
            .map(|(n, e)| format!("{n} = {}", e.to_text()))
            .collect();
        s.push_str(&format!("posture: {}\n", posture.join(", ")));
        s.push_str(&relabel_text(eq));
        for k in &imp.skipped {
            s.push_str(&format!("skipped: {k}{}\n", factored_note(imp, k)));
        }
        if let Some(xi) = &imp.xi_posture {
            s.push_str(&text_matrix("Xi", xi));
        }
        if let Some((at, f)) = factors_to_print(imp) {
            s.push_str(&format!("Xi {at}{FACTORS_TEXT}"));
            s.push_str(&text_matrix("M_plus", &f.mass_after));
            s.push_str(&text_matrix("B", &f.momentum));
        }
        for (p, m) in &imp.xi_limits {
            s.push_str(&text_matrix(&format!("lim {p}->0 Xi"), m));
        }
        if let Some(el) = &imp.energy_loss {
            s.push_str(&format!(
                "N_eps = {}\nD_eps = {}\n",
                el.epsilon.numerator_string(Style::Text),
                el.epsilon.denominator_string(Style::Text)
            ));
        }
    }
    if eq.has_phase_graph() {
        s.push_str(&super::derive_phases::to_text(eq));
    }
    s
}

/// Which contact each is after the strike, where the derivation proves it
/// ([`Equations::relabel_partners`]).
fn relabel_text(eq: &Equations) -> String {
    match eq.relabel_partners() {
        Some(k) => {
            let pairs: Vec<String> = k
                .iter()
                .enumerate()
                .map(|(j, &k)| format!("{} = {}", eq.contacts[j].name, eq.contacts[k].name))
                .collect();
            format!(
                "contacts after the strike (each the one before it named here, moved to the new stance contact, at every state): {}\n",
                pairs.join(", ")
            )
        }
        None => "contacts after the strike: not proved to be the contacts before it at every state; each strike checks them with numbers\n".to_string(),
    }
}

pub(crate) fn latex_matrix(m: &Matrix) -> String {
    let rows: Vec<String> = entries_in(m, Style::Latex)
        .into_iter()
        .map(|r| r.join(" & "))
        .collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// LaTeX display equations.
pub fn to_latex(eq: &Equations) -> String {
    let mut s = String::new();
    if let Some(l) = &eq.limit {
        s.push_str(&format!("% {}", limit_text(l)));
    }
    s.push_str(&format!("K = {}\n\n", eq.kinetic.to_latex()));
    s.push_str(&format!("P = {}\n\n", eq.potential.to_latex()));
    s.push_str(&format!("M = {}\n\n", latex_matrix(&eq.mass_matrix)));
    s.push_str(&format!("c = {}\n\n", latex_matrix(&eq.coriolis)));
    s.push_str(&format!("g = {}\n\n", latex_matrix(&eq.gravity)));
    if eq.damping.names.is_empty() {
        // (An empty matrix is not LaTeX anyone can typeset.)
        s.push_str("% S, u_H: none (the model has no joint dampers)\n\n");
    } else {
        s.push_str(&format!("S = {}\n\n", latex_matrix(&eq.damping.input)));
        s.push_str(&format!("u_H = {}\n\n", latex_matrix(&eq.damping.torque)));
    }
    s.push_str(&format!(
        "F_x = {}\n\nF_z = {}\n\n",
        eq.stance_reaction[0].to_latex(),
        eq.stance_reaction[1].to_latex()
    ));
    for (name, f) in legs(eq) {
        // The ground's force through each spring leg while it acts.
        let name = name.replace('_', "\\_");
        s.push_str(&format!(
            "F_{{x,\\mathrm{{{name}}}}} = {}\n\nF_{{z,\\mathrm{{{name}}}}} = {}\n\n",
            f[0].to_latex(),
            f[1].to_latex()
        ));
    }
    if let Some(imp) = &eq.impact {
        s.push_str(&format!(
            "\\bar{{M}} = {}\n\n",
            latex_matrix(&imp.extended.mass_matrix)
        ));
        s.push_str(&format!(
            "J_I = {}\n\n",
            latex_matrix(&imp.extended.constraint_jacobian)
        ));
        for k in &imp.skipped {
            s.push_str(&format!("% skipped: {k}{}\n\n", factored_note(imp, k)));
        }
        if let Some(xi) = &imp.xi_posture {
            s.push_str(&format!("\\Xi = {}\n\n", latex_matrix(xi)));
        }
        if let Some((at, f)) = factors_to_print(imp) {
            s.push_str(&format!("% \\Xi {at}{FACTORS_TEXT}"));
            s.push_str(&format!(
                "M_+ = {}\n\nB = {}\n\n",
                latex_matrix(&f.mass_after),
                latex_matrix(&f.momentum)
            ));
        }
        if let Some(el) = &imp.energy_loss {
            s.push_str(&format!(
                "N_\\varepsilon = {}\n\nD_\\varepsilon = {}\n",
                el.epsilon.numerator_string(Style::Latex),
                el.epsilon.denominator_string(Style::Latex)
            ));
        }
    }
    if eq.has_phase_graph() {
        s.push_str(&super::derive_phases::to_latex(eq));
    }
    s
}

/// The spring legs (`leg`, `foot` in the model file) with the ground's force through each.
fn legs(eq: &Equations) -> Vec<(&str, &[Expr; 2])> {
    eq.springs
        .iter()
        .filter_map(|s| Some((s.name.as_str(), s.leg_force.as_ref()?)))
        .collect()
}

/// The ground's force through each spring leg while it acts; empty without legs.
fn legs_text(eq: &Equations) -> String {
    let legs = legs(eq);
    if legs.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "spring legs: the ground's force through each while it acts, k (L0 - L) (P - F)/L for the attachment point P and the foot F [N]:\n",
    );
    for (name, f) in legs {
        s.push_str(&format!(
            "  {name}: F_x = {}\n    F_z = {}\n",
            f[0].to_text(),
            f[1].to_text()
        ));
    }
    s
}

/// Each contact's position, Jacobian J = d(x, z)/dq and J' q' (its acceleration at q'' = 0), the
/// terms a constraint holding it on the ground is made of; zero entries left out.
fn contacts_text(eq: &Equations) -> String {
    let mut s = String::from(
        "contacts (x along, z normal to the slope [m]; J = d(x, z)/dq, velocity J q'; J' q' [m/s^2], acceleration J q'' + J' q'):\n",
    );
    for c in &eq.contacts {
        s.push_str(&format!(
            "  {}: x = {}, z = {}\n",
            c.name,
            c.x.to_text(),
            c.z.to_text()
        ));
        let j = c.jacobian(&eq.coordinates);
        for (axis, row) in ["x", "z"].iter().zip(&j) {
            let entries: Vec<String> = eq
                .coordinates
                .iter()
                .zip(row)
                .filter(|(_, e)| !e.is_zero())
                .map(|(q, e)| format!("d{axis}/d{q} = {}", e.to_text()))
                .collect();
            if !entries.is_empty() {
                s.push_str(&format!("    {}\n", entries.join(", ")));
            }
        }
        let b = c.bias(&eq.coordinates);
        s.push_str(&format!(
            "    J' q' = [{}, {}]\n",
            b[0].to_text(),
            b[1].to_text()
        ));
    }
    s
}
