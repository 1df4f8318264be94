//! The phase graph's part of `walker derive`: each phase in its own coordinates and each
//! transition's reset, in text, LaTeX and JSON. Printed only for a model with phases, so a
//! one-phase model's output is what it was.

use serde_json::{json, Value};
use walker_derive::derive::{FallEq, GuardEq, Held, Impact, PhaseEq};
use walker_derive::expr::Matrix;
use walker_derive::Equations;

use super::derive_cmd::{add_skipped, latex_matrix, mat_text, text_matrix};

fn own_coordinates(eq: &Equations, ph: &PhaseEq) -> Vec<String> {
    ph.free.iter().map(|&i| eq.coordinates[i].clone()).collect()
}

fn column(m: &Matrix) -> Value {
    Value::Array(m.data.iter().map(|e| Value::String(e.to_text())).collect())
}

/// The reset of a plastic impact as JSON.
fn reset_json(imp: &Impact) -> Value {
    let mut o = json!({
        "extended_coordinates": imp.extended.coordinates,
        "extended_mass_matrix": mat_text(&imp.extended.mass_matrix),
        "constraint_jacobian": mat_text(&imp.extended.constraint_jacobian),
        "constraint_rows": imp.extended.constraint_rows,
        "xi_pre_impact_state": imp.xi.as_ref().map(mat_text),
        "post_coordinates": imp.relabel_stance.iter().map(|e| e.to_text()).collect::<Vec<_>>(),
    });
    add_skipped(&mut o, imp);
    o
}

/// `"phases"` and `"transitions"` of `walker derive --format json` (the heel strike last).
pub fn to_json(eq: &Equations) -> (Value, Value) {
    let phases = eq
        .phases
        .iter()
        .map(|ph| {
            json!({
                "name": ph.name,
                "doc": ph.doc,
                "locked": ph.locked,
                "coordinates": own_coordinates(eq, ph),
                "eliminated": ph.slaved.iter().map(|(i, e)| (eq.coordinates[*i].clone(), Value::String(e.to_text()))).collect::<serde_json::Map<_, _>>(),
                "basis": mat_text(&ph.basis),
                "mass_matrix": mat_text(&ph.mass_matrix),
                "coriolis": column(&ph.coriolis),
                "gravity": column(&ph.gravity),
                "input": mat_text(&ph.input),
                "springs": ph.springs,
                "potential": ph.potential.to_text(),
                "contacts": watched(eq, ph),
                "constraints": constraints_json(eq, ph),
            })
        })
        .collect();
    let mut transitions: Vec<Value> = eq
        .transitions
        .iter()
        .map(|t| {
            let mut o = match &t.reset {
                Some(r) => {
                    let mut o = reset_json(r);
                    o["pinned"] = json!(r.strike);
                    o["reset"] = json!("plastic");
                    o
                }
                None => json!({ "reset": "continuous" }),
            };
            o["name"] = json!(t.name);
            o["from"] = json!(eq.phases[t.from].name);
            o["to"] = json!(eq.phases[t.to].name);
            o["guard"] = guard_json(eq, &t.guard);
            o
        })
        .collect();
    if let Some(imp) = &eq.impact {
        let mut o = reset_json(imp);
        o["name"] = json!("heel_strike");
        o["from"] = json!(eq.phases[eq.strike_phase()].name);
        if eq.strike_phases.len() > 1 {
            o["from_any"] = json!(eq.strike_phase_names());
        }
        o["to"] = json!(eq.phases[0].name);
        o["guard"] = json!({ "strike": imp.strike });
        o["pinned"] = json!(imp.strike);
        o["relabel"] = json!(true);
        o["reset"] = json!(if imp.continuous {
            "continuous"
        } else if imp.extended.strike_across.is_some() {
            "telescopic"
        } else {
            "plastic"
        });
        transitions.push(o);
    }
    for f in &eq.falls {
        transitions.push(json!({
            "name": f.name,
            "fall": true,
            "doc": f.doc,
            "in": fall_phases(eq, f),
            "guard": guard_json(eq, &f.guard()),
        }));
    }
    (Value::Array(phases), Value::Array(transitions))
}

