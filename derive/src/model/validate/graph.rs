//! The phase graph of a step: joints, phases, transitions, and the heel strike that closes the step.
//!
//! A model without `[[phase]]` has one phase, `stance`, ended by its `[impact]`: the one-phase
//! files need no new table. With phases, the step starts in the first phase (the Poincare
//! section's, just after the heel strike), runs through `[[transition]]`s (a joint reaching its
//! stop, locked by a plastic impact), and ends with the `[impact]` from the phase it names
//! (`from`), whose relabel maps the end of the step back onto the first phase. Checked here: every
//! name resolves (joints, bodies, phases), every phase has a way out, every phase is reached from
//! the first, and the step can close (the heel strike's phase is reached).

use std::collections::HashMap;

use super::super::raw::{RawGuard, RawModel, Str};
use super::super::{Fall, Guard, Joint, Phase, Stop, Transition};
use super::{did_you_mean, list, Scope, Validator};
use crate::model::ModelError;

/// The validated graph and the heel strike's phase and held joints.
pub(super) struct Graph {
    pub joints: Vec<Joint>,
    pub phases: Vec<Phase>,
    pub transitions: Vec<Transition>,
    pub falls: Vec<Fall>,
    /// The phase the `[impact]` ends, and the joints it holds.
    pub strike_from: String,
    /// Further phases the `[impact]` ends (`from` a list).
    pub strike_also_from: Vec<String>,
    pub strike_hold: Vec<String>,
}

