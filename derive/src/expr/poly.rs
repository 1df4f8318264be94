//! Multivariate Laurent polynomials over Q(i): the numerators and denominator factors of [`Expr`].
//!
//! Variables are symbols (`m`, `theta1`), phases `e^{i theta}` of angle symbols (the only place an
//! angle enters a trigonometric function), and atoms such as `sqrt(u)`. Phase exponents may be
//! negative; symbol and atom exponents are not. Because `cos` and `sin` of integer combinations
//! of angles become monomials in the phases, a product of sines and cosines *is* a sum of
//! monomials: equal trigonometric polynomials have equal term maps, so the form is canonical.
//!
//! The terms are kept in a weighted monomial order (see `impl Ord for Monomial`): each name has
//! a fixed pseudo-random weight from its text (salted for a test by
//! [`super::name::TERM_ORDER_SALT`]), a monomial the sum of exponent times weight, and
//! the lexicographic order over the variables only breaks ties. Comparing two monomials is then
//! one integer comparison whatever the names are, where the lexicographic walk along both
//! variable lists cost a third of a derivation and more for some namings than others (monomials
//! that differ only in `sqrt` atoms, which weigh nothing, still tie and walk). What is printed
//! is kept from following the weights (and tests/tests/term_order.rs checks it): the display
//! sorts a term's factors by name and argument and its terms by degree and factors, as before;
//! an expression's denominator factors print in the lexicographic order ([`Poly::cmp_lex`]; the
//! normalisation keeps them by size, then that order, rational.rs); numeric evaluation, error
//! texts and input size bounds take that order too. What the weights do change is internal:
//! the order of the term maps, and so the signs `primitive` gives factors (normalised again for
//! printing) and the order in which a derivation's steps meet terms, so how much work a step
//! takes, and near its budget whether it finishes.

use super::budget;
use super::coeff::Coeff;
use super::name::Name;
use super::rational::Expr;
use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::sync::Arc;

/// One variable of the polynomial ring.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Var {
    /// A symbol as a polynomial variable (`m`, `l`, `theta1_dot`, and an angle outside trig).
    Sym(Name),
    /// `e^{i s}` for an angle symbol `s`.
    Phase(Name),
    /// `sqrt(u)` of a canonical expression, an atom with its own derivative rule.
    Sqrt(Arc<Expr>),
}

