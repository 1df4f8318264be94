//! Property tests of the expression engine and of derived chains, on random inputs (proptest):
//! the fast paths agree with the exact canonical form, renaming symbols changes nothing but the
//! names, and the derived dynamics of random N-link chains agree with independent numerical
//! evaluations (M from the kinematics by finite differences, M symmetric positive definite,
//! energy rate equal to the damper power).

use proptest::prelude::*;
use walker_derive::expr::{trig, Expr, Matrix};
use walker_derive::model::parse_model;
use walker_tests::{assert_close, close, solve, Rng};

/// A random trigonometric polynomial in x, y and the angle a: small integer coefficients.
fn poly() -> impl Strategy<Value = Expr> {
    poly_of(1..5)
}

/// The same with a given range of terms.
fn poly_of(terms: std::ops::Range<usize>) -> impl Strategy<Value = Expr> {
    prop::collection::vec(
        (-3i64..=3, 0u32..3, 0u32..2, -2i64..=2, any::<bool>()),
        terms,
    )
    .prop_map(|terms| {
        let (x, y, a) = (Expr::symbol("x"), Expr::symbol("y"), Expr::symbol("a"));
        let parts: Vec<Expr> = terms
            .into_iter()
            .map(|(c, ex, ey, k, use_sin)| {
                let angle = a.scale(k);
                let trig = if use_sin {
                    trig::sin(&angle).expect("linear angle")
                } else {
                    trig::cos(&angle).expect("linear angle")
                };
                Expr::int(c)
                    .mul(&x.pow(ex as i32).expect("power"))
                    .mul(&y.pow(ey as i32).expect("power"))
                    .mul(&trig)
            })
            .collect();
        Expr::sum(&parts)
    })
}

