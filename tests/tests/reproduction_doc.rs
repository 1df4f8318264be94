//! docs/reproduction.md is written from a run; this test recomputes its numbers and fails when
//! one no longer matches (a changed model, engine or integrator), so the document cannot go
//! stale silently. Each number is read from the document after a phrase that locates it, and
//! compared to the precision it is printed with (half a unit of its last digit).
//!
//! The numbers that do not depend on a sweep grid are recomputed directly (cycles, multipliers,
//! eps); the sweep figures' end points are recomputed as single cycles at those parameter values.

use walker_generated::{compass_gait as cg, crossed_frames as cf};
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::model::{State, Walker};

const DOC: &str = include_str!("../../docs/reproduction.md");

/// The number printed right after the first occurrence of `marker` (after `from`, if given), and
/// half a unit of its last printed digit.
fn number_after(marker: &str) -> (f64, f64) {
    let at = DOC
        .find(marker)
        .unwrap_or_else(|| panic!("docs/reproduction.md no longer contains {marker:?}"));
    let rest = DOC[at + marker.len()..].trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .unwrap_or(rest.len());
    let text = rest[..end].trim_end_matches('.');
    let v: f64 = text
        .parse()
        .unwrap_or_else(|_| panic!("after {marker:?}: {text:?} is not a number"));
    let decimals = text.split('.').nth(1).map_or(0, str::len);
    (v, 0.5 * 10f64.powi(-(decimals as i32)))
}

fn check(what: &str, marker: &str, computed: f64) {
    let (doc, half_unit) = number_after(marker);
    // Half a unit of the last digit, plus rounding slack for a value printed from a run whose
    // last digits moved by integration error (1e-9).
    assert!(
        (computed - doc).abs() <= half_unit + 1e-9,
        "{what}: docs/reproduction.md says {doc} (after {marker:?}), a fresh run gives {computed}"
    );
}

fn cycle(w: &dyn Walker, guess: &State) -> CycleResult {
    analysis::search_cycle(w, guess, &CycleOptions::default()).expect("a cycle")
}

fn crossed_frames(settings: &[(&str, f64)]) -> (cf::Params, CycleResult) {
    let mut p = cf::Params::default();
    for (n, v) in settings {
        p.set(n, *v).unwrap();
    }
    let g = State::from_slice(cf::DEFAULT.guess().unwrap()).unwrap();
    let c = cycle(&p, &g);
    (p, c)
}

fn sorted_real_multipliers(c: &CycleResult) -> Vec<f64> {
    c.multipliers.iter().map(|m| m.0).collect()
}

#[test]
fn fig7_cycle_and_its_multipliers_are_those_of_the_document() {
    let (_, c) = crossed_frames(&[]);
    check(
        "Fig. 7 alpha",
        "period-1 cycle exists (alpha ",
        c.descriptors[0],
    );
    check("Fig. 7 step period", "alpha 0.36632, T ", c.step_period);
    check("Fig. 7 speed", "T 0.29241 s, v ", c.speed);
    let m = sorted_real_multipliers(&c);
    check("Fig. 7 leading multiplier", "but multipliers ", m[0]);
    check("Fig. 7 second multiplier", "multipliers -1.684, ", m[1]);
    check(
        "Fig. 7 third multiplier",
        "multipliers -1.684, 0.609, ",
        m[2],
    );
    check(
        "Fig. 7 start theta1",
        "Start: the period-1 fixed point (theta1 ",
        c.section[0],
    );
    check(
        "Fig. 7 start theta2",
        "(theta1 -0.36632, theta2 ",
        c.section[1],
    );
    check(
        "Fig. 7 start theta1_dot",
        "theta2 -1.20447, theta1_dot ",
        c.section[2],
    );
    check(
        "Fig. 7 start theta2_dot",
        "theta1_dot 2.28178,\ntheta2_dot ",
        c.section[3],
    );
}

