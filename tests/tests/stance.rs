//! Stance dynamics (eq. 1-4): printed equations for review, and the generated functions against
//! eq. (3) typed in from the paper, M symmetric positive definite, and the energy-rate identity.

use walker_derive::expr::Style;
use walker_generated::{compass_gait as cg, crossed_frames as cf};
use walker_tests::{assert_close, entries, equations, Rng};

fn cf_params(rng: &mut Rng) -> cf::Params {
    walker_tests::crossed_frames_params(rng)
}

fn cf_state(rng: &mut Rng) -> cf::State {
    [
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-3.0, 3.0),
        rng.range(-3.0, 3.0),
    ]
}

fn cg_params(rng: &mut Rng) -> cg::Params {
    walker_tests::compass_gait_params(rng)
}

#[test]
fn crossed_frames_printed_stance_equations() {
    let eq = equations("crossed_frames");
    let mut s = entries("M", &eq.mass_matrix, Style::Text);
    s += &entries("g", &eq.gravity, Style::Text);
    s += &entries("S", &eq.damping.input, Style::Text);
    s += &entries("u_H", &eq.damping.torque, Style::Text);
    s += &format!("K = {}\n", eq.kinetic.to_text());
    s += &format!("P = {}\n", eq.potential.to_text());
    s += &format!("dE/dt = {}\n", eq.energy_rate.to_text());
    insta::assert_snapshot!(s);
}

/// The pieces `walker derive --format json` is made of (its keys are tested in tests/tests/cli.rs):
/// parameters with value and unit, coordinates, M, g, S, K and P.
#[test]
fn derive_json_ingredients_are_public_and_complete() {
    let eq = equations("crossed_frames");
    assert_eq!(eq.name, "crossed_frames");
    let names: Vec<&str> = eq.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["m", "l", "r", "I", "eta", "phi", "g"]);
    for p in &eq.parameters {
        assert!(!p.unit.is_empty(), "parameter {} has a unit", p.name);
        assert!(
            p.value.is_some() != p.derived.is_some(),
            "parameter {} has exactly one of value and expression",
            p.name
        );
    }
    let i = eq.parameters.iter().find(|p| p.name == "I").unwrap();
    assert_eq!(i.derived.as_ref().unwrap().to_text(), "m*r^2");
    assert_eq!(eq.coordinates, ["theta1", "theta2"]);
    assert_eq!(eq.velocities(), ["theta1_dot", "theta2_dot"]);
    assert_eq!((eq.mass_matrix.rows, eq.mass_matrix.cols), (2, 2));
    assert_eq!((eq.gravity.rows, eq.gravity.cols), (2, 1));
    assert_eq!((eq.damping.input.rows, eq.damping.input.cols), (2, 1));
    assert!(eq.kinetic.to_text().contains("theta1_dot"));
    assert!(eq.potential.to_text().contains("cos(phi + theta1)"));
}

/// Eq. (3) of the paper, typed in: M = [[I + 2 m l^2, 0], [0, I]],
/// g = [-2 m g l sin(theta1 + phi), 0], S u = -[1, -1] eta (theta1' - theta2').
#[test]
fn generated_stance_dynamics_match_paper_eq3() {
    let mut rng = Rng::new(3);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let x = cf_state(&mut rng);
        let (m, l, eta, phi, g) = (p.m, p.l, p.eta, p.phi, p.g);
        let i = m * p.r * p.r;
        let mm = [[i + 2.0 * m * l * l, 0.0], [0.0, i]];
        let grav = [-2.0 * m * g * l * (x[0] + phi).sin(), 0.0];
        let w = x[2] - x[3];
        let su = [-eta * w, eta * w];
        let forcing = [su[0] - grav[0], su[1] - grav[1]];
        let acc = [forcing[0] / mm[0][0], forcing[1] / mm[1][1]];
        let gm = cf::mass_matrix(&p, &x);
        let gf = cf::forcing(&p, &x);
        let ga = cf::accelerations(&p, &x);
        for r in 0..2 {
            for c in 0..2 {
                assert_close(gm[r][c], mm[r][c], 1e-12, &format!("M[{r}][{c}] at {x:?}"));
            }
            assert_close(gf[r], forcing[r], 1e-12, &format!("forcing[{r}] at {x:?}"));
            assert_close(ga[r], acc[r], 1e-12, &format!("accel[{r}] at {x:?}"));
            assert_close(
                cf::gravity(&p, &x)[r],
                grav[r],
                1e-12,
                &format!("g[{r}] at {x:?}"),
            );
        }
    }
}

