//! The compass gait (Goswami, Thuilot & Espiau 1996; models/compass_gait.toml) against an
//! independent implementation: bench/reference/compass_gait.py (its own sympy Lagrangian, checked
//! against Goswami's M, C, G and a Newton-Euler form, SciPy's DOP853 at 1e-12, its own impact
//! solved two ways, multipliers from the variational equations; its output
//! bench/reference/compass_gait.json is read here). Published figures only give the gait to about
//! three digits (0.735 s, 0.271 rad: tests/tests/hybrid.rs); the reference checks every digit the
//! tool prints.

use serde_json::Value;
use walker_tests::assert_close;
use walker_tests::cli::{json, walker};

/// The state components in the reference's order.
const NAMES: [&str; 4] = ["theta1", "theta2", "theta1_dot", "theta2_dot"];

/// `walker cycle compass_gait --json` at the reference's point (3 degrees: the model's own value)
/// against the reference, to just above the differences measured when the reference was written
/// (fixed points 1.5e-10, times and lengths 5e-11, multipliers 2.7e-9: ours are central
/// differences on the map integrated at rtol 1e-12, a hundred times the cycle's, the reference's
/// from the variational equations; 2.1e-8 when the differences were on the map at 1e-10; the
/// stance foot's smallest normal force 1.1e-8 N, at gamma 0.05; 2.9e-9 N at 3 degrees).
fn check(r: &Value, set: Option<f64>) {
    let gamma = r["gamma"].as_f64().unwrap();
    let arg = set.map(|g| format!("gamma={g}"));
    let mut args = vec!["cycle", "compass_gait", "--json"];
    if let Some(a) = &arg {
        args.extend(["--set", a]);
    }
    let v = json(&walker(&args).unwrap());
    let at = |what: &str| format!("{what} at gamma {gamma}");
    let x = walker_tests::reference::numbers(&r["fixed_point"]);
    for (n, b) in NAMES.iter().zip(&x) {
        let a = v["section"][n].as_f64().unwrap();
        assert_close(a, *b, 5e-10, &at(n));
    }
    for (ours, theirs, what) in [
        ("step_period", "period", "step period [s]"),
        ("step_length", "step_length", "step length [m]"),
        ("speed", "speed", "speed [m/s]"),
    ] {
        assert_close(
            v[ours].as_f64().unwrap(),
            r[theirs].as_f64().unwrap(),
            2e-10,
            &at(what),
        );
    }
    assert_close(
        v["descriptors"]["alpha"].as_f64().unwrap(),
        r["alpha"].as_f64().unwrap(),
        2e-10,
        &at("alpha [rad]"),
    );
    walker_tests::reference::assert_multipliers(
        &v["multipliers"],
        &r["multipliers_variational"],
        5e-9,
        &format!("gamma {gamma}"),
    );
    assert_eq!(
        v["stable"].as_bool(),
        r["stable"].as_bool(),
        "{}",
        at("stable")
    );
    let (ours, theirs) = (
        v["min_normal_force"]["value"].as_f64().unwrap(),
        r["min_normal_force"].as_f64().unwrap(),
    );
    assert!(
        (ours - theirs).abs() < 3e-8,
        "{}: {ours} N, the reference's {theirs} N",
        at("smallest normal force")
    );
}

#[test]
fn the_gait_at_3_degrees_matches_the_independent_implementation() {
    let r = walker_tests::reference("compass_gait.json");
    check(&r["cycle_3deg"], None);
    // The reference's own checks passed where it ran: its impact by momenta and by the impulse
    // solve agree, and its equations agree with Goswami's.
    assert!(
        r["cycle_3deg"]["impact"]["momentum_vs_kkt_max_abs"]
            .as_f64()
            .unwrap()
            < 1e-12
    );
    assert!(r["self_checks"]["goswami"].as_f64().unwrap() < 1e-10);
}

#[test]
fn the_gaits_along_the_slope_match_the_independent_implementation() {
    let r = walker_tests::reference("compass_gait.json");
    let points = r["period1_points"].as_object().expect("points");
    assert_eq!(points.len(), 3);
    for p in points.values() {
        check(p, Some(p["gamma"].as_f64().unwrap()));
    }
}