#[test]
fn the_flip_multiplier_table_against_eta_is_that_of_the_document() {
    let row = DOC
        .lines()
        .find(|l| l.starts_with("| flip multiplier |"))
        .expect("the eta table");
    let etas = [0.05, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0];
    let cells: Vec<&str> = row
        .split('|')
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .skip(1)
        .collect();
    assert_eq!(cells.len(), etas.len(), "{row}");
    for (eta, cell) in etas.iter().zip(cells) {
        let (_, c) = crossed_frames(&[("eta", *eta)]);
        let doc: f64 = cell.parse().unwrap();
        let got = sorted_real_multipliers(&c)[0];
        assert!(
            (got - doc).abs() <= 5e-4 + 1e-9,
            "eta {eta}: document {doc}, fresh run {got}"
        );
    }
}

#[test]
fn fig9_eps_at_the_cycle_alpha_is_that_of_the_document() {
    let (_, c) = crossed_frames(&[]);
    check(
        "Fig. 9 alpha",
        "at alpha 0.366324 (the default cycle's): eps = ",
        {
            let mut p = cf::Params::default();
            p.set("r", 0.0).unwrap();
            p.energy_loss(&c.descriptors, 0.5).unwrap()
        },
    );
    check("Fig. 9's alpha", "eps from the generated `energy_loss` (eq. 20, derived from the model, not typed in) at\nalpha = ", c.descriptors[0]);
}

#[test]
fn fig10_and_fig11_end_points_are_those_of_the_document() {
    let at = |r: f64, eta: f64, phi: f64| crossed_frames(&[("eta", eta), ("phi", phi), ("r", r)]).1;
    check(
        "Fig. 10 eta 0.1 period at r 0.05",
        "**falls** with r overall: eta 0.1 ",
        at(0.05, 0.1, 0.3).step_period,
    );
    check(
        "Fig. 10 eta 0.1 period at r 1.0",
        "eta 0.1 0.3336 s (r 0.05) -> ",
        at(1.0, 0.1, 0.3).step_period,
    );
    check(
        "Fig. 10 eta 0.1 speed at r 0.05",
        "**increases** monotonically: eta 0.1 ",
        at(0.05, 0.1, 0.3).speed,
    );
    check(
        "Fig. 10 eta 0.1 speed at r 1.0",
        "eta 0.1 2.289 -> ",
        at(1.0, 0.1, 0.3).speed,
    );
    check(
        "Fig. 10 eta 0.1 alpha at r 0.05",
        "falls then rises: eta 0.1 ",
        at(0.05, 0.1, 0.3).descriptors[0],
    );
    check(
        "Fig. 11 eta 0.2 period at phi 0.05",
        "monotonically decreasing for all eta: eta 0.2 ",
        at(0.3, 0.2, 0.05).step_period,
    );
    check(
        "Fig. 11 eta 0.2 period at phi 0.5",
        "eta 0.2 1.0402 s (phi 0.05) -> ",
        at(0.3, 0.2, 0.5).step_period,
    );
    check(
        "Fig. 11 eta 0.2 speed at phi 0.5",
        "eta 0.2 0.639 -> ",
        at(0.3, 0.2, 0.5).speed,
    );
}

#[test]
fn the_compass_gait_numbers_are_those_of_the_document() {
    let p = cg::Params::default();
    let opts = CycleOptions::default();
    let start = analysis::posture_start(&p, &opts.sim).expect("a walking start");
    let c = analysis::find_cycle(&p, &start, &opts).expect("a cycle");
    check(
        "compass gait step period",
        "At 3 degrees (Goswami, Thuilot & Espiau\n1996, read off their figures): step period ",
        c.step_period,
    );
    check(
        "compass gait alpha",
        "s against about 0.735 s, alpha ",
        c.descriptors[0],
    );
}

#[test]
fn the_atlas_verdict_s_smallest_multipliers_are_those_of_the_document() {
    let largest = |c: &CycleResult| {
        c.multipliers
            .iter()
            .map(|(re, im)| re.hypot(*im))
            .fold(0.0, f64::max)
    };
    let (_, c) = crossed_frames(&[("r", 0.01), ("eta", 3.0)]);
    check(
        "smallest |multiplier| at r 0.01, eta 3",
        "--set r=0.01 --set eta=3` gives the largest |multiplier| ",
        largest(&c),
    );
    let (_, c) = crossed_frames(&[("r", 0.01)]);
    check(
        "smallest |multiplier| at r 0.01, eta 0.2",
        "model's eta 0.2 N m s/rad it is ",
        largest(&c),
    );
}

