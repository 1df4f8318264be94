//! The heel-strike impact map (eq. 5-22): printed Xi and eps for review, the paper's closed forms
//! typed in, and the physics of an inelastic impact (J_I q'+ = 0, angular momentum about the new
//! contact conserved, kinetic energy not increasing) for both models.

use walker_derive::expr::{from_ast, parse::parse, Expr, Style};
use walker_generated::{compass_gait as cg, crossed_frames as cf};
use walker_tests::{assert_close, entries, equations, solve, values, Rng};

/// `r x v` in the slope frame (x downhill, z up the normal): positive counter-clockwise seen
/// with x to the right.
fn cross(r: [f64; 2], v: [f64; 2]) -> f64 {
    r[0] * v[1] - r[1] * v[0]
}

/// d/dt of `l (sin t, cos t)` (a point at distance l along an angle t from the normal).
fn along_rate(l: f64, t: f64, w: f64) -> [f64; 2] {
    [l * w * t.cos(), -l * w * t.sin()]
}

fn crossed_frames_impact_text() -> String {
    let eq = equations("crossed_frames");
    let imp = eq.impact.as_ref().expect("crossed_frames has an impact");
    let el = imp.energy_loss.as_ref().expect("two coordinates: eps");
    let mut s = String::new();
    s += &entries(
        "Xi",
        imp.xi_posture.as_ref().expect("symbolic Xi"),
        Style::Text,
    );
    for (p, m) in &imp.xi_limits {
        s += &entries(&format!("lim_{p}->0 Xi"), m, Style::Text);
    }
    s += &format!("N_eps = {}\n", el.epsilon.numerator_string(Style::Text));
    s += &format!("D_eps = {}\n", el.epsilon.denominator_string(Style::Text));
    s
}

#[test]
fn crossed_frames_printed_impact_map_and_energy_loss_text() {
    let s = crossed_frames_impact_text();
    assert!(s.contains("cos(2*alpha)"), "Xi in cos(2*alpha):\n{s}");
    let d = s.lines().find(|l| l.starts_with("D_eps")).unwrap();
    assert!(d.contains("(I + 2*l^2*m)"), "D_eps factored: {d}");
    insta::assert_snapshot!(s);
}

#[test]
fn crossed_frames_printed_impact_map_and_energy_loss_latex() {
    let eq = equations("crossed_frames");
    let imp = eq.impact.as_ref().unwrap();
    let el = imp.energy_loss.as_ref().unwrap();
    let mut s = entries(
        "\\Xi",
        imp.xi_posture.as_ref().expect("symbolic Xi"),
        Style::Latex,
    );
    s += &format!("N_eps = {}\n", el.epsilon.numerator_string(Style::Latex));
    s += &format!("D_eps = {}\n", el.epsilon.denominator_string(Style::Latex));
    assert!(s.contains("\\cos\\left(2 \\alpha\\right)"), "{s}");
    insta::assert_snapshot!(s);
}

/// A printed expression read back and evaluated (what a person copies out of the report).
fn eval_text(text: &str, v: &dyn Fn(&str) -> Option<f64>) -> f64 {
    let ast = parse(text).unwrap_or_else(|e| panic!("parsing {text}: {e}"));
    let e = from_ast(&ast, &|n| Some(Expr::symbol(n))).unwrap();
    e.eval(v).unwrap()
}

