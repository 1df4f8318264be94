//! Printing: plain infix text in SymPy's syntax (`* / + - ^ sin cos sqrt`; SymPy reads it
//! back with the model's names given as symbols), and LaTeX. Both print the
//! [`Display`](super::display::Display) form.

use super::display::{Angle, Factor, Term};
use super::rational::Expr;
use num_bigint::BigInt;
use num_traits::{One, Signed};

/// Output flavour.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Style {
    /// Plain infix text, as [`Expr::to_text`] prints it.
    Text,
    /// LaTeX math, as [`Expr::to_latex`] prints it.
    Latex,
}

impl Expr {
    /// Plain infix text, e.g. `(2*l^2*m*cos(2*alpha))/(I + 2*l^2*m)`.
    pub fn to_text(&self) -> String {
        render(self, Style::Text, None)
    }
    /// Text or LaTeX with powers of cos/sin of a given base angle (see [`Expr::print_base`]).
    pub fn to_string_in(&self, st: Style, base: Option<&Angle>) -> String {
        render(self, st, Some(base))
    }
    /// LaTeX, e.g. `\frac{2 l^{2} m \cos(2 \alpha)}{I + 2 l^{2} m}`.
    pub fn to_latex(&self) -> String {
        render(self, Style::Latex, None)
    }
}

impl Expr {
    /// The numerator alone (text or LaTeX), integer content included.
    pub fn numerator_string(&self, st: Style) -> String {
        sum(&self.display().numerator, st)
    }
    /// The denominator alone as a product of its factors, e.g. `(I + 2*l^2*m)*(I + I*nu^2 + 2*l^2*m)`.
    pub fn denominator_string(&self, st: Style) -> String {
        let d = self.display();
        let mut parts: Vec<String> = Vec::new();
        if !d.den_int.is_one() || d.den_factors.is_empty() {
            parts.push(d.den_int.to_string());
        }
        let many = d.den_factors.len() + usize::from(!d.den_int.is_one()) > 1;
        for (f, k) in &d.den_factors {
            let s = sum(f, st);
            let s = if f.len() > 1 && (many || *k > 1) {
                paren(&s, st)
            } else {
                s
            };
            parts.push(power(&s, *k as i32, st));
        }
        parts.join(if st == Style::Text { "*" } else { " " })
    }
}

impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.to_text())
    }
}

/// `base`: `None` picks the expression's own base; `Some(b)` uses `b` (Fourier form for `None`).
fn render(e: &Expr, st: Style, base: Option<Option<&Angle>>) -> String {
    let d = match base {
        None => e.display(),
        Some(b) => e.display_in(b),
    };
    let num = sum(&d.numerator, st);
    if d.den_factors.is_empty() && d.den_int.is_one() {
        return num;
    }
    let mut parts: Vec<String> = Vec::new();
    if !d.den_int.is_one() {
        parts.push(d.den_int.to_string());
    }
    let many = d.den_factors.len() + usize::from(!d.den_int.is_one()) > 1;
    for (f, k) in &d.den_factors {
        let s = sum(f, st);
        let compound = f.len() == 1 && f[0].factors.len() + usize::from(!f[0].coeff.is_one()) > 1;
        let needs_paren = match st {
            Style::Text => f.len() > 1 || (*k > 1 && compound),
            Style::Latex => (f.len() > 1 && (many || *k > 1)) || (*k > 1 && compound),
        };
        let s = if needs_paren { paren(&s, st) } else { s };
        parts.push(power(&s, *k as i32, st));
    }
    match st {
        Style::Text => {
            let den = parts.join("*");
            let num = if d.numerator.len() > 1 {
                paren(&num, st)
            } else {
                num
            };
            let den = if many { format!("({den})") } else { den };
            format!("{num}/{den}")
        }
        Style::Latex => format!("\\frac{{{num}}}{{{}}}", parts.join(" ")),
    }
}

fn paren(s: &str, st: Style) -> String {
    match st {
        Style::Text => format!("({s})"),
        Style::Latex => format!("\\left({s}\\right)"),
    }
}

fn power(base: &str, k: i32, st: Style) -> String {
    match (k, st) {
        (1, _) => base.to_string(),
        (_, Style::Text) => format!("{base}^{k}"),
        (_, Style::Latex) => format!("{base}^{{{k}}}"),
    }
}

fn sum(terms: &[Term], st: Style) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let mut out = String::new();
    for (i, t) in terms.iter().enumerate() {
        let neg = t.coeff.is_negative();
        let body = term(t, st);
        match (i, neg) {
            (0, false) => out.push_str(&body),
            (0, true) => {
                out.push('-');
                out.push_str(&body);
            }
            (_, false) => {
                out.push_str(" + ");
                out.push_str(&body);
            }
            (_, true) => {
                out.push_str(" - ");
                out.push_str(&body);
            }
        }
    }
    out
}