/// The compass gait's located flips, from the bifurcation command the document names (the
/// brute-force diagram is cut to one step: the branches do not depend on it).
#[test]
fn the_compass_gait_flips_are_those_of_the_document() {
    let out = walker_tests::cli::walker(&[
        "bifurcation",
        "compass_gait",
        "--param",
        "gamma=0.070:0.095:101",
        "--transient",
        "0",
        "--keep",
        "1",
        "--json",
        "--quiet",
    ])
    .unwrap();
    let v = walker_tests::cli::json(&out);
    let first = |key: &str| v[key][0]["value"].as_f64().unwrap_or(f64::NAN);
    check(
        "period-1 flip",
        "through a flip located at gamma = ",
        first("flips"),
    );
    check(
        "period-2 flip",
        "finds its flip (period 4) at",
        first("period2_flips"),
    );
    check("period-4 flip", "flip (period 8) at", first("period4"));
}

/// The Fig. 7 gait's stance normal force: its smallest value and where a unilateral contact
/// lifts off.
#[test]
fn the_fig7_gait_s_normal_force_is_that_of_the_document() {
    use walker_sim::hybrid::{step, Options, StepOutcome};
    let (p, c) = crossed_frames(&[]);
    let f = analysis::min_normal_force(&p, &c.section, 1, &Options::default()).unwrap();
    check(
        "Fig. 7 smallest normal force",
        "s stance and reaches\n  ",
        f.value,
    );
    let unilateral = Options {
        unilateral: true,
        ..Options::default()
    };
    let StepOutcome::GroundPulls { t, .. } = step(&p, &c.section, &unilateral) else {
        panic!("the Fig. 7 gait lifts off");
    };
    check("Fig. 7 lift-off time", "falls through 0 at t = ", t);
}

/// The other models' smallest normal forces, from `walker cycle --json`.
#[test]
fn the_other_models_normal_forces_are_those_of_the_document() {
    for (model, marker) in [
        ("compass_gait", "3 degrees keeps at least "),
        ("rimless_wheel", "weight 196.2 N), the rimless wheel "),
        ("simplest_walker", " N, the simplest walker "),
    ] {
        let out = walker_tests::cli::walker(&["cycle", model, "--json"]).unwrap();
        let v = walker_tests::cli::json(&out);
        let f = v["min_normal_force"]["value"].as_f64().unwrap();
        check(&format!("{model} smallest normal force"), marker, f);
    }
}

/// The simplest walker's basin slice, from the command the document names.
#[test]
fn the_simplest_walker_s_basin_is_that_of_the_document() {
    let out = walker_tests::cli::walker(&[
        "basin",
        "simplest_walker",
        "--vary",
        "theta1_dot=0.1:0.3:40",
        "--vary",
        "theta2_dot=0:0.4:40",
        "--json",
        "--quiet",
    ])
    .unwrap();
    let v = walker_tests::cli::json(&out);
    check(
        "simplest walker basin",
        "50 steps at most) has ",
        v["counts"]["reached"].as_f64().unwrap(),
    );
}