/// Eq. (15), (16), (20)-(22) of Asano's paper, typed in, at seeded random (m, l, I, alpha, nu).
#[test]
fn impact_map_and_energy_loss_match_paper_eq15_16_20_22() {
    let eq = equations("crossed_frames");
    let imp = eq.impact.as_ref().unwrap();
    let el = imp.energy_loss.as_ref().unwrap();
    let (_, lim) = imp
        .xi_limits
        .iter()
        .find(|(p, _)| p == "I")
        .expect("limit I -> 0");
    let mut rng = Rng::new(15);
    for _ in 0..200 {
        let (m, l, i) = (
            rng.range(0.5, 2.0),
            rng.range(0.5, 1.5),
            rng.range(0.0, 2.0),
        );
        let (alpha, nu) = (rng.range(0.05, 0.7), rng.range(-1.0, 1.5));
        let c = (2.0 * alpha).cos();
        let d = i + 2.0 * m * l * l;
        // eq. (15)
        let xi = [[2.0 * m * l * l * c / d, i / d], [1.0, 0.0]];
        // eq. (16)
        let xi0 = [[c, 0.0], [1.0, 0.0]];
        // eq. (21), (22)
        let n_eps = i * (i + i * nu * nu + 2.0 * m * l * l)
            + 4.0 * m * l * l * c * (i * nu + m * l * l * c);
        let d_eps = (i + 2.0 * m * l * l) * (i + i * nu * nu + 2.0 * m * l * l);
        // eq. (20) directly: [1 nu] Xi^T M Xi [1 nu]^T / [1 nu] M [1 nu]^T
        let mm = [d, i];
        let w = [xi[0][0] + xi[0][1] * nu, xi[1][0] + xi[1][1] * nu];
        let eps20 = (mm[0] * w[0] * w[0] + mm[1] * w[1] * w[1]) / (mm[0] + mm[1] * nu * nu);
        assert_close(n_eps / d_eps, eps20, 1e-12, "eq. (20) vs (21)/(22)");

        let vals = [("m", m), ("l", l), ("I", i), ("alpha", alpha), ("nu", nu)];
        let v = values(&vals);
        let p = cf::Params {
            m,
            l,
            r: (i / m).sqrt(),
            ..cf::Params::default()
        };
        let gen = cf::impact_map_posture(&p, &[alpha]);
        for r in 0..2 {
            for k in 0..2 {
                let what = format!("Xi[{r}][{k}] at m={m} l={l} I={i} alpha={alpha}");
                assert_close(
                    imp.xi_posture
                        .as_ref()
                        .expect("symbolic Xi")
                        .get(r, k)
                        .eval(&v)
                        .unwrap(),
                    xi[r][k],
                    1e-12,
                    &what,
                );
                assert_close(gen[r][k], xi[r][k], 1e-12, &format!("generated {what}"));
                assert_close(
                    lim.get(r, k).eval(&v).unwrap(),
                    xi0[r][k],
                    1e-12,
                    "eq. (16)",
                );
            }
        }
        let what = format!("eps at m={m} l={l} I={i} alpha={alpha} nu={nu}");
        assert_close(el.epsilon.eval(&v).unwrap(), eps20, 1e-12, &what);
        assert_close(
            cf::energy_loss(&p, &[alpha], nu),
            eps20,
            1e-12,
            &format!("generated {what}"),
        );
        let num = eval_text(&el.epsilon.numerator_string(Style::Text), &v);
        let den = eval_text(&el.epsilon.denominator_string(Style::Text), &v);
        assert_close(num, n_eps, 1e-12, "printed N_eps vs eq. (21)");
        assert_close(den, d_eps, 1e-12, "printed D_eps vs eq. (22)");
    }
}

/// "Where I = 0, eps is kept constant and is cos^2(2 alpha)" (text after eq. 22).
#[test]
fn energy_loss_without_inertia_is_cos_squared_two_alpha() {
    let eq = equations("crossed_frames");
    let el = eq.impact.as_ref().unwrap().energy_loss.clone().unwrap();
    let mut rng = Rng::new(16);
    for _ in 0..200 {
        let (m, l) = (rng.range(0.5, 2.0), rng.range(0.5, 1.5));
        let (alpha, nu) = (rng.range(0.0, 0.78), rng.range(-2.0, 2.0));
        let want = (2.0 * alpha).cos().powi(2);
        let vals = [("m", m), ("l", l), ("I", 0.0), ("alpha", alpha), ("nu", nu)];
        assert_close(
            el.epsilon.eval(&values(&vals)).unwrap(),
            want,
            1e-12,
            "symbolic",
        );
        let p = cf::Params {
            m,
            l,
            r: 0.0,
            ..cf::Params::default()
        };
        assert_close(cf::energy_loss(&p, &[alpha], nu), want, 1e-12, "generated");
    }
}

