//! Turns a [`RawModel`] into a [`Model`], checking names, references and expression scopes.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use super::error::{ModelError, Source};
use super::ident::rust_ident;
use super::limits::{Limits, RAISABLE};
use super::physical::{
    stiffness_rule, Rule, BODY_INERTIA, BODY_MASS, DAMPER_COEFFICIENT, GRAVITY, REST_LENGTH,
    SPRING_DAMPING,
};
use super::range::parse_range;
use super::raw::{RawBody, RawModel, RawParameter, Str};
use super::*;
use crate::expr::from_ast::{from_ast, from_ast_limited};
use crate::expr::parse::parse_with;
use crate::expr::Expr;
use toml::Spanned;

mod energy_loss;
mod graph;

/// The functions expressions may call; each takes one argument.
const FUNCTIONS: &[&str] = &["sin", "cos", "sqrt"];

/// The striking contact's place in `[impact] relabel` (`strike.x`, `strike.z`).
const STRIKE: &str = "strike";

/// The extended coordinates of a body, as in `frame2.theta`.
const EXTENDED: &[&str] = &["theta", "x", "z"];

/// Which names an expression may use.
struct Scope<'a> {
    /// Named groups of allowed symbols, e.g. `("parameters", [m, l])`.
    groups: Vec<(&'static str, Vec<&'a str>)>,
    /// Bodies whose extended coordinates `BODY.theta`, `BODY.x`, `BODY.z` are allowed.
    bodies: Option<Vec<&'a str>>,
    /// Whether the striking contact's place `strike.x`, `strike.z` is allowed (the relabel's;
    /// a body named `strike` hides it).
    strike: bool,
}

/// Joins names for a help text, shortening long lists.
fn list(names: &[&str]) -> String {
    const MAX: usize = 10;
    if names.is_empty() {
        return "(none)".into();
    }
    let mut s = names
        .iter()
        .take(MAX)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > MAX {
        s.push_str(&format!(" and {} more", names.len() - MAX));
    }
    s
}

/// Edit distance, for "did you mean" hints.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The closest of `known` to `name`, if it is close enough to be a likely typo: the name in
/// another case first, else at most two edits and fewer than `name` has characters (so a
/// one-letter name is matched only in another case: `B` is `b`, not the first one-letter
/// name); the model file's "did you mean" hints, and the command line's for a parameter name.
pub fn suggest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let known: Vec<&'a str> = known.into_iter().collect();
    if let Some(k) = known.iter().find(|k| k.eq_ignore_ascii_case(name)) {
        return Some(k);
    }
    let chars = name.chars().count();
    known
        .into_iter()
        .map(|k| (distance(name, k), k))
        .filter(|(d, _)| *d <= 2 && *d < chars)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn did_you_mean(name: &str, known: &[&str]) -> String {
    suggest(name, known.iter().copied())
        .map(|k| format!("did you mean `{k}`? "))
        .unwrap_or_default()
}

impl Scope<'_> {
    fn known(&self) -> String {
        let mut parts: Vec<String> = self
            .groups
            .iter()
            .filter(|(_, names)| !names.is_empty())
            .map(|(what, names)| format!("{} ({what})", list(names)))
            .collect();
        if let Some(bodies) = &self.bodies {
            parts.push(format!(
                "BODY.theta, BODY.x, BODY.z for the bodies {}",
                list(bodies)
            ));
        }
        parts.push("pi".into());
        parts.join("; ")
    }

    fn all(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.groups.iter().flat_map(|(_, n)| n.clone()).collect();
        v.push("pi");
        v
    }

    /// Checks one symbol; on failure gives the message's subject and the help text.
    fn check(&self, sym: &str) -> Result<(), (String, String)> {
        if sym == "pi" || self.groups.iter().any(|(_, n)| n.contains(&sym)) {
            return Ok(());
        }
        if let Some((body, field)) = sym.split_once('.') {
            let Some(bodies) = &self.bodies else {
                return Err((
                    format!("unknown symbol `{sym}`"),
                    format!(
                        "dotted names like BODY.theta are only allowed in [impact] relabel; \
                         known symbols here are: {}",
                        self.known()
                    ),
                ));
            };
            if body == STRIKE && self.strike && !bodies.contains(&body) {
                return match field {
                    "x" | "z" => Ok(()),
                    _ => Err((
                        format!("unknown coordinate `{sym}` of the striking contact"),
                        "the striking contact is a point: its place is strike.x and strike.z"
                            .into(),
                    )),
                };
            }
            if !bodies.contains(&body) {
                return Err((
                    format!("unknown body `{body}` in `{sym}`"),
                    format!(
                        "{}known bodies are: {}",
                        did_you_mean(body, bodies),
                        list(bodies)
                    ),
                ));
            }
            if !EXTENDED.contains(&field) {
                return Err((
                    format!("unknown extended coordinate `{sym}`"),
                    format!(
                        "a body's extended coordinates are {body}.theta, {body}.x and {body}.z"
                    ),
                ));
            }
            return Ok(());
        }
        let all = self.all();
        let mut help = did_you_mean(sym, &all);
        if let Some(base) = sym.strip_suffix("_dot") {
            help.push_str(&format!(
                "velocities like `{base}_dot` cannot be used here; "
            ));
        }
        help.push_str(&format!("known symbols here are: {}", self.known()));
        Err((format!("unknown symbol `{sym}`"), help))
    }
}

/// What a name in the shared namespace belongs to.
struct Named {
    kind: &'static str,
    name: String,
    position: Position,
}

/// A body as far as references to it need: its name and its points (with `com`).
struct BodyInfo<'a> {
    name: &'a str,
    points: BTreeSet<&'a str>,
}

impl BodyInfo<'_> {
    fn points_list(&self) -> String {
        list(&self.points.iter().copied().collect::<Vec<_>>())
    }
}

struct Validator<'a> {
    src: &'a Source<'a>,
    limits: Limits,
}

/// An expression's text for a message: long texts are cut to their first 60 characters.
fn quoted(text: &str) -> String {
    const MAX: usize = 60;
    match text.char_indices().nth(MAX) {
        None => format!("\"{text}\""),
        Some((cut, _)) => format!(
            "\"{}...\" ({} characters)",
            &text[..cut],
            text.chars().count()
        ),
    }
}

/// Every model expression's canonical form, with each name as a symbol (as the derivation
/// converts it).
fn as_symbol(s: &str) -> Option<Expr> {
    Some(Expr::symbol(s))
}

impl<'a> Validator<'a> {
    /// The file offset where a string value's text starts.
    fn start(&self, s: &Str) -> usize {
        self.src.string_content(&s.span()).0
    }

    fn pos(&self, s: &Str) -> Position {
        self.src.position(self.start(s))
    }