#[track_caller]
fn assert_spd(m: [[f64; 2]; 2], what: &str) {
    assert_eq!(m[0][1], m[1][0], "{what}: M symmetric");
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    assert!(
        m[0][0] > 0.0 && det > 0.0,
        "{what}: M = {m:?} positive definite (det {det:e})"
    );
}

#[test]
fn mass_matrix_symmetric_positive_definite_crossed_frames() {
    let mut rng = Rng::new(11);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let x = cf_state(&mut rng);
        assert_spd(
            cf::mass_matrix(&p, &x),
            &format!("crossed_frames {p:?} {x:?}"),
        );
    }
}

#[test]
fn mass_matrix_symmetric_positive_definite_compass_gait() {
    let mut rng = Rng::new(12);
    for _ in 0..200 {
        let p = cg_params(&mut rng);
        let x = cf_state(&mut rng);
        assert_spd(
            cg::mass_matrix(&p, &x),
            &format!("compass_gait {p:?} {x:?}"),
        );
    }
}

/// dE/dt along the flow by central differences of `energy` in the flow's direction.
fn energy_rate_fd<P>(
    p: &P,
    x: &[f64; 4],
    energy: fn(&P, &[f64; 4]) -> [f64; 2],
    flow: fn(&P, &[f64; 4], &mut [f64; 4]),
) -> f64 {
    let mut dx = [0.0; 4];
    flow(p, x, &mut dx);
    let h = 1e-6;
    let at = |s: f64| {
        let y: [f64; 4] = std::array::from_fn(|k| x[k] + s * dx[k]);
        let e = energy(p, &y);
        e[0] + e[1]
    };
    (at(h) - at(-h)) / (2.0 * h)
}

/// E' = theta'^T S u_H = -eta (theta1' - theta2')^2 (text after eq. 4).
#[test]
fn energy_rate_identity_crossed_frames() {
    let mut rng = Rng::new(21);
    for _ in 0..200 {
        let p = cf_params(&mut rng);
        let x = cf_state(&mut rng);
        let paper = -p.eta * (x[2] - x[3]).powi(2);
        let fd = energy_rate_fd(&p, &x, cf::energy, cf::flow);
        let scale = 1.0 + cf::energy(&p, &x).iter().map(|e| e.abs()).sum::<f64>();
        assert_close(
            cf::energy_rate(&p, &x),
            paper,
            1e-12,
            "energy_rate vs -eta w^2",
        );
        assert!(
            (fd - paper).abs() <= 1e-6 * scale,
            "dE/dt by differences {fd:e} vs {paper:e} at {p:?} {x:?}"
        );
    }
}

#[test]
fn energy_conserved_along_compass_gait_flow() {
    let mut rng = Rng::new(22);
    for _ in 0..200 {
        let p = cg_params(&mut rng);
        let x = cf_state(&mut rng);
        let fd = energy_rate_fd(&p, &x, cg::energy, cg::flow);
        let scale = 1.0 + cg::energy(&p, &x).iter().map(|e| e.abs()).sum::<f64>();
        assert_eq!(cg::energy_rate(&p, &x), 0.0);
        assert!(
            fd.abs() <= 1e-6 * scale,
            "dE/dt by differences {fd:e} (energy scale {scale:e}) at {p:?} {x:?}"
        );
    }
}
