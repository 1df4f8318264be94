//! The `walker` command line: bad input is a clear, typed error, never a panic; outputs have the
//! documented shape.

use walker_sim::cli::{run, CliError};

fn walker(args: &[&str]) -> Result<String, CliError> {
    run(
        walker_generated::MODELS,
        std::iter::once("walker").chain(args.iter().copied()),
    )
}

#[test]
fn unknown_model_lists_the_known_ones() {
    let e = walker(&["derive", "no_such_walker"]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("unknown model `no_such_walker`"), "{msg}");
    assert!(msg.contains("crossed_frames"), "{msg}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn unknown_parameter_is_named() {
    let e = walker(&["cycle", "crossed_frames", "--set", "etaa=0.1"]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("etaa"), "{msg}");
    assert!(msg.contains("eta"), "{msg}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn derived_parameter_cannot_be_set() {
    let e = walker(&["simulate", "crossed_frames", "--set", "I=0.1"]).unwrap_err();
    assert!(e.to_string().contains("derived"), "{e}");
}

#[test]
fn bad_number_is_an_error() {
    let e = walker(&["cycle", "crossed_frames", "--set", "eta=fast"]).unwrap_err();
    assert!(e.to_string().contains("fast"), "{e}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn bad_flag_value_is_a_usage_error() {
    let e = walker(&["derive", "crossed_frames", "--format", "pdf"]).unwrap_err();
    assert!(matches!(e, CliError::Usage(_)), "{e:?}");
}

#[test]
fn derive_json_has_the_documented_keys() {
    let out = walker(&["derive", "crossed_frames", "--format", "json"]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "model",
        "parameters",
        "coordinates",
        "mass_matrix",
        "gravity",
        "input",
        "energy",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["model"], "crossed_frames");
    assert_eq!(v["parameters"]["eta"]["unit"], "N m s/rad");
    assert_eq!(v["parameters"]["eta"]["value"], 0.2);
    assert_eq!(v["mass_matrix"][0][0], "I + 2*l^2*m");
    assert!(v["energy"]["kinetic"]
        .as_str()
        .unwrap()
        .contains("theta1_dot"));
    let imp = &v["impacts"][0];
    assert_eq!(imp["xi"][0][1], "I/(I + 2*l^2*m)");
    assert_eq!(
        imp["epsilon"]["denominator"],
        "(I + 2*l^2*m)*(I + I*nu^2 + 2*l^2*m)"
    );
    assert_eq!(imp["extended_mass_matrix"].as_array().unwrap().len(), 6);
    assert_eq!(imp["constraint_jacobian"].as_array().unwrap().len(), 4);
}

#[test]
fn cycle_json_has_the_documented_keys() {
    let out = walker(&["cycle", "crossed_frames", "--json"]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "period",
        "section",
        "step_period",
        "step_length",
        "speed",
        "descriptors",
        "multipliers",
        "stable",
        "residual",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["section"].get("theta1_dot").is_some());
    assert!(v["descriptors"].get("alpha").is_some());
    assert!(v["multipliers"][0].get("re").is_some());
    assert!(v["residual"].as_f64().unwrap() < 1e-10);
}

#[test]
fn a_fall_is_a_result_not_a_panic() {
    // A push far too weak to pass mid-stance: the walker falls back.
    let out = walker(&[
        "simulate",
        "crossed_frames",
        "--init",
        "theta1=-0.36,theta2=-1.2,theta1_dot=0.1,theta2_dot=0.1",
    ]);
    let text = match out {
        Ok(s) => s,
        Err(e) => e.to_string(),
    };
    assert!(text.contains("fell backward"), "{text}");
}

#[test]
fn surface_works_for_any_model_with_an_energy_loss() {
    let out = walker(&[
        "surface",
        "compass_gait",
        "--param",
        "mh",
        "--from",
        "1",
        "--to",
        "20",
        "--quick",
        "--json",
    ])
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let eps: Vec<f64> = v["epsilon"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    assert_eq!(eps.len(), 121);
    assert!(eps.iter().all(|e| (0.0..=1.0).contains(e)), "{eps:?}");
}

#[test]
fn surface_of_a_model_without_energy_loss_is_refused() {
    let e = walker(&["surface", "rimless_wheel"]).unwrap_err();
    assert!(e.to_string().contains("no energy-loss coefficient"), "{e}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn absurd_step_counts_are_errors_not_aborts() {
    let e = walker(&[
        "sweep",
        "crossed_frames",
        "--param",
        "r",
        "--from",
        "0.1",
        "--to",
        "0.2",
        "--steps",
        "18446744073709551615",
    ])
    .unwrap_err();
    assert!(e.to_string().contains("grid points"), "{e}");
    let e = walker(&[
        "surface",
        "crossed_frames",
        "--steps",
        "18446744073709551615",
        "--json",
    ])
    .unwrap_err();
    assert!(e.to_string().contains("grid points"), "{e}");
    // A huge step limit is a limit, not an allocation: the walker falls long before.
    let out = walker(&["simulate", "crossed_frames", "--steps", "100000000000"]).unwrap();
    assert!(out.contains("outcome"), "{out}");
}

#[test]
fn a_missing_model_file_is_named_as_such() {
    let e = walker(&["derive", "/nonexistent/walker.toml"]).unwrap_err();
    assert!(e.to_string().contains("no such model file"), "{e}");
}

/// `--set r=1e155` made the Poincare map's Jacobian NaN, and nalgebra's SVD of it never
/// returned: the cycle search now stops with a typed error.
#[test]
fn a_non_finite_jacobian_is_an_error_not_a_hang() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(
            walker(&["cycle", "crossed_frames", "--set", "r=1e155"]).map_err(|e| e.to_string()),
        );
    });
    let out = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("walker cycle returns");
    assert!(out.is_err(), "no cycle at r = 1e155: {out:?}");
}

/// A value outside the model file's `range` is refused, with the unit, for `--set` and for
/// either end of a sweep grid (`--set phi=1.6` walked, `eta=-1` found a cycle, `m=-1` walked).
#[test]
fn values_outside_a_parameter_range_are_refused_with_the_unit() {
    for (set, unit) in [("phi=1.6", "rad"), ("eta=-1", "N m s/rad"), ("m=-1", "kg")] {
        let e = walker(&["cycle", "crossed_frames", "--set", set]).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("outside its range"), "{set}: {msg}");
        assert!(msg.contains(unit), "{set}: {msg}");
        assert_eq!(e.exit_code(), 2, "{set}");
    }
    let dir = std::env::temp_dir().join("walker-range-sweep");
    let e = walker(&[
        "sweep",
        "crossed_frames",
        "--param",
        "phi",
        "--from",
        "0.1",
        "--to",
        "1.6",
        "--steps",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(
        e.to_string().contains("outside its range [0, pi/2) rad"),
        "{e}"
    );
}

/// `--init` is taken as written: empty, repeated or below-ground starts are refused (a start with
/// frame2_tip1 1.7 cm below the ground "walked").
#[test]
fn bad_initial_states_are_refused() {
    let sim = |init: &str| walker(&["simulate", "crossed_frames", "--steps", "1", "--init", init]);
    let e = sim(",,,").unwrap_err().to_string();
    assert!(e.contains("no name=value"), "{e}");
    let e = sim("theta1=-0.3,theta1=-0.2").unwrap_err().to_string();
    assert!(e.contains("given twice"), "{e}");
    let e = sim("theta1=-0.37,theta2=-1.25,theta1_dot=2.3,theta2_dot=3.0")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("frame2_tip1") && e.contains("below the ground"),
        "{e}"
    );
}

/// Parameters that overflow (`r = 1e160` m makes `I = m r^2` infinite) gave a recorded step with
/// a null velocity; the non-finite impact now ends the run as an integrator failure instead.
#[test]
fn a_non_finite_impact_ends_the_run_without_recording_a_step() {
    let out = walker(&[
        "simulate",
        "crossed_frames",
        "--set",
        "r=1e160",
        "--steps",
        "2",
        "--json",
    ])
    .unwrap();
    assert!(
        !out.contains("null"),
        "no non-finite number is printed: {out}"
    );
    assert!(out.contains("integrator_failure"), "{out}");
}

/// energy_before and energy_after measure P from different stance contacts, so their difference
/// is not the impact loss; each step reports the loss itself, K- - K+ > 0 for a plastic impact.
#[test]
fn each_step_reports_its_impact_loss() {
    let out = walker(&["simulate", "crossed_frames", "--steps", "2", "--json"]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let steps = v["steps"].as_array().expect("steps");
    assert!(!steps.is_empty());
    for s in steps {
        let loss = s["impact_loss"].as_f64().expect("impact_loss");
        let eps = s["eps"].as_f64().expect("eps");
        assert!(loss > 0.0 && eps < 1.0, "{s}");
    }
}