    /// An error at the start of string value `s`.
    fn at(&self, s: &Str, message: impl Into<String>, help: impl Into<String>) -> ModelError {
        self.src.error(self.start(s), message, help)
    }

    /// An error at byte `offset` inside string value `s`.
    fn inside(
        &self,
        s: &Str,
        offset: usize,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> ModelError {
        self.src
            .error(self.src.in_string(&s.span(), offset), message, help)
    }

    /// Checks that `s` is a valid name of a `what`, returning it.
    fn ident(&self, s: &Str, what: &str) -> Result<String, ModelError> {
        let name = s.get_ref();
        rust_ident(name).map_err(|why| {
            let fixed: String = name
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            let fixed = match fixed.chars().next() {
                None => "x".to_string(),
                Some(c) if c.is_ascii_digit() => format!("_{fixed}"),
                Some(_) if fixed == "_" => "x".to_string(),
                Some(_) => fixed,
            };
            self.at(
                s,
                format!("invalid {what} name `{name}`: {why}"),
                format!(
                    "use letters, digits and `_`, starting with a letter or `_`, e.g. `{fixed}`"
                ),
            )
        })?;
        Ok(name.clone())
    }

    /// Parses expression `s` and checks its functions and symbols against `scope`, and that its
    /// canonical form is within the limits.
    fn expression(&self, s: &Str, scope: &Scope) -> Result<Expression, ModelError> {
        let text = s.get_ref();
        let ast = parse_with(text, &self.limits).map_err(|e| {
            self.inside(
                s,
                e.span.start,
                format!("{} in expression {}", e.message, quoted(text)),
                e.help
                    .unwrap_or_else(|| "fix the expression's syntax".to_string()),
            )
        })?;
        for (name, span, args) in ast.calls() {
            if !FUNCTIONS.contains(&name) {
                return Err(self.inside(
                    s,
                    span.start,
                    format!("unknown function `{name}` in expression {}", quoted(text)),
                    format!(
                        "{}the functions are sin, cos and sqrt; write powers with `^`",
                        did_you_mean(name, FUNCTIONS)
                    ),
                ));
            }
            if args != 1 {
                return Err(self.inside(
                    s,
                    span.start,
                    format!(
                        "`{name}` takes one argument, but is given {args} in expression {}",
                        quoted(text)
                    ),
                    format!("call it with exactly one argument, e.g. `{name}(x)`"),
                ));
            }
        }
        for (sym, span) in ast.symbols() {
            scope.check(sym).map_err(|(subject, help)| {
                self.inside(
                    s,
                    span.start,
                    format!("{subject} in expression {}", quoted(text)),
                    help,
                )
            })?;
        }
        from_ast_limited(&ast, &as_symbol, &self.limits).map_err(|e| {
            self.inside(
                s,
                e.span.start,
                format!("{} in expression {}", e.message, quoted(text)),
                e.help,
            )
        })?;
        Ok(Expression {
            source: text.clone(),
            ast,
            position: self.pos(s),
        })
    }

    /// Checks a name of the shared namespace (parameters, coordinates, descriptors).
    fn namespace(
        &self,
        seen: &mut HashMap<String, Named>,
        s: &Str,
        kind: &'static str,
    ) -> Result<String, ModelError> {
        let name = self.ident(s, kind)?;
        if name == "pi" {
            return Err(self.at(
                s,
                format!("the {kind} name `pi` is reserved for the constant"),
                "choose another name; `pi` is always available in expressions",
            ));
        }
        if name.starts_with("__") {
            return Err(self.at(
                s,
                format!("the {kind} name `{name}` starts with `__`"),
                "names starting with `__` are reserved for generated code; rename it",
            ));
        }
        if let Some(base) = name.strip_suffix("_dot") {
            return Err(self.at(
                s,
                format!("the {kind} name `{name}` ends in `_dot`"),
                format!("`_dot` names are reserved for velocities; rename it, e.g. `{base}_rate`"),
            ));
        }
        self.unique(seen, s, kind, &name)?;
        Ok(name)
    }

    /// Checks that `name` (already an identifier) was not used before in `seen`.
    fn unique(
        &self,
        seen: &mut HashMap<String, Named>,
        s: &Str,
        kind: &'static str,
        name: &str,
    ) -> Result<(), ModelError> {
        let key = rust_ident(name).unwrap_or_else(|_| name.to_string());
        if let Some(prev) = seen.get(&key) {
            let what = if prev.name == name {
                format!("duplicate name `{name}`")
            } else {
                format!(
                    "name `{name}` collides with `{}` in generated Rust (both become `{key}`)",
                    prev.name
                )
            };
            return Err(self.at(
                s,
                format!(
                    "{what}: already used by the {} at line {}, column {}",
                    prev.kind, prev.position.line, prev.position.column
                ),
                format!("rename this {kind} or the earlier {}", prev.kind),
            ));
        }
        seen.insert(
            key,
            Named {
                kind,
                name: name.to_string(),
                position: self.pos(s),
            },
        );
        Ok(())
    }

    /// Resolves `BODY.POINT` in string `s` against the known bodies.
    fn body_point(
        &self,
        s: &Str,
        bodies: &[BodyInfo],
        what: &str,
    ) -> Result<(usize, String), ModelError> {
        let text = s.get_ref();
        let Some((body, point)) = text.split_once('.') else {
            return Err(self.at(
                s,
                format!("{what} `{text}` is not of the form BODY.POINT"),
                format!(
                    "write a body's name, a dot and one of its points, e.g. `{}.com`",
                    bodies.first().map_or("body", |b| b.name)
                ),
            ));
        };
        let names: Vec<&str> = bodies.iter().map(|b| b.name).collect();
        let Some(index) = names.iter().position(|n| *n == body) else {
            return Err(self.at(
                s,
                format!("unknown body `{body}` in {what} `{text}`"),
                format!(
                    "{}known bodies are: {}",
                    did_you_mean(body, &names),
                    list(&names)
                ),
            ));
        };
        let info = &bodies[index];
        if !info.points.contains(point) {
            let points: Vec<&str> = info.points.iter().copied().collect();
            return Err(self.inside(
                s,
                body.len() + 1,
                format!("unknown point `{point}` of body `{body}` in {what} `{text}`"),
                format!(
                    "{}the points of `{body}` are: {}",
                    did_you_mean(point, &points),
                    info.points_list()
                ),
            ));
        }
        Ok((index, point.to_string()))
    }

    /// Checks a point name of `body` against its points.
    fn point_of(&self, s: &Str, body: &BodyInfo, what: &str) -> Result<String, ModelError> {
        let point = s.get_ref();
        if !body.points.contains(point.as_str()) {
            let points: Vec<&str> = body.points.iter().copied().collect();
            return Err(self.at(
                s,
                format!("unknown point `{point}` of body `{}` in {what}", body.name),
                format!(
                    "{}the points of `{}` are: {}",
                    did_you_mean(point, &points),
                    body.name,
                    body.points_list()
                ),
            ));
        }
        Ok(point.clone())
    }

    /// Finds a cycle in a dependency graph; `deps[i]` lists, as `(j, _)`, the nodes `i` refers
    /// to. A cycle is returned as its nodes with the first repeated at the end.
    fn find_cycle<T>(deps: &[Vec<(usize, T)>]) -> Option<Vec<usize>> {
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            New,
            Open,
            Done,
        }
        fn visit<T>(
            i: usize,
            deps: &[Vec<(usize, T)>],
            marks: &mut [Mark],
            stack: &mut Vec<usize>,
        ) -> Option<Vec<usize>> {
            marks[i] = Mark::Open;
            stack.push(i);
            for &(j, _) in &deps[i] {
                match marks[j] {
                    Mark::Open => {
                        let from = stack
                            .iter()
                            .position(|&k| k == j)
                            .expect("open is on stack");
                        let mut cycle = stack[from..].to_vec();
                        cycle.push(j);
                        return Some(cycle);
                    }
                    Mark::New => {
                        if let Some(c) = visit(j, deps, marks, stack) {
                            return Some(c);
                        }
                    }
                    Mark::Done => {}
                }
            }
            stack.pop();
            marks[i] = Mark::Done;
            None
        }
        let mut marks = vec![Mark::New; deps.len()];
        for i in 0..deps.len() {
            if marks[i] == Mark::New {
                if let Some(c) = visit(i, deps, &mut marks, &mut Vec::new()) {
                    return Some(c);
                }
            }
        }
        None
    }