#[test]
fn energy_loss_between_zero_and_one_for_nu_in_unit_interval() {
    let eq = equations("crossed_frames");
    let el = eq.impact.as_ref().unwrap().energy_loss.clone().unwrap();
    let mut rng = Rng::new(17);
    for k in 0..400 {
        let (m, l, i) = (
            rng.range(0.5, 2.0),
            rng.range(0.5, 1.5),
            rng.range(0.0, 2.0),
        );
        let alpha = rng.range(0.0, 0.78);
        let nu = match k % 4 {
            0 => 0.0,
            1 => 1.0,
            _ => rng.unit(),
        };
        let vals = [("m", m), ("l", l), ("I", i), ("alpha", alpha), ("nu", nu)];
        let e = el.epsilon.eval(&values(&vals)).unwrap();
        let p = cf::Params {
            m,
            l,
            r: (i / m).sqrt(),
            ..cf::Params::default()
        };
        let g = cf::energy_loss(&p, &[alpha], nu);
        for (what, v) in [("symbolic", e), ("generated", g)] {
            assert!(
                (-1e-15..=1.0 + 1e-12).contains(&v),
                "{what} eps = {v} at m={m} l={l} I={i} alpha={alpha} nu={nu}"
            );
        }
    }
}

/// A pre-impact state at the impact posture theta1 = alpha, theta2 = -alpha, random rates.
fn posture_state(rng: &mut Rng) -> [f64; 4] {
    let alpha = rng.range(0.05, 0.7);
    [alpha, -alpha, rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)]
}

fn cf_params(rng: &mut Rng) -> cf::Params {
    walker_tests::crossed_frames_params(rng)
}

fn cg_params(rng: &mut Rng) -> cg::Params {
    walker_tests::compass_gait_params(rng)
}

#[track_caller]
fn assert_states_close(a: &[f64; 4], b: &[f64; 4], tol: f64, what: &str) {
    let scale = a.iter().chain(b).fold(1f64, |s, x| s.max(x.abs()));
    for k in 0..4 {
        assert!(
            (a[k] - b[k]).abs() <= tol * scale,
            "{what}: {a:?} vs {b:?} (entry {k})"
        );
    }
}

/// Crossed frames: the post-impact extended velocities (pre-impact labels: `frame1.x, .z` is
/// Frame 1's tip0, and so on) rebuilt from the post-impact state `y`: Frame 2's tip0 is at rest and
/// spins at y2 (it is the new stance frame); Frame 1 spins at y3 about the common hub.
fn cf_extended_after(p: &cf::Params, y: &[f64; 4]) -> [f64; 6] {
    let hub = along_rate(p.l, y[0], y[2]);
    let frame1 = y[1] + std::f64::consts::FRAC_PI_2;
    let spin1 = along_rate(p.l, frame1, y[3]);
    [hub[0] - spin1[0], hub[1] - spin1[1], y[3], 0.0, 0.0, y[2]]
}

/// Angular momentum about `c` of both frames: masses at the hub, each spinning with -theta'.
fn cf_momentum(p: &cf::Params, x: &[f64; 4], c: [f64; 2]) -> f64 {
    let i = p.m * p.r * p.r;
    let cp = cf::contact_positions(p, x);
    // hub = midpoint of Frame 1's opposite spoke tips 0 and 2
    let hub = [(cp[0][0] + cp[2][0]) / 2.0, (cp[0][1] + cp[2][1]) / 2.0];
    assert_close(hub[0], p.l * x[0].sin(), 1e-12, "hub x");
    assert_close(hub[1], p.l * x[0].cos(), 1e-12, "hub z");
    let v = along_rate(p.l, x[0], x[2]);
    2.0 * p.m * cross([hub[0] - c[0], hub[1] - c[1]], v) - i * x[2] - i * x[3]
}

