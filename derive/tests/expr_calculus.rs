//! The expression engine: derivatives against finite differences, print -> parse round trips,
//! and the canonical form's simplifications, all at seeded random expressions and points.

use std::collections::BTreeMap;
use walker_derive::expr::{from_ast, parse::parse, trig, Expr};

/// xorshift64*: seeded, so every run sees the same expressions.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % ((hi - lo + 1) as u64)) as i64
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const SYMS: [&str; 3] = ["x", "y", "z"];

fn sym(s: &str) -> Expr {
    Expr::symbol(s)
}

/// A nonzero integer combination of x, y, z.
fn angle(rng: &mut Rng) -> Expr {
    loop {
        let mut a = Expr::zero();
        for s in SYMS {
            a = a.add(&sym(s).scale(rng.int(-2, 2)));
        }
        if !a.is_zero() {
            return a;
        }
    }
}

fn trig_of(rng: &mut Rng) -> Expr {
    let a = angle(rng);
    if rng.int(0, 1) == 0 {
        trig::sin(&a).unwrap()
    } else {
        trig::cos(&a).unwrap()
    }
}

/// A random expression tree of the given depth: sums, products, small powers, sin/cos of integer
/// angle combinations, square roots of positive things, quotients by nonvanishing things.
fn random_expr(rng: &mut Rng, depth: u32) -> Expr {
    if depth == 0 {
        return match rng.int(0, 4) {
            0 | 1 => sym(SYMS[rng.int(0, 2) as usize]),
            2 => Expr::ratio(rng.int(-5, 5), rng.int(1, 4)),
            _ => trig_of(rng),
        };
    }
    let a = random_expr(rng, depth - 1);
    match rng.int(0, 7) {
        0 => a.add(&random_expr(rng, depth - 1)),
        1 => a.sub(&random_expr(rng, depth - 1)),
        2 | 3 => a.mul(&random_expr(rng, depth - 1)),
        4 => a.pow(rng.int(0, 3) as i32).unwrap(),
        // 1 + a^2 > 0
        5 => Expr::sqrt(Expr::one().add(&a.mul(&a))),
        // 2 + sin(...) >= 1
        6 => a.div(&Expr::int(2).add(&trig_of(rng))).unwrap(),
        // 1 + b^2 >= 1
        _ => {
            let b = random_expr(rng, depth - 1);
            a.div(&Expr::one().add(&b.mul(&b))).unwrap()
        }
    }
}

fn point(rng: &mut Rng) -> [f64; 3] {
    [0.0; 3].map(|_| -1.0 + 2.0 * rng.unit())
}

fn at(e: &Expr, p: [f64; 3]) -> f64 {
    e.eval(&|s| SYMS.iter().position(|n| *n == s).map(|i| p[i]))
        .unwrap_or_else(|| panic!("{e} has a symbol outside x, y, z"))
}