    /// An error at the first of `items` past `limit` (whose key and noun name it in messages).
    fn count<T>(
        &self,
        items: &[T],
        name: impl Fn(&T) -> &Str,
        limit: usize,
        key: &str,
        noun: &str,
    ) -> Result<(), ModelError> {
        match items.get(limit) {
            None => Ok(()),
            Some(first_over) => Err(self.at(
                name(first_over),
                format!(
                    "the model has {} {noun}, more than the limit of {limit} ({key})",
                    items.len()
                ),
                self.limits.raise_help(key, &format!("use fewer {noun}; ")),
            )),
        }
    }

    fn parameters(
        &self,
        raw: &RawModel,
        seen: &mut HashMap<String, Named>,
    ) -> Result<Vec<Parameter>, ModelError> {
        let names: Vec<String> = raw
            .parameter
            .iter()
            .map(|p| self.namespace(seen, &p.name, "parameter"))
            .collect::<Result<_, _>>()?;
        let scope = Scope {
            groups: vec![("parameters", names.iter().map(String::as_str).collect())],
            bodies: None,
            strike: false,
        };
        let mut out = Vec::new();
        for (p, name) in raw.parameter.iter().zip(&names) {
            let value = if let Some(limit) = &p.limit {
                self.limit_value(p, name, limit)?
            } else {
                match (&p.value, &p.expr) {
                    (Some(_), Some(expr)) => return Err(self.at(
                        expr,
                        format!("parameter `{name}` has both `value` and `expr`"),
                        "keep `value = NUMBER` for a given parameter or `expr = \"...\"` for a \
                         derived one, not both",
                    )),
                    (None, None) => {
                        return Err(self.at(
                            &p.name,
                            format!("parameter `{name}` has neither `value` nor `expr`"),
                            "add `value = 1.0` (a number) or `expr = \"...\"` (derived from other \
                         parameters)",
                        ))
                    }
                    (Some(v), None) => {
                        if !v.get_ref().is_finite() {
                            return Err(self.src.error(
                                v.span().start,
                                format!(
                                    "parameter `{name}` has the non-finite value {}",
                                    v.get_ref()
                                ),
                                "give a finite number",
                            ));
                        }
                        ParameterValue::Value(*v.get_ref())
                    }
                    (None, Some(expr)) => ParameterValue::Derived(self.expression(expr, &scope)?),
                }
            };
            let range = p
                .range
                .as_ref()
                .map(|r| {
                    parse_range(r.get_ref(), &self.limits)
                        .map_err(|e| self.inside(r, e.offset, e.message, e.help))
                })
                .transpose()?;
            out.push(Parameter {
                name: name.clone(),
                value,
                unit: p.unit.clone(),
                doc: p.doc.clone(),
                position: self.pos(&p.name),
                range,
            });
        }
        // Derived parameters may refer to later ones, but not (indirectly) to themselves.
        let mut refs: Vec<Vec<(usize, usize)>> = vec![Vec::new(); out.len()];
        for (i, p) in out.iter().enumerate() {
            if let ParameterValue::Derived(e) = &p.value {
                for (sym, span) in e.ast.symbols() {
                    if let Some(j) = names.iter().position(|n| n == sym) {
                        refs[i].push((j, span.start));
                    }
                }
            }
        }
        if let Some(cycle) = Self::find_cycle(&refs) {
            let (first, next) = (cycle[0], cycle[1]);
            let offset = refs[first]
                .iter()
                .find(|(j, _)| *j == next)
                .map_or(0, |(_, off)| *off);
            let path: Vec<&str> = cycle.iter().map(|&i| names[i].as_str()).collect();
            let members = list(&path[..path.len() - 1]);
            return Err(self.inside(
                raw.parameter[first]
                    .expr
                    .as_ref()
                    .expect("cycles run through derived parameters"),
                offset,
                format!(
                    "derived parameter `{}` depends on itself: {}",
                    names[first],
                    path.join(" -> ")
                ),
                format!(
                    "break the cycle: give one of {members} a `value = NUMBER` instead of `expr`"
                ),
            ));
        }
        self.check_ranges(raw, &out)?;
        Ok(out)
    }

    /// A parameter declared `limit = 0`: neither `value` nor `expr` beside it, and the limit 0
    /// (the derivation keeps the lowest order in the parameter; another limit point would need
    /// a shift the file can write itself, `beta = b - b0`).
    fn limit_value(
        &self,
        p: &RawParameter,
        name: &str,
        limit: &Spanned<f64>,
    ) -> Result<ParameterValue, ModelError> {
        if p.value.is_some() || p.expr.is_some() {
            return Err(self.src.error(
                limit.span().start,
                format!("parameter `{name}` has `limit` beside `value` or `expr`"),
                "a limit parameter has no value: keep `limit = 0` alone, or remove it to give \
                 the parameter a value",
            ));
        }
        if *limit.get_ref() != 0.0 {
            return Err(self.src.error(
                limit.span().start,
                format!(
                    "parameter `{name}` has the limit {}; only the limit 0 is supported",
                    limit.get_ref()
                ),
                "write `limit = 0` for a parameter that tends to 0 (a mass ratio m/M -> 0); for \
                 another limit use a parameter that tends to 0 (1/k for k -> inf)",
            ));
        }
        Ok(ParameterValue::Limit(0.0))
    }

