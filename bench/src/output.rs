//! Reading `walker derive`'s text output back: its size, and whether two runs (a model and its
//! renamed twin) printed the same equations.
//!
//! The text format is `LABEL = EXPR` lines and matrices (`LABEL =` then one `  [e,  e]` line per
//! row); anything else is skipped. Expressions are parsed with the model-file parser
//! (`walker_derive::expr::parse`) and evaluated here on the syntax tree, so the check does not
//! rely on the engine it measures.

use crate::rename::Names;
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use walker_derive::expr::ast::{Ast, AstKind};
use walker_derive::expr::parse::parse_with;
use walker_derive::model::Limits;

/// Parses a printed expression. Printed sums are flat (a 20-link chain's c has hundreds of
/// terms, each `+` a level of the parse tree), so the read-back allows deeper trees than a model
/// file does by default; the evaluation below runs on the main thread's stack.
fn parse(
    text: &str,
) -> Result<walker_derive::expr::ast::Ast, walker_derive::expr::parse::ParseError> {
    let limits = Limits {
        depth: 1 << 16,
        ..Limits::default()
    };
    parse_with(text, &limits)
}

/// One printed expression: its place (`M[1,0]`, `K`) and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub place: String,
    pub text: String,
}

/// Every expression of a text derivation, in print order.
pub fn entries(out: &str) -> Vec<Entry> {
    let mut v = Vec::new();
    let mut block: Option<(String, usize)> = None;
    for line in out.lines() {
        if let Some(row) = line.strip_prefix("  [").and_then(|r| r.strip_suffix(']')) {
            if let Some((name, i)) = &mut block {
                for (j, e) in row.split(',').enumerate() {
                    v.push(Entry {
                        place: format!("{name}[{i},{j}]"),
                        text: e.trim().to_string(),
                    });
                }
                *i += 1;
            }
            continue;
        }
        block = None;
        if let Some(name) = line.strip_suffix(" =") {
            block = Some((name.to_string(), 0));
        } else if let Some((lhs, rhs)) = line.split_once(" = ") {
            let skip = ["model ", "coordinates:", "posture:", "impact:"];
            if !skip.iter().any(|s| lhs.starts_with(s)) && !lhs.contains(' ') {
                v.push(Entry {
                    place: lhs.to_string(),
                    text: rhs.trim().to_string(),
                });
            }
        }
    }
    v
}

/// Whether an entry belongs to the stance dynamics M q'' + c + g (what SymPy's mass matrix and
/// forcing hold).
pub fn is_stance_dynamics(e: &Entry) -> bool {
    ["M[", "c[", "g["].iter().any(|p| e.place.starts_with(p))
}

/// Operations in an expression, counted as SymPy's `count_ops` does: one per binary operator,
/// negation and function call.
fn ops(a: &Ast) -> usize {
    match &a.kind {
        AstKind::Number(_) | AstKind::Symbol(_) => 0,
        AstKind::Neg(x) => 1 + ops(x),
        AstKind::Binary(_, x, y) => 1 + ops(x) + ops(y),
        AstKind::Call { args, .. } => 1 + args.iter().map(ops).sum::<usize>(),
    }
}

/// Operations in the stance dynamics (M, c, g) of a text derivation; `None` if an entry does
/// not parse.
pub fn stance_ops(out: &str) -> Option<usize> {
    entries(out)
        .iter()
        .filter(|e| is_stance_dynamics(e))
        .map(|e| parse(&e.text).ok().map(|a| ops(&a)))
        .sum()
}

/// The value given to a symbol at sample point `k`: a pseudo-random number in [0.2, 1.2) that
/// depends only on the name (so both runs see the same values once names are mapped back).
fn sample(name: &str, k: u64) -> f64 {
    let mut h = DefaultHasher::new();
    (name, k, "walker-bench").hash(&mut h);
    0.2 + (h.finish() >> 11) as f64 / (1u64 << 53) as f64
}

/// The value of `a` with every symbol from `value` (NaN where it has none).
fn eval(a: &Ast, value: &dyn Fn(&str) -> f64) -> f64 {
    a.eval_f64(&|s| Some(value(s))).unwrap_or(f64::NAN)
}

/// Relative agreement two evaluations of the same expression must reach: printed forms that
/// differ only in term order agree to a few ulps; a different equation disagrees at O(1).
const SAME: f64 = 1e-9;

/// Compares the equations of a run under the original names with those of a run of the renamed
/// model (`names` maps original names to the renamed file's names). `Ok` says how many
/// expressions agree; `Err` says where the first difference is.
pub fn same_equations(original: &str, renamed: &str, names: &Names) -> Result<usize, String> {
    let back = names.inverse();
    let a = entries(original);
    let b = entries(renamed);
    if a.len() != b.len() {
        return Err(format!("{} expressions against {}", a.len(), b.len()));
    }
    for (x, y) in a.iter().zip(&b) {
        let place = back.expr(&y.place);
        if x.place != place {
            return Err(format!("{} printed where {} was", place, x.place));
        }
        let ex = parse(&x.text).map_err(|e| format!("{}: {e}", x.place))?;
        let ey = parse(&back.expr(&y.text)).map_err(|e| format!("{} (renamed): {e}", x.place))?;
        for k in 0..3 {
            let v = |s: &str| sample(s, k);
            let (p, q) = (eval(&ex, &v), eval(&ey, &v));
            let scale = p.abs().max(q.abs()).max(1.0);
            let agree = (p - q).abs() <= SAME * scale || (p.is_nan() && q.is_nan());
            if !agree {
                return Err(format!("{} differs: {p} against {q}", x.place));
            }
        }
    }
    Ok(a.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "model m: d\ncoordinates: q1, q2\n\nK = m1*q1_dot^2/2\nP = 0\n\nM =\n  \
        [a + b,  cos(q1 - q2)]\n  [cos(q1 - q2),  b]\ng =\n  [-sin(q1)]\n  [0]\n\
        S, u: none (the model has no dampers)\nposture: q1 = alpha, q2 = -alpha\n";

    #[test]
    fn entries_are_read_by_place() {
        let e = entries(TEXT);
        let places: Vec<&str> = e.iter().map(|e| e.place.as_str()).collect();
        assert_eq!(
            places,
            ["K", "P", "M[0,0]", "M[0,1]", "M[1,0]", "M[1,1]", "g[0,0]", "g[1,0]"]
        );
        assert_eq!(e[3].text, "cos(q1 - q2)");
        // a + b, cos(.), -, cos(.), -, and -sin(.): 1 + 2 + 2 + 2.
        assert_eq!(stance_ops(TEXT), Some(7));
    }

    #[test]
    fn renamed_equations_are_the_same_and_a_changed_one_is_not() {
        let names = Names::reversed(["a", "b", "m1", "q1", "q2"]);
        let renamed = names.expr(&TEXT.replace("a + b", "b + a"));
        assert_eq!(same_equations(TEXT, &renamed, &names), Ok(8));
        let changed = names.expr(&TEXT.replace("[-sin(q1)]", "[-sin(q2)]"));
        assert!(same_equations(TEXT, &changed, &names)
            .unwrap_err()
            .contains("g[0,0]"));
    }
}