/// Symbols, then phases, then `sqrt` atoms; symbols and phases by name (text), atoms by their
/// arguments in the lexicographic order (`Expr::cmp_lex`), so that the order of variables
/// (inside a monomial, and so in printing) does not depend on the monomial weights. Equal atoms
/// share one allocation (hash-consed), which is tested first.
impl Ord for Var {
    fn cmp(&self, o: &Var) -> Ordering {
        match (self, o) {
            (Var::Sym(a), Var::Sym(b)) | (Var::Phase(a), Var::Phase(b)) => a.cmp(b),
            (Var::Sqrt(a), Var::Sqrt(b)) => {
                if Arc::ptr_eq(a, b) {
                    Ordering::Equal
                } else {
                    a.cmp_lex(b)
                }
            }
            _ => self.rank().cmp(&o.rank()),
        }
    }
}
impl PartialOrd for Var {
    fn partial_cmp(&self, o: &Var) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Var {
    fn rank(&self) -> u8 {
        match self {
            Var::Sym(_) => 0,
            Var::Phase(_) => 1,
            Var::Sqrt(_) => 2,
        }
    }
    /// The symbol `name` as a variable.
    pub fn sym(name: &str) -> Var {
        Var::Sym(Name::new(name))
    }
    /// The variable's weight in the monomial order: its name's (scrambled for a phase, so that
    /// `theta` and `e^{i theta}` differ), 0 for a `sqrt` atom (an atom adds nothing to the
    /// weight: monomials that differ only in atoms tie on it and are ordered lexicographically).
    pub fn weight(&self) -> i64 {
        match self {
            Var::Sym(n) => i64::from(n.weight()),
            Var::Phase(n) => i64::from(n.weight().wrapping_mul(0x9e37_79b9) >> 12 | 1),
            Var::Sqrt(_) => 0,
        }
    }
}

/// A monomial: variables with nonzero exponents, sorted by variable, and its weight in the
/// monomial order (the sum of exponent times variable weight, [`Var::weight`]), kept with it.
///
/// Read the variables through `.0`; build a monomial with [`Monomial::new`], which computes
/// the weight.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Monomial(pub Vec<(Var, i32)>, i64);

impl Monomial {
    /// The monomial of `vars` (sorted by variable, nonzero exponents).
    pub fn new(vars: Vec<(Var, i32)>) -> Self {
        // |weight| < 2^20 and |e| < 2^31: below 2^12 variables the sum cannot overflow.
        let w = vars.iter().map(|(v, e)| i64::from(*e) * v.weight()).sum();
        Monomial(vars, w)
    }
    /// 1 (no variables).
    pub fn one() -> Self {
        Monomial::new(Vec::new())
    }
    /// `v^e` (1 when `e == 0`).
    pub fn var(v: Var, e: i32) -> Self {
        if e == 0 {
            Monomial::one()
        } else {
            Monomial::new(vec![(v, e)])
        }
    }
    /// Whether it is 1 (no variables).
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }
    /// Exponent of `v` (0 when absent).
    pub fn exponent(&self, v: &Var) -> i32 {
        self.0
            .iter()
            .find(|(w, _)| w == v)
            .map(|(_, e)| *e)
            .unwrap_or(0)
    }
    /// Product: exponents add.
    pub fn mul(&self, o: &Monomial) -> Monomial {
        self.combine(o, 1)
    }
    /// Quotient, exponents subtract; `None` if a symbol or atom exponent would go negative.
    pub fn div(&self, o: &Monomial) -> Option<Monomial> {
        let q = self.combine(o, -1);
        if q.0
            .iter()
            .any(|(v, e)| *e < 0 && !matches!(v, Var::Phase(_)))
        {
            None
        } else {
            Some(q)
        }
    }
    fn combine(&self, o: &Monomial, sign: i32) -> Monomial {
        if o.0.is_empty() {
            return self.clone();
        }
        if self.0.is_empty() && sign == 1 {
            return o.clone();
        }
        let (a, b) = (&self.0, &o.0);
        let (mut i, mut j) = (0, 0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        while i < a.len() || j < b.len() {
            let ord = match (a.get(i), b.get(j)) {
                (Some(x), Some(y)) => x.0.cmp(&y.0),
                (Some(_), None) => Ordering::Less,
                _ => Ordering::Greater,
            };
            match ord {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push((b[j].0.clone(), sign * b[j].1));
                    j += 1;
                }
                Ordering::Equal => {
                    let e = a[i].1 + sign * b[j].1;
                    if e != 0 {
                        out.push((a[i].0.clone(), e));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        // Weights are linear in the exponents.
        Monomial(out, self.1 + i64::from(sign) * o.1)
    }
    /// The same monomial with every phase exponent negated (complex conjugation of the phases).
    pub fn conj(&self) -> Monomial {
        Monomial::new(
            self.0
                .iter()
                .map(|(v, e)| match v {
                    Var::Phase(_) => (v.clone(), -e),
                    _ => (v.clone(), *e),
                })
                .collect(),
        )
    }
    /// Splits into the non-phase part and the phase part.
    pub fn split_phase(&self) -> (Monomial, Vec<(Name, i32)>) {
        let mut rest = Vec::new();
        let mut phase = Vec::new();
        for (v, e) in &self.0 {
            match v {
                Var::Phase(s) => phase.push((*s, *e)),
                _ => rest.push((v.clone(), *e)),
            }
        }
        (Monomial::new(rest), phase)
    }
}

/// The monomial order: by weight, then lexicographic on dense exponent vectors over the
/// variable order `Var: Ord`. Both are compatible with products (weights add, as exponents
/// do), so it is a monomial order, and a total order on exponent vectors of any sign.
///
/// Why the weight first: the lexicographic order alone runs along both variable lists until
/// they differ, and the terms of a mass matrix share long prefixes (every term of an entry
/// has the same lengths and masses first), so that walk was a third of a derivation's time,
/// and how long it was depended on which names sort first: renaming a model's symbols changed
/// its derivation time 1.7-fold. Weights from the names' texts almost never tie, so a
/// comparison is mostly one integer comparison (`sqrt` atoms weigh nothing: monomials that
/// differ only in them tie).
impl Ord for Monomial {
    fn cmp(&self, o: &Self) -> Ordering {
        if self.1 != o.1 {
            return self.1.cmp(&o.1);
        }
        self.cmp_lex(o)
    }
}

impl Monomial {
    /// The lexicographic order on dense exponent vectors over `Var: Ord` alone (the order the
    /// printers sort by, so that printed equations do not depend on the weights).
    pub fn cmp_lex(&self, o: &Self) -> Ordering {
        let (a, b) = (&self.0, &o.0);
        let (mut i, mut j) = (0, 0);
        loop {
            match (a.get(i), b.get(j)) {
                (None, None) => return Ordering::Equal,
                (Some((_, e)), None) => return e.cmp(&0),
                (None, Some((_, e))) => return 0.cmp(e),
                (Some((va, ea)), Some((vb, eb))) => match va.cmp(vb) {
                    Ordering::Less => return ea.cmp(&0),
                    Ordering::Greater => return 0.cmp(eb),
                    Ordering::Equal => {
                        if ea != eb {
                            return ea.cmp(eb);
                        }
                        i += 1;
                        j += 1;
                    }
                },
            }
        }
    }
}
impl PartialOrd for Monomial {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Two sequences compared element by element with `cmp`, a shorter prefix first (the order
/// `Ord` gives slices, with a comparator of one's own).
pub(crate) fn cmp_seq<T>(a: &[T], b: &[T], cmp: impl Fn(&T, &T) -> Ordering) -> Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| cmp(x, y))
        .find(|c| *c != Ordering::Equal)
        .unwrap_or_else(|| a.len().cmp(&b.len()))
}

/// A Laurent polynomial: monomial -> nonzero coefficient.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Poly(pub BTreeMap<Monomial, Coeff>);

impl Poly {
    /// 0 (no terms).
    pub fn zero() -> Self {
        Poly(BTreeMap::new())
    }
    /// The constant `c`.
    pub fn constant(c: Coeff) -> Self {
        Poly::term(Monomial::one(), c)
    }
    /// 1.
    pub fn one() -> Self {
        Poly::constant(Coeff::one())
    }
    /// `c * m` (zero when `c` is).
    pub fn term(m: Monomial, c: Coeff) -> Self {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.0.insert(m, c);
        }
        p
    }
    /// The variable `v` itself.
    pub fn var(v: Var) -> Self {
        Poly::term(Monomial::var(v, 1), Coeff::one())
    }
    /// Whether it has no terms.
    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }
    /// The constant value if the polynomial has no variables.
    pub fn as_constant(&self) -> Option<Coeff> {
        match self.0.len() {
            0 => Some(Coeff::zero()),
            1 => self.0.get(&Monomial::one()).cloned(),
            _ => None,
        }
    }
    /// The greatest monomial (in the monomial order) and its coefficient; `None` for zero.
    pub fn leading(&self) -> Option<(&Monomial, &Coeff)> {
        self.0.iter().next_back()
    }
    /// Adds `c * m` in place, dropping the term if it cancels.
    pub fn add_term(&mut self, m: Monomial, c: Coeff) {
        if c.is_zero() {
            return;
        }
        match self.0.get_mut(&m) {
            Some(x) => {
                let s = &*x + &c;
                if s.is_zero() {
                    self.0.remove(&m);
                } else {
                    *x = s;
                }
            }
            None => {
                self.0.insert(m, c);
            }
        }
    }
    /// `self + o`.
    pub fn add(&self, o: &Poly) -> Poly {
        let (big, small) = if self.0.len() >= o.0.len() {
            (self, o)
        } else {
            (o, self)
        };
        let mut r = big.clone();
        r.add_assign(small);
        r
    }
    /// `self += o` in place.
    pub fn add_assign(&mut self, o: &Poly) {
        if budget::charge(o.0.len() as u64) {
            return;
        }
        for (m, c) in &o.0 {
            self.add_term(m.clone(), c.clone());
        }
    }
    /// `self += c * m * o` in place.
    pub fn add_scaled(&mut self, o: &Poly, m: &Monomial, c: &Coeff) {
        if budget::charge(o.0.len() as u64) {
            return;
        }
        if self.is_zero() {
            *self = o.mul_term(m, c);
            return;
        }
        for (mo, co) in &o.0 {
            let k = if m.is_one() { mo.clone() } else { mo.mul(m) };
            self.add_term(k, co * c);
        }
    }
    /// `self - o`.
    pub fn sub(&self, o: &Poly) -> Poly {
        if budget::charge((self.0.len() + o.0.len()) as u64) {
            return Poly::zero();
        }
        let mut r = self.clone();
        for (m, c) in &o.0 {
            r.add_term(m.clone(), -c);
        }
        r
    }
    /// `-self`.
    pub fn neg(&self) -> Poly {
        Poly(self.0.iter().map(|(m, c)| (m.clone(), -c)).collect())
    }
    /// `self * o`.
    pub fn mul(&self, o: &Poly) -> Poly {
        if budget::charge((self.0.len() * o.0.len()) as u64) {
            return Poly::zero();
        }
        let mut r = Poly::zero();
        for (ma, ca) in &self.0 {
            for (mb, cb) in &o.0 {
                r.add_term(ma.mul(mb), ca * cb);
            }
        }
        r
    }
    /// `self * c * m`.
    pub fn mul_term(&self, m: &Monomial, c: &Coeff) -> Poly {
        if c.is_zero() || budget::charge(self.0.len() as u64) {
            return Poly::zero();
        }
        if m.is_one() {
            if c.is_one() {
                return self.clone();
            }
            return Poly(self.0.iter().map(|(k, v)| (k.clone(), v * c)).collect());
        }
        // The monomial order is compatible with products and Q(i) has no zero divisors: the
        // terms stay sorted, distinct and nonzero.
        Poly(self.0.iter().map(|(k, v)| (k.mul(m), v * c)).collect())
    }
    /// Every coefficient times `c`, in place (`c` nonzero).
    pub fn scale_in_place(&mut self, c: &Coeff) {
        if c.is_one() {
            return;
        }
        for v in self.0.values_mut() {
            *v = &*v * c;
        }
    }
    /// `self^k` by repeated multiplication (1 for k = 0).
    pub fn pow(&self, k: u32) -> Poly {
        let mut r = Poly::one();
        for _ in 0..k {
            r = r.mul(self);
        }
        r
    }
    /// Every variable that occurs.
    pub fn vars(&self) -> Vec<Var> {
        let mut v: Vec<Var> = self
            .0
            .keys()
            .flat_map(|m| m.0.iter().map(|(v, _)| v.clone()))
            .collect();
        v.sort();
        v.dedup();
        v
    }
    /// The monomial of the lowest exponent of each variable over all terms (a common factor;
    /// for phases possibly a negative power).
    pub fn min_monomial(&self) -> Monomial {
        let vars = self.vars();
        let mut out = Vec::new();
        for v in vars {
            let e = self.0.keys().map(|m| m.exponent(&v)).min().unwrap_or(0);
            if e != 0 {
                out.push((v, e));
            }
        }
        Monomial::new(out)
    }
    /// The terms compared in sequence in the lexicographic monomial order
    /// ([`Monomial::cmp_lex`]), each by monomial and then coefficient, a shorter sequence
    /// first: the order the printers sort polynomials by, independent of the weights.
    pub fn cmp_lex(&self, o: &Poly) -> Ordering {
        cmp_seq(&self.terms_lex(), &o.terms_lex(), |x, y| {
            x.0.cmp_lex(y.0).then_with(|| x.1.cmp(y.1))
        })
    }
    /// The terms in the lexicographic monomial order.
    pub fn terms_lex(&self) -> Vec<(&Monomial, &Coeff)> {
        let mut v: Vec<(&Monomial, &Coeff)> = self.0.iter().collect();
        v.sort_by(|x, y| x.0.cmp_lex(y.0));
        v
    }
    /// Exact division by `d`; `None` if `d` does not divide `self` in the Laurent ring.
    pub fn exact_div(&self, d: &Poly) -> Option<Poly> {
        if d.is_zero() {
            return None;
        }
        if self.is_zero() {
            return Some(Poly::zero());
        }
        // Shift both into ordinary polynomials (phase exponents >= 0), divide there.
        let sd = d.min_phase_monomial();
        let sn = self.min_phase_monomial();
        fn shifted<'p>(p: &'p Poly, by: &Monomial) -> std::borrow::Cow<'p, Poly> {
            if by.is_one() {
                std::borrow::Cow::Borrowed(p)
            } else {
                std::borrow::Cow::Owned(p.div_monomial(by))
            }
        }
        let dd = shifted(d, &sd);
        let nn = shifted(self, &sn).into_owned();
        // Long division from both ends of the term order at once. With rem = dd q, the leading
        // term of rem is lead(dd) lead(q) and its trailing term trail(dd) trail(q) (a term
        // order is multiplicative), so each end gives one quotient term, and a quotient term t
        // found at the top with t trail(dd) below trail(rem) (or at the bottom with t lead(dd)
        // above lead(rem)) proves that dd does not divide. A failing trial division thus ends
        // at whichever end fails first. From one end only, how long it ran depended on the term
        // order, so on the names; from both, much less (measured: the impact chain of two links
        // and its renamed twin, 370M and 160M instructions before, 127M each after), though not
        // in general (a renaming does not simply reverse a lexicographic order).
        let (lm, lc) = dd.leading().map(|(m, c)| (m.clone(), c.clone()))?;
        let (bm, bc) = dd.0.iter().next().map(|(m, c)| (m.clone(), c.clone()))?;
        let (lc_inv, bc_inv) = (lc.inv()?, bc.inv()?);
        // The budget is charged the dividend's size where the remainder's was (twice a step,
        // at the top and for the subtraction, which also pays |dd|, and `mul_term` |dd| more):
        // about as much, but fixed, so a division that succeeds costs |q| (2 |nn| + 2 |dd|)
        // plus |q| whatever the term order (a failing one still stops after an
        // order-dependent number of steps). The remainder's size along the way depends on the
        // order, so on the names, and with it whether a derivation near its budget finished.
        let size = nn.0.len() as u64;
        let mut rem = nn;
        let mut q = Poly::zero();
        let mut steps = 0usize;
        let mut from_top = true;
        loop {
            let end = if from_top {
                rem.leading()
            } else {
                rem.0.iter().next()
            };
            let Some((rm, rc)) = end.map(|(m, c)| (m.clone(), c.clone())) else {
                break;
            };
            steps += 1;
            if steps > 100_000 || budget::charge(size) {
                return None;
            }
            let (own, other, inv) = if from_top {
                (&lm, &bm, &lc_inv)
            } else {
                (&bm, &lm, &bc_inv)
            };
            let tm = rm.div(own)?;
            if tm.0.iter().any(|(_, e)| *e < 0) {
                return None;
            }
            // The other end of t dd must stay within rem's ends.
            let reach = tm.mul(other);
            let within = if from_top {
                rem.0.keys().next().is_some_and(|b| reach >= *b)
            } else {
                rem.leading().is_some_and(|(t, _)| reach <= *t)
            };
            if !within {
                return None;
            }
            let tc = &rc * inv;
            // rem -= tm tc dd, in place: a copy of the remainder per quotient term made the
            // division quadratic in the remainder's size. Charged `size + |dd|`.
            let step = dd.mul_term(&tm, &tc);
            if budget::charge(size + step.0.len() as u64) {
                // As `sub` past the budget: the result no longer counts (the caller sees the
                // budget spent and discards the step).
                rem = Poly::zero();
            } else {
                for (m, c) in &step.0 {
                    rem.add_term(m.clone(), -c);
                }
            }
            q.add_term(tm, tc);
            from_top = !from_top;
        }
        // self = nn * sn and d = dd * sd, so self / d = q * sn / sd.
        Some(q.mul_term(&sn.div_laurent(&sd), &Coeff::one()))
    }
    /// The lowest power of each phase over all terms (a unit of the Laurent ring).
    pub fn min_phase_monomial(&self) -> Monomial {
        // One pass over the terms: per phase, how many terms have it and its lowest exponent
        // there (a term without it has exponent 0).
        let mut seen: BTreeMap<&Var, (usize, i32)> = BTreeMap::new();
        for m in self.0.keys() {
            for (v, e) in m.0.iter().filter(|(v, _)| matches!(v, Var::Phase(_))) {
                let s = seen.entry(v).or_insert((0, i32::MAX));
                *s = (s.0 + 1, s.1.min(*e));
            }
        }
        let terms = self.0.len();
        Monomial::new(
            seen.into_iter()
                .map(|(v, (n, e))| (v.clone(), if n < terms { e.min(0) } else { e }))
                .filter(|(_, e)| *e != 0)
                .collect(),
        )
    }
    /// Multiplies every term by the inverse of `m` (exponents subtract, any sign).
    pub fn div_monomial(&self, m: &Monomial) -> Poly {
        Poly(
            self.0
                .iter()
                .map(|(k, c)| (k.div_laurent(m), c.clone()))
                .collect(),
        )
    }
    /// Whether coefficients on conjugate phase monomials are conjugate: the polynomial is real-valued.
    pub fn is_real_valued(&self) -> bool {
        self.0.iter().all(|(m, c)| {
            let cm = m.conj();
            match self.0.get(&cm) {
                Some(c2) => *c2 == c.conj(),
                None => false,
            }
        })
    }
}

