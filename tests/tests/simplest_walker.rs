//! The simplest walker of Garcia, Chatterjee, Ruina & Coleman, "The simplest walking model"
//! (ASME J. Biomech. Eng. 120(2), 1998), derived from models/simplest_walker.toml in the limit
//! beta = m/M -> 0 (`limit = 0` on beta): the printed derivation for review, the generated
//! equations of motion and heel-strike map against the paper's, typed in here from
//! ../shared/references.md, the limit against a small but finite beta derived from the same file,
//! and the paper's 14-digit period-one gait at gamma = 0.009.
//!
//! Conventions: Garcia's stance angle theta is measured the other way round from ours and his
//! swing angle phi is the swing leg's angle from the stance leg, so theta = -theta1 and
//! phi = theta2 - theta1 (mapped here in the test, never in the model or the generator). Garcia
//! scales time by sqrt(l/g); the model file's l = 1 m and g = 1 m/s^2 make its times and rates
//! directly comparable.

use walker_derive::expr::Expr;
use walker_generated::simplest_walker as sw;
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::hybrid::Options;
use walker_sim::model::{State, Walker};
use walker_tests::{assert_close, equations, model_file, values, Rng};

/// Garcia's angles and rates (theta, phi, theta', phi') from our state.
fn garcia(x: &sw::State) -> [f64; 4] {
    [-x[0], x[1] - x[0], -x[2], x[3] - x[2]]
}

fn random_params(rng: &mut Rng) -> sw::Params {
    sw::Params {
        gamma: rng.range(0.0, 0.05),
        ..sw::Params::default()
    }
}

fn random_state(rng: &mut Rng) -> sw::State {
    [
        rng.range(-0.6, 0.6),
        rng.range(-0.6, 0.6),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    ]
}

#[test]
fn simplest_walker_printed_derivation() {
    let eq = equations("simplest_walker");
    insta::assert_snapshot!(walker_cli::cli::derive_cmd::to_text(&eq));
}

/// The limit that was taken: beta and the foot mass m = beta*M are gone, the stance row kept
/// at order beta^0 and the swing row at order beta^1.
#[test]
fn the_limit_is_recorded_and_its_parameters_are_gone() {
    let eq = equations("simplest_walker");
    let l = eq.limit.as_ref().expect("a limit");
    assert_eq!(l.parameter, "beta");
    assert_eq!(l.eliminated, ["m"]);
    assert_eq!(l.row_orders, [0, 1]);
    let names: Vec<&str> = eq.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["M", "l", "g", "gamma"]);
    let names: Vec<&str> = sw::PARAMETERS.iter().map(|p| p.name).collect();
    assert_eq!(names, ["M", "l", "g", "gamma"]);
}

/// Garcia's eq. of motion (time in sqrt(l/g)): theta'' - sin(theta - gamma) = 0 and
/// theta'' - phi'' + theta'^2 sin(phi) - cos(theta - gamma) sin(phi) = 0, at random states.
#[test]
fn limit_equations_of_motion_are_garcias() {
    let mut rng = Rng::new(81);
    for _ in 0..500 {
        let p = random_params(&mut rng);
        let x = random_state(&mut rng);
        let a = sw::accelerations(&p, &x);
        let [th, phi, thd, _] = garcia(&x);
        let (thdd, phidd) = (-a[0], a[1] - a[0]);
        let stance = thdd - (th - p.gamma).sin();
        let swing = thdd - phidd + thd * thd * phi.sin() - (th - p.gamma).cos() * phi.sin();
        let at = format!("gamma = {}, x = {x:?}", p.gamma);
        assert_close(stance, 0.0, 1e-13, &format!("stance equation, {at}"));
        assert_close(swing, 0.0, 1e-13, &format!("swing equation, {at}"));
    }
}