fn at(x: f64, y: f64, a: f64) -> impl Fn(&str) -> Option<f64> {
    move |s| match s {
        "x" => Some(x),
        "y" => Some(y),
        "a" => Some(a),
        _ => None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Sums normalised once equal sums built term by term; products distribute.
    #[test]
    fn batch_sums_and_products_agree_with_the_canonical_form(a in poly(), b in poly(), c in poly()) {
        prop_assert_eq!(Expr::sum([&a, &b, &c]), a.add(&b).add(&c));
        prop_assert_eq!(a.add(&b).mul(&c), a.mul(&c).add(&b.mul(&c)));
        prop_assert_eq!(a.mul(&b), b.mul(&a));
        if !b.is_zero() {
            prop_assert_eq!(a.mul(&b).div(&b).expect("nonzero"), a.clone());
            // A quotient plus a polynomial, then the polynomial taken away again.
            let q = a.div(&b).expect("nonzero");
            prop_assert_eq!(q.add(&c).sub(&c), q);
        }
    }

    /// The fraction-free solve (Bareiss) and the rational Gaussian solve give the same solution.
    #[test]
    fn fraction_free_solve_agrees_with_gaussian_elimination(
        entries in prop::collection::vec(poly(), 9), rhs in prop::collection::vec(poly(), 3),
        x in 0.3f64..2.0, y in -2.0f64..2.0, ang in -1.5f64..1.5,
    ) {
        let a = Matrix::from_rows(entries.chunks(3).map(|r| r.to_vec()).collect());
        let b = Matrix::column(rhs);
        let v = at(x, y, ang);
        if let Some(exact) = a.solve(&b) {
            let (num, det) = a.solve_fraction_free(&b).expect("nonsingular both ways");
            let d = det.eval(&v).expect("values");
            for i in 0..3 {
                let want = exact.get(i, 0).eval(&v).expect("values");
                let got = num.get(i, 0).eval(&v).expect("values") / d;
                if want.is_finite() && d.abs() > 1e-6 {
                    prop_assert!(close(want, got, 1e-7), "x{i}: {want} vs {got}");
                }
            }
        }
    }

    /// The modular coprimality certificate never clears two polynomials with a common factor,
    /// and the reduced quotient keeps the value of the unreduced one.
    #[test]
    fn common_factors_survive_the_coprimality_shortcut(g in poly_of(1..3), p in poly_of(1..3), q in poly_of(1..3),
        x in 0.3f64..2.0, y in -2.0f64..2.0, ang in -1.5f64..1.5) {
        let (num, den) = (g.mul(&p), g.mul(&q).add(&g));
        if let Some(ratio) = num.div(&den) {
            let v = at(x, y, ang);
            let (r0, r1) = (ratio.eval(&v).expect("values"), ratio.reduced().eval(&v).expect("values"));
            if r0.is_finite() && r0.abs() < 1e6 {
                prop_assert!(close(r0, r1, 1e-7), "{r0} vs {r1}");
            }
        }
    }
}

/// An N-link planar chain: link k hangs from link k-1's top, point mass at each top, the first
/// link's foot on the ground, a damper between links 1 and 2. `names` renames every symbol.
fn chain(n: usize, rng: &mut Rng, names: [&str; 5]) -> String {
    let [m, l, q, link, c] = names;
    let mut s = "name = \"chain\"\ndoc = \"chain\"\n".to_string();
    for k in 1..=n {
        s += &format!(
            "[[parameter]]\nname = \"{m}{k}\"\nvalue = {}\nunit = \"kg\"\ndoc = \"mass\"\n",
            rng.range(0.5, 2.0)
        );
        s += &format!(
            "[[parameter]]\nname = \"{l}{k}\"\nvalue = {}\nunit = \"m\"\ndoc = \"length\"\n",
            rng.range(0.5, 1.5)
        );
    }
    s += &format!(
        "[[parameter]]\nname = \"{c}\"\nvalue = 0.3\nunit = \"N m s/rad\"\ndoc = \"damper\"\n"
    );
    s += "[[parameter]]\nname = \"grav\"\nvalue = 9.81\nunit = \"m/s^2\"\ndoc = \"g\"\n";
    s += "[[parameter]]\nname = \"slope\"\nvalue = 0.1\nunit = \"rad\"\ndoc = \"slope\"\n";
    for k in 1..=n {
        s += &format!("[[coordinate]]\nname = \"{q}{k}\"\nunit = \"rad\"\ndoc = \"angle\"\n");
    }
    s += "[gravity]\ng = \"grav\"\nslope = \"slope\"\n";
    for k in 1..=n {
        s += &format!(
            "[[body]]\nname = \"{link}{k}\"\nmass = \"{m}{k}\"\ninertia = \"0\"\nangle = \"{q}{k}\"\n\
             points = {{ foot = [\"-{l}{k}\", \"0\"], top = [\"0\", \"0\"] }}\n"
        );
        s += &if k == 1 {
            "attach = { point = \"foot\", to = \"ground\" }\n".to_string()
        } else {
            format!(
                "attach = {{ point = \"foot\", to = \"{link}{}.top\" }}\n",
                k - 1
            )
        };
    }
    s += &format!("[[damper]]\nname = \"joint\"\ncoefficient = \"{c}\"\nbetween = [\"{link}2\", \"{link}1\"]\n");
    s += &format!("[[contact]]\nname = \"base\"\nat = \"{link}1.foot\"\n");
    s
}

/// Symbol values for a chain: the model's parameter defaults and a random state.
fn chain_values(
    eq: &walker_derive::Equations,
    rng: &mut Rng,
) -> std::collections::BTreeMap<String, f64> {
    let mut v = std::collections::BTreeMap::new();
    for p in &eq.parameters {
        v.insert(p.name.clone(), p.value.expect("base parameters"));
    }
    for q in &eq.coordinates {
        v.insert(q.clone(), rng.range(-1.5, 1.5));
        v.insert(format!("{q}_dot"), rng.range(-2.0, 2.0));
    }
    v
}

fn eval(e: &Expr, v: &std::collections::BTreeMap<String, f64>) -> f64 {
    e.eval(&|s: &str| v.get(s).copied())
        .expect("every symbol has a value")
}

#[test]
fn derived_chains_agree_with_finite_differences_of_their_kinematics() {
    let mut rng = Rng::new(7);
    for n in 2..=5 {
        let src = chain(n, &mut rng, ["m", "l", "q", "link", "c"]);
        let eq =
            walker_derive::derive_equations(&parse_model("chain.toml", &src).unwrap()).unwrap();
        for _ in 0..5 {
            let v = chain_values(&eq, &mut rng);
            let m: Vec<Vec<f64>> = (0..n)
                .map(|i| (0..n).map(|j| eval(eq.mass_matrix.get(i, j), &v)).collect())
                .collect();
            // M = sum_b m_b J_b^T J_b with J_b = d com_b / dq by central differences.
            let h = 1e-6;
            let jac = |b: &walker_derive::derive::BodyKinematics, axis: usize, i: usize| {
                let mut vp = v.clone();
                let mut vm = v.clone();
                *vp.get_mut(&eq.coordinates[i]).unwrap() += h;
                *vm.get_mut(&eq.coordinates[i]).unwrap() -= h;
                (eval(&b.com[axis], &vp) - eval(&b.com[axis], &vm)) / (2.0 * h)
            };
            for i in 0..n {
                for j in 0..n {
                    let fd: f64 = eq
                        .bodies
                        .iter()
                        .map(|b| {
                            eval(&b.mass, &v)
                                * (0..2).map(|a| jac(b, a, i) * jac(b, a, j)).sum::<f64>()
                        })
                        .sum();
                    assert_close(m[i][j], fd, 1e-7, &format!("N = {n}: M[{i}][{j}]"));
                    assert_eq!(m[i][j], m[j][i], "M symmetric");
                }
            }
            // Positive definite: a Cholesky factorisation exists.
            let mut l = vec![vec![0.0; n]; n];
            for i in 0..n {
                for j in 0..=i {
                    let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                    if i == j {
                        assert!(m[i][i] - s > 0.0, "N = {n}: M positive definite");
                        l[i][i] = (m[i][i] - s).sqrt();
                    } else {
                        l[i][j] = (m[i][j] - s) / l[j][j];
                    }
                }
            }
            // dE/dt along the flow = damper power q'^T S u.
            let qd: Vec<f64> = eq.velocities().iter().map(|s| v[s]).collect();
            let forcing: Vec<f64> = (0..n)
                .map(|i| {
                    let su: f64 = (0..eq.damping.names.len())
                        .map(|d| {
                            eval(eq.damping.input.get(i, d), &v)
                                * eval(eq.damping.torque.get(d, 0), &v)
                        })
                        .sum();
                    su - eval(eq.coriolis.get(i, 0), &v) - eval(eq.gravity.get(i, 0), &v)
                })
                .collect();
            let qdd = solve(m.clone(), forcing).expect("M invertible");
            let energy = |v: &std::collections::BTreeMap<String, f64>| {
                eval(&eq.kinetic, v) + eval(&eq.potential, v)
            };
            let mut vp = v.clone();
            let mut vm = v.clone();
            for (i, q) in eq.coordinates.iter().enumerate() {
                let dq = format!("{q}_dot");
                *vp.get_mut(q).unwrap() += h * qd[i];
                *vm.get_mut(q).unwrap() -= h * qd[i];
                *vp.get_mut(&dq).unwrap() += h * qdd[i];
                *vm.get_mut(&dq).unwrap() -= h * qdd[i];
            }
            let rate = (energy(&vp) - energy(&vm)) / (2.0 * h);
            assert_close(
                rate,
                eval(&eq.energy_rate, &v),
                1e-6,
                &format!("N = {n}: dE/dt"),
            );
        }
    }
}

#[test]
fn renaming_every_symbol_changes_nothing_but_the_names() {
    let mut rng = Rng::new(11);
    let a = chain(4, &mut rng.clone(), ["m", "l", "q", "link", "c"]);
    let b = chain(4, &mut rng, ["zmass", "alen", "th", "seg", "bdamp"]);
    let ea = walker_derive::derive_equations(&parse_model("chain.toml", &a).unwrap()).unwrap();
    let eb = walker_derive::derive_equations(&parse_model("chain.toml", &b).unwrap()).unwrap();
    let rename = |s: &str| -> String {
        let pairs = [("zmass", "m"), ("alen", "l"), ("th", "q"), ("bdamp", "c")];
        for (from, to) in pairs {
            if let Some(rest) = s.strip_prefix(from) {
                return format!("{to}{rest}");
            }
        }
        s.to_string()
    };
    let mut check = Rng::new(3);
    for _ in 0..5 {
        let va = chain_values(&ea, &mut check);
        let vb: std::collections::BTreeMap<String, f64> = eb
            .parameters
            .iter()
            .map(|p| p.name.clone())
            .chain(eb.coordinates.iter().cloned())
            .chain(eb.velocities())
            .map(|s| {
                let x = va[&rename(&s)];
                (s, x)
            })
            .collect();
        let pairs = [
            (&ea.mass_matrix, &eb.mass_matrix),
            (&ea.coriolis, &eb.coriolis),
            (&ea.gravity, &eb.gravity),
        ];
        for (ma, mb) in pairs {
            for (x, y) in ma.data.iter().zip(&mb.data) {
                assert_close(eval(x, &va), eval(y, &vb), 1e-12, &format!("{x} vs {y}"));
                assert_eq!(x.size(), y.size(), "same number of terms");
            }
        }
    }
}