fn read(text: &str) -> Expr {
    let ast = parse(text).unwrap_or_else(|e| panic!("parsing `{text}`: {e}"));
    from_ast(&ast, &|n| Some(Expr::symbol(n))).unwrap_or_else(|e| panic!("`{text}`: {e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

#[test]
fn derivatives_of_random_expressions_match_finite_differences() {
    let mut rng = Rng::new(1);
    for case in 0..150 {
        let e = random_expr(&mut rng, 3);
        let p = point(&mut rng);
        for (k, s) in SYMS.iter().enumerate() {
            let d = e.diff(s);
            let f = |h: f64| {
                let mut q = p;
                q[k] += h;
                at(&e, q)
            };
            // fourth-order central difference
            let h = 1e-3;
            let fd = (8.0 * (f(h) - f(-h)) - (f(2.0 * h) - f(-2.0 * h))) / (12.0 * h);
            let exact = at(&d, p);
            let scale = 1f64.max(at(&e, p).abs());
            assert!(
                (exact - fd).abs() <= 1e-6 * scale.max(exact.abs()),
                "case {case}: d/d{s} of {e} at {p:?}: {exact:e} vs difference {fd:e}\n derivative: {d}"
            );
        }
    }
}

#[test]
fn printed_text_parses_back_to_the_same_canonical_form() {
    let mut rng = Rng::new(2);
    for case in 0..200 {
        let e = random_expr(&mut rng, 3);
        let text = e.to_text();
        let back = read(&text);
        let p = point(&mut rng);
        assert!(
            close(at(&back, p), at(&e, p), 1e-9),
            "case {case}: value of `{text}` read back at {p:?}: {} vs {}",
            at(&back, p),
            at(&e, p)
        );
        assert_eq!(back, e, "case {case}: `{text}` reads back as `{back}`");
    }
}

#[test]
fn substitution_agrees_with_evaluation() {
    let mut rng = Rng::new(3);
    for case in 0..100 {
        let e = random_expr(&mut rng, 3);
        // x -> 2 y - z, a linear angle combination (allowed inside sin/cos)
        let mut map = BTreeMap::new();
        map.insert("x".to_string(), sym("y").scale(2).sub(&sym("z")));
        let s = e.subst(&map).unwrap();
        let p = point(&mut rng);
        let want = at(&e, [2.0 * p[1] - p[2], p[1], p[2]]);
        assert!(
            close(at(&s, p), want, 1e-9),
            "case {case}: {e} with x = 2y - z at {p:?}: {} vs {want}",
            at(&s, p)
        );
    }
}

#[test]
fn sin_squared_plus_cos_squared_is_one() {
    for a in ["x", "x - 2*y", "theta1 + phi"] {
        let a = read(a);
        let s = trig::sin(&a).unwrap();
        let c = trig::cos(&a).unwrap();
        assert_eq!(s.mul(&s).add(&c.mul(&c)), Expr::one(), "angle {a}");
    }
}

#[test]
fn cos_sum_formula_is_structural() {
    let (a, b) = (sym("a"), sym("b"));
    let lhs = trig::cos(&a)
        .unwrap()
        .mul(&trig::cos(&b).unwrap())
        .sub(&trig::sin(&a).unwrap().mul(&trig::sin(&b).unwrap()));
    assert_eq!(lhs, trig::cos(&a.add(&b)).unwrap());
    assert_eq!(lhs.to_text(), "cos(a + b)");
}

#[test]
fn cos_theta1_minus_theta2_at_impact_posture_is_cos_two_alpha() {
    let e = read("cos(theta1 - theta2)");
    let mut map = BTreeMap::new();
    map.insert("theta1".to_string(), sym("alpha"));
    map.insert("theta2".to_string(), sym("alpha").neg());
    assert_eq!(e.subst(&map).unwrap().to_text(), "cos(2*alpha)");
}

#[test]
fn difference_of_squares_over_difference_cancels() {
    let (x, y) = (sym("x"), sym("y"));
    let q = x.mul(&x).sub(&y.mul(&y)).div(&x.sub(&y)).unwrap();
    assert_eq!(q, x.add(&y));
    assert_eq!(q.to_text(), "x + y");
}

#[test]
fn equal_expressions_built_differently_print_identically() {
    let pairs = [
        ("(x + y)^2", "y^2 + 2*x*y + x^2"),
        ("sin(2*x)", "2*sin(x)*cos(x)"),
        ("cos(2*x)", "1 - 2*sin(x)^2"),
        ("(m*l^2)/(2*m)", "l^2/2"),
    ];
    for (a, b) in pairs {
        let (ea, eb) = (read(a), read(b));
        assert_eq!(ea.to_text(), eb.to_text(), "`{a}` and `{b}`");
        assert_eq!(ea, eb, "`{a}` and `{b}`");
    }
    let mut rng = Rng::new(4);
    for case in 0..100 {
        let (e, f, g) = (
            random_expr(&mut rng, 2),
            random_expr(&mut rng, 2),
            random_expr(&mut rng, 2),
        );
        let what = format!("case {case}: e = {e}, f = {f}, g = {g}");
        assert_eq!(e.mul(&f).to_text(), f.mul(&e).to_text(), "ef = fe, {what}");
        assert_eq!(
            e.add(&f).add(&g).to_text(),
            e.add(&f.add(&g)).to_text(),
            "associativity, {what}"
        );
        assert_eq!(
            e.mul(&f.add(&g)).to_text(),
            e.mul(&f).add(&e.mul(&g)).to_text(),
            "distributivity, {what}"
        );
        assert!(e.sub(&e).is_zero(), "e - e = 0, {what}");
    }
}

/// Minimal case behind the random derivative failures: d/dx 1/(2 + sin x) = -cos x / (2 + sin x)^2.
#[test]
fn derivative_of_reciprocal_of_trig_sum_is_exact() {
    let x = sym("x");
    let e = Expr::one()
        .div(&Expr::int(2).add(&trig::sin(&x).unwrap()))
        .unwrap();
    let p = [-0.5f64, 0.0, 0.0];
    let want = -p[0].cos() / (2.0 + p[0].sin()).powi(2);
    let got = at(&e.diff("x"), p);
    assert!(close(got, want, 1e-12), "{got} vs {want}");
}

/// Minimal case behind the random round-trip failures: `1/(2 + cos x)` is printed as
/// `-4*cos(x)/(1 - 8*cos(x) - 4*cos(x)^2)`, which is another function.
#[test]
fn printed_trig_denominator_keeps_its_value() {
    let e = Expr::one()
        .div(&Expr::int(2).add(&trig::cos(&sym("x")).unwrap()))
        .unwrap();
    let p = [-0.5f64, 0.0, 0.0];
    let want = 1.0 / (2.0 + p[0].cos());
    assert!(
        close(at(&e, p), want, 1e-12),
        "eval {} vs {want}",
        at(&e, p)
    );
    let text = e.to_text();
    let back = read(&text);
    assert!(
        close(at(&back, p), want, 1e-12),
        "`{text}` = {} vs {want}",
        at(&back, p)
    );
    assert_eq!(back, e, "`{text}`");
}

/// Regression (slip_cart's swing leg at `alpha0 - pi/2`, an impact map of 4e10): `e^{-ix}` of an
/// angle with an odd multiple of pi/2 carries a factor `+-i`, which the reciprocal lost, so
/// `cos(a - pi/2)` printed as `sin(a)` but was a non-real form with another value. Sine, cosine
/// and substitution of such angles, directly and into phases with negative exponents.
#[test]
fn trig_of_angles_shifted_by_half_pi_is_real_and_exact() {
    let mut rng = Rng::new(7);
    let f = read("cos(x) + sin(x) + 3*cos(2*x) + sin(-3*x) + 1/(2 + cos(x))");
    for k in -4i64..=4 {
        let shift = sym("pi").mul(&Expr::ratio(k, 2));
        let x = sym("y").add(&shift);
        let mut map = BTreeMap::new();
        map.insert("x".to_string(), x.clone());
        let g = f.subst(&map).unwrap();
        for _ in 0..5 {
            let p = point(&mut rng);
            let t = p[1] + k as f64 * std::f64::consts::FRAC_PI_2;
            let want = [
                (trig::cos(&x).unwrap(), t.cos()),
                (trig::sin(&x).unwrap(), t.sin()),
                (
                    g.clone(),
                    t.cos()
                        + t.sin()
                        + 3.0 * (2.0 * t).cos()
                        + (-3.0 * t).sin()
                        + 1.0 / (2.0 + t.cos()),
                ),
            ];
            for (e, want) in want {
                let (re, im) = e
                    .eval_complex(&|s| SYMS.iter().position(|n| *n == s).map(|i| p[i]))
                    .unwrap();
                assert!(
                    close(re, want, 1e-12) && im.abs() < 1e-12,
                    "k = {k}: `{e}` at {p:?} is {re} + {im} i, want {want}"
                );
            }
        }
    }
    let half_pi = sym("pi").mul(&Expr::ratio(1, 2));
    let a = sym("a");
    assert_eq!(trig::cos(&a.sub(&half_pi)).unwrap(), trig::sin(&a).unwrap());
    assert_eq!(trig::sin(&a.add(&half_pi)).unwrap(), trig::cos(&a).unwrap());
}

/// The root of the regression above, in the canonical form's normalisation (rational.rs, step 1
/// of `normalized`): a denominator factor that is a constant once its phase unit is taken out was
/// dropped instead of dividing the numerator, so `1/i` came out as `1` and `1/(-i e^{ia})` as
/// `-e^{-ia}`.
#[test]
fn reciprocal_of_an_imaginary_phase() {
    let half_pi = sym("pi").mul(&Expr::ratio(1, 2));
    for x in [half_pi.clone(), sym("a").sub(&half_pi)] {
        let e = trig::phase_of(&x).unwrap();
        assert_eq!(e.mul(&e.recip().unwrap()), Expr::one(), "e^(i ({x}))");
    }
}

/// `order_in` and `limit_zero`, the two halves of a `limit = 0` derivation: the lowest order of
/// a rational function in a symbol (numerator minus denominator), and the ratio of the lowest
/// terms; a phase of the symbol does not count as a power of it.
#[test]
fn order_and_limit_in_a_symbol() {
    let cases: [(&str, Option<i32>, &str); 6] = [
        ("b*M*l^2 + M*l^2", Some(0), "M*l^2"),
        ("b*M*l^2*cos(x)", Some(1), "0"),
        ("b^2*M/(b + M)", Some(2), "0"),
        ("(b*M + b^2)/(b*l)", Some(0), "M/l"),
        ("cos(b + x)", Some(0), "cos(b + x)"),
        ("0", None, "0"),
    ];
    for (text, order, limit) in cases {
        let e = read(text);
        assert_eq!(e.order_in("b"), order, "order of {text}");
        assert_eq!(e.limit_zero("b").unwrap(), read(limit), "limit of {text}");
    }
    assert!(
        read("M/b").limit_zero("b").is_err(),
        "1/b has no finite limit"
    );
    assert_eq!(read("M/b").order_in("b"), Some(-1));
}

/// A derivative and a substitution take work linear in their terms: each sums its terms once
/// (`Expr::sum`). Adding every term to the growing sum renormalised the whole sum each time,
/// quadratic in the terms: the 495 terms of this power took 60,000 term operations to
/// differentiate that way and 367,000 to substitute, 1,300 and 5,600 now (a model file's kinetic
/// energy of 10^4 terms took half a minute). Counted in the engine's term operations, not timed;
/// the results are checked exactly.
#[test]
fn a_derivative_and_a_substitution_are_linear_in_their_terms() {
    use walker_derive::expr::budget::within;
    let s = sym("a")
        .add(&sym("b"))
        .add(&sym("c"))
        .add(&sym("d"))
        .add(&sym("x"));
    let p = s.pow(8).expect("power");
    let budget = 20_000;
    let dp = within(budget, || p.diff("x")).expect("the derivative within its budget");
    let want = s.pow(7).expect("power").scale(8);
    assert!(
        dp.sub(&want).is_zero(),
        "d/dx (a+b+c+d+x)^8 = 8 (a+b+c+d+x)^7"
    );
    let mut map = BTreeMap::new();
    map.insert("x".to_string(), sym("y").add(&Expr::int(1)));
    let q = within(budget, || p.subst(&map)).expect("the substitution within its budget");
    let want = s.subst(&map).and_then(|e| e.pow(8).ok_or_else(String::new));
    assert!(q.expect("substitutes").sub(&want.expect("power")).is_zero());
}