#[test]
fn crossed_frames_impact_physics_at_random_pre_impact_states() {
    let mut rng = Rng::new(31);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let x = posture_state(&mut rng);
        let y = cf::impact(&p, &x);
        let what = format!("{p:?} x- = {x:?} x+ = {y:?}");
        // symbolic vs run-time numeric
        let yn = cf::impact_numeric(&p, &x).expect("nonsingular impact");
        assert_states_close(&y, &yn, 1e-12, &format!("impact vs impact_numeric, {what}"));
        // eq. (5)-(6)
        assert_close(y[0], x[1], 1e-15, "theta1+ = theta2-");
        assert_close(
            y[1],
            x[0] - std::f64::consts::FRAC_PI_2,
            1e-15,
            "theta2+ = theta1- - pi/2",
        );
        // J_I q'+ = 0 (eq. 9)
        let j = cf::constraint_jacobian(&p, &x);
        let qd = cf_extended_after(&p, &y);
        let scale = p.l * y[2].abs().max(y[3].abs()).max(1.0);
        for (r, row) in j.iter().enumerate() {
            let v: f64 = row.iter().zip(&qd).map(|(a, b)| a * b).sum();
            assert!(v.abs() <= 1e-12 * scale, "J_I q'+ row {r} = {v:e}, {what}");
        }
        // angular momentum about the new contact (Frame 2's tip0) is conserved
        let c = cf::contact_positions(&p, &x)[cf::STRIKE];
        assert!(c[1].abs() < 1e-12, "striking tip on the ground: {c:?}");
        let h_before = cf_momentum(&p, &x, c);
        let h_after = cf_momentum(&p, &y, [0.0, 0.0]);
        assert_close(
            h_after,
            h_before,
            1e-12,
            &format!("angular momentum, {what}"),
        );
        // Frame 1's centre of mass is on the axis: its spin is unchanged (ERRATA, eq. 13)
        assert_close(y[3], x[2], 1e-12, "Frame 1 spin");
        // kinetic energy does not increase
        let (kb, ka) = (cf::energy(&p, &x)[0], cf::energy(&p, &y)[0]);
        assert!(
            ka <= kb * (1.0 + 1e-12) + 1e-15,
            "K+ {ka} > K- {kb}, {what}"
        );
    }
}

/// Compass gait: extended velocities (`leg1.x, .z, .theta, hip.x, .z, leg2.x, .z, .theta`, at
/// the legs' masses) after impact from the post-impact state: leg 2 is the stance leg (angle y0,
/// rate y2) pivoting on its foot, leg 1 swings from the hip (angle y1, rate y3).
fn cg_extended_after(p: &cg::Params, y: &[f64; 4]) -> [f64; 8] {
    let l = p.a + p.b;
    let leg2 = along_rate(p.a, y[0], y[2]);
    let hip = along_rate(l, y[0], y[2]);
    let sw = along_rate(p.b, y[1], y[3]);
    [
        hip[0] - sw[0],
        hip[1] - sw[1],
        y[3],
        hip[0],
        hip[1],
        leg2[0],
        leg2[1],
        y[2],
    ]
}

/// Angular momentum about `c` of the three point masses, stance foot at the origin.
fn cg_momentum(p: &cg::Params, x: &[f64; 4], c: [f64; 2]) -> f64 {
    let l = p.a + p.b;
    let (s1, c1, s2, c2) = (x[0].sin(), x[0].cos(), x[1].sin(), x[1].cos());
    let leg1 = [p.a * s1, p.a * c1];
    let hip = [l * s1, l * c1];
    let leg2 = [hip[0] - p.b * s2, hip[1] - p.b * c2];
    let cp = cg::contact_positions(p, x);
    assert_close(cp[1][0], hip[0] - l * s2, 1e-12, "swing foot x");
    assert_close(cp[1][1], hip[1] - l * c2, 1e-12, "swing foot z");
    let v_leg1 = along_rate(p.a, x[0], x[2]);
    let v_hip = along_rate(l, x[0], x[2]);
    let sw = along_rate(p.b, x[1], x[3]);
    let v_leg2 = [v_hip[0] - sw[0], v_hip[1] - sw[1]];
    let rel = |r: [f64; 2]| [r[0] - c[0], r[1] - c[1]];
    p.m * cross(rel(leg1), v_leg1) + p.mh * cross(rel(hip), v_hip) + p.m * cross(rel(leg2), v_leg2)
}