/// Garcia's heel strike at phi = 2 theta: theta+ = -theta-, phi+ = -2 theta-,
/// theta'+ = cos(2 theta) theta'-, phi'+ = cos(2 theta)(1 - cos(2 theta)) theta'-, at random
/// pre-impact states on the guard (any swing rate: it carries no momentum in the limit).
#[test]
fn limit_heel_strike_is_garcias() {
    let mut rng = Rng::new(82);
    for _ in 0..500 {
        let p = random_params(&mut rng);
        let alpha = rng.range(0.02, 0.6);
        let x = [alpha, -alpha, rng.range(0.05, 1.5), rng.range(-1.5, 1.5)];
        let [th, phi, thd, _] = garcia(&x);
        assert_close(phi, 2.0 * th, 1e-15, "on the guard phi = 2 theta");
        let y = garcia(&sw::impact(&p, &x));
        let c = (2.0 * th).cos();
        let want = [-th, -2.0 * th, c * thd, c * (1.0 - c) * thd];
        for (k, what) in ["theta+", "phi+", "theta'+", "phi'+"].iter().enumerate() {
            assert_close(y[k], want[k], 1e-14, &format!("{what} at x- = {x:?}"));
        }
        // The ground pushes on the new stance foot.
        assert!(
            sw::ground_impulse(&p, &x)[1] > 0.0,
            "impulse pushes at {x:?}"
        );
    }
}

/// The energy of the limit, K + P = M l^2 theta1'^2 / 2 + M g l cos(theta1 + gamma) (the swing
/// foot's share vanishes with its mass), is constant along the limit flow: dE/dt by central
/// differences along the flow at random states.
#[test]
fn limit_energy_is_conserved_by_the_limit_flow() {
    let mut rng = Rng::new(83);
    let e = |p: &sw::Params, x: &sw::State| {
        let [k, v] = sw::energy(p, x);
        k + v
    };
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let x = random_state(&mut rng);
        let mut f = [0.0; 4];
        sw::flow(&p, &x, &mut f);
        let h = 1e-5;
        let at = |s: f64| -> sw::State { std::array::from_fn(|i| x[i] + s * f[i]) };
        let rate = (e(&p, &at(h)) - e(&p, &at(-h))) / (2.0 * h);
        assert_close(rate, 0.0, 1e-9, &format!("dE/dt at {x:?}"));
        assert_close(sw::energy_rate(&p, &x), 0.0, 0.0, "no damper power");
    }
}

/// The same model file with beta given a small value instead of `limit = 0`: its stance
/// accelerations and heel-strike map tend to the limit's, the difference shrinking in proportion
/// to beta (checked at beta = 1e-3 and 1e-6: the difference is at most 2 beta at these states).
#[test]
fn finite_beta_tends_to_the_limit() {
    let text = std::fs::read_to_string(model_file("simplest_walker")).unwrap();
    assert!(text.contains("\nlimit = 0\n"));
    let mut rng = Rng::new(84);
    let points: Vec<(sw::Params, sw::State)> = (0..50)
        .map(|_| (random_params(&mut rng), random_state(&mut rng)))
        .collect();
    for beta in [1e-3, 1e-6] {
        let src = text.replacen("\nlimit = 0\n", &format!("\nvalue = {beta:e}\n"), 1);
        let model = walker_derive::model::parse_model("simplest_walker.toml", &src).unwrap();
        let eq = walker_derive::derive_equations(&model).unwrap();
        assert!(eq.limit.is_none());
        let xi = eq.impact.as_ref().unwrap().xi.clone().unwrap();
        let mut worst: f64 = 0.0;
        for (p, x) in &points {
            let vals = [
                ("M", p.M),
                ("beta", beta),
                ("m", beta * p.M),
                ("l", p.l),
                ("g", p.g),
                ("gamma", p.gamma),
                ("theta1", x[0]),
                ("theta2", x[1]),
                ("theta1_dot", x[2]),
                ("theta2_dot", x[3]),
            ];
            let v = values(&vals);
            let ev = |e: &Expr| e.eval(&v).expect("a finite value");
            let m = |i, j| ev(eq.mass_matrix.get(i, j));
            let f = |i| -ev(eq.coriolis.get(i, 0)) - ev(eq.gravity.get(i, 0));
            let det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
            let a = [
                (f(0) * m(1, 1) - m(0, 1) * f(1)) / det,
                (m(0, 0) * f(1) - m(1, 0) * f(0)) / det,
            ];
            let lim = sw::accelerations(p, x);
            let xi_lim = sw::impact_map(p, x);
            for i in 0..2 {
                worst = worst.max((a[i] - lim[i]).abs());
                for (j, lim_ij) in xi_lim[i].iter().enumerate() {
                    worst = worst.max((ev(xi.get(i, j)) - lim_ij).abs());
                }
            }
        }
        assert!(
            worst <= 2.0 * beta,
            "beta = {beta:e}: finite-beta equations differ from the limit by {worst:e}"
        );
        // ... and not by much less: beta really is the size of the neglected terms.
        assert!(
            worst >= 1e-2 * beta,
            "beta = {beta:e}: difference {worst:e}"
        );
    }
}