/// `|coeff| * factors`, e.g. `l^2*m/2`.
fn term(t: &Term, st: Style) -> String {
    let c = t.coeff.abs();
    let (p, q): (BigInt, BigInt) = (c.numer().clone(), c.denom().clone());
    let fs: Vec<String> = t.factors.iter().map(|f| factor(f, st)).collect();
    let sep = if st == Style::Text { "*" } else { " " };
    let mut body = fs.join(sep);
    if body.is_empty() {
        body = p.to_string();
    } else if !p.is_one() {
        body = format!("{p}{sep}{body}");
    }
    if !q.is_one() {
        body = match st {
            Style::Text => format!("{body}/{q}"),
            Style::Latex => format!("\\frac{{{body}}}{{{q}}}"),
        };
    }
    body
}

fn factor(f: &Factor, st: Style) -> String {
    match f {
        Factor::Sym(s, e) => power(&symbol(s, st), *e, st),
        Factor::Sqrt(u, e) => {
            let inner = match st {
                Style::Text => format!("sqrt({})", u.to_text()),
                Style::Latex => format!("\\sqrt{{{}}}", u.to_latex()),
            };
            if *e == 1 {
                inner
            } else {
                power(&paren(&inner, st), *e, st)
            }
        }
        Factor::Cos(a, e) => trig("cos", a, *e, st),
        Factor::Sin(a, e) => trig("sin", a, *e, st),
    }
}

fn trig(name: &str, a: &Angle, e: i32, st: Style) -> String {
    let arg = angle(a, st);
    match st {
        Style::Text => power(&format!("{name}({arg})"), e, st),
        Style::Latex if e == 1 => format!("\\{name}\\left({arg}\\right)"),
        Style::Latex => format!("\\{name}^{{{e}}}\\left({arg}\\right)"),
    }
}

/// `2*alpha`, `theta1 - theta2`, `phi + theta1`.
fn angle(a: &Angle, st: Style) -> String {
    let mut out = String::new();
    for (i, (s, k)) in a.iter().enumerate() {
        let name = symbol(s, st);
        let mag = k.unsigned_abs();
        let body = if mag == 1 {
            name
        } else if st == Style::Text {
            format!("{mag}*{name}")
        } else {
            format!("{mag} {name}")
        };
        match (i, *k < 0) {
            (0, false) => out.push_str(&body),
            (0, true) => out.push_str(&format!("-{body}")),
            (_, false) => out.push_str(&format!(" + {body}")),
            (_, true) => out.push_str(&format!(" - {body}")),
        }
    }
    out
}

const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega",
];

/// A symbol's name in the given style: `theta1_dot` -> `\dot{\theta}_{1}`, `theta1_ddot` ->
/// `\ddot{\theta}_{1}` and a body's extended coordinate `leg1.theta` -> `\theta_{\mathrm{leg1}}` in
/// LaTeX.
pub fn symbol(s: &str, st: Style) -> String {
    if st == Style::Text {
        return s.to_string();
    }
    // A body's coordinate (`leg1.theta`, `frame2.x`): the coordinate, the body as its subscript.
    if let Some((body, field)) = s.split_once('.') {
        let head = symbol(field, st);
        let head = if head.contains('_') {
            format!("{{{head}}}")
        } else {
            head
        };
        return format!("{head}_{{\\mathrm{{{body}}}}}");
    }
    let (base, dots) = match (s.strip_suffix("_ddot"), s.strip_suffix("_dot")) {
        (Some(b), _) => (b, "\\ddot"),
        (None, Some(b)) => (b, "\\dot"),
        (None, None) => (s, ""),
    };
    let digits_at = base.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (stem, sub) = base.split_at(digits_at);
    let (stem, sub) = match stem.split_once('_') {
        Some((a, b)) if sub.is_empty() => (a, b),
        _ => (stem, sub),
    };
    let head = if GREEK.contains(&stem) {
        format!("\\{stem}")
    } else if stem.len() > 1 {
        format!("\\mathrm{{{stem}}}")
    } else {
        stem.to_string()
    };
    let head = if dots.is_empty() {
        head
    } else {
        format!("{dots}{{{head}}}")
    };
    if sub.is_empty() {
        head
    } else {
        format!("{head}_{{{sub}}}")
    }
}

#[cfg(test)]
mod tests {
    use super::{symbol, Style};

    #[test]
    fn symbols_print_as_latex_with_their_rates_and_bodies() {
        for (name, latex) in [
            ("theta1", "\\theta_{1}"),
            ("theta1_dot", "\\dot{\\theta}_{1}"),
            ("theta1_ddot", "\\ddot{\\theta}_{1}"),
            ("mh", "\\mathrm{mh}"),
            ("x_dot", "\\dot{x}"),
            ("leg1.theta", "\\theta_{\\mathrm{leg1}}"),
            ("frame2.x", "x_{\\mathrm{frame2}}"),
            ("leg1.theta_dot", "\\dot{\\theta}_{\\mathrm{leg1}}"),
            ("hip.theta2", "{\\theta_{2}}_{\\mathrm{hip}}"),
        ] {
            assert_eq!(symbol(name, Style::Latex), latex, "{name}");
            assert_eq!(symbol(name, Style::Text), name);
        }
    }
}