#[test]
fn compass_gait_impact_physics_at_random_pre_impact_states() {
    let mut rng = Rng::new(32);
    for _ in 0..200 {
        let p = cg_params(&mut rng);
        let x = posture_state(&mut rng);
        let y = cg::impact(&p, &x);
        let what = format!("{p:?} x- = {x:?} x+ = {y:?}");
        let yn = cg::impact_numeric(&p, &x).expect("nonsingular impact");
        assert_states_close(&y, &yn, 1e-12, &format!("impact vs impact_numeric, {what}"));
        assert_eq!([y[0], y[1]], [x[1], x[0]], "legs swap");
        let j = cg::constraint_jacobian(&p, &x);
        let qd = cg_extended_after(&p, &y);
        let scale = (p.a + p.b) * y[2].abs().max(y[3].abs()).max(1.0);
        for (r, row) in j.iter().enumerate() {
            let v: f64 = row.iter().zip(&qd).map(|(a, b)| a * b).sum();
            assert!(v.abs() <= 1e-12 * scale, "J_I q'+ row {r} = {v:e}, {what}");
        }
        let c = cg::contact_positions(&p, &x)[cg::STRIKE];
        assert!(c[1].abs() < 1e-12, "swing foot on the ground: {c:?}");
        let h_before = cg_momentum(&p, &x, c);
        let h_after = cg_momentum(&p, &y, [0.0, 0.0]);
        assert_close(
            h_after,
            h_before,
            1e-12,
            &format!("angular momentum, {what}"),
        );
        let (kb, ka) = (cg::energy(&p, &x)[0], cg::energy(&p, &y)[0]);
        assert!(
            ka <= kb * (1.0 + 1e-12) + 1e-15,
            "K+ {ka} > K- {kb}, {what}"
        );
    }
}

/// The textbook compass-gait impact (Goswami, Thuilot & Espiau, INRIA RR-2996, 1996), with
/// l = a + b and q = (theta_ns, theta_s): Q+(alpha) q'+ = Q-(alpha) q'-,
/// Q- = [[-m a b, -m a b + (mh l^2 + 2 m a l) cos 2alpha], [0, -m a b]],
/// Q+ = [[m b (b - l cos 2alpha), m l (l - b cos 2alpha) + m a^2 + mh l^2], [m b^2, -m b l cos 2alpha]].
/// Their angles are both measured from the vertical in one rotational sense, so up to a common
/// sign (irrelevant to a linear velocity map) (theta_ns, theta_s)' = (theta2', theta1') in ours,
/// before and after the impact.
#[test]
fn compass_gait_impact_matches_goswami_1996() {
    let eq = equations("compass_gait");
    let xi_sym = eq
        .impact
        .as_ref()
        .unwrap()
        .xi_posture
        .clone()
        .expect("symbolic Xi");
    let mut rng = Rng::new(33);
    for _ in 0..200 {
        let p = cg_params(&mut rng);
        let x = posture_state(&mut rng);
        let alpha = x[0];
        let (m, mh, a, b) = (p.m, p.mh, p.a, p.b);
        let l = a + b;
        let c = (2.0 * alpha).cos();
        let qm = [
            [-m * a * b, -m * a * b + (mh * l * l + 2.0 * m * a * l) * c],
            [0.0, -m * a * b],
        ];
        let qp = vec![
            vec![
                m * b * (b - l * c),
                m * l * (l - b * c) + m * a * a + mh * l * l,
            ],
            vec![m * b * b, -m * b * l * c],
        ];
        let wm = [x[3], x[2]];
        let rhs = vec![
            qm[0][0] * wm[0] + qm[0][1] * wm[1],
            qm[1][0] * wm[0] + qm[1][1] * wm[1],
        ];
        let wp = solve(qp, rhs).expect("Q+ invertible");
        let y = cg::impact(&p, &x);
        let what = format!("{p:?} alpha = {alpha} rates {:?}", [x[2], x[3]]);
        assert_close(
            y[3],
            wp[0],
            1e-12,
            &format!("theta2'+ = theta_ns'+, {what}"),
        );
        assert_close(y[2], wp[1], 1e-12, &format!("theta1'+ = theta_s'+, {what}"));
        // the symbolic Xi(alpha) of the derivation, evaluated
        let vals = [("m", m), ("mh", mh), ("a", a), ("b", b), ("alpha", alpha)];
        let v = values(&vals);
        let xi = |r: usize, k: usize| xi_sym.get(r, k).eval(&v).unwrap();
        let sym = [
            xi(0, 0) * x[2] + xi(0, 1) * x[3],
            xi(1, 0) * x[2] + xi(1, 1) * x[3],
        ];
        assert_close(sym[0], wp[1], 1e-12, &format!("symbolic Xi row 0, {what}"));
        assert_close(sym[1], wp[0], 1e-12, &format!("symbolic Xi row 1, {what}"));
    }
}