impl Monomial {
    /// Quotient allowing negative exponents of any variable (used only for shifts and units).
    pub fn div_laurent(&self, o: &Monomial) -> Monomial {
        self.combine(o, -1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A random polynomial in x, y and the phase e^{ia} (exponents -1..=1): small integer
    /// coefficients.
    fn poly(terms: std::ops::Range<usize>) -> impl Strategy<Value = Poly> {
        prop::collection::vec((-3i64..=3, 0i32..3, 0i32..2, -1i32..=1), terms).prop_map(|ts| {
            let mut p = Poly::zero();
            for (c, ex, ey, ea) in ts {
                let mut m = Monomial::one();
                for (v, e) in [
                    (Var::sym("x"), ex),
                    (Var::sym("y"), ey),
                    (Var::Phase(Name::new("a")), ea),
                ] {
                    if e != 0 {
                        m = m.mul(&Monomial::var(v, e));
                    }
                }
                p.add_term(m, Coeff::int(c));
            }
            p
        })
    }

    /// The atom `sqrt(u + k)` as a variable.
    fn atom(k: i64) -> Var {
        let e = Expr::sqrt(Expr::symbol("u").add(&Expr::int(k)));
        let m = e.num.0.keys().next().expect("one term");
        m.0[0].0.clone()
    }

    /// A random monomial in x, y, the phases of a and b (exponents of either sign) and two
    /// `sqrt` atoms, which weigh nothing (so that ties on the weight occur).
    fn monomial() -> impl Strategy<Value = Monomial> {
        (0i32..4, 0i32..4, -3i32..=3, -3i32..=3, 0i32..3, 0i32..3).prop_map(
            |(ex, ey, ea, eb, s1, s2)| {
                let mut m = Monomial::one();
                for (v, e) in [
                    (Var::sym("x"), ex),
                    (Var::sym("y"), ey),
                    (Var::Phase(Name::new("a")), ea),
                    (Var::Phase(Name::new("b")), eb),
                    (atom(1), s1),
                    (atom(2), s2),
                ] {
                    m = m.mul(&Monomial::var(v, e));
                }
                m
            },
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The weighted order is a monomial order: total, equal only for equal monomials, and
        /// kept by products (`a < b` implies `a c < b c`), which exact division and the
        /// leading terms rely on; a product's kept weight is the one computed afresh.
        #[test]
        fn the_order_is_a_monomial_order(a in monomial(), b in monomial(), c in monomial()) {
            prop_assert_eq!(a.cmp(&b) == Ordering::Equal, a == b);
            prop_assert_eq!(a.cmp(&b), b.cmp(&a).reverse());
            prop_assert_eq!(a.mul(&c).cmp(&b.mul(&c)), a.cmp(&b));
            let ac = a.mul(&c);
            prop_assert_eq!(&ac, &Monomial::new(ac.0.clone()));
            // The printers' lexicographic order is one too.
            prop_assert_eq!(a.mul(&c).cmp_lex(&b.mul(&c)), a.cmp_lex(&b));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// A product divides by either factor back to the other, from both ends of the term
        /// order; a product plus 1 is no multiple of a factor with two or more terms (it would
        /// divide 1, and only a monomial does in the Laurent ring).
        #[test]
        fn exact_division_of_products_and_of_non_multiples(a in poly(1..6), b in poly(1..5)) {
            prop_assume!(!a.is_zero() && !b.is_zero());
            let ab = a.mul(&b);
            prop_assert_eq!(ab.exact_div(&b), Some(a.clone()));
            prop_assert_eq!(ab.exact_div(&a), Some(b.clone()));
            if b.0.len() >= 2 {
                let off = ab.add(&Poly::constant(Coeff::int(1)));
                prop_assert_eq!(off.exact_div(&b), None);
            }
        }
    }
}
