//! The paper's rigid walker (models/crossed_frames.toml) against an independent implementation:
//! bench/reference/crossed_frames.py (its own sympy Lagrangian of two frames of point masses,
//! checked against the paper's closed form and a Newton-Euler form; SciPy's DOP853 at 1e-12; the
//! heel strike solved by angular momenta and by an impulse solve with the hub free; multipliers
//! from the variational equations; its output bench/reference/crossed_frames.json is read here).
//! The paper's figures are missing (ERRATA.md) and where our gaits contradict its claims (Fig. 7's
//! gait is unstable, docs/reproduction.md) this is the check that the contradiction is not ours:
//! the cycle, its multipliers, the impact's energy ratio and the stance tip's smallest normal
//! force at the default point and at every Fig. 10 and Fig. 11 point the reference computed, and
//! eps over (I, nu) of Fig. 9.

use serde_json::Value;
use walker_tests::assert_close;
use walker_tests::cli::{json, walker, NAMES};

/// The --set arguments of a reference point's parameters (those the figures vary).
fn settings(p: &Value) -> Vec<String> {
    ["eta", "r", "phi"]
        .iter()
        .map(|n| format!("{n}={}", p[n].as_f64().unwrap()))
        .collect()
}

/// One point against the reference, to just above the differences measured when the reference
/// was written (at our default rtol 1e-10): fixed points 3.2e-10 (where our Newton stops at a
/// residual of 1e-10, which the reference's map confirms; the test's 1e-9 is relative above
/// 1), times, angles and speeds 1.9e-10 relative, multipliers 2.4e-8 (phi 0.05), K+/K-
/// 1.8e-11, the normal force 4e-9 N.
fn check(r: &Value) {
    let set = settings(&r["parameters"]);
    let at = |what: &str| format!("{what} at {}", set.join(", "));
    let mut args = vec!["cycle", "crossed_frames", "--json"];
    for s in &set {
        args.extend(["--set", s]);
    }
    let v = json(&walker(&args).unwrap());
    let x = walker_tests::reference::numbers(&r["fixed_point"]);
    for (n, b) in NAMES.iter().zip(&x) {
        assert_close(v["section"][n].as_f64().unwrap(), *b, 1e-9, &at(n));
    }
    for (ours, theirs) in [
        ("step_period", "step_period_s"),
        ("step_length", "step_length_m"),
        ("speed", "speed_m_per_s"),
    ] {
        assert_close(
            v[ours].as_f64().unwrap(),
            r[theirs].as_f64().unwrap(),
            1e-9,
            &at(ours),
        );
    }
    assert_close(
        v["descriptors"]["alpha"].as_f64().unwrap(),
        r["alpha_rad"].as_f64().unwrap(),
        1e-9,
        &at("alpha [rad]"),
    );
    walker_tests::reference::assert_multipliers(
        &v["multipliers"],
        &r["multipliers_variational"],
        1e-7,
        &set.join(", "),
    );
    assert_eq!(
        v["stable"].as_bool(),
        r["stable"].as_bool(),
        "{}",
        at("stable")
    );
    let force = &r["min_normal_force"];
    let (ours, theirs) = (
        v["min_normal_force"]["value"].as_f64().unwrap(),
        force["N"].as_f64().unwrap(),
    );
    assert!(
        (ours - theirs).abs() < 1e-8,
        "{}: {ours} N, the reference's {theirs} N",
        at("smallest normal force")
    );
    assert_close(
        v["min_normal_force"]["t"].as_f64().unwrap(),
        force["t_s"].as_f64().unwrap(),
        1e-9,
        &at("time of the smallest normal force [s]"),
    );
    // The heel strike's K+/K-: one step from our fixed point.
    let init = NAMES
        .iter()
        .map(|n| format!("{n}={}", v["section"][n].as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",");
    let mut args = vec!["simulate", "crossed_frames", "--steps", "1", "--json"];
    for s in &set {
        args.extend(["--set", s]);
    }
    args.extend(["--init", &init]);
    let step = json(&walker(&args).unwrap());
    assert_close(
        step["steps"][0]["eps"].as_f64().unwrap(),
        r["K_plus_over_K_minus"].as_f64().unwrap(),
        1e-10,
        &at("K+/K-"),
    );
}

#[test]
fn the_fig7_gait_matches_the_independent_implementation() {
    let r = walker_tests::reference("crossed_frames.json");
    check(&r["default"]);
    // The reference's own checks where it ran: its Lagrangian against the paper's closed form,
    // its two impact solves against each other.
    let own = &r["self_checks"];
    assert!(
        own["qdd_lagrangian_vs_closed_form_scipy_baseline_max_abs"]
            .as_f64()
            .unwrap()
            < 1e-12
    );
    assert!(
        own["impact_momentum_vs_kkt_rates_max_abs"]
            .as_f64()
            .unwrap()
            < 1e-12
    );
}

#[test]
fn the_fig10_and_fig11_gaits_match_the_independent_implementation() {
    let r = walker_tests::reference("crossed_frames.json");
    let (fig10, fig11) = (
        r["fig10"].as_array().unwrap(),
        r["fig11"].as_array().unwrap(),
    );
    assert_eq!((fig10.len(), fig11.len()), (15, 3));
    for p in fig10.iter().chain(fig11) {
        check(p);
    }
}

/// eps over (I, nu) at alpha 0.366324 (Fig. 9), `walker surface` against the reference's impact
/// map (I = m r^2 with m = 1 kg: r 0, 0.3, 0.5 and 1 give I 0, 0.09, 0.25 and 1 kg m^2).
#[test]
fn fig9_eps_matches_the_independent_implementation() {
    let r = walker_tests::reference("crossed_frames.json");
    let eps = &r["eps"];
    let alpha = eps["alpha"].as_f64().unwrap().to_string();
    let s = json(
        &walker(&[
            "surface",
            "crossed_frames",
            "--alpha",
            &alpha,
            "--from",
            "0",
            "--to",
            "1",
            "--steps",
            "11",
            "--json",
        ])
        .unwrap(),
    );
    let index = |axis: &str, value: f64| {
        s[axis]
            .as_array()
            .unwrap()
            .iter()
            .position(|x| (x.as_f64().unwrap() - value).abs() < 1e-12)
            .unwrap_or_else(|| panic!("{axis} {value} on the surface's grid"))
    };
    let rows = eps["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 12);
    for row in rows {
        let (i, nu) = (row["I"].as_f64().unwrap(), row["nu"].as_f64().unwrap());
        let ours = s["epsilon"][index("nu", nu)][index("values", i.sqrt())]
            .as_f64()
            .unwrap();
        assert_close(
            ours,
            row["eps"].as_f64().unwrap(),
            1e-14,
            &format!("eps at I {i}, nu {nu}"),
        );
    }
}
