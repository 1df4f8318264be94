//! A canonical expression as Rust source for `f64`, sharing every trigonometric value and power
//! of a function through `let` bindings (hash-consing at emission: each distinct factor once).

use crate::expr::display::{Angle, Factor, Term};
use crate::expr::Expr;
use num_traits::{One, Signed, ToPrimitive};
use std::collections::BTreeMap;

/// Shared subexpressions of one emitted function body.
#[derive(Default)]
pub struct Cse {
    /// binding name -> Rust expression, in insertion order.
    lets: Vec<(String, String)>,
    index: BTreeMap<String, String>,
}

impl Cse {
    fn bind(&mut self, prefix: &str, code: String) -> String {
        if let Some(name) = self.index.get(&code) {
            return name.clone();
        }
        // `__` keeps these apart from every model name (validation reserves the prefix).
        let name = format!("__{prefix}{}", self.lets.len());
        self.index.insert(code.clone(), name.clone());
        self.lets.push((name.clone(), code));
        name
    }
    /// The `let` statements, in dependency order.
    pub fn statements(&self) -> String {
        self.lets
            .iter()
            .map(|(n, c)| format!("let {n} = {c};\n"))
            .collect()
    }
}

fn lit(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// A model symbol as the generated code names it: a Rust keyword with its trailing `_` (`type`
/// is `type_`), as every binding and field of it is named (`crate::model::rust_ident`).
fn symbol(s: &str) -> String {
    crate::model::rust_ident(s).unwrap_or_else(|_| s.to_string())
}

fn angle(a: &Angle) -> String {
    let parts: Vec<String> = a
        .iter()
        .map(|(s, k)| {
            let s = symbol(s);
            match k {
                1 => s,
                -1 => format!("-{s}"),
                _ => format!("{}.0 * {s}", k),
            }
        })
        .collect();
    parts.join(" + ").replace("+ -", "- ")
}

fn power(cse: &mut Cse, base: String, e: i32) -> String {
    match e {
        1 => base,
        2 => cse.bind("p", format!("{base} * {base}")),
        _ => cse.bind("p", format!("{base}.powi({e})")),
    }
}

fn factor(cse: &mut Cse, f: &Factor) -> String {
    match f {
        Factor::Sym(s, e) => {
            let base = if &**s == "pi" {
                "::core::f64::consts::PI".to_string()
            } else {
                symbol(s)
            };
            power(cse, base, *e)
        }
        Factor::Sqrt(u, e) => {
            let inner = to_rust(cse, u);
            let s = cse.bind("r", format!("f64::sqrt({inner})"));
            power(cse, s, *e)
        }
        Factor::Cos(a, e) => {
            let c = cse.bind("c", format!("__cos({})", angle(a)));
            power(cse, c, *e)
        }
        Factor::Sin(a, e) => {
            let s = cse.bind("s", format!("__sin({})", angle(a)));
            power(cse, s, *e)
        }
    }
}

/// A factor's base (exponent 1) and its exponent.
fn base_of(f: &Factor) -> (Factor, i32) {
    match f {
        Factor::Sym(s, e) => (Factor::Sym(*s, 1), *e),
        Factor::Sqrt(u, e) => (Factor::Sqrt(u.clone(), 1), *e),
        Factor::Cos(a, e) => (Factor::Cos(a.clone(), 1), *e),
        Factor::Sin(a, e) => (Factor::Sin(a.clone(), 1), *e),
    }
}

/// `f` with its exponent lowered by one (`None` at exponent 1).
fn lowered(f: &Factor) -> Option<Factor> {
    let (b, e) = base_of(f);
    (e > 1).then(|| match b {
        Factor::Sym(s, _) => Factor::Sym(s, e - 1),
        Factor::Sqrt(u, _) => Factor::Sqrt(u, e - 1),
        Factor::Cos(a, _) => Factor::Cos(a, e - 1),
        Factor::Sin(a, _) => Factor::Sin(a, e - 1),
    })
}

/// The sum, with the factor shared by the most terms taken out (greedy multivariate Horner):
/// `eta*a - eta*b + c` becomes `eta * (a - b) + c`, one multiplication instead of two, applied
/// again inside and outside the parentheses until no factor is shared by two terms. The value
/// is the same sum, evaluated in fewer operations.
fn sum(cse: &mut Cse, terms: &[Term]) -> String {
    let mut counts: BTreeMap<Factor, usize> = BTreeMap::new();
    for t in terms {
        for f in &t.factors {
            // Only positive powers are taken out.
            let (b, e) = base_of(f);
            if e >= 1 {
                *counts.entry(b).or_default() += 1;
            }
        }
    }
    let best = counts
        .into_iter()
        .filter(|(_, n)| *n >= 2)
        .max_by(|a, b| a.1.cmp(&b.1).then_with(|| b.0.cmp(&a.0)));
    let Some((b, _)) = best else {
        return flat_sum(cse, terms);
    };
    let (mut inner, mut rest) = (Vec::new(), Vec::new());
    for t in terms {
        match t.factors.iter().position(|f| {
            let (fb, e) = base_of(f);
            e >= 1 && fb == b
        }) {
            Some(i) => {
                let mut r = t.clone();
                match lowered(&t.factors[i]) {
                    Some(l) => r.factors[i] = l,
                    None => {
                        r.factors.remove(i);
                    }
                }
                inner.push(r);
            }
            None => rest.push(t.clone()),
        }
    }
    let f = factor(cse, &b);
    let inner = sum(cse, &inner);
    let head = format!("{f} * ({inner})");
    if rest.is_empty() {
        head
    } else {
        format!("{head} + {}", sum(cse, &rest))
    }
}

/// The sum term by term.
fn flat_sum(cse: &mut Cse, terms: &[Term]) -> String {
    if terms.is_empty() {
        return "0.0".into();
    }
    let mut out = String::new();
    for (i, t) in terms.iter().enumerate() {
        let mag = t.coeff.abs();
        let mut parts: Vec<String> = t.factors.iter().map(|f| factor(cse, f)).collect();
        if !mag.is_one() || parts.is_empty() {
            parts.insert(0, lit(mag.to_f64().unwrap_or(f64::NAN)));
        }
        let body = parts.join(" * ");
        let neg = t.coeff.is_negative();
        match (i, neg) {
            (0, false) => out.push_str(&body),
            (0, true) => out.push_str(&format!("-{body}")),
            (_, false) => out.push_str(&format!(" + {body}")),
            (_, true) => out.push_str(&format!(" - {body}")),
        }
    }
    out
}

/// Rust source of `e`, with its shared pieces added to `cse`.
pub fn to_rust(cse: &mut Cse, e: &Expr) -> String {
    let d = e.display();
    let num = sum(cse, &d.numerator);
    if d.den_factors.is_empty() && d.den_int.is_one() {
        return num;
    }
    let mut parts = Vec::new();
    if !d.den_int.is_one() {
        parts.push(lit(d.den_int.to_f64().unwrap_or(f64::NAN)));
    }
    for (f, k) in &d.den_factors {
        let s = sum(cse, f);
        let b = cse.bind("d", format!("({s})"));
        parts.push(power(cse, b, *k as i32));
    }
    format!("({num}) / ({})", parts.join(" * "))
}
