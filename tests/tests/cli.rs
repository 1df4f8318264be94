//! The `walker` command line: bad input is a clear, typed error, never a panic; outputs have the
//! documented shape.

use walker_cli::cli::CliError;
use walker_tests::cli::{cycle_section, json, walker, NAMES};

/// The message of `walker ARGS`, which must fail as a usage error.
#[track_caller]
fn usage_message(args: &[&str]) -> String {
    match walker(args) {
        Err(CliError::Usage(m)) => m,
        other => panic!("{args:?}: {other:?}"),
    }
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
    // The likely name, for a typo or a letter of the wrong case; none for a name far from all.
    assert!(
        msg.contains("unknown parameter `etaa` (did you mean `eta`?)"),
        "{msg}"
    );
    let upper = usage_message(&["cycle", "compass_gait", "--set", "M=3"]);
    assert!(upper.contains("(did you mean `m`?)"), "{upper}");
    // A one-letter name is matched in another case only, not to the first one-letter name.
    let b = usage_message(&["cycle", "compass_gait", "--set", "B=3"]);
    assert!(b.contains("(did you mean `b`?)"), "{b}");
    let x = usage_message(&["cycle", "compass_gait", "--set", "x=3"]);
    assert!(!x.contains("did you mean"), "{x}");
    let far = usage_message(&["cycle", "compass_gait", "--set", "stiffness=3"]);
    assert!(!far.contains("did you mean"), "{far}");
}

/// The simplest walker's beta (and m = beta*M) are taken to 0 in the derivation: setting one
/// said "unknown parameter", as if the model file had none; it now says the limit was taken.
#[test]
fn a_parameter_taken_to_its_limit_says_so() {
    for (flag, says) in [
        (
            "beta=0.1",
            "`beta` is taken to 0 in the derivation (`limit = 0`",
        ),
        ("m=0.1", "`m` depends on `beta`, which is taken to 0"),
    ] {
        let e = usage_message(&["simulate", "simplest_walker", "--set", flag]);
        assert!(e.contains(says), "{e}");
        assert!(!e.contains("unknown"), "{e}");
    }
    let e = walker(&[
        "sweep",
        "simplest_walker",
        "--param",
        "beta",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "3",
    ])
    .unwrap_err();
    assert!(e.to_string().contains("`beta` is taken to 0"), "{e}");
}

/// `--set`, `sweep --param` and `surface --param` list a model's parameters the same way, with
/// a derived one marked (it cannot be set or swept).
#[test]
fn an_unknown_parameter_lists_the_same_parameters_everywhere() {
    let list = "m, l, r, I (derived), eta, phi, g";
    let usage = usage_message;
    for args in [
        &["simulate", "crossed_frames", "--set", "etaa=0.1"][..],
        &[
            "sweep",
            "crossed_frames",
            "--param",
            "etaa",
            "--from",
            "0",
            "--to",
            "1",
            "--steps",
            "3",
        ],
        &[
            "surface",
            "crossed_frames",
            "--param",
            "etaa",
            "--from",
            "0",
            "--to",
            "1",
            "--quick",
        ],
    ] {
        let m = usage(args);
        assert!(m.contains("etaa"), "{m}");
        assert!(m.contains(list), "{args:?}: {m}");
    }
}

