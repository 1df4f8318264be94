//! Numeric evaluation of the canonical form (tests, reports, and checks of generated code).
//!
//! Terms are summed, and denominator factors divided, in the lexicographic monomial order (the
//! terms' order before the weighted order of poly.rs), so that a reported value does not depend
//! on the weights in its last bits.

use super::poly::{Poly, Var};
use super::rational::Expr;

impl Expr {
    /// The value at the point `value(name)`; `None` if a symbol has no value.
    /// `pi` needs no value.
    pub fn eval(&self, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        let (nr, _) = eval_poly(&self.num, value)?;
        let (cr, ci) = self.coeff.to_f64_pair();
        debug_assert!(ci == 0.0, "canonical coefficients are real");
        let mut v = nr * cr;
        for (f, e) in self.den_lex() {
            let (fr, _) = eval_poly(f, value)?;
            v /= fr.powi(*e as i32);
        }
        Some(v)
    }
}

impl Expr {
    /// The complex value `(re, im)` of the canonical form at a real point. A real expression has
    /// `im = 0` up to rounding; [`Expr::eval`] returns the real part only, so a form that is not
    /// real (an engine bug) would go unnoticed there: tests check `im` with this.
    pub fn eval_complex(&self, value: &dyn Fn(&str) -> Option<f64>) -> Option<(f64, f64)> {
        let (mut re, mut im) = eval_poly(&self.num, value)?;
        let (cr, ci) = self.coeff.to_f64_pair();
        (re, im) = (re * cr - im * ci, re * ci + im * cr);
        for (f, e) in self.den_lex() {
            let (fr, fi) = eval_poly(f, value)?;
            for _ in 0..*e {
                // (re + i im) / (fr + i fi)
                let d = fr * fr + fi * fi;
                (re, im) = ((re * fr + im * fi) / d, (im * fr - re * fi) / d);
            }
        }
        Some((re, im))
    }
}

/// Complex value `(re, im)` of a Laurent polynomial.
fn eval_poly(p: &Poly, value: &dyn Fn(&str) -> Option<f64>) -> Option<(f64, f64)> {
    let sym = |s: &str| -> Option<f64> {
        if s == "pi" {
            Some(std::f64::consts::PI)
        } else {
            value(s)
        }
    };
    let (mut re, mut im) = (0.0, 0.0);
    for (m, c) in p.terms_lex() {
        let (mut tr, mut ti) = c.to_f64_pair();
        for (v, e) in &m.0 {
            let (fr, fi) = match v {
                Var::Sym(s) => (sym(s)?.powi(*e), 0.0),
                Var::Phase(s) => {
                    let x = sym(s)? * f64::from(*e);
                    (x.cos(), x.sin())
                }
                Var::Sqrt(u) => (u.eval(value)?.sqrt().powi(*e), 0.0),
            };
            (tr, ti) = (tr * fr - ti * fi, tr * fi + ti * fr);
        }
        re += tr;
        im += ti;
    }
    Some((re, im))
}