impl Validator<'_> {
    /// A name from `known`, or an error at `s` saying what it should name.
    fn known_name(&self, s: &Str, what: &str, known: &[&str]) -> Result<String, ModelError> {
        let name = s.get_ref();
        if known.contains(&name.as_str()) {
            return Ok(name.clone());
        }
        Err(self.at(
            s,
            format!("unknown {what} `{name}`"),
            if known.is_empty() {
                format!("the model declares no {what}; add a `[[{what}]]` table")
            } else {
                let plural = if what == "body" {
                    "bodies".to_string()
                } else {
                    format!("{what}s")
                };
                format!(
                    "{}known {plural} are: {}",
                    did_you_mean(name, known),
                    list(known)
                )
            },
        ))
    }

    fn joints(&self, raw: &RawModel, bodies: &[&str]) -> Result<Vec<Joint>, ModelError> {
        let mut seen = HashMap::new();
        let mut out = Vec::new();
        for j in &raw.joint {
            let name = self.ident(&j.name, "joint")?;
            self.unique(&mut seen, &j.name, "joint", &name)?;
            let a = self.known_name(&j.between[0], "body", bodies)?;
            let b = self.known_name(&j.between[1], "body", bodies)?;
            if a == b {
                return Err(self.at(
                    &j.between[1],
                    format!("joint `{name}` is between `{a}` and itself"),
                    "a joint angle is the second body's angle minus the first's: name two bodies",
                ));
            }
            let stop = match j.stop.get_ref().as_str() {
                "min" => Stop::Min,
                "max" => Stop::Max,
                other => {
                    return Err(self.at(
                        &j.stop,
                        format!("unknown joint stop `{other}`"),
                        "write `stop = \"min\"` (the angle stays >= 0, a knee that cannot \
                         hyperextend) or `stop = \"max\"` (it stays <= 0)",
                    ))
                }
            };
            out.push(Joint {
                name,
                between: [a, b],
                stop,
                doc: j.doc.clone(),
            });
        }
        Ok(out)
    }

    /// Validates the phase graph; `strike_at` locates errors about the `[impact]` as a whole.
    pub(super) fn graph(
        &self,
        raw: &RawModel,
        bodies: &[&str],
        strike_at: &Str,
        state: &Scope,
        [springs, spokes]: [&[&str]; 2],
        contacts: &[&str],
    ) -> Result<Graph, ModelError> {
        let all = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let joints = self.joints(raw, bodies)?;
        let joint_names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        let imp = raw.impact.as_ref();
        if raw.phase.is_empty() {
            if let Some(t) = raw.transition.first() {
                return Err(self.at(
                    &t.name,
                    format!(
                        "transition `{}` but the model has no phases",
                        t.name.get_ref()
                    ),
                    "declare the phases it joins with `[[phase]]` tables (name, locked)",
                ));
            }
            if let Some(f) = raw.fall.first() {
                return Err(self.at(
                    &f.name,
                    format!("fall `{}` but the model has no phases", f.name.get_ref()),
                    "declare the phases it is watched in with `[[phase]]` tables",
                ));
            }
            if let Some(from) = imp.and_then(|i| i.from.as_ref()) {
                return Err(self.src.error(
                    from.span().start,
                    format!(
                        "impact from `{}` but the model has no phases",
                        from.get_ref().as_str().unwrap_or("...")
                    ),
                    "a one-phase model's impact ends its only phase: remove `from`, or declare \
                     the phases with `[[phase]]` tables",
                ));
            }
            let hold = self.holds(imp.map_or(&[][..], |i| &i.hold), &joint_names)?;
            return Ok(Graph {
                joints,
                phases: vec![Phase {
                    name: "stance".into(),
                    doc: "The stance phase (the model's only phase).".into(),
                    locked: Vec::new(),
                    springs: all(springs),
                    contacts: all(contacts),
                    pinned: Vec::new(),
                }],
                transitions: Vec::new(),
                falls: Vec::new(),
                strike_from: "stance".into(),
                strike_also_from: Vec::new(),
                strike_hold: hold,
            });
        }
        let mut seen = HashMap::new();
        let mut phases = Vec::new();
        for p in &raw.phase {
            let name = self.ident(&p.name, "phase")?;
            self.unique(&mut seen, &p.name, "phase", &name)?;
            let mut locked: Vec<String> = Vec::new();
            for l in &p.locked {
                let j = self.known_name(l, "joint", &joint_names)?;
                if locked.contains(&j) {
                    return Err(self.at(
                        l,
                        format!("joint `{j}` is locked twice in phase `{name}`"),
                        "name each locked joint once",
                    ));
                }
                locked.push(j);
            }
            let springs = match &p.springs {
                Some(list) => self.subset(list, "spring", springs, &name)?,
                None => all(springs),
            };
            let pinned = self.subset(&p.pinned, "contact", contacts, &name)?;
            if let (Some(l), false) = (p.pinned.first(), locked.is_empty()) {
                return Err(self.at(
                    l,
                    format!("phase `{name}` pins a contact and locks joints"),
                    "a phase with pinned contacts is a closed loop solved at run time: lock the \
                     joints in a phase without pins",
                ));
            }
            let contacts = match &p.contacts {
                Some(list) => self.subset(list, "contact", contacts, &name)?,
                None => all(contacts),
            };
            phases.push(Phase {
                name,
                doc: p.doc.clone(),
                locked,
                springs,
                contacts,
                pinned,
            });
        }
        let phase_names: Vec<&str> = phases.iter().map(|p| p.name.as_str()).collect();
        let mut seen = HashMap::new();
        let mut transitions = Vec::new();
        for t in &raw.transition {
            let name = self.ident(&t.name, "transition")?;
            self.unique(&mut seen, &t.name, "transition", &name)?;
            let from = self.known_name(&t.from, "phase", &phase_names)?;
            let to = self.known_name(&t.to, "phase", &phase_names)?;
            let guard = self.guard(t, &name, &from, &to, &phases, &joint_names, state, spokes)?;
            let pins = |p: &str| &phases.iter().find(|q| q.name == p).expect("known").pinned;
            if let Some(c) = pins(&to).iter().find(|c| !pins(&from).contains(c)) {
                return Err(self.at(
                    &t.to,
                    format!(
                        "transition `{name}` pins contact `{c}`, which phase `{from}` does not"
                    ),
                    "a contact is pinned by the heel strike (it lands at the origin through the \
                     relabel) and released by a transition (`guard = { lift_off = \"CONTACT\" }`)",
                ));
            }
            // A transition releases exactly the pinned contact its guard lifts off.
            for c in pins(&from).iter().filter(|c| !pins(&to).contains(c)) {
                if guard != Guard::Unpin(c.clone()) {
                    return Err(self.at(
                        &t.name,
                        format!("transition `{name}` releases the pinned contact `{c}` without its lift-off"),
                        format!("guard it with `guard = {{ lift_off = \"{c}\" }}` and keep every other pinned contact in `pinned` of phase `{to}`: a pinned contact leaves the ground when its normal force falls through 0, one transition each"),
                    ));
                }
            }
            if let Guard::Unpin(c) = &guard {
                if pins(&to).contains(c) {
                    return Err(self.at(
                        &t.to,
                        format!("transition `{name}` lifts off `{c}`, but phase `{to}` still pins it"),
                        format!("remove \"{c}\" from `pinned` of phase `{to}`: the lift-off releases it"),
                    ));
                }
            }
            transitions.push(Transition {
                name,
                from,
                to,
                guard,
            });
        }
        let mut seen = HashMap::new();
        let mut falls = Vec::new();
        for f in &raw.fall {
            let name = self.ident(&f.name, "fall")?;
            self.unique(&mut seen, &f.name, "fall", &name)?;
            if f.phases.is_empty() {
                return Err(self.at(
                    &f.name,
                    format!("fall `{name}` is watched in no phase"),
                    format!(
                        "write `in = [\"PHASE\", ...]`, phases among: {}",
                        list(&phase_names)
                    ),
                ));
            }
            let mut in_phases = Vec::new();
            for p in &f.phases {
                let p = self.known_name(p, "phase", &phase_names)?;
                if !in_phases.contains(&p) {
                    in_phases.push(p);
                }
            }
            let guard = match (&f.guard.joint, &f.guard.expr, &f.guard.lift_off) {
                (None, Some(e), None) => Guard::Expr {
                    expr: self.expression(e, state)?,
                    rising: self.direction(&f.guard, e)?,
                },
                (None, None, Some(s)) => self.lift_off(&f.guard, s, spokes)?,
                _ => {
                    return Err(self.at(
                        &f.name,
                        format!("fall `{name}` needs an expression guard"),
                        "write `guard = { expr = \"EXPR\", direction = \"rising\" }`: the step ends as this fall when EXPR crosses 0 that way",
                    ))
                }
            };
            falls.push(Fall {
                name,
                phases: in_phases,
                guard,
                doc: f.doc.clone(),
            });
        }
        let Some(imp) = imp else {
            return Err(self.src.error(
                0,
                "the model has phases but no `[impact]` to end the step",
                "add an `[impact]` with `from = \"PHASE\"`: the heel strike that closes the step",
            ));
        };
        let from_list = imp.from.as_ref().map(|f| self.phase_list(f)).transpose()?;
        let mut strike_also_from = Vec::new();
        let strike_from = match &from_list {
            Some(list) => {
                let mut names: Vec<String> = Vec::new();
                for f in list {
                    let p = self.known_name(f, "phase", &phase_names)?;
                    if !names.contains(&p) {
                        names.push(p);
                    }
                }
                strike_also_from = names.split_off(1);
                names.remove(0)
            }
            None if phases.len() == 1 => phases[0].name.clone(),
            None => {
                return Err(self.at(
                    strike_at,
                    "the impact does not say which phase it ends",
                    format!(
                        "add `from = \"PHASE\"` to `[impact]`, one of: {}",
                        list(&phase_names)
                    ),
                ))
            }
        };
        let strike_hold = self.holds(&imp.hold, &joint_names)?;
        // Every phase has a way out; every phase is reached from the first; the step closes.
        for (p, raw_p) in phases.iter().zip(&raw.phase) {
            let out = transitions.iter().any(|t| t.from == p.name)
                || strike_from == p.name
                || strike_also_from.contains(&p.name);
            if !out {
                return Err(self.at(
                    &raw_p.name,
                    format!("phase `{}` has no way out", p.name),
                    format!(
                        "add a `[[transition]]` with `from = \"{}\"`, or end the step there with \
                         `[impact] from = \"{}\"`",
                        p.name, p.name
                    ),
                ));
            }
        }
        let index = |n: &str| phases.iter().position(|p| p.name == n).expect("validated");
        let edges: Vec<(usize, usize)> = transitions
            .iter()
            .map(|t| (index(&t.from), index(&t.to)))
            .collect();
        let mut reached = vec![false; phases.len()];
        reached[0] = true;
        spread(&mut reached, &edges);
        if let Some(p) = (0..phases.len()).find(|&p| !reached[p]) {
            return Err(self.at(
                &raw.phase[p].name,
                format!(
                    "phase `{}` is never reached from the first phase `{}`",
                    phases[p].name, phases[0].name
                ),
                "the step starts in the first `[[phase]]`; add a transition into this phase, or \
                 remove it",
            ));
        }
        // Every phase reaches the heel strike (the phases that do, spread backwards along the
        // transitions): a phase whose transitions lead only into phases that never strike would
        // be walked round until the phase's time ran out.
        let struck: Vec<&str> = std::iter::once(strike_from.as_str())
            .chain(strike_also_from.iter().map(String::as_str))
            .collect();
        let mut strikes: Vec<bool> = phases
            .iter()
            .map(|p| struck.contains(&p.name.as_str()))
            .collect();
        let backwards: Vec<(usize, usize)> = edges.iter().map(|&(a, b)| (b, a)).collect();
        spread(&mut strikes, &backwards);
        if let Some(p) = (0..phases.len()).find(|&p| !strikes[p]) {
            // Where the step can go from there: phases that never strike either.
            let mut ahead = vec![false; phases.len()];
            ahead[p] = true;
            spread(&mut ahead, &edges);
            let trapped: Vec<&str> = (0..phases.len())
                .filter(|&q| ahead[q])
                .map(|q| phases[q].name.as_str())
                .collect();
            // The impact's `from` as the file can write it: a phase, or a list of them.
            let quoted: Vec<String> = struck.iter().map(|n| format!("\"{n}\"")).collect();
            let from = match quoted.as_slice() {
                [one] => one.clone(),
                all => format!("[{}]", all.join(", ")),
            };
            return Err(self.at(
                &raw.phase[p].name,
                format!(
                    "from phase `{}` the step never reaches the heel strike (`[impact] from = {from}`): its transitions lead only among {}",
                    phases[p].name,
                    list(&trapped)
                ),
                "add a transition from one of these phases towards the phase the impact ends, or \
                 end the step in one of them with `[impact] from = [...]`",
            ));
        }
        Ok(Graph {
            joints,
            phases,
            transitions,
            falls,
            strike_from,
            strike_also_from,
            strike_hold,
        })
    }

    /// `from = "PHASE"` or `from = ["PHASE", ...]` as names, each located at the value.
    fn phase_list(&self, f: &toml::Spanned<toml::Value>) -> Result<Vec<Str>, ModelError> {
        let at = |s: String| Str::new(f.span(), s);
        let help = "write `from = \"PHASE\"` or `from = [\"PHASE\", ...]`: the phases the heel strike ends";
        match f.get_ref() {
            toml::Value::String(s) => Ok(vec![at(s.clone())]),
            toml::Value::Array(a) if !a.is_empty() => a
                .iter()
                .map(|v| match v {
                    toml::Value::String(s) => Ok(at(s.clone())),
                    _ => Err(self.src.error(
                        f.span().start,
                        "impact `from` lists a value that is not a phase name",
                        help,
                    )),
                })
                .collect(),
            _ => Err(self.src.error(
                f.span().start,
                "impact `from` is not a phase name or a list of them",
                help,
            )),
        }
    }

    /// A transition's guard: a joint stop (free in `from`, locked in `to`), or an expression
    /// crossing 0 in a direction.
    #[allow(clippy::too_many_arguments)]
    fn guard(
        &self,
        t: &super::super::raw::RawTransition,
        name: &str,
        from: &str,
        to: &str,
        phases: &[Phase],
        joint_names: &[&str],
        state: &Scope,
        spokes: &[&str],
    ) -> Result<Guard, ModelError> {
        let g = &t.guard;
        if let (None, None, Some(s)) = (&g.joint, &g.expr, &g.lift_off) {
            let pinned = &phases
                .iter()
                .find(|q| q.name == from)
                .expect("known")
                .pinned;
            if pinned.contains(s.get_ref()) {
                if let Some(d) = &g.direction {
                    return Err(self.at(
                        d,
                        "a lift-off guard has no direction",
                        "it fires as the contact's normal force falls through 0; remove `direction`",
                    ));
                }
                return Ok(Guard::Unpin(s.get_ref().clone()));
            }
            if phases.iter().any(|q| q.pinned.contains(s.get_ref())) {
                return Err(self.at(
                    s,
                    format!("transition `{name}` lifts off `{}`, which phase `{from}` does not pin", s.get_ref()),
                    format!("add \"{}\" to `pinned` of phase `{from}`, or start the transition from a phase that pins it", s.get_ref()),
                ));
            }
            if !pinned.is_empty() && !spokes.contains(&s.get_ref().as_str()) {
                // Neither a spoke nor the phase's pinned contact: name both kinds.
                let known: Vec<&str> = spokes
                    .iter()
                    .copied()
                    .chain(pinned.iter().map(String::as_str))
                    .collect();
                return Err(self.at(
                    s,
                    format!(
                        "transition `{name}` lifts off `{}`, neither a telescopic spoke nor a contact phase `{from}` pins",
                        s.get_ref()
                    ),
                    format!(
                        "{}lift off one of: {}",
                        did_you_mean(s.get_ref(), &known),
                        list(&known)
                    ),
                ));
            }
            return self.lift_off(g, s, spokes);
        }
        let locked_in = |p: &str, joint: &str| {
            phases
                .iter()
                .find(|q| q.name == p)
                .is_some_and(|q| q.locked.iter().any(|l| l == joint))
        };
        match (&g.joint, &g.expr.as_ref().filter(|_| g.lift_off.is_none())) {
            (Some(j), None) => {
                if let Some(d) = &g.direction {
                    return Err(self.at(
                        d,
                        "a joint guard has no direction",
                        "the joint's `stop` says from which side it reaches 0; remove `direction`",
                    ));
                }
                let joint = self.known_name(j, "joint", joint_names)?;
                if locked_in(from, &joint) {
                    return Err(self.at(
                        j,
                        format!("joint `{joint}` is already locked in phase `{from}`: it cannot reach its stop there"),
                        "guard the transition with a joint that is free in its `from` phase",
                    ));
                }
                if !locked_in(to, &joint) {
                    return Err(self.at(
                        &t.to,
                        format!("transition `{name}` reaches the stop of `{joint}`, but phase `{to}` does not lock it"),
                        format!("add \"{joint}\" to `locked` of phase `{to}`: the joint's stop is a plastic lock"),
                    ));
                }
                Ok(Guard::Joint(joint))
            }
            (None, Some(e)) => {
                let expr = self.expression(e, state)?;
                let rising = self.direction(g, e)?;
                Ok(Guard::Expr { expr, rising })
            }
            _ => Err(self.at(
                &t.name,
                format!("transition `{name}` needs exactly one guard"),
                "write `guard = { joint = \"JOINT\" }` (a joint reaching its stop) or `guard = { expr = \"EXPR\", direction = \"rising\" }` (an expression of the coordinates crossing 0)",
            )),
        }
    }

    /// The `[cycle] section` phase's index: the first phase, or one a transition starts (the
    /// section is just after a reset).
    pub(super) fn section(&self, raw: &RawModel, graph: &Graph) -> Result<usize, ModelError> {
        let Some(s) = raw.cycle.as_ref().and_then(|c| c.section.as_ref()) else {
            return Ok(0);
        };
        let names: Vec<&str> = graph.phases.iter().map(|p| p.name.as_str()).collect();
        let name = self.known_name(s, "phase", &names)?;
        let index = names.iter().position(|n| *n == name).expect("known");
        if index != 0 && !graph.transitions.iter().any(|t| t.to == name) {
            return Err(self.at(
                s,
                format!("phase `{name}` does not start with a reset, so it cannot carry the Poincare section"),
                format!(
                    "the section is just after a reset: the first phase `{}` (after the heel strike) or a phase a transition leads into",
                    names[0]
                ),
            ));
        }
        Ok(index)
    }

    /// `lift_off = "SPRING"`: a telescopic spoke's spring back at rest length while extending
    /// (no direction: it fires as the length rises through the rest length).
    fn lift_off(&self, g: &RawGuard, s: &Str, spokes: &[&str]) -> Result<Guard, ModelError> {
        if let Some(d) = &g.direction {
            return Err(self.at(
                d,
                "a lift-off guard has no direction",
                "it fires as the spoke's length rises through its rest length; remove `direction`",
            ));
        }
        if spokes.is_empty() {
            // (known_name would ask for a `[[telescopic spoke]]` table, which the format does
            // not have.)
            return Err(self.at(
                s,
                format!(
                    "`lift_off = \"{}\"` names no telescopic spoke: the model has none",
                    s.get_ref()
                ),
                "lift_off names a telescopic spoke (a `[[spring]]` with `spoke` and `anchor`) or a \
                 contact the phase pins; a spring leg's lift-off is the condition on its length, \
                 e.g. `guard = { expr = \"(x - xr)^2 + z^2 - l0^2\", direction = \"rising\" }`",
            ));
        }
        Ok(Guard::LiftOff(self.known_name(
            s,
            "telescopic spoke",
            spokes,
        )?))
    }

    /// An expression guard's direction: rising (true) or falling.
    fn direction(&self, g: &RawGuard, e: &Str) -> Result<bool, ModelError> {
        match g.direction.as_ref().map(|d| d.get_ref().as_str()) {
            Some("rising") => Ok(true),
            Some("falling") => Ok(false),
            other => {
                let help = "write `direction = \"rising\"` or `direction = \"falling\"`: the guard fires as `expr` crosses 0 that way";
                Err(match (other, &g.direction) {
                    (Some(o), Some(d)) => {
                        self.at(d, format!("unknown guard direction `{o}`"), help)
                    }
                    _ => self.at(e, "an expression guard needs a direction", help),
                })
            }
        }
    }

    /// The names of `list`, each one of `known` (a phase's springs or contacts), once each.
    fn subset(
        &self,
        list: &[Str],
        what: &str,
        known: &[&str],
        phase: &str,
    ) -> Result<Vec<String>, ModelError> {
        let mut out: Vec<String> = Vec::new();
        for s in list {
            let name = self.known_name(s, what, known)?;
            if out.contains(&name) {
                return Err(self.at(
                    s,
                    format!("{what} `{name}` is listed twice in phase `{phase}`"),
                    format!("name each {what} once"),
                ));
            }
            out.push(name);
        }
        // In the model file's order.
        out.sort_by_key(|n| known.iter().position(|k| k == n));
        Ok(out)
    }

    fn holds(&self, hold: &[Str], joints: &[&str]) -> Result<Vec<String>, ModelError> {
        let mut out: Vec<String> = Vec::new();
        for h in hold {
            let j = self.known_name(h, "joint", joints)?;
            if !out.contains(&j) {
                out.push(j);
            }
        }
        Ok(out)
    }
}

/// Marks every phase reachable along `edges` (from, to) from those already marked.
fn spread(marked: &mut [bool], edges: &[(usize, usize)]) {
    loop {
        let mut grew = false;
        for &(from, to) in edges {
            if marked[from] && !marked[to] {
                marked[to] = true;
                grew = true;
            }
        }
        if !grew {
            break;
        }
    }
}