/// The kneed walker's gait, from `walker cycle kneed_walker --json`.
#[test]
fn the_kneed_walkers_gait_is_that_of_the_document() {
    let v = walker_tests::cli::json(
        &walker_tests::cli::walker(&["cycle", "kneed_walker", "--json"]).unwrap(),
    );
    let f = |p: &[&str]| p.iter().fold(&v, |v, k| &v[*k]).as_f64().unwrap();
    check(
        "kneed theta1",
        "kneed walker section theta1 = ",
        f(&["section", "theta1"]),
    );
    check(
        "kneed theta2",
        "rad, theta2 = theta3 = ",
        f(&["section", "theta2"]),
    );
    check(
        "kneed stance rate",
        "kneed walker stance rate ",
        f(&["section", "theta1_dot"]),
    );
    check(
        "kneed swing rate",
        "rad/s, swing rates ",
        f(&["section", "theta2_dot"]),
    );
    check(
        "kneed period",
        "kneed walker step period ",
        f(&["step_period"]),
    );
    check(
        "kneed knee strike",
        "kneed walker knee strike at ",
        v["phases"][0]["duration"].as_f64().unwrap(),
    );
    let mu = &v["multipliers"][0];
    check(
        "kneed multiplier re",
        "kneed walker multipliers ",
        mu["re"].as_f64().unwrap(),
    );
    check(
        "kneed multiplier im",
        "0.352574 +- ",
        mu["im"].as_f64().unwrap().abs(),
    );
    check(
        "kneed real multiplier",
        "(modulus 0.655) and real ",
        v["multipliers"][2]["re"].as_f64().unwrap(),
    );
    check(
        "kneed normal force",
        "kneed walker normal force ",
        f(&["min_normal_force", "value"]),
    );
}

/// The telescopic crossed frames' numbers that the study's conclusions rest on: the first
/// touchdown's energy ratio and double support from the rigid gait's start, the rigid limit's
/// alpha at k = 1e6 N/m and the least unstable damped gait.
#[test]
fn the_telescopic_walker_s_numbers_are_those_of_the_document() {
    use walker_sim::hybrid::{self, Options};
    use walker_tests::telescopic::{damped_cycle, start_from_rigid, walker};
    let w = walker(0.2, 10000.0, 0.0);
    let run = hybrid::simulate(&w, &start_from_rigid(&w), 1, &Options::default(), false);
    let step = &run.steps[0];
    check("first touchdown K+/K-", "(K+/K- = ", step.eps);
    let double = step
        .phases
        .iter()
        .find(|p| p.phase == 0)
        .expect("double support");
    check("first double support [s]", "6 ms: ", double.duration());
    let c = damped_cycle(0.2, 1e6);
    check(
        "rigid limit alpha at 1e6 N/m",
        "alpha 0.38421, 0.37316,",
        c.descriptors[0],
    );
    let c = damped_cycle(0.25, 1000.0);
    let largest = c
        .multipliers
        .iter()
        .map(|(re, im)| re.hypot(*im))
        .fold(0.0, f64::max);
    check(
        "least unstable damped gait",
        "Their largest multiplier modulus lies between ",
        largest,
    );
}