    /// Checks every parameter's default (a derived one: its value at the defaults) against its
    /// range, at the value (or the expression) in the file.
    fn check_ranges(&self, raw: &RawModel, params: &[Parameter]) -> Result<(), ModelError> {
        let values = defaults(params);
        for (p, r) in params.iter().zip(&raw.parameter) {
            let Some(&v) = values.get(p.name.as_str()) else {
                continue;
            };
            // A derived value that is not a number (1/(a - 0.5) at a = 0.5, sqrt(a - 1) at
            // a = 0.5) is refused with or without a range: no range contains it.
            let (message, help) = match (&p.range, v.is_finite()) {
                (_, false) => (
                    format!("parameter `{}` = {v} {} is not a finite number", p.name, p.unit),
                    "write an expression that is a finite number at the other parameters' \
                     defaults (no division by zero, no square root of a negative number)"
                        .to_string(),
                ),
                _ if !super::range::within_magnitudes(v) => (
                    format!(
                        "parameter `{}` = {v:e} {} is outside the magnitudes the equations are \
                         computed at ({:e} to {:e}, or 0): products of such values over- or \
                         underflow in double precision",
                        p.name,
                        p.unit,
                        super::range::MAGNITUDES.0,
                        super::range::MAGNITUDES.1
                    ),
                    "write the model in units that bring its values within (g, not kg, for a \
                     mass of 1e-32 kg)"
                        .to_string(),
                ),
                (Some(range), true) => match range.check(&p.name, v, &p.unit) {
                    Err(message) => (
                        message,
                        format!(
                            "give a value in {range} {}, or widen the range if the value is physical",
                            p.unit
                        ),
                    ),
                    Ok(()) => continue,
                },
                (None, true) => continue,
            };
            let at = match (&r.value, &r.expr) {
                (Some(value), _) => value.span().start,
                (None, Some(expr)) => self.start(expr),
                (None, None) => self.start(&r.name),
            };
            let what = if r.expr.is_some() {
                "its value at the other parameters' defaults"
            } else {
                "its default"
            };
            return Err(self.src.error(at, format!("{message} ({what})"), help));
        }
        Ok(())
    }