/// Each loaded spoke's constraint of a phase as JSON: its spring, length, anchor, C, dC/dq and
/// J' q'.
fn constraints_json(eq: &Equations, ph: &PhaseEq) -> Value {
    ph.constraints
        .iter()
        .map(|c| {
            let texts =
                |v: &[walker_derive::expr::Expr]| v.iter().map(|e| e.to_text()).collect::<Vec<_>>();
            let Some(k) = c.spoke() else {
                return json!({
                    "pinned": pin_name(eq, c),
                    "constraint": c.value.to_text(),
                    "jacobian": texts(&c.jacobian),
                    "bias": c.bias.to_text(),
                });
            };
            let s = &eq.springs[k];
            json!({
                "spoke": s.name,
                "length": s.length.to_text(),
                "rest_length": s.rest_length.to_text(),
                "stiffness": s.stiffness.to_text(),
                "damping": s.damping.to_text(),
                "anchor": s.spoke.as_ref().map(|sp| sp.anchor.to_text()),
                "constraint": c.value.to_text(),
                "jacobian": texts(&c.jacobian),
                "bias": c.bias.to_text(),
            })
        })
        .collect()
}

/// Each loaded spoke's constraint of a phase as text.
fn constraints_text(eq: &Equations, ph: &PhaseEq) -> String {
    let mut s = String::new();
    if ph.constraints.is_empty() {
        return s;
    }
    s.push_str(
        "  flow: [M J^T; J 0] [q''; lambda] = [S u - c - g; -J' q' - 2 w J q' - w^2 C], solved at \
         run time (w: drift control)",
    );
    if ph.constraints.iter().any(|c| c.spoke().is_some()) {
        s.push_str("; the ground's force on a loaded tip: (k (L - L0) + c L') u/L0 - lambda dC/dc");
    }
    if !ph.pinned().is_empty() {
        s.push_str("; the ground's force on a pinned contact: -(lambda_x, lambda_z)");
    }
    s.push('\n');
    for c in &ph.constraints {
        let Some(k) = c.spoke() else {
            s.push_str(&format!(
                "  contact {} pinned at the origin:\n    C = {}\n    dC/dq = [{}]\n    J' q' = {}\n",
                pin_name(eq, c),
                c.value.to_text(),
                joined(&c.jacobian),
                c.bias.to_text()
            ));
            continue;
        };
        let sp = &eq.springs[k];
        let anchor = sp
            .spoke
            .as_ref()
            .map_or(String::new(), |k| k.anchor.to_text());
        s.push_str(&format!(
            "  spoke {} loaded, tip held at ({anchor}, 0):
    L = {}, L0 = {}, k = {}, c = {}
    C = {}
    dC/dq = [{}]
    J' q' = {}
",
            sp.name,
            sp.length.to_text(),
            sp.rest_length.to_text(),
            sp.stiffness.to_text(),
            sp.damping.to_text(),
            c.value.to_text(),
            joined(&c.jacobian),
            c.bias.to_text()
        ));
    }
    s
}

/// Expressions as text, comma-separated.
fn joined(v: &[walker_derive::expr::Expr]) -> String {
    v.iter().map(|e| e.to_text()).collect::<Vec<_>>().join(", ")
}

/// A pinned contact's row as `NAME (x)` or `NAME (z)`.
fn pin_name(eq: &Equations, c: &walker_derive::derive::ConstraintEq) -> String {
    match c.held {
        Held::Pin { contact, axis } => {
            format!(
                "{} ({})",
                eq.contacts[contact].name,
                ["x", "z"][axis.min(1)]
            )
        }
        Held::Spoke(k) => eq.springs[k].name.clone(),
    }
}

fn guard_json(eq: &Equations, g: &GuardEq) -> Value {
    match g {
        GuardEq::Joint(j) => json!({ "joint": eq.joints[*j].name }),
        GuardEq::Unpin(c) => json!({ "lift_off": eq.contacts[*c].name, "force": "normal" }),
        GuardEq::Expr { expr, rising } => json!({
            "expr": expr.to_text(),
            "direction": if *rising { "rising" } else { "falling" },
        }),
    }
}

fn guard_text(eq: &Equations, g: &GuardEq) -> String {
    match g {
        GuardEq::Joint(j) => format!("joint {} reaches its stop", eq.joints[*j].name),
        GuardEq::Unpin(c) => format!(
            "the normal force on contact {} falls through 0 (lift-off)",
            eq.contacts[*c].name
        ),
        GuardEq::Expr { expr, rising } => format!(
            "{} crosses 0 {}",
            expr.to_text(),
            if *rising { "rising" } else { "falling" }
        ),
    }
}

/// The names of the contacts phase `ph` watches.
fn watched(eq: &Equations, ph: &PhaseEq) -> Vec<String> {
    ph.contacts
        .iter()
        .map(|&c| eq.contacts[c].name.clone())
        .collect()
}

/// The names of the phases fall `f` is watched in.
fn fall_phases(eq: &Equations, f: &FallEq) -> Vec<String> {
    f.phases
        .iter()
        .map(|&p| eq.phases[p].name.clone())
        .collect()
}