/// Tight integrator tolerances (rtol 1e-12, atol 1e-14) and a Newton tolerance of 1e-12, so
/// that the fixed point is good to well below the 1e-9 asked of it.
fn tight() -> CycleOptions {
    CycleOptions {
        sim: Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Options::default()
        },
        tol: 1e-12,
        ..CycleOptions::default()
    }
}

fn gait(p: &sw::Params, guess: &[f64]) -> CycleResult {
    let g = State::from_slice(guess).unwrap();
    analysis::search_cycle(p, &g, &tight()).expect("a period-one gait")
}

/// Garcia et al.'s stable period-one gait at gamma = 0.009, just after heel strike:
/// theta* = 0.20031090049483, theta'* = -0.19983247291764 (their code, quoted to 14 digits in
/// ../shared/references.md), to 1e-9; its step period (in sqrt(l/g)) and multipliers are those
/// of docs/reproduction.md.
#[test]
fn period_one_gait_matches_garcia_to_1e_9() {
    let p = sw::Params::default();
    assert_eq!(p.gamma, 0.009);
    let c = gait(&p, p.guess().unwrap());
    let x: sw::State = std::array::from_fn(|i| c.section[i]);
    let [th, phi, thd, phid] = garcia(&x);
    eprintln!(
        "simplest walker, gamma = 0.009: theta* = {th:.14}, theta'* = {thd:.14}, phi* = {phi:.14}, \
         phi'* = {phid:.14}, step period {:.10}, multipliers {:?}, residual {:e}",
        c.step_period, c.multipliers, c.residual
    );
    assert!((th - 0.20031090049483).abs() < 1e-9, "theta* = {th:.15}");
    assert!((thd + 0.19983247291764).abs() < 1e-9, "theta'* = {thd:.15}");
    assert!(c.stable, "the gait is stable: {:?}", c.multipliers);
    let doc = include_str!("../../docs/reproduction.md");
    // The first number after `marker` in the simplest walker's section (other sections quote
    // multipliers too).
    let section = &doc[doc.find("## The simplest walker").expect("its section")..];
    let number = |marker: &str| -> f64 {
        let at = section.find(marker).expect("the simplest walker's section") + marker.len();
        let doc = section;
        let rest = doc[at..].trim_start();
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
            .unwrap_or(rest.len());
        rest[..end].trim_end_matches('.').parse().unwrap()
    };
    assert!((number("simplest walker step period ") - c.step_period).abs() < 5e-9);
    let (re, im) = c.multipliers[0];
    assert!((number("simplest walker multipliers ") - re).abs() < 5e-5);
    assert!((number(" +- ") - im.abs()).abs() < 5e-5);
}