    fn bodies_info<'r>(&self, bodies: &'r [RawBody]) -> Result<Vec<BodyInfo<'r>>, ModelError> {
        let mut seen = HashMap::new();
        let mut out = Vec::new();
        for b in bodies {
            let name = self.ident(&b.name, "body")?;
            self.unique(&mut seen, &b.name, "body", &name)?;
            let mut points = BTreeSet::from(["com"]);
            let keys: Vec<&Str> = b.points.keys().collect();
            self.count(
                &keys,
                |k| k,
                self.limits.points,
                "points",
                "points in one body",
            )?;
            for key in b.points.keys() {
                self.ident(key, "point")?;
                if key.get_ref() == "com" {
                    return Err(self.at(
                        key,
                        format!("body `{name}` defines the point `com`"),
                        "`com` is the implicit centre of mass (at [0, 0]); remove it or rename it",
                    ));
                }
                points.insert(key.get_ref().as_str());
            }
            out.push(BodyInfo {
                name: b.name.get_ref(),
                points,
            });
        }
        Ok(out)
    }

    /// Checks a physical quantity of `owner` ("body `frame1`", "spring `front`": a mass, an
    /// inertia, a stiffness...) at the parameters' defaults: positive (`zero_ok = false`) or not
    /// negative (`zero_ok`); `help` says what to write instead.
    /// (The rules are `physical.rs`'s, which the generated `set` checks again at run time.)
    fn physical(
        &self,
        s: &Str,
        e: &Expression,
        values: &HashMap<&str, f64>,
        owner: &str,
        rule: Rule,
        help: &str,
    ) -> Result<(), ModelError> {
        let Some(v) = value_at_defaults(e, values) else {
            return Ok(());
        };
        if !rule.broken_by(v) {
            return Ok(());
        }
        let (what, unit, need) = (rule.what, rule.unit, rule.need(v));
        let at = at_defaults(e, values);
        Err(self.at(
            s,
            format!("{owner} has the {what} {v} {unit}{at}; a {what} must be {need}"),
            help.to_string(),
        ))
    }

    /// Checks that an expression of the parameters is a finite number at their defaults (a
    /// slope `1/(gamma - 0.05)` at gamma = 0.05 is not).
    fn finite(
        &self,
        s: &Str,
        e: &Expression,
        values: &HashMap<&str, f64>,
        what: &str,
        help: &str,
    ) -> Result<(), ModelError> {
        match value_at_defaults(e, values) {
            Some(v) if !v.is_finite() => Err(self.at(
                s,
                format!(
                    "{what} `{}` is {v}{}, not a finite number",
                    e.source,
                    at_defaults(e, values)
                ),
                help.to_string(),
            )),
            _ => Ok(()),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn bodies(
        &self,
        raw: &[RawBody],
        info: &[BodyInfo],
        params: &Scope,
        state: &Scope,
        values: &HashMap<&str, f64>,
    ) -> Result<Vec<Body>, ModelError> {
        let mut out = Vec::new();
        let mut root: Option<usize> = None;
        for (i, b) in raw.iter().enumerate() {
            let name = info[i].name;
            let mut points = Vec::new();
            for (key, [u, w]) in &b.points {
                points.push((
                    key.get_ref().clone(),
                    [self.expression(u, state)?, self.expression(w, state)?],
                ));
            }
            let point = self.point_of(&b.attach.point, &info[i], "its attach point")?;
            let ground_at = match &b.attach.at {
                Some([x, z]) if b.attach.to.get_ref() == "ground" => {
                    Some([self.expression(x, state)?, self.expression(z, state)?])
                }
                Some([x, _]) => {
                    return Err(self.at(
                        x,
                        format!("body `{name}` is attached to a body point, which has no `at`"),
                        "only the root (`to = \"ground\"`) takes `at = [\"X\", \"Z\"]`: the \
                         ground point its attach point sits at",
                    ))
                }
                None => None,
            };
            let to = if b.attach.to.get_ref() == "ground" {
                if let Some(r) = root {
                    return Err(self.at(
                        &b.attach.to,
                        format!(
                            "body `{name}` is attached to ground, but `{}` already is",
                            info[r].name
                        ),
                        format!(
                            "only the stance root attaches to ground; attach `{name}` to a \
                             point of an earlier body, e.g. `to = \"{}.com\"`",
                            info[r].name
                        ),
                    ));
                }
                root = Some(i);
                AttachTo::Ground
            } else {
                let (j, p) = self.body_point(&b.attach.to, info, "attach target")?;
                if j >= i {
                    let which = if j == i {
                        "itself".to_string()
                    } else {
                        format!("`{}`, which is declared after it", info[j].name)
                    };
                    return Err(self.at(
                        &b.attach.to,
                        format!("body `{name}` is attached to {which}"),
                        "bodies form a tree: declare the stance root (attached to \"ground\") \
                         first, and attach every other body to a point of an earlier one",
                    ));
                }
                AttachTo::Point {
                    body: info[j].name.to_string(),
                    point: p,
                }
            };
            let extended_reference = b
                .extended_reference
                .as_ref()
                .map(|s| self.point_of(s, &info[i], "extended_reference"))
                .transpose()?;
            let mass = self.expression(&b.mass, params)?;
            let inertia = self.expression(&b.inertia, params)?;
            let owner = format!("body `{name}`");
            self.physical(
                &b.mass,
                &mass,
                values,
                &owner,
                BODY_MASS,
                "give the body a positive mass (a massless body makes the stance mass matrix and \
                 the impact's constraint form singular)",
            )?;
            self.physical(
                &b.inertia,
                &inertia,
                values,
                &owner,
                BODY_INERTIA,
                "give a zero or positive moment of inertia (0 for a point mass)",
            )?;
            out.push(Body {
                name: name.to_string(),
                mass,
                inertia,
                angle: self.expression(&b.angle, state)?,
                points,
                attach: Attach { point, to },
                extended_reference,
                ground_at,
            });
        }
        if root.is_none() {
            let first = &raw[0];
            return Err(self.at(
                &first.attach.to,
                "no body is attached to ground",
                format!(
                    "attach the stance root `{}` with `attach = {{ point = \"...\", to = \"ground\" }}`",
                    info[0].name
                ),
            ));
        }
        Ok(out)
    }

    /// Checks that a per-coordinate table (relabel or posture) gives every coordinate exactly
    /// once, and returns its expressions in coordinate order.
    fn per_coordinate(
        &self,
        table: &toml::Spanned<BTreeMap<Str, Str>>,
        what: &str,
        coordinates: &[&str],
        scope: &Scope,
    ) -> Result<Vec<(String, Expression)>, ModelError> {
        let map = table.get_ref();
        for key in map.keys() {
            if !coordinates.contains(&key.get_ref().as_str()) {
                return Err(self.at(
                    key,
                    format!("`{}` in impact {what} is not a coordinate", key.get_ref()),
                    format!(
                        "{}{what} gives each coordinate exactly once; the coordinates are: {}",
                        did_you_mean(key.get_ref(), coordinates),
                        list(coordinates)
                    ),
                ));
            }
        }
        let mut out = Vec::new();
        for c in coordinates {
            let Some((_, expr)) = map.iter().find(|(k, _)| k.get_ref() == c) else {
                return Err(self.src.error(
                    table.span().start,
                    format!("impact {what} misses the coordinate `{c}`"),
                    format!(
                        "add `{c} = \"...\"` to {what}: it gives every coordinate ({}) exactly once",
                        list(coordinates)
                    ),
                ));
            };
            out.push((c.to_string(), self.expression(expr, scope)?));
        }
        Ok(out)
    }
}

/// The limits of a model file: the defaults, raised (or lowered) by its `[limits]` table.
fn read_limits(src: &Source, raw: &RawModel) -> Result<Limits, ModelError> {
    let mut limits = Limits::default();
    let v = Validator { src, limits };
    let Some(table) = &raw.limits else {
        return Ok(limits);
    };
    let keys: Vec<&str> = RAISABLE.iter().map(|c| c.key).collect();
    for (key, value) in table {
        let name = key.get_ref().as_str();
        let Some(c) = Limits::ceiling(name) else {
            let why = if let Some(fixed) = limits.fixed(name) {
                format!("the limit `{name}` is fixed ({fixed})")
            } else {
                format!("unknown limit `{name}`")
            };
            return Err(v.at(
                key,
                why,
                format!(
                    "{}the limits a model file may raise are: {}",
                    did_you_mean(name, &keys),
                    list(&keys)
                ),
            ));
        };
        let n = *value.get_ref();
        if n < 1 || n as u64 > c.max as u64 {
            return Err(src.error(
                value.span().start,
                format!(
                    "limit `{name}` = {n} is outside 1..={} (default {})",
                    c.max, c.default
                ),
                format!(
                    "give a value from 1 to {}: beyond it the stack or the run time is no longer safe",
                    c.max
                ),
            ));
        }
        limits.set(name, n as usize);
    }
    Ok(limits)
}

/// The value of an expression of the parameters at their defaults; `None` where it has no
/// canonical form or uses a parameter without a value (a limit), which other checks report.
fn value_at_defaults(e: &Expression, values: &HashMap<&str, f64>) -> Option<f64> {
    from_ast(&e.ast, &as_symbol)
        .ok()?
        .eval(&|n| values.get(n).copied())
}

/// ` at the parameters' defaults (with a = 0.5, g = 9.81)`: the values an expression was
/// evaluated at, for a message (empty when it uses no parameter).
fn at_defaults(e: &Expression, values: &HashMap<&str, f64>) -> String {
    let used: Vec<String> = e
        .ast
        .symbols()
        .into_iter()
        .filter_map(|(n, _)| values.get(n).map(|v| format!("{n} = {v}")))
        .collect();
    if used.is_empty() {
        String::new()
    } else {
        format!(" at the parameters' defaults (with {})", used.join(", "))
    }
}

/// The default value of every parameter: base ones as given, derived ones evaluated from them
/// (an infinite or NaN value kept, for `check_ranges` to refuse; one that depends on a parameter
/// without a value, a limit, left out).
pub(crate) fn defaults(params: &[Parameter]) -> HashMap<&str, f64> {
    let mut values: HashMap<&str, f64> = HashMap::new();
    let mut derived: Vec<(&str, Expr)> = Vec::new();
    for p in params {
        match &p.value {
            ParameterValue::Value(v) => {
                values.insert(&p.name, *v);
            }
            ParameterValue::Derived(e) => {
                if let Ok(c) = from_ast(&e.ast, &as_symbol) {
                    derived.push((&p.name, c));
                }
            }
            // No value: what depends on it is left out (checked on the limit's equations).
            ParameterValue::Limit(_) => {}
        }
    }
    // Derived parameters form no cycle: each pass evaluates at least one more, or none can be.
    for _ in 0..derived.len() {
        let before = values.len();
        for (name, e) in &derived {
            if values.contains_key(name) {
                continue;
            }
            if let Some(v) = e.eval(&|n| {
                if n == "pi" {
                    Some(std::f64::consts::PI)
                } else {
                    values.get(n).copied()
                }
            }) {
                // Kept when not finite too: `check_ranges` refuses it at this parameter.
                values.insert(name, v);
            }
        }
        if values.len() == before {
            break;
        }
    }
    values
}

pub(crate) fn validate(src: &Source, raw: RawModel) -> Result<Model, ModelError> {
    let limits = read_limits(src, &raw)?;
    let v = Validator { src, limits };
    v.count(
        &raw.parameter,
        |p| &p.name,
        limits.parameters,
        "parameters",
        "parameters",
    )?;
    v.count(
        &raw.coordinate,
        |c| &c.name,
        limits.coordinates,
        "coordinates",
        "coordinates",
    )?;
    v.count(&raw.body, |b| &b.name, limits.bodies, "bodies", "bodies")?;
    v.count(
        &raw.contact,
        |c| &c.name,
        limits.contacts,
        "contacts",
        "contact points",
    )?;
    v.count(
        &raw.damper,
        |d| &d.name,
        limits.elements,
        "elements",
        "dampers",
    )?;
    v.count(
        &raw.spring,
        |s| &s.name,
        limits.elements,
        "elements",
        "springs",
    )?;
    v.count(
        &raw.descriptor,
        |d| &d.name,
        limits.elements,
        "elements",
        "descriptors",
    )?;

    let name = v.ident(&raw.name, "model")?;
    let stem = Path::new(src.file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    if name != stem {
        return Err(v.at(
            &raw.name,
            format!(
                "model name `{name}` does not match the file name `{}`",
                src.file
            ),
            format!("rename the model to `{stem}`, or the file to `{name}.toml`"),
        ));
    }

    let mut seen = HashMap::new();
    let parameters = v.parameters(&raw, &mut seen)?;
    let mut coordinates = Vec::new();
    for c in &raw.coordinate {
        coordinates.push(Coordinate {
            name: v.namespace(&mut seen, &c.name, "coordinate")?,
            unit: c.unit.clone(),
            doc: c.doc.clone(),
            anchor: c.anchor,
        });
    }
    if let Some(c) = raw.coordinate.iter().find(|c| c.anchor) {
        if raw.coordinate.iter().all(|c| c.anchor) {
            return Err(v.at(
                &c.name,
                "every coordinate is an anchor: the model has no degree of freedom",
                "an anchor (`anchor = true`) is a foot's place on the ground, held by the flow; \
                 declare the bodies' coordinates as well",
            ));
        }
    }
    if coordinates.is_empty() {
        return Err(src.error(
            0,
            "the model has no coordinates",
            "add at least one `[[coordinate]]` with name, unit and doc",
        ));
    }
    let descriptor_names: Vec<String> = raw
        .descriptor
        .iter()
        .map(|d| v.namespace(&mut seen, &d.name, "descriptor"))
        .collect::<Result<_, _>>()?;
    let coord_list: Vec<&str> = coordinates.iter().map(|c| c.name.as_str()).collect();
    // The energy-loss ratio is a symbol of eps beside the parameters and descriptors: it shares
    // their namespace.
    let energy_loss = match raw.impact.as_ref().and_then(|i| i.energy_loss.as_ref()) {
        Some(el) => Some(v.energy_loss(el, &mut seen, &coord_list)?),
        None => None,
    };

    let param_names: Vec<&str> = parameters.iter().map(|p| p.name.as_str()).collect();
    let coord_names: Vec<&str> = coordinates.iter().map(|c| c.name.as_str()).collect();
    let params = Scope {
        groups: vec![("parameters", param_names.clone())],
        bodies: None,
        strike: false,
    };
    let state = Scope {
        groups: vec![
            ("parameters", param_names.clone()),
            ("coordinates", coord_names.clone()),
        ],
        bodies: None,
        strike: false,
    };

    let gravity = Gravity {
        g: v.expression(&raw.gravity.g, &params)?,
        slope: v.expression(&raw.gravity.slope, &params)?,
    };

    if raw.body.is_empty() {
        return Err(src.error(
            0,
            "the model has no bodies",
            "add at least one `[[body]]`; the first is the stance root, attached to \"ground\"",
        ));
    }
    let info = v.bodies_info(&raw.body)?;
    let values = defaults(&parameters);
    // Gravity at the defaults (a value set at run time is checked by the generated `set`).
    v.physical(
        &raw.gravity.g,
        &gravity.g,
        &values,
        "`[gravity]`",
        GRAVITY,
        "give g as a number or parameter of at least 0 (9.81 m/s^2 on Earth); to walk uphill, \
         give a negative slope rather than a negative g",
    )?;
    v.finite(
        &raw.gravity.slope,
        &gravity.slope,
        &values,
        "the `[gravity]` slope",
        "give the slope angle in rad as a finite number (0.05 for about 2.9 degrees downhill)",
    )?;
    let bodies = v.bodies(&raw.body, &info, &params, &state, &values)?;
    let body_names: Vec<&str> = info.iter().map(|b| b.name).collect();
    let root = bodies
        .iter()
        .position(|b| b.attach.to == AttachTo::Ground)
        .expect("bodies() checks there is a root");

    let mut seen = HashMap::new();
    let mut dampers = Vec::new();
    for d in &raw.damper {
        let name = v.ident(&d.name, "damper")?;
        v.unique(&mut seen, &d.name, "damper", &name)?;
        let mut between = Vec::new();
        for b in &d.between {
            if !body_names.contains(&b.get_ref().as_str()) {
                return Err(v.at(
                    b,
                    format!("unknown body `{}` in damper `{name}`", b.get_ref()),
                    format!(
                        "{}known bodies are: {}",
                        did_you_mean(b.get_ref(), &body_names),
                        list(&body_names)
                    ),
                ));
            }
            between.push(b.get_ref().clone());
        }
        if between[0] == between[1] {
            return Err(v.at(
                &d.between[1],
                format!("damper `{name}` is between `{}` and itself", between[0]),
                "a damper acts between two different bodies",
            ));
        }
        let coefficient = v.expression(&d.coefficient, &params)?;
        // A negative coefficient feeds energy in (dE/dt = -c w^2 > 0): a motor, not a damper.
        v.physical(
            &d.coefficient,
            &coefficient,
            &values,
            &format!("damper `{name}`"),
            DAMPER_COEFFICIENT,
            "a damper takes energy out: give zero or a positive coefficient",
        )?;
        dampers.push(Damper {
            name,
            coefficient,
            between: [between[0].clone(), between[1].clone()],
        });
    }

    let mut seen = HashMap::new();
    let mut springs = Vec::new();
    for s in &raw.spring {
        let name = v.ident(&s.name, "spring")?;
        v.unique(&mut seen, &s.name, "spring", &name)?;
        if s.anchor.is_some() != s.spoke.is_some() {
            return Err(v.at(
                &s.name,
                format!("spring `{name}`: `spoke` and `anchor` go together"),
                "a telescopic spoke needs both: `spoke = \"BODY.TIP\"` and `anchor = \"X\"` \
                 (the tip's place on the ground while it is down)",
            ));
        }
        if s.foot.is_some() != s.leg.is_some() {
            return Err(v.at(
                &s.name,
                format!("spring `{name}`: `leg` and `foot` go together"),
                "a spring leg needs both: `leg = \"BODY.POINT\"` (where it is attached) and \
                 `foot = \"X\"` (its foot's place on the ground)",
            ));
        }
        let length = match (&s.length, &s.between, &s.spoke, &s.leg) {
            (Some(l), None, None, None) => SpringLength::Expression(v.expression(l, &state)?),
            (None, None, None, Some(at)) => {
                let (ib, point) = v.body_point(at, &info, "leg attachment")?;
                SpringLength::Leg {
                    body: body_names[ib].to_string(),
                    point,
                    foot: v.expression(s.foot.as_ref().expect("checked together"), &state)?,
                }
            }
            (None, None, Some(tip), None) => {
                let (ib, point) = v.body_point(tip, &info, "spoke tip")?;
                if point == "com" {
                    return Err(v.at(
                        tip,
                        format!("spring `{name}`: the spoke runs from the centre of mass to its tip, which cannot be `com`"),
                        "name the tip at rest length, a point of the body away from its centre of mass",
                    ));
                }
                SpringLength::Spoke {
                    body: body_names[ib].to_string(),
                    point,
                    anchor: v.expression(s.anchor.as_ref().expect("checked together"), &state)?,
                }
            }
            (None, Some([a, b]), None, None) => {
                let (ia, pa) = v.body_point(a, &info, "spring end")?;
                let (ib, pb) = v.body_point(b, &info, "spring end")?;
                SpringLength::Between([
                    (body_names[ia].to_string(), pa),
                    (body_names[ib].to_string(), pb),
                ])
            }
            _ => {
                return Err(v.at(
                    &s.name,
                    format!(
                    "spring `{name}` needs exactly one of `length`, `between`, `spoke` and `leg`"
                ),
                    "write `length = \"EXPR\"`, `between = [\"BODY.POINT\", \"BODY.POINT\"]`, \
                     `spoke = \"BODY.TIP\"` with `anchor = \"X\"`, or `leg = \"BODY.POINT\"` with \
                     `foot = \"X\"`",
                ))
            }
        };
        let damping = match &s.damping {
            Some(c) if matches!(length, SpringLength::Spoke { .. }) => {
                Some(v.expression(c, &params)?)
            }
            Some(c) => return Err(v.at(
                c,
                format!("spring `{name}`: `damping` is for telescopic spokes"),
                "a damper along the spring acts on a telescopic spoke (`spoke = \"BODY.TIP\"`); \
                     damp a joint with a `[[damper]]`",
            )),
            None => None,
        };
        let (stiffness, rest_length) = (
            v.expression(&s.stiffness, &params)?,
            v.expression(&s.rest_length, &params)?,
        );
        // Each at the defaults (a value set at run time is checked by the generated `set`).
        let owner = format!("spring `{name}`");
        // A spring between points may be off (k = 0); a spoke or leg without one carries nothing.
        let bears = matches!(
            length,
            SpringLength::Spoke { .. } | SpringLength::Leg { .. }
        );
        v.physical(
            &s.stiffness,
            &stiffness,
            &values,
            &owner,
            stiffness_rule(&length),
            if bears {
                "a telescopic spoke or spring leg bears on the ground through its spring: give a \
                 positive stiffness"
            } else {
                "a spring pushes back against its stretch: give a stiffness of 0 (off) or more"
            },
        )?;
        v.physical(
            &s.rest_length,
            &rest_length,
            &values,
            &owner,
            REST_LENGTH,
            "give a length of 0 or more (a telescopic spoke's is its hub-to-tip length)",
        )?;
        if let (Some(c), Some(e)) = (&s.damping, &damping) {
            v.physical(
                c,
                e,
                &values,
                &owner,
                SPRING_DAMPING,
                "a damper takes energy out: give zero or a positive coefficient",
            )?;
        }
        springs.push(Spring {
            damping,
            name,
            stiffness,
            rest_length,
            length,
        });
    }

    let mut seen = HashMap::new();
    let mut contacts = Vec::new();
    for c in &raw.contact {
        let name = v.ident(&c.name, "contact")?;
        v.unique(&mut seen, &c.name, "contact", &name)?;
        let (body, point) = v.body_point(&c.at, &info, "contact point")?;
        contacts.push(Contact {
            name,
            body: body_names[body].to_string(),
            point,
        });
    }

    let mut descriptors = Vec::new();
    for (d, name) in raw.descriptor.iter().zip(descriptor_names) {
        descriptors.push(Descriptor {
            name,
            expr: v.expression(&d.expr, &state)?,
            unit: d.unit.clone(),
            doc: d.doc.clone(),
        });
    }

    let strike_at = raw.impact.as_ref().map_or(&raw.name, |i| &i.strike);
    let guard_scope = Scope {
        groups: vec![
            ("parameters", param_names.clone()),
            ("coordinates", coord_names.clone()),
            (
                "descriptors",
                descriptors.iter().map(|d| d.name.as_str()).collect(),
            ),
        ],
        bodies: None,
        strike: false,
    };
    let spring_names: Vec<&str> = springs.iter().map(|s| s.name.as_str()).collect();
    let contact_list: Vec<&str> = contacts.iter().map(|c| c.name.as_str()).collect();
    let spoke_names: Vec<&str> = springs
        .iter()
        .filter(|s| matches!(s.length, SpringLength::Spoke { .. }))
        .map(|s| s.name.as_str())
        .collect();
    let graph = v.graph(
        &raw,
        &body_names,
        strike_at,
        &guard_scope,
        [&spring_names, &spoke_names],
        &contact_list,
    )?;
    let impact = match &raw.impact {
        None => None,
        Some(imp) => {
            let strike = imp.strike.get_ref();
            let contact_names: Vec<&str> = contacts.iter().map(|c| c.name.as_str()).collect();
            let Some(contact) = contacts.iter().find(|c| &c.name == strike) else {
                return Err(v.at(
                    &imp.strike,
                    format!("unknown contact `{strike}` as impact strike"),
                    format!(
                        "{}known contacts are: {}",
                        did_you_mean(strike, &contact_names),
                        list(&contact_names)
                    ),
                ));
            };
            // The heel strike fires on the striking contact's height in its phase: that phase
            // must watch it.
            for from in graph
                .phases
                .iter()
                .filter(|p| p.name == graph.strike_from || graph.strike_also_from.contains(&p.name))
            {
                if from.contacts.contains(strike) && !from.pinned.contains(strike) {
                    continue;
                }
                return Err(v.at(
                    &imp.strike,
                    format!(
                        "the impact strikes with `{strike}`, which phase `{}` does not watch",
                        from.name
                    ),
                    format!(
                        "add \"{strike}\" to `contacts` of phase `{}` (and not to its `pinned`)",
                        from.name
                    ),
                ));
            }
            // The stance contact itself cannot strike (it is already on the ground); any other
            // contact can, on a swing body or on the stance body itself (a rimless wheel's next spoke).
            if contact.body == body_names[root] && contact.point == bodies[root].attach.point {
                let others: Vec<&str> = contacts
                    .iter()
                    .filter(|c| {
                        !(c.body == body_names[root] && c.point == bodies[root].attach.point)
                    })
                    .map(|c| c.name.as_str())
                    .collect();
                return Err(v.at(
                    &imp.strike,
                    format!("impact strike `{strike}` is the stance contact itself"),
                    format!(
                        "the striking contact must be another contact point; candidates: {}",
                        list(&others)
                    ),
                ));
            }
            // Besides the bodies' extended coordinates: the anchors (held through the event) and
            // `strike.x`, `strike.z`, the striking contact's place (the new origin).
            let anchors: Vec<&str> = coordinates
                .iter()
                .filter(|c| c.anchor)
                .map(|c| c.name.as_str())
                .collect();
            let relabel_scope = Scope {
                groups: vec![("parameters", param_names.clone()), ("anchors", anchors)],
                bodies: Some(body_names.clone()),
                strike: true,
            };
            let posture_scope = Scope {
                groups: vec![
                    ("parameters", param_names.clone()),
                    (
                        "descriptors",
                        descriptors.iter().map(|d| d.name.as_str()).collect(),
                    ),
                ],
                bodies: None,
                strike: false,
            };
            let ignore_scuffing =
                match imp.scuffing.as_ref().map(|s| s.get_ref().as_str()) {
                    None | Some("violation") => false,
                    Some("ignore") => true,
                    Some(other) => return Err(v.at(
                        imp.scuffing.as_ref().expect("matched Some"),
                        format!("unknown scuffing convention `{other}`"),
                        "write `scuffing = \"violation\"` (the default) or `scuffing = \"ignore\"`",
                    )),
                };
            let (continuous, telescopic) = match imp.reset.as_ref().map(|s| s.get_ref().as_str()) {
                None | Some("plastic") => (false, false),
                Some("continuous") => (true, false),
                Some("telescopic") => (false, true),
                Some(other) => {
                    return Err(v.at(
                        imp.reset.as_ref().expect("matched Some"),
                        format!("unknown impact reset `{other}`"),
                        "write `reset = \"plastic\"` (the default: an inelastic impact), \
                         `reset = \"continuous\"` (no impulse: a massless leg touching down) or \
                         `reset = \"telescopic\"` (a telescopic spoke engaging across itself)",
                    ))
                }
            };
            if continuous {
                if let Some(el) = &imp.energy_loss {
                    return Err(v.src.error(
                        el.span().start,
                        "a continuous impact loses no energy: it has no eps",
                        "remove `energy_loss`, or make the impact plastic",
                    ));
                }
                if let Some(h) = imp.hold.first() {
                    return Err(v.at(
                        h,
                        "a continuous impact holds no joints (it has no impulse)",
                        "remove `hold`, or make the impact plastic",
                    ));
                }
            }
            if telescopic {
                if let Some(h) = imp.hold.first() {
                    return Err(v.at(
                        h,
                        "a telescopic impact holds no joints",
                        "remove `hold`, or make the impact plastic",
                    ));
                }
            }
            Some(Impact {
                continuous,
                telescopic,
                from: graph.strike_from.clone(),
                also_from: graph.strike_also_from.clone(),
                hold: graph.strike_hold.clone(),
                ignore_scuffing,
                energy_loss: energy_loss.clone(),
                strike: strike.clone(),
                relabel: v.per_coordinate(&imp.relabel, "relabel", &coord_names, &relabel_scope)?,
                posture: v.per_coordinate(&imp.posture, "posture", &coord_names, &posture_scope)?,
            })
        }
    };

    let section = v.section(&raw, &graph)?;
    let bilateral_ground = match raw.ground.as_ref().and_then(|g| g.contact.as_ref()) {
        None => false,
        Some(c) => match c.get_ref().as_str() {
            "unilateral" => false,
            "bilateral" => true,
            other => {
                return Err(v.at(
                    c,
                    format!("unknown ground contact `{other}`"),
                    "write `contact = \"unilateral\"` (the default: the ground only pushes) or `contact = \"bilateral\"` (a stance contact holds whatever its force)",
                ))
            }
        },
    };
    let cycle_energy = match raw.cycle.as_ref().and_then(|c| c.energy.as_ref()) {
        Some(e) => Some(v.expression(e, &params)?),
        None => None,
    };
    let guess = match raw.cycle.as_ref().and_then(|c| c.guess.as_ref()) {
        None => None,
        Some(map) => {
            let states: Vec<String> = coord_names
                .iter()
                .map(|c| c.to_string())
                .chain(coord_names.iter().map(|c| format!("{c}_dot")))
                .collect();
            let state_refs: Vec<&str> = states.iter().map(String::as_str).collect();
            for (key, x) in map {
                if !x.get_ref().is_finite() {
                    return Err(v.at(
                        key,
                        format!(
                            "`{}` in the cycle guess is {}, not a finite number",
                            key.get_ref(),
                            x.get_ref()
                        ),
                        "a guess is a state to start the cycle search from: give every component a number".to_string(),
                    ));
                }
                if !states.contains(key.get_ref()) {
                    return Err(v.at(
                        key,
                        format!("`{}` in the cycle guess is not a state", key.get_ref()),
                        format!(
                            "{}the guess names coordinates and their velocities: {}",
                            did_you_mean(key.get_ref(), &state_refs),
                            list(&state_refs)
                        ),
                    ));
                }
            }
            Some(
                states
                    .iter()
                    .filter_map(|s| {
                        map.iter()
                            .find(|(k, _)| k.get_ref() == s)
                            .map(|(_, x)| (s.clone(), *x.get_ref()))
                    })
                    .collect(),
            )
        }
    };

    Ok(Model {
        name,
        doc: raw.doc,
        file: src.file.to_string(),
        source_hash: 0,
        parameters,
        coordinates,
        gravity,
        bodies,
        dampers,
        springs,
        contacts,
        descriptors,
        section,
        joints: graph.joints,
        phases: graph.phases,
        transitions: graph.transitions,
        falls: graph.falls,
        cycle_energy,
        bilateral_ground,
        impact,
        guess,
        limits,
    })
}