/// The compass gait's whole derivation as `walker derive compass_gait` prints it, for review:
/// the same code that gives eq. (15) for the crossed frames gives this map.
#[test]
fn compass_gait_printed_derivation() {
    let eq = equations("compass_gait");
    insta::assert_snapshot!(walker_cli::cli::derive_cmd::to_text(&eq));
}

/// The impulse: the only external impulse at heel strike acts at the new contact, so the ground
/// impulse equals the change of the total linear momentum. Both frames' centres of mass sit at
/// the hub, `hub = l (sin theta1, cos theta1)` from the stance tip, so `p = 2 m l theta1' (cos, -sin)`
/// before (frame 1 on the ground) and after (frame 2, angle theta1+). The ground must push (z > 0).
#[test]
fn crossed_frames_ground_impulse_is_the_momentum_change() {
    let mut rng = Rng::new(41);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let alpha = rng.range(0.05, 0.7);
        // A walking strike: the stance frame moves forward, the swing frame slower (0 < nu < 1).
        let w1 = rng.range(0.5, 3.0);
        let x = [alpha, -alpha, w1, w1 * rng.range(0.0, 1.0)];
        let y = cf::impact(&p, &x);
        let momentum = |th: f64, w: f64| {
            [
                2.0 * p.m * p.l * w * th.cos(),
                -2.0 * p.m * p.l * w * th.sin(),
            ]
        };
        let (before, after) = (momentum(x[0], x[2]), momentum(y[0], y[2]));
        let j = cf::ground_impulse(&p, &x);
        for k in 0..2 {
            assert_close(
                j[k],
                after[k] - before[k],
                1e-12,
                "ground impulse vs momentum change",
            );
        }
        assert!(j[1] > 0.0, "the ground pushes: {j:?}");
    }
}

/// The emitted kinetic-energy forms (eq. 18-19): `K- = kinetic_before * theta1'^2 / 2` is the
/// kinetic energy at the posture with rates (theta1', nu theta1'), and `K+ = kinetic_after *
/// theta1'^2 / 2` that of the post-impact state.
#[test]
fn crossed_frames_kinetic_energy_forms_match_the_states() {
    let mut rng = Rng::new(43);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let alpha = rng.range(0.05, 0.7);
        let (w1, nu) = (rng.range(0.5, 3.0), rng.range(0.0, 1.0));
        let x = [alpha, -alpha, w1, nu * w1];
        let k_minus = cf::energy(&p, &x)[0];
        let k_plus = cf::energy(&p, &cf::impact(&p, &x))[0];
        assert_close(
            cf::kinetic_before(&p, &[alpha], nu) * w1 * w1 / 2.0,
            k_minus,
            1e-12,
            "K-",
        );
        assert_close(
            cf::kinetic_after(&p, &[alpha], nu) * w1 * w1 / 2.0,
            k_plus,
            1e-12,
            "K+",
        );
        assert_close(
            cf::energy_loss(&p, &[alpha], nu),
            k_plus / k_minus,
            1e-12,
            "eps = K+/K-",
        );
    }
}