/// The compass gait's gait depends on its masses' ratio alone: scaled by 1e-25 it is the same
/// cycle; scaled by 1e-200 (where products of masses underflow, and the run reported a ground
/// that would pull) the values are refused, naming the bound, which both crates share.
#[test]
fn parameters_beyond_the_magnitudes_are_refused_and_scaling_within_them_changes_nothing() {
    assert_eq!(
        walker_sim::model::MAGNITUDES,
        walker_derive::model::MAGNITUDES
    );
    let cycle = |set: &[&str]| {
        let mut a = vec!["cycle", "compass_gait", "--json"];
        a.extend_from_slice(set);
        json(&walker(&a).unwrap())["section"].clone()
    };
    let (at_defaults, scaled) = (
        cycle(&[]),
        cycle(&["--set", "m=5e-25", "--set", "mh=1e-24"]),
    );
    for n in ["theta1", "theta2", "theta1_dot", "theta2_dot"] {
        let (a, b) = (
            at_defaults[n].as_f64().unwrap(),
            scaled[n].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{n}: {a} and {b}");
    }
    for set in ["m=5e-200", "mh=1e40"] {
        let e = walker(&["simulate", "compass_gait", "--set", set]).unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        let m = e.to_string();
        assert!(
            m.contains(
                "outside the magnitudes the equations are computed at (1e-30 to 1e30 kg, or 0)"
            ),
            "{m}"
        );
    }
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
        "steps_per_cycle",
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
    // The k of a period-k cycle has a name that cannot be read as the step period in seconds.
    assert!(v.get("period").is_none());
    assert_eq!(v["steps_per_cycle"].as_u64(), Some(1));
    assert!(v["section"].get("theta1_dot").is_some());
    assert!(v["descriptors"].get("alpha").is_some());
    assert!(v["multipliers"][0].get("re").is_some());
    assert!(v["residual"].as_f64().unwrap() < 1e-10);
    assert_eq!(v["found"], "model_guess");
}

/// `walker cycle` says how it found the cycle. With parameters set it found its cycle from the
/// model file's guess, made for the file's values, and may reach another gait than a sweep
/// continued from them (a reviewer's compass gait with a leg inertia: `cycle --set J=0.4` found
/// a gait of multiplier 4.5, `sweep` one of -1.35, both real): it says so.
#[test]
fn cycle_says_how_it_found_the_cycle() {
    let plain = walker(&["cycle", "crossed_frames"]).unwrap();
    assert!(
        plain.contains("found by Newton from the model file's [cycle] guess\n"),
        "{plain}"
    );
    let set = walker(&["cycle", "crossed_frames", "--set", "eta=0.25"]).unwrap();
    assert!(
        set.contains(
            "found by Newton from the model file's [cycle] guess; the guess is for the \
             model file's own parameter values"
        ),
        "{set}"
    );
    let given = walker(&[
        "cycle",
        "crossed_frames",
        "--json",
        "--guess",
        "theta1=-0.37,theta2=-1.2,theta1_dot=2.3,theta2_dot=3",
    ])
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&given).unwrap();
    assert_eq!(v["found"], "guess");
    let searched = walker(&["cycle", "compass_gait", "--json"]).unwrap();
    let v: serde_json::Value = serde_json::from_str(&searched).unwrap();
    assert_eq!(v["found"], "posture_search");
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

/// The paper's Fig. 7 gait is unstable: from the model's guess the walk ends when the swing
/// spoke meets the ground behind the stance tip. That is said as a scuff (it read "contact
/// `frame2_tip0` reached the ground", like a heel strike), and `--json` carries `scuff`.
#[test]
fn a_scuff_is_said_to_be_one() {
    let text = walker(&["simulate", "crossed_frames", "--steps", "20"]).unwrap();
    let last = text.lines().last().unwrap();
    assert!(
        last.starts_with("outcome: contact `frame2_tip0` struck the ground at or behind the stance contact in step ")
            && last.ends_with("(a scuff)"),
        "{last}"
    );
    let v = json(&walker(&["simulate", "crossed_frames", "--steps", "20", "--json"]).unwrap());
    let o = &v["outcome"];
    assert_eq!(o["kind"], "contact_violation", "{o}");
    assert_eq!(o["scuff"], true, "{o}");
    assert_eq!(o["contact"], "frame2_tip0", "{o}");
    // The step it ends in is the one after the last completed step.
    assert_eq!(o["step"], v["steps"].as_array().unwrap().len(), "{o}");
}

/// A period-2 cycle's `step_period` and `step_length` are its two steps' totals: the text says
/// "cycle period", with the mean per step, where it said "step period" of the totals.
#[test]
fn a_period_2_cycle_gives_its_period_and_length_as_the_cycle_s() {
    let args = [
        "cycle",
        "compass_gait",
        "--set",
        "gamma=0.08",
        "--period",
        "2",
    ];
    let text = walker(&args).unwrap();
    let v = json(&walker(&[&args[..], &["--json"]].concat()).unwrap());
    let (t, l) = (
        v["step_period"].as_f64().unwrap(),
        v["step_length"].as_f64().unwrap(),
    );
    assert!(!text.contains("step period"), "{text}");
    let line = format!(
        "cycle period {t:.9} s and length {l:.9} m over its 2 steps (per step on average {:.9} s and {:.9} m)",
        t / 2.0,
        l / 2.0
    );
    assert!(text.contains(&line), "{line}\n{text}");
    // The totals: the two steps simulated from the section take that long and go that far.
    let section = v["section"].as_object().unwrap();
    let init: Vec<String> = section.iter().map(|(k, x)| format!("{k}={x}")).collect();
    let sim = json(
        &walker(&[
            "simulate",
            "compass_gait",
            "--set",
            "gamma=0.08",
            "--steps",
            "2",
            "--json",
            "--init",
            &init.join(","),
        ])
        .unwrap(),
    );
    let steps = sim["steps"].as_array().unwrap();
    let sum = |key: &str| steps.iter().map(|s| s[key].as_f64().unwrap()).sum::<f64>();
    assert!((sum("step_period") - t).abs() < 1e-8, "{t} {steps:?}");
    assert!((sum("length") - l).abs() < 1e-8, "{l} {steps:?}");
}

/// `derive --format latex` typesets every model: the Coriolis terms with the rest, rates and
/// bodies' coordinates as symbols (`\ddot{\theta}_{1}`, `\theta_{\mathrm{leg1}}`; they printed as
/// `\mathrm{theta1}_{ddot}` and `\mathrm{leg1.theta}`), and no empty matrix for a model without
/// dampers.
#[test]
fn derive_latex_has_the_coriolis_terms_and_no_raw_names() {
    for model in ["compass_gait", "crossed_frames", "kneed_walker"] {
        let tex = walker(&["derive", model, "--format", "latex"]).unwrap();
        assert!(tex.contains("\nc = \\begin{bmatrix}"), "{model}: {tex}");
        for raw in [
            "_{ddot}",
            "_{dot}",
            ".theta",
            ".x",
            ".z",
            "\\begin{bmatrix}  ",
        ] {
            assert!(!tex.contains(raw), "{model}: {raw} in {tex}");
        }
    }
    let tex = walker(&["derive", "compass_gait", "--format", "latex"]).unwrap();
    assert!(tex.contains("\\ddot{\\theta}_{1}") && tex.contains("\\theta_{\\mathrm{leg1}}"));
    assert!(tex.contains("% S, u_H: none (the model has no joint dampers)"));
}

/// A guess of zeros given with `--guess` is searched from like any other: it was taken for no
/// guess at all, and the multi-start search ran in its place, unsaid (the compass gait's
/// default cycle came back "after 1 Newton iteration").
#[test]
fn a_guess_of_zeros_is_a_guess() {
    let zeros = "theta1=0,theta2=0,theta1_dot=0,theta2_dot=0";
    match walker(&["cycle", "compass_gait", "--quiet", "--guess", zeros]) {
        Err(CliError::NoResult(m)) => {
            assert!(m.contains("does not complete the cycle"), "{m}")
        }
        other => panic!("{other:?}"),
    }
    // Without a guess in the model file or on the command line, the search still runs.
    walker(&["cycle", "rimless_wheel", "--quiet"]).unwrap();
}

/// On a slope where no start from the impact posture walks, `walker cycle` finds the cycle by
/// continuation from the model file's values; `surface` takes its gait angle from that same
/// cycle (it said "no cycle to take alpha from"), and `simulate` points to it.
#[test]
fn surface_and_simulate_find_or_point_to_the_cycle_cycle_finds() {
    let set = ["--set", "gamma=0.07"];
    let c = json(
        &walker(
            &[
                &["cycle", "compass_gait", "--quiet", "--json"][..],
                &set[..],
            ]
            .concat(),
        )
        .unwrap(),
    );
    let alpha = c["descriptors"]["alpha"].as_f64().unwrap();
    let text = walker(
        &[
            &[
                "surface",
                "compass_gait",
                "--quick",
                "--param",
                "m",
                "--from",
                "1",
                "--to",
                "10",
            ][..],
            &set[..],
        ]
        .concat(),
    )
    .unwrap();
    assert!(
        text.contains(&format!("at alpha = {alpha:.6} rad (of the period-1 cycle")),
        "{alpha} {text}"
    );
    match walker(&[&["simulate", "compass_gait"][..], &set[..]].concat()) {
        Err(CliError::NoResult(m)) => assert!(
            m.contains(
                "`walker cycle compass_gait --set gamma=0.07 --json` also follows the cycle"
            ),
            "{m}"
        ),
        other => panic!("{other:?}"),
    }
}

/// A number that is not 0 as written but reads as 0 (`1e-400`) is refused wherever a number is
/// given: `--set m=1e-400` was refused as "`m` = 0 kg is outside its range", a value nobody
/// typed, and `--set gamma=1e-400` ran on a level slope. An axis named by `--param` is named so
/// in its errors (they said `--set`), and a count too large for a grid is said to be one.
#[test]
fn numbers_that_read_as_zero_or_beyond_range_are_refused_where_given() {
    let tiny = "would be read as 0";
    for args in [
        &["cycle", "compass_gait", "--set", "m=1e-400"][..],
        &["cycle", "compass_gait", "--set", "gamma=1e-400"],
        &["simulate", "compass_gait", "--init", "theta1=1e-999"],
        &[
            "sweep",
            "compass_gait",
            "--param",
            "m",
            "--from",
            "1e-400",
            "--to",
            "2",
            "--steps",
            "3",
        ],
        &[
            "atlas",
            "compass_gait",
            "--param",
            "m=1e-400:2:2",
            "--param",
            "mh=9:10:2",
        ],
        &[
            "bifurcation",
            "compass_gait",
            "--param",
            "gamma=1e-400:0.1:3",
        ],
    ] {
        let e = match walker(args) {
            Err(CliError::Usage(m)) => m,
            other => panic!("{args:?}: {other:?}"),
        };
        assert!(e.contains(tiny) && e.contains("1e-"), "{args:?}: {e}");
    }
    let e = usage_message(&["cycle", "compass_gait", "--set", "m=1e400"]);
    assert!(e.contains("beyond the largest number"), "{e}");
    for cmd in ["atlas", "bifurcation"] {
        let mut args = vec![cmd, "compass_gait", "--param", "foo=1:2:3"];
        if cmd == "atlas" {
            args.extend(["--param", "m=4:5:2"]);
        }
        let e = usage_message(&args);
        assert!(
            e.starts_with("--param foo: unknown parameter `foo`"),
            "{cmd}: {e}"
        );
    }
    let e = usage_message(&[
        "atlas",
        "compass_gait",
        "--param",
        "m=4:5:99999999999999999999",
        "--param",
        "mh=9:10:2",
    ]);
    assert!(e.contains("is more grid points than a sweep takes"), "{e}");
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
    // simulate keeps a record of every step: a walker on a stable gait (the kneed walker)
    // asked for 10^11 steps grew without bound and printed nothing. Above 10^6 it is refused,
    // pointing to `walker batch`; a fall ends a long run early, as before.
    let e = walker(&["simulate", "kneed_walker", "--steps", "100000000000"]).unwrap_err();
    assert!(e.to_string().contains("walker batch"), "{e}");
    let out = walker(&["simulate", "crossed_frames", "--steps", "1000000"]).unwrap();
    assert!(out.contains("outcome"), "{out}");
}

#[test]
fn a_missing_model_file_is_named_as_such() {
    let e = walker(&["derive", "/nonexistent/walker.toml"]).unwrap_err();
    assert!(e.to_string().contains("no such model file"), "{e}");
    // A directory whose name ends in .toml is called one.
    let dir = std::env::temp_dir().join(format!("walker-dir-{}.toml", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let e = walker(&["derive", dir.to_str().unwrap()]).unwrap_err();
    let _ = std::fs::remove_dir(&dir);
    assert!(
        e.to_string().contains("a directory, not a model file"),
        "{e}"
    );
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

/// Starts that no walker can be in are refused before a step, naming what is wrong: a spring
/// leg stretched past its rest length (it would pull the mass into the ground: the run "fell
/// backward"), a loaded telescopic spoke with the hub 0.62 m off its line (drift control made up
/// a trajectory). A start within 0.1 mm of possible (rounded) is taken: the kneed walker's own
/// guess has a foot 2.4e-5 m below the ground, and every --init on top of it was refused.
#[test]
fn impossible_starts_are_refused_with_what_is_wrong() {
    let one_step =
        |model: &str, init: &str| walker(&["simulate", model, "--steps", "1", "--init", init]);
    let e = one_step("spring_mass_walker", "z=1.5")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("stance_leg") && e.contains("0.500000 m past its rest length"),
        "{e}"
    );
    let tel = |init: &str| {
        walker(&[
            "simulate",
            "crossed_frames_telescopic",
            "--set",
            "phi=0.2",
            "--steps",
            "1",
            "--init",
            init,
        ])
    };
    let e = tel("theta1=0.3").unwrap_err().to_string();
    assert!(
        e.contains("spoke `front`") && e.contains("0.617661 m off the line"),
        "{e}"
    );
    // A spoke stretched along its line: the hub 1.5 m from the tip.
    let e = tel("x=0,z=1.5,theta1=0").unwrap_err().to_string();
    assert!(e.contains("stretches spring `front`"), "{e}");
    one_step("kneed_walker", "theta1_dot=1.1014").unwrap();
    // A knee hyperextended past its stop (the knee angle theta3 - theta2 = -0.15 rad).
    let e = one_step("kneed_walker", "theta2=0.6,theta3=0.45")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("0.150000 rad past its stop") && e.contains("knee_strike"),
        "{e}"
    );
    // A basin's cells get the same checks: moving x and z off the damped gait's fixed point
    // takes the hub off the front spoke's line (or a contact below the ground). The gait needs
    // the ground to hold its rear tip at lift-off (`--bilateral`; the model's tips only push).
    let out = walker(&[
        "basin",
        "crossed_frames_telescopic",
        "--bilateral",
        "--set",
        "phi=0.2",
        "--set",
        "c=282.842712474619",
        "--vary",
        "x=-0.40:-0.33:4",
        "--vary",
        "z=0.90:0.95:3",
        "--steps",
        "3",
        "--quiet",
    ])
    .unwrap();
    assert!(out.contains("no_start: 8"), "{out}");
    let e = one_step("spring_mass_walker", "z=1.01")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("0.010000 m past") && e.contains("[cycle] guess"),
        "{e}"
    );
    one_step("spring_mass_walker", "z=1.00001").unwrap();
}

/// Settings that would be silently dropped are errors: a step count of 0, a parameter given
/// twice, a sweep's own parameter fixed with --set, a one-point grid between two values, an
/// angle of 1e300 rad, and a period-2 search that found the period-1 cycle (it was printed as a
/// period-2 cycle, with per-cycle times as the step's).
#[test]
fn settings_that_would_be_dropped_are_errors() {
    let usage = |args: &[&str], want: &str| {
        let e = walker(args).unwrap_err();
        assert!(matches!(e, CliError::Usage(_)), "{args:?}: {e:?}");
        assert!(e.to_string().contains(want), "{args:?}: {e}");
    };
    usage(
        &["simulate", "kneed_walker", "--steps", "0"],
        "--steps must be at least 1",
    );
    usage(
        &[
            "simulate",
            "kneed_walker",
            "--set",
            "gamma=0.01",
            "--set",
            "gamma=0.02",
        ],
        "given twice",
    );
    let sweep = [
        "sweep",
        "kneed_walker",
        "--param",
        "gamma",
        "--from",
        "0.05",
        "--to",
        "0.06",
    ];
    usage(
        &[&sweep[..], &["--steps", "3", "--set", "gamma=0.1"]].concat(),
        "fixes the parameter",
    );
    let surface = [
        "surface",
        "crossed_frames",
        "--param",
        "r",
        "--from",
        "0",
        "--to",
        "0.3",
    ];
    usage(
        &[
            &surface[..],
            &["--set", "r=0.5", "--quick", "--alpha", "0.3"],
        ]
        .concat(),
        "fixes the parameter",
    );
    usage(
        &[
            "bifurcation",
            "compass_gait",
            "--param",
            "gamma=0.01:0.02:3",
            "--set",
            "gamma=0.015",
        ],
        "fixes the parameter",
    );
    usage(
        &[&sweep[..], &["--steps", "1"]].concat(),
        "--steps 1 is the one value",
    );
    usage(
        &[&surface[..], &["--alpha", "1e300", "--quick"]].concat(),
        "between -pi and pi",
    );
    let e = walker(&["cycle", "kneed_walker", "--period", "2"]).unwrap_err();
    assert!(matches!(e, CliError::NoResult(_)), "{e:?}");
    assert!(e.to_string().contains("returned a period-1 cycle"), "{e}");
}

/// Parameters that overflow (`r = 1e160` m makes `I = m r^2` infinite) gave a recorded step with
/// a null velocity, then a run that ended as an integrator failure; such a value is now refused
/// before the run, as outside the magnitudes the equations are computed at. At the bound
/// (r = 1e30 m) every number printed is finite.
#[test]
fn a_parameter_that_would_overflow_is_refused_before_the_run() {
    let run = |r: &str| {
        walker(&[
            "simulate",
            "crossed_frames",
            "--set",
            r,
            "--steps",
            "2",
            "--json",
        ])
    };
    let e = usage_message(&["simulate", "crossed_frames", "--set", "r=1e160"]);
    assert!(e.contains("`r` = 1e160 m is outside the magnitudes"), "{e}");
    let out = run("r=1e30").unwrap();
    assert!(
        !out.contains("null"),
        "no non-finite number is printed: {out}"
    );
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

/// The final state of a 3-step walk from the cycle's section at the given tolerances.
fn simulate_final(extra: &[&str]) -> Vec<f64> {
    let c = cycle_section();
    let init = (0..4)
        .map(|k| format!("{}={}", NAMES[k], c[k]))
        .collect::<Vec<_>>()
        .join(",");
    let mut args = vec![
        "simulate",
        "crossed_frames",
        "--steps",
        "3",
        "--init",
        &init,
        "--json",
    ];
    args.extend_from_slice(extra);
    let v = json(&walker(&args).unwrap());
    assert_eq!(v["outcome"]["kind"], "walking", "{extra:?}");
    let post = &v["steps"][2]["post"];
    NAMES.iter().map(|n| post[n].as_f64().unwrap()).collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Three steps from the cycle at other tolerances differ from the default run by about the
/// tolerance's size: a tighter rtol by the default's own error (rtol 1e-10 scale), a looser one
/// by its own (1e-7 scale). The bounds are 100 times those scales: three steps of local errors,
/// grown by multipliers of size below 2, stay far inside them unless a tolerance is ignored or
/// misapplied.
#[test]
fn rtol_changes_a_walk_by_about_its_size() {
    let default = simulate_final(&[]);
    assert_eq!(
        default,
        simulate_final(&["--rtol", "1e-10", "--atol", "1e-12"]),
        "the defaults are rtol 1e-10, atol 1e-12"
    );
    let tight = max_diff(&default, &simulate_final(&["--rtol", "1e-12"]));
    let loose = max_diff(&default, &simulate_final(&["--rtol", "1e-7"]));
    assert!(
        tight > 0.0,
        "another tolerance takes other integrator steps"
    );
    assert!(tight < 100.0 * 1e-10, "{tight:e}");
    assert!(loose < 100.0 * 1e-7, "{loose:e}");
    assert!(
        loose > tight,
        "looser is further off: {loose:e} vs {tight:e}"
    );
}

#[test]
fn bad_tolerances_are_usage_errors_on_simulate_cycle_and_sweep() {
    let commands: [&[&str]; 3] = [
        &["simulate", "crossed_frames", "--steps", "1"],
        &["cycle", "crossed_frames"],
        &[
            "sweep",
            "crossed_frames",
            "--param",
            "r",
            "--from",
            "0.1",
            "--to",
            "0.2",
            "--steps",
            "2",
            "--quiet",
        ],
    ];
    let common = ["0", "-1", "-0", "nan", "inf", "-inf", "1", "2", "fast", ""];
    for cmd in commands {
        for (flag, below) in [("--rtol", "1e-20"), ("--atol", "-1e-300")] {
            for bad in common.iter().chain([&below]) {
                let mut args = cmd.to_vec();
                args.extend_from_slice(&[flag, *bad]);
                let e = walker(&args).unwrap_err();
                assert!(matches!(e, CliError::Usage(_)), "{args:?}: {e:?}");
                assert!(e.to_string().contains(flag), "{args:?}: {e}");
            }
        }
    }
}

/// A sweep's points are keyed by the tolerances: at another atol the same points file is read,
/// but none of the points computed at the default atol is reused; a rerun at that atol reuses
/// its own.
#[test]
fn a_sweep_at_another_atol_does_not_reuse_points_of_the_default() {
    let dir = walker_tests::TempDir::new("atol-sweep");
    let out = dir.to_str().unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "crossed_frames",
            "--param",
            "eta",
            "--from",
            "0.19",
            "--to",
            "0.2",
            "--steps",
            "2",
            "--out",
            out,
            "--quiet",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&walker(&args).unwrap())
    };
    let default = sweep(&[]);
    let other = sweep(&["--atol", "1e-11"]);
    assert_eq!(other["reused"], 0, "{other}");
    assert_eq!(default["points_file"], other["points_file"]);
    assert_eq!(
        sweep(&[])["reused"],
        2,
        "the default's points are still there"
    );
    assert_eq!(
        sweep(&["--atol", "1e-11"])["reused"],
        2,
        "a rerun reuses its own points"
    );
}

/// The tolerances reach the cycle search and the sweep, not only the parser: a looser rtol moves
/// the fixed point and a sweep point by a small nonzero amount.
#[test]
fn tolerances_reach_cycle_and_sweep() {
    let section = |extra: &[&str]| {
        let mut args = vec!["cycle", "crossed_frames", "--json"];
        args.extend_from_slice(extra);
        let v = json(&walker(&args).unwrap());
        NAMES.map(|n| v["section"][n].as_f64().expect(n))
    };
    let d = max_diff(&section(&[]), &section(&["--rtol", "1e-7"]));
    assert!(d > 0.0 && d < 1e-4, "{d:e}");
    let period = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "crossed_frames",
            "--param",
            "eta",
            "--from",
            "0.2",
            "--to",
            "0.21",
            "--steps",
            "2",
            "--quiet",
            "--json",
        ];
        args.extend_from_slice(extra);
        let v = json(&walker(&args).unwrap());
        v["points"][0]["step_period"]
            .as_f64()
            .expect("a found cycle")
    };
    let d = (period(&[]) - period(&["--rtol", "1e-7"])).abs();
    assert!(d > 0.0 && d < 1e-4, "{d:e}");
}