/// Names joined by commas, `none` for none.
fn listed(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn locked(ph: &PhaseEq) -> String {
    if ph.locked.is_empty() {
        "nothing locked".into()
    } else {
        format!("locked: {}", ph.locked.join(", "))
    }
}

/// The phases and transitions as text.
pub fn to_text(eq: &Equations) -> String {
    let mut s = String::new();
    for ph in &eq.phases {
        s.push_str(&format!(
            "\nphase {} ({}), own coordinates {}: {}\n",
            ph.name,
            locked(ph),
            own_coordinates(eq, ph).join(", "),
            ph.doc
        ));
        for (i, e) in &ph.slaved {
            s.push_str(&format!("  {} = {}\n", eq.coordinates[*i], e.to_text()));
        }
        if ph.has_own_springs(eq) {
            s.push_str(&format!(
                "  springs: {}\n  P = {}\n",
                listed(&ph.springs),
                ph.potential.to_text()
            ));
        }
        if ph.contacts.len() != eq.contacts.len() {
            s.push_str(&format!(
                "  contacts watched: {}\n",
                listed(&watched(eq, ph))
            ));
        }
        if ph.has_model_flow(eq) {
            s.push_str("  M, c, g, S: the model's (above)\n");
            continue;
        }
        s.push_str(&constraints_text(eq, ph));
        if !ph.constraints.is_empty() {
            s.push_str("  M, c: the model's (above)\n");
            s.push_str(&text_matrix("g", &ph.gravity));
            continue;
        }
        s.push_str(&text_matrix("Z", &ph.basis));
        s.push_str(&text_matrix("M_v = Z^T M Z", &ph.mass_matrix));
        s.push_str(&text_matrix("c_v = Z^T c", &ph.coriolis));
        s.push_str(&text_matrix("g_v = Z^T g", &ph.gravity));
    }
    for t in &eq.transitions {
        let head = format!(
            "\ntransition {}: {} -> {} when {}",
            t.name,
            eq.phases[t.from].name,
            eq.phases[t.to].name,
            guard_text(eq, &t.guard)
        );
        let Some(reset) = &t.reset else {
            s.push_str(&format!("{head}; continuous (constraints released)\n"));
            continue;
        };
        s.push_str(&format!(
            "{head}; plastic, {} stays pinned, constraints:\n",
            reset.strike
        ));
        for r in &reset.extended.constraint_rows {
            s.push_str(&format!("  {r}\n"));
        }
        for k in &reset.skipped {
            s.push_str(&format!("skipped: {k}\n"));
        }
        if let Some(xi) = &reset.xi {
            s.push_str(&text_matrix("Xi", xi));
        }
    }
    for f in &eq.falls {
        s.push_str(&format!(
            "\nfall {} in {} when {}: {}\n",
            f.name,
            fall_phases(eq, f).join(", "),
            guard_text(eq, &f.guard()),
            f.doc
        ));
    }
    s
}

/// The phases and transitions as LaTeX.
pub fn to_latex(eq: &Equations) -> String {
    let mut s = String::new();
    for ph in eq.phases.iter().filter(|p| !p.has_model_flow(eq)) {
        s.push_str(&format!("% phase {} ({})\n", ph.name, locked(ph)));
        for c in &ph.constraints {
            let row = Matrix::from_rows(vec![c.jacobian.clone()]);
            let what = match c.spoke() {
                Some(k) => format!("spoke {} loaded", eq.springs[k].name),
                None => format!("contact {} pinned", pin_name(eq, c)),
            };
            s.push_str(&format!(
                "% {what}\nC = {}\n\n\\frac{{\\partial C}}{{\\partial q}} = {}\n\n",
                c.value.to_latex(),
                latex_matrix(&row)
            ));
        }
        s.push_str(&format!("Z = {}\n\n", latex_matrix(&ph.basis)));
        s.push_str(&format!("M_v = {}\n\n", latex_matrix(&ph.mass_matrix)));
        s.push_str(&format!("g_v = {}\n\n", latex_matrix(&ph.gravity)));
    }
    for t in &eq.transitions {
        let Some(reset) = &t.reset else {
            s.push_str(&format!(
                "% transition {}: {} -> {}, continuous\n\n",
                t.name, eq.phases[t.from].name, eq.phases[t.to].name
            ));
            continue;
        };
        s.push_str(&format!(
            "% transition {}: {} -> {}\nJ_I = {}\n\n",
            t.name,
            eq.phases[t.from].name,
            eq.phases[t.to].name,
            latex_matrix(&reset.extended.constraint_jacobian)
        ));
        if let Some(xi) = &reset.xi {
            s.push_str(&format!("\\Xi = {}\n\n", latex_matrix(xi)));
        }
    }
    s
}