/// Garcia's small-slope asymptotics of the long-period gait, theta* ~ 0.970956 gamma^(1/3)
/// - 0.270837 gamma (../shared/references.md), at gamma = 1e-4, loosely: to 1e-3 relative.
///
/// What we find (docs/reproduction.md): theta* = 0.0450491481 against the formula's 0.0450407,
/// 1.9e-4 relative, 8.4e-6 absolute: far more than the series' next order (gamma^(5/3) = 2e-7)
/// would allow. The leading coefficient is confirmed (theta* / gamma^(1/3) -> 0.97094 at
/// gamma = 1e-6), but (theta* - 0.970956 gamma^(1/3)) / gamma is -0.186 at gamma = 1e-3, 1e-4 and
/// 1e-5, not -0.270837: the quoted gamma coefficient does not describe this gait. The bound here
/// is the loose one asked for (the leading behaviour), not tuned to the difference.
#[test]
fn small_slope_gait_follows_garcias_asymptotics() {
    let gamma: f64 = 1e-4;
    let p = sw::Params {
        gamma,
        ..sw::Params::default()
    };
    let t = 0.970956 * gamma.cbrt() - 0.270837 * gamma;
    // Post-impact: the stance leg must pass over the top, slightly faster than theta* itself.
    let guess = [-t, t, 1.04 * t, 1.04 * t];
    let c = gait(&p, &guess);
    let th = -c.section[0];
    let diff = th - t;
    eprintln!(
        "gamma = 1e-4: theta* = {th:.12}, asymptotic {t:.12}, difference {diff:e} ({:e} relative), \
         (theta* - 0.970956 gamma^(1/3)) / gamma = {:.4}",
        diff / t,
        (th - 0.970956 * gamma.cbrt()) / gamma
    );
    assert!((diff / t).abs() < 1e-3, "theta* {th} vs {t}");
}

/// The model file with `find` replaced by `with`, derived: its error text.
fn derive_error(find: &str, with: &str) -> String {
    let text = std::fs::read_to_string(model_file("simplest_walker")).unwrap();
    assert!(text.contains(find), "{find:?} is in the model file");
    let src = text.replacen(find, with, 1);
    match walker_derive::model::parse_model("simplest_walker.toml", &src) {
        Err(e) => e.to_string(),
        Ok(m) => match walker_derive::derive_equations(&m) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{with:?} was accepted"),
        },
    }
}

/// A hip damper on the massless swing leg: its torque is of order beta^0 where the swing leg's
/// inertia is of order beta, so the leading-order swing row has no acceleration in it.
#[test]
fn a_limit_that_leaves_a_massless_coordinate_is_a_located_error() {
    let damper = "[[damper]]\nname = \"hip\"\ncoefficient = \"0.1\"\nbetween = [\"leg1\", \"leg2\"]\n\n[[contact]]";
    let e = derive_error("[[contact]]", damper);
    assert!(
        e.contains("limit beta -> 0 leaves a singular mass matrix"),
        "{e}"
    );
    assert!(
        e.starts_with("simplest_walker.toml:22:"),
        "located at beta: {e}"
    );
    assert!(e.contains("help:"), "{e}");
}

#[test]
fn a_limit_other_than_zero_or_beside_a_value_is_refused() {
    let e = derive_error("\nlimit = 0\n", "\nlimit = 1\n");
    assert!(e.contains("only the limit 0 is supported"), "{e}");
    assert!(
        e.starts_with("simplest_walker.toml:23:9:"),
        "located at the limit: {e}"
    );
    let e = derive_error("\nlimit = 0\n", "\nlimit = 0\nvalue = 0.1\n");
    assert!(e.contains("has `limit` beside `value` or `expr`"), "{e}");
    let e = derive_error("slope = \"gamma\"", "slope = \"gamma + beta\"");
    assert!(
        e.contains("depends on `beta` inside a sine, cosine or square root"),
        "{e}"
    );
    // A spring of stiffness 1/beta dominates both rows (order beta^-1), where no inertia is: the
    // stiff limit would be a constraint, which this does not derive.
    let spring = "[[spring]]\nname = \"s\"\nstiffness = \"1/beta\"\nrest_length = \"l\"\nbetween = [\"leg1.com\", \"leg2.com\"]\n\n[[contact]]";
    let e = derive_error("[[contact]]", spring);
    assert!(e.starts_with("simplest_walker.toml:22:9:"), "{e}");
    assert!(
        e.contains("orders [-1, -1]") && e.contains("singular mass matrix"),
        "{e}"
    );
}