/// A 5-link chain with inertias whose flat Xi is past the default budget (the fixture
/// `derive/tests/models/impact_chain5.toml`): `walker derive` prints Xi at the posture as its
/// null-space factors `M_plus Xi = B`, for review; derive/tests/impact_vs_numeric.rs checks that
/// they solve to the constraint form's Xi, and tests/external/tests/impact_factors.rs the
/// generated code that solves them.
#[test]
fn impact_chain5_printed_null_space_factors() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../derive/tests/models/impact_chain5.toml"
    );
    let model = walker_derive::model::load(std::path::Path::new(file)).expect("the fixture loads");
    let eq = walker_derive::derive_equations(&model).expect("the fixture derives");
    let text = walker_cli::cli::derive_cmd::to_text(&eq);
    let impact = &text[text.find("\nimpact:").expect("an impact section")..];
    insta::assert_snapshot!(impact);
}

/// The heel strike's single-purpose functions (`strike_normal_impulse`, `kinetic_energy`,
/// `contact_x`: what the strike computes where it needs no more) against the full ones they
/// stand for, on random states of every model with an impact: the same numbers, bit for bit
/// (the same expressions, only without the rows the strike does not read).
macro_rules! check_strike_parts {
    ($module:ident) => {{
        use walker_generated::$module as m;
        let p = m::Params::default();
        let w: &dyn walker_sim::model::Walker = &p;
        let mut rng = Rng::new(0x5717 ^ m::DOF as u64);
        for _ in 0..50 {
            let mut x: m::State = [0.0; 2 * m::DOF];
            for v in x.iter_mut() {
                *v = rng.range(-2.0, 2.0);
            }
            let what = stringify!($module);
            let (z, full) = (
                m::strike_normal_impulse(&p, &x),
                m::ground_impulse(&p, &x)[1],
            );
            assert!(
                z.to_bits() == full.to_bits() || (z.is_nan() && full.is_nan()),
                "{what}: {z} vs {full}"
            );
            assert_eq!(w.strike_normal_impulse(&x).to_bits(), z.to_bits(), "{what}");
            let (k, e) = (m::kinetic_energy(&p, &x), m::energy(&p, &x)[0]);
            assert_eq!(k.to_bits(), e.to_bits(), "{what}: {k} vs {e}");
            assert_eq!(w.kinetic_energy(&x).to_bits(), k.to_bits(), "{what}");
            let c = m::contact_positions(&p, &x);
            for (i, c) in c.iter().enumerate() {
                assert_eq!(
                    m::contact_x(&p, &x, i).to_bits(),
                    c[0].to_bits(),
                    "{what} {i}"
                );
                assert_eq!(w.contact_x(i, &x).to_bits(), c[0].to_bits(), "{what} {i}");
            }
            assert!(w.contact_x(c.len(), &x).is_nan(), "{what}: no such contact");
        }
    }};
}

#[test]
fn the_strikes_single_purpose_functions_are_the_full_ones() {
    check_strike_parts!(crossed_frames);
    check_strike_parts!(compass_gait);
    check_strike_parts!(rimless_wheel);
    check_strike_parts!(simplest_walker);
    check_strike_parts!(kneed_walker);
    check_strike_parts!(spring_mass_walker);
    check_strike_parts!(crossed_frames_telescopic);
    check_strike_parts!(crossed_frames_flight);
    check_strike_parts!(crossed_frames_telescopic_running);
}