/// `walker cycle compass_gait --set gamma=G` past the multi-start search's reach (gamma 0.07,
/// 0.0745-0.077: no start walks 30 steps) follows the cycle from the model file's slope: it finds
/// the gait the sweep finds there (alpha 0.306374 rad at gamma 0.0750492, the sweep test's first
/// point), at a residual below the cycle tolerance.
#[test]
fn cycle_with_set_beyond_the_search_is_continued_from_the_model_values() {
    for g in ["0.07", "0.0745", "0.0750492", "0.077"] {
        let out = json(
            &walker(&[
                "cycle",
                "compass_gait",
                "--set",
                &format!("gamma={g}"),
                "--json",
            ])
            .unwrap(),
        );
        assert!(
            out["residual"].as_f64().unwrap() < 1e-10,
            "gamma {g}: {out}"
        );
        // The search from the posture found none here: the cycle is the one continued.
        assert_eq!(out["found"], "continuation", "gamma {g}");
        if g == "0.0750492" {
            let alpha = out["descriptors"]["alpha"].as_f64().unwrap();
            assert!((alpha - 0.306374).abs() < 5e-7, "alpha {alpha}");
        }
    }
}

/// `walker reproduce` ends with its verdict table: a header, then one row per claim, each judged
/// yes, partly or no.
#[test]
fn reproduce_ends_with_its_verdict_table() {
    let dir =
        std::env::temp_dir().join(format!("walker-reproduce-verdicts-{}", std::process::id()));
    let out = walker(&[
        "reproduce",
        "--quick",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ])
    .unwrap();
    let lines: Vec<&str> = out.lines().collect();
    let head = lines
        .iter()
        .position(|l| l.starts_with("figure  agree?  claim"))
        .expect("a verdict table header");
    let rows = &lines[head + 1..];
    assert!(rows.len() >= 10, "{out}");
    for r in rows {
        let agree = r.split_whitespace().nth(1).unwrap_or_default();
        assert!(["yes", "partly", "no"].contains(&agree), "row {r:?}");
        assert!(r.starts_with("fig"), "row {r:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `walker sweep --out` writes the sweep's figure beside its points file.
#[test]
fn sweep_writes_its_figure() {
    let dir = std::env::temp_dir().join(format!("walker-sweep-figure-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let args = [
        "sweep",
        "crossed_frames",
        "--param",
        "r",
        "--from",
        "0.2",
        "--to",
        "0.4",
    ];
    let out = walker(&[&args[..], &["--steps", "2", "--quiet", "--out", d]].concat()).unwrap();
    for ext in ["svg", "png", "csv", "json"] {
        let f = dir.join(format!("crossed_frames_r.{ext}"));
        assert!(f.is_file(), "{} missing:\n{out}", f.display());
        assert!(out.contains(&f.display().to_string()));
    }
    let fig: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("crossed_frames_r.json")).unwrap())
            .unwrap();
    let panels = fig["chart"]["Panels"].as_array().expect("panels");
    // The largest-|multiplier| panel carries the dashed |multiplier| = 1 line.
    let reference = panels
        .iter()
        .flat_map(|p| p["series"].as_array().unwrap())
        .find(|s| s["style"] == "Dashed" && s["y"][0].as_f64() == Some(1.0));
    assert!(reference.is_some(), "no |multiplier| = 1 line");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The ground contact comes from the model file: crossed_frames declares the paper's bilateral
/// pin, so its gait (whose stance normal force falls through 0 late in each stance) walks by
/// default; `--unilateral` lets the ground only push and the same step ends as `ground_pulls`; a
/// model that declares nothing is unilateral. Both flags at once are a usage error.
#[test]
fn the_ground_contact_is_the_model_files_unless_a_flag_overrides_it() {
    let x = cycle_section();
    let init = format!(
        "theta1={},theta2={},theta1_dot={},theta2_dot={}",
        x[0], x[1], x[2], x[3]
    );
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "crossed_frames",
            "--steps",
            "1",
            "--json",
            "--init",
            &init,
        ];
        args.extend_from_slice(extra);
        json(&walker(&args).unwrap())["outcome"]["kind"].clone()
    };
    assert_eq!(run(&[]), "walking");
    assert_eq!(run(&["--bilateral"]), "walking");
    assert_eq!(run(&["--unilateral"]), "ground_pulls");
    let both = ["simulate", "crossed_frames", "--unilateral", "--bilateral"];
    assert!(matches!(walker(&both), Err(CliError::Usage(_))));

    use walker_sim::hybrid::Options;
    use walker_sim::model::Walker;
    let cf = walker_generated::crossed_frames::Params::default();
    let cg = walker_generated::compass_gait::Params::default();
    assert!(cf.bilateral_ground() && !Options::for_walker(&cf).unilateral);
    assert!(!cg.bilateral_ground() && Options::for_walker(&cg).unilateral);
    // `walker cycle` says which it searched with.
    let contact = |args: &[&str]| json(&walker(args).unwrap())["ground_contact"].clone();
    assert_eq!(contact(&["cycle", "crossed_frames", "--json"]), "bilateral");
    assert_eq!(contact(&["cycle", "compass_gait", "--json"]), "unilateral");
    assert_eq!(
        contact(&["cycle", "compass_gait", "--json", "--bilateral"]),
        "bilateral"
    );
}

/// `--out` naming a file is an error naming it, once, and saying what is wrong, for every
/// command that writes a folder (it was the points file inside it with "File exists", or the
/// path twice).
#[test]
fn an_out_folder_that_is_a_file_is_named_once() {
    let file = std::env::temp_dir().join(format!("walker-out-file-{}", std::process::id()));
    std::fs::write(&file, "not a folder").unwrap();
    let f = file.to_str().unwrap();
    let commands: [&[&str]; 4] = [
        &[
            "sweep",
            "compass_gait",
            "--param",
            "gamma",
            "--from",
            "0.02",
            "--to",
            "0.05",
            "--steps",
            "2",
            "--quiet",
            "--out",
            f,
        ],
        &["surface", "crossed_frames", "--quick", "--out", f],
        &["simulate", "compass_gait", "--steps", "1", "--plot", f],
        &[
            "basin",
            "compass_gait",
            "--vary",
            "theta1_dot=0.8:1.4:3",
            "--vary",
            "theta2_dot=0.2:0.5:3",
            "--quiet",
            "--out",
            f,
        ],
    ];
    // And merging an atlas's shards into it.
    let shards = std::env::temp_dir().join(format!("walker-out-shards-{}", std::process::id()));
    let files = walker_tests::grid::run_shards(
        &[
            "atlas",
            "compass_gait",
            "--param",
            "gamma=0.02:0.05:2",
            "--param",
            "mh=8:12:2",
        ],
        &shards,
        2,
    );
    let names: Vec<&str> = files.iter().map(|p| p.to_str().unwrap()).collect();
    let mut merge = vec!["merge", f];
    merge.extend(&names);
    for args in commands.iter().copied().chain([merge.as_slice()]) {
        let e = walker(args).unwrap_err().to_string();
        assert_eq!(
            e,
            format!("{f}: exists and is not a folder (the output goes into a folder)"),
            "{args:?}"
        );
    }
    let _ = std::fs::remove_file(&file);
    let _ = std::fs::remove_dir_all(&shards);
}

/// The model-file errors docs/reliability.md and docs/model-format.md quote, line and column
/// included, are what the tool says for models/crossed_frames.toml edited as they describe (a
/// slope of 2 rad; the first frame's mass 0).
#[test]
fn the_documented_model_errors_are_the_tool_s() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let model = std::fs::read_to_string(format!("{root}/models/crossed_frames.toml")).unwrap();
    let docs = [
        std::fs::read_to_string(format!("{root}/docs/reliability.md")).unwrap(),
        std::fs::read_to_string(format!("{root}/docs/model-format.md")).unwrap(),
    ];
    let dir = std::env::temp_dir().join(format!("walker-doc-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("crossed_frames.toml");
    // The edited model's error, from "crossed_frames.toml:" on (the docs give the path as
    // models/crossed_frames.toml).
    let error_of = |edited: &str| {
        std::fs::write(&file, edited).unwrap();
        let e = walker(&["derive", file.to_str().unwrap()])
            .unwrap_err()
            .to_string();
        let at = e.find("crossed_frames.toml:").expect("a located error");
        e[at..].lines().next().unwrap().to_string()
    };
    // phi's value: the first `value = ` after its name.
    let phi = model.find("name = \"phi\"").unwrap();
    let value = phi + model[phi..].find("value = 0.3").unwrap();
    let slope = format!("{}value = 2{}", &model[..value], &model[value + 11..]);
    let mass = model.replacen("mass = \"m\"", "mass = \"0\"", 1);
    for (what, edited, doc_count) in [("phi = 2", slope, 2), ("mass 0", mass, 1)] {
        let e = error_of(&edited);
        let quoted = format!("models/{e}");
        let found = docs.iter().filter(|d| d.contains(&quoted)).count();
        assert_eq!(found, doc_count, "{what}: the docs should quote `{quoted}`");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A count past what a command takes is a usage error before anything runs (`--keep 2^64 - 1`
/// once wrapped `--transient + --keep` to a small number and gave an empty diagram, which its
/// points file then kept; the others ran for hours or asked for more memory than there is).
#[test]
fn counts_past_their_bounds_are_usage_errors() {
    let diagram = [
        "bifurcation",
        "compass_gait",
        "--param",
        "gamma=0.05:0.06:3",
        "--quiet",
    ];
    let basin = [
        "basin",
        "compass_gait",
        "--vary",
        "theta1_dot=0.6:1.6:3",
        "--vary",
        "theta2_dot=-0.5:1.5:3",
        "--quiet",
    ];
    let cases: [Vec<&str>; 6] = [
        [&diagram[..], &["--keep", "18446744073709551615"]].concat(),
        [
            &diagram[..],
            &["--transient", "18446744073709551584", "--keep", "64"],
        ]
        .concat(),
        vec!["cycle", "compass_gait", "--period", "1001"],
        [&basin[..], &["--steps", "1000001"]].concat(),
        vec!["surface", "crossed_frames", "--steps", "1001"],
        vec![
            "batch",
            "crossed_frames",
            "--starts",
            "/nonexistent.csv",
            "--steps",
            "1000000001",
        ],
    ];
    for args in &cases {
        match walker(args) {
            Err(CliError::Usage(m)) => {
                assert!(
                    m.contains("is more than this command takes"),
                    "{args:?}: {m}"
                )
            }
            other => panic!("{args:?}: {other:?}"),
        }
    }
}

/// A surface whose cells would overflow (r up to 1e80 m: I = m r^2 squared is past f64) is
/// refused before any cell, naming the end of the axis; it had counted the cells without eps,
/// and once the magnitudes were checked it computed those cells at the default r instead,
/// silently. Within the bound every cell has an eps.
#[test]
fn a_surface_refuses_an_axis_end_past_the_magnitudes() {
    let surface = |to: &str| {
        walker(&[
            "surface",
            "crossed_frames",
            "--quick",
            "--param",
            "r",
            "--from",
            "0",
            "--to",
            to,
        ])
    };
    let e = match surface("1e80") {
        Err(CliError::Usage(m)) => m,
        other => panic!("{other:?}"),
    };
    assert!(e.contains("`r` = 1e80 m is outside the magnitudes"), "{e}");
    let out = surface("1e30").unwrap();
    assert!(out.contains("r in [0, 1e30]"), "{out}");
    assert!(!out.contains("no finite eps"), "{out}");
    // r = 1e30 m: the wheel is all spokes, I >> m l^2, and the impact loses nothing.
    assert!(out.contains(", 1.000000]"), "{out}");
}

/// A column a model has no value for (the rimless wheel has no energy-loss ratio nu) reads `-`
/// in walker simulate's table, not NaN (the JSON has null).
#[test]
fn a_value_a_model_lacks_reads_as_a_dash() {
    let out = walker(&["simulate", "rimless_wheel", "--steps", "2"]).unwrap();
    assert!(!out.contains("NaN"), "{out}");
    let row = out.lines().nth(1).unwrap();
    assert_eq!(row.split_whitespace().nth(5), Some("-"), "{out}");
}

/// Usage errors that named the wrong thing, or showed a value unreadably: each now says what
/// was given and what to give.
#[test]
fn usage_errors_name_what_was_given_and_what_to_give() {
    let usage = usage_message;
    // surface's default axis r on a model without it (no --param was given).
    let m = usage(&["surface", "compass_gait", "--quick"]);
    assert!(m.contains("compass_gait has no parameter `r`"), "{m}");
    assert!(m.contains("--param r is the default"), "{m}");
    assert!(
        m.contains("its parameters are m, mh, a, b, g, gamma"),
        "{m}"
    );
    // A negative or fractional count of grid points.
    let atlas = |axis: &str| {
        usage(&[
            "atlas",
            "compass_gait",
            "--param",
            axis,
            "--param",
            "a=0.4:0.5:3",
        ])
    };
    let m = atlas("gamma=0.01:0.02:-3");
    assert!(m.contains("N = -3 must be at least 1"), "{m}");
    let m = atlas("gamma=0.01:0.02:2.5");
    assert!(m.contains("N = `2.5` must be a whole number"), "{m}");
    // One --vary for a basin of two axes.
    let m = usage(&["basin", "compass_gait", "--vary", "theta1=-0.3:-0.2:5"]);
    assert!(m.contains("give exactly 2 --vary"), "{m}");
    // A value of 309 digits, as 1e308; the sweep's end named by its flag.
    let m = usage(&["simulate", "compass_gait", "--set", "gamma=1e308"]);
    assert!(m.contains("`gamma` = 1e308 rad is outside"), "{m}");
    let m = usage(&[
        "sweep",
        "compass_gait",
        "--param",
        "gamma",
        "--from",
        "0",
        "--to",
        "1e308",
        "--steps",
        "3",
    ]);
    assert!(m.starts_with("--to 1e308: `gamma` = 1e308 rad"), "{m}");
    // A model name with a path in it is not looked up in the models folder.
    let m = usage(&["simulate", "../models/compass_gait"]);
    assert!(m.contains("is a path, not a model name"), "{m}");
    assert!(m.contains("`../models/compass_gait.toml`"), "{m}");
}

/// A swing angle a whole turn on is the same posture, but the descriptors read it as given
/// (alpha a half turn off): a start with an angle coordinate more than a half turn from 0 is
/// refused, with the angle within a half turn to give instead (the compiled model carries its
/// coordinates' units, so only angles are checked).
#[test]
fn a_start_with_an_angle_a_turn_off_is_refused_with_the_angle_to_give() {
    let m = usage_message(&["simulate", "compass_gait", "--init", "theta2=6.6"]);
    assert!(m.contains("theta2 = 6.6 rad, more than a half turn"), "{m}");
    assert!(m.contains("(theta2 = 0.316815 rad)"), "{m}");
    // An angle of 1e308 rad was printed with its 309 digits and an angle "within" that its
    // rounding made up; past a million turns no posture is meant.
    let m = usage_message(&["simulate", "compass_gait", "--init", "theta1=1e308"]);
    assert!(
        m.contains("theta1 = 1e308 rad, more than a half turn"),
        "{m}"
    );
    assert!(
        m.contains("give an angle within [-pi, pi]") && !m.contains("(theta1 ="),
        "{m}"
    );
    use walker_sim::model::Walker;
    assert_eq!(
        walker_generated::compass_gait::DEFAULT.coordinate_units(),
        ["rad", "rad"]
    );
    let telescopic = walker_generated::crossed_frames_telescopic::DEFAULT.coordinate_units();
    assert!(
        telescopic.contains(&"m") && telescopic.contains(&"rad"),
        "{telescopic:?}"
    );
    // Within a half turn: a start (it need not walk).
    let out = walker(&[
        "simulate",
        "compass_gait",
        "--init",
        "theta2=3.1",
        "--steps",
        "1",
    ]);
    assert!(out.is_ok(), "{out:?}");
}

/// A model file the tool was not built from is refused, with what to do about it: a copy with
/// an edit elsewhere is to be copied into models/ and rebuilt; the built-in file by its name
/// (and by a path with `..` in it) is the file the code came from, unedited here, and runs.
#[test]
fn an_edited_copy_of_a_model_is_refused_and_the_built_in_file_runs() {
    let dir = walker_tests::TempDir::new("edited-copy");
    let built = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");
    let text = std::fs::read_to_string(built).unwrap();
    let copy = dir.join("crossed_frames.toml");
    std::fs::write(&copy, format!("{text}\n# an edit\n")).unwrap();
    let e = usage_message(&["cycle", copy.to_str().unwrap()]);
    assert!(
        e.contains("differs from the model file `crossed_frames` was compiled from")
            && e.contains("copy the file to models/crossed_frames.toml and rebuild"),
        "{e}"
    );
    // The built-in file, named by a path through `..`: it is what the code came from.
    walker(&["cycle", built, "--quiet"]).unwrap();
}

/// `--set` takes several settings separated by commas, as `--init` does (`--set m=3,mh=4` was
/// refused as one setting whose value `3,mh=4` is no number): the same as repeating it.
#[test]
fn set_takes_comma_separated_settings_like_repeated_ones() {
    let one = walker(&[
        "cycle",
        "crossed_frames",
        "--json",
        "--set",
        "eta=0.25,phi=0.28",
    ])
    .unwrap();
    let two = walker(&[
        "cycle",
        "crossed_frames",
        "--json",
        "--set",
        "eta=0.25",
        "--set",
        "phi=0.28",
    ])
    .unwrap();
    assert_eq!(one, two);
    let e = usage_message(&["cycle", "crossed_frames", "--set", "eta=0.25,eta=0.3"]);
    assert!(e.contains("--set eta is given twice"), "{e}");
}

/// A cycle search that fails from an impossible start says what is wrong with the start, not
/// only how the walker did not walk (a `[cycle] guess` written in degrees got "fell backward").
#[test]
fn a_failed_cycle_search_names_what_is_wrong_with_its_start() {
    let e = walker(&[
        "cycle",
        "crossed_frames",
        "--guess",
        "theta1=-21,theta2=-69",
    ])
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("the start, --guess (on top of the model file's guess), has the angle theta1 = -21 rad, more than a half turn from 0"),
        "{e}"
    );
}

/// A model file without an `[impact]` derives but has no step to simulate: the command says
/// so and points to `walker derive`, rather than telling to copy the file into models/ and
/// rebuild (which gives no walker either).
#[test]
fn a_model_without_an_impact_is_said_to_be_derive_only() {
    let dir = walker_tests::TempDir::new("derive-only");
    let built = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    let text = std::fs::read_to_string(built).unwrap();
    let cut = text[..text.find("[impact]").unwrap()]
        .replace("name = \"compass_gait\"", "name = \"cg_stance\"");
    let file = dir.join("cg_stance.toml");
    std::fs::write(&file, cut).unwrap();
    let path = file.to_str().unwrap();
    let e = usage_message(&["simulate", path]);
    assert!(
        e.contains(&format!(
            "model `cg_stance` declares no [impact], so it has no step to simulate: `walker derive {path}`"
        )),
        "{e}"
    );
    walker(&["derive", file.to_str().unwrap()]).unwrap();
}

/// `walker simulate` whose computation fails prints its record all the same and exits with 1, so
/// that a script sees it; a walker that falls is a result (exit 0). Before, every outcome exited
/// with 0, an integrator failure too.
#[test]
fn simulate_exits_with_1_after_a_failure_of_the_computation_and_0_after_a_fall() {
    // r = 0 leaves the swing frame without inertia: its accelerations are not finite.
    for extra in [&[][..], &["--json"][..]] {
        let args = [
            &["simulate", "crossed_frames", "--set", "r=0", "--steps", "2"][..],
            extra,
        ]
        .concat();
        match walker(&args) {
            Err(e @ CliError::Failed { .. }) => {
                assert_eq!(e.exit_code(), 1);
                assert!(e.to_string().contains("integrator failure"), "{e}");
                let CliError::Failed { output, .. } = e else {
                    unreachable!()
                };
                if extra.is_empty() {
                    assert!(
                        output.contains("outcome: integrator failure in step 0"),
                        "{output}"
                    );
                } else {
                    assert_eq!(
                        json(&output)["outcome"]["kind"],
                        "integrator_failure",
                        "{output}"
                    );
                }
            }
            other => panic!("{args:?}: {other:?}"),
        }
    }
    // Too slow a start rolls back: a fall, printed, and not an error.
    let out = walker(&[
        "simulate",
        "crossed_frames",
        "--init",
        "theta1_dot=0.01",
        "--steps",
        "2",
        "--json",
    ])
    .unwrap();
    assert_eq!(json(&out)["outcome"]["kind"], "fell_backward", "{out}");
}