/// The pinned walker on a ground that only pushes (models/crossed_frames_flight.toml): its
/// gait at phi 0.2, the rigid gait's feasibility edge, the lift-off at phi 0.3 that would slip,
/// a fast start's flight and the bounding gait.
#[test]
fn the_flight_walker_s_numbers_are_those_of_the_document() {
    use walker_generated::crossed_frames_flight as fl;
    use walker_sim::hybrid::{step, Options, StepOutcome};
    let at = |phi: f64| {
        let mut w = fl::Params::default();
        w.set("phi", phi).unwrap();
        w
    };
    // The rigid walker's [theta1, theta2, theta1', theta2'] with the tip at the origin.
    let lift = |w: &fl::Params, s: [f64; 4]| {
        let (t1, w1, l) = (s[0], s[2], w.l);
        let x = [l * t1.sin(), l * t1.cos(), t1, s[1]];
        let v = [l * w1 * t1.cos(), -l * w1 * t1.sin(), w1, s[3]];
        walker_tests::state(&[x[0], x[1], x[2], x[3], v[0], v[1], v[2], v[3]])
    };
    let w = at(0.2);
    let g = walker_tests::state(w.guess().unwrap());
    let c = analysis::find_cycle(&w, &g, &CycleOptions::default()).unwrap();
    check(
        "phi 0.2 step period",
        "At phi 0.2: step period ",
        c.step_period,
    );
    let f = analysis::min_normal_force(&w, &c.section, 1, &Options::for_walker(&w)).unwrap();
    check(
        "phi 0.2 normal force",
        "0.365292705 s, smallest normal force ",
        f.value,
    );
    let pins = analysis::ground_forces(&w, &c.section, 1, &Options::for_walker(&w))
        .unwrap()
        .pins;
    check(
        "phi 0.2 friction ratio",
        "the largest friction ratio |F_t/F_n| the tip needs is ",
        pins[0].max_friction_ratio.value,
    );
    // The rigid gait's normal force at the feasibility edge.
    let (edge, ce) = crossed_frames(&[("phi", 0.2605)]);
    let fe = analysis::min_normal_force(&edge, &ce.section, 1, &Options::default()).unwrap();
    check(
        "edge normal force",
        "normal force up to phi = 0.26050 rad\n  (",
        fe.value,
    );
    // Phi 0.3: the lift-off that would slip, from the rigid gait's section.
    let (_, c3) = crossed_frames(&[]);
    let s = c3.section;
    let w3 = at(0.3);
    let StepOutcome::LiftOffSlips { t, tangential, .. } = step(
        &w3,
        &lift(&w3, [s[0], s[1], s[2], s[3]]),
        &Options::for_walker(&w3),
    ) else {
        panic!("the lift-off at phi 0.3 slips");
    };
    check("lift-off time", "force reaches 0 at t = ", t);
    check("tangential force", "tangential force of ", tangential);
    // The fast start's lift-off and heel strike from flight.
    let fast = lift(&w3, [-0.37, -1.2, 3.0, 3.9]);
    let StepOutcome::Strike { t, phases, .. } = step(&w3, &fast, &Options::for_walker(&w3)) else {
        panic!("the fast start flies to a heel strike");
    };
    let first = phases.spans().next().unwrap();
    check("fast lift-off", "the tip lifts off at\n  ", first.end);
    check("fast strike", "heel strike from\n  flight at ", t);
    let mut last = None;
    walker_sim::hybrid::step_observed_phases(
        &w3,
        &fast,
        &Options::for_walker(&w3),
        &mut |p, _, y| {
            if p == 0 {
                last = Some(*y);
            }
        },
    );
    let mut pin = [[0.0; 2]; 8];
    w3.pin_forces(0, last.unwrap().as_ref(), &mut pin);
    check(
        "fast lift-off tangential force",
        "the tip still carries a tangential force of\n  ",
        pin[0][0],
    );
    // The rigid gait just past the edge.
    let (edge2, ce2) = crossed_frames(&[("phi", 0.2606)]);
    let fe2 = analysis::min_normal_force(&edge2, &ce2.section, 1, &Options::default()).unwrap();
    check("past the edge normal force", "N at 0.2605, ", fe2.value);
    // The cycle search at phi 0.265, as the document quotes it.
    let e = walker_tests::cli::walker(&["cycle", "crossed_frames_flight", "--set", "phi=0.265"])
        .unwrap_err()
        .to_string();
    for quoted in ["lift off at t = 0.315455 s", "tangential force -0.579490 N"] {
        assert!(DOC.contains(quoted), "the document quotes {quoted:?}");
    }
    assert!(
        e.contains("at t = 0.315455 s") && e.contains("-0.579490 N"),
        "{e}"
    );
    // The bounding gait.
    let b = analysis::find_cycle(
        &w3,
        &lift(&w3, [-0.37, -1.2, 3.5, 4.55]),
        &CycleOptions::default(),
    )
    .unwrap();
    check("bounding period", "At phi 0.3: step period ", b.step_period);
    check("bounding length", "0.2225568 s (the flight time, checked against a\n  bisection of the closed-form flight), step length ", b.step_length);
    check("bounding speed", "0.8221168 m, speed ", b.speed);
    let m: Vec<f64> = b.multipliers.iter().map(|m| m.0).collect();
    check(
        "bounding multiplier 1",
        "speed 3.693964 m/s, multipliers\n  ",
        m[0],
    );
    check("bounding multiplier 2", "multipliers\n  1.342190, ", m[1]);
    check("bounding multiplier 3", "1.342190, -1.123537, ", m[2]);
    check("bounding multiplier 4", "-1.123537, 0.263932, ", m[3]);
}