/// The command on the limit model: `derive --format json` names the limit and has no beta or m
/// among the parameters; `simulate` walks (the energy checks of the hybrid simulator, K+ <= K- at
/// each impact with the limit's K, do not misfire), each impact keeping eps = cos^2(2 alpha) of
/// the kinetic energy; `cycle` finds the stable gait.
#[test]
fn the_walker_command_runs_the_limit_model() {
    use walker_tests::cli::{json, walker};
    let d = json(&walker(&["derive", "simplest_walker", "--format", "json"]).unwrap());
    assert_eq!(d["limit"]["parameter"], "beta");
    assert_eq!(d["limit"]["row_orders"], serde_json::json!([0, 1]));
    let params = d["parameters"].as_object().unwrap();
    assert!(!params.contains_key("beta") && !params.contains_key("m"));
    let s = json(&walker(&["simulate", "simplest_walker", "--steps", "10", "--json"]).unwrap());
    assert_eq!(s["outcome"]["kind"], "walking", "{s}");
    for st in s["steps"].as_array().unwrap() {
        let (eps, alpha) = (
            st["eps"].as_f64().unwrap(),
            st["descriptors"]["alpha"].as_f64().unwrap(),
        );
        assert_close(
            eps,
            (2.0 * alpha).cos().powi(2),
            1e-12,
            "eps = cos^2(2 alpha)",
        );
    }
    assert_eq!(s["steps"].as_array().unwrap().len(), 10);
    let c = json(&walker(&["cycle", "simplest_walker", "--json"]).unwrap());
    assert_eq!(c["stable"], true);
    let th = -c["section"]["theta1"].as_f64().unwrap();
    assert!(
        (th - 0.20031090049483).abs() < 1e-9,
        "default tolerances: {th}"
    );
}

/// The period-one gait's flip multiplier reaches -1 (period doubling) at the slope Garcia et al.
/// give as the end of stable period-one walking, 0.0151 (../shared/references.md), to the half
/// unit of its last digit. The stable gait is followed from the model file's gamma = 0.009 (each
/// cycle the guess of the next), then the crossing is bisected to 1e-6 rad.
#[test]
fn period_doubling_begins_at_garcias_slope() {
    let at = |gamma: f64, guess: &[f64]| -> CycleResult {
        let p = sw::Params {
            gamma,
            ..sw::Params::default()
        };
        let c = gait(&p, guess);
        assert!(
            -c.section[0] > 0.2,
            "the long-period gait at gamma = {gamma}"
        );
        c
    };
    let flip = |c: &CycleResult| {
        c.multipliers
            .iter()
            .map(|m| m.0)
            .fold(f64::INFINITY, f64::min)
    };
    let mut guess = sw::Params::default().guess().unwrap().to_vec();
    for gamma in [0.009, 0.011, 0.013, 0.0145] {
        guess = at(gamma, &guess).section.as_ref().to_vec();
    }
    let (mut lo, mut hi) = (0.0145, 0.0155);
    assert!(flip(&at(lo, &guess)) > -1.0 && flip(&at(hi, &guess)) < -1.0);
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        let c = at(mid, &guess);
        if flip(&c) > -1.0 {
            lo = mid;
            guess = c.section.as_ref().to_vec();
        } else {
            hi = mid;
        }
    }
    eprintln!(
        "simplest walker period doubling at gamma = {:.6}",
        0.5 * (lo + hi)
    );
    assert!((0.5 * (lo + hi) - 0.0151).abs() < 5e-5, "at {lo}..{hi}");
}
