//! Several parameters set as one change: the quantities that keep a sign are checked once all
//! values are in, so the order of the settings does not matter. Before, each `--set` was checked
//! as it came, with the others still at their old values: the annulus wheel's inertia
//! m (ro^2 - ri^2)/2 refused `--set ro=0.05,ri=0.01` (an annulus from 1 cm to 5 cm) because
//! ro = 0.05 m alone, with ri still 0.1 m, gave a negative inertia; `--set ri=0.01,ro=0.05`
//! passed. A quantity already broken before a setting (a field written directly) is no more
//! blamed on the parameter being set.

use walker_external::{annulus_wheel as wheel, MODELS};
use walker_sim::model::{SetError, Walker};

/// The wheel's inertia [kg m^2] at its parameters.
fn inertia(p: &wheel::Params) -> f64 {
    p.m * (p.ro * p.ro - p.ri * p.ri) / 2.0
}

#[test]
fn settings_checked_together_pass_in_either_order() {
    for order in [[("ro", 0.05), ("ri", 0.01)], [("ri", 0.01), ("ro", 0.05)]] {
        let mut p = wheel::Params::default();
        p.set_all(&order).unwrap();
        assert_eq!((p.ri, p.ro), (0.01, 0.05), "{order:?}");
        assert!(inertia(&p) > 0.0);
    }
    // One by one, the first order is refused at its first setting (that is what set_all mends).
    let mut p = wheel::Params::default();
    assert!(matches!(
        p.set("ro", 0.05),
        Err(SetError::Unphysical { ref name, .. }) if name == "ro"
    ));
    // Through the runtime's trait, as the command line and the sweeps call it.
    let mut w: Box<dyn Walker> = wheel::Params::default().boxed();
    w.set_all(&[("ro", 0.05), ("ri", 0.01)]).unwrap();
    assert_eq!((w.get("ri"), w.get("ro")), (Some(0.01), Some(0.05)));
}

#[test]
fn settings_that_break_a_quantity_together_are_refused_together_and_nothing_is_set() {
    let mut p = wheel::Params::default();
    let before = p;
    let e = p.set_all(&[("ro", 0.05), ("ri", 0.06)]).unwrap_err();
    // m (0.05^2 - 0.06^2) / 2 with m = 2 kg.
    let at = 2.0 * (0.05_f64 * 0.05 - 0.06 * 0.06) / 2.0;
    match &e {
        SetError::UnphysicalTogether {
            settings,
            quantity,
            at: got,
        } => {
            assert_eq!(
                settings,
                &[
                    ("ro".to_string(), 0.05, "m".to_string()),
                    ("ri".to_string(), 0.06, "m".to_string())
                ]
            );
            assert_eq!((quantity.owner, quantity.what), ("body `wheel`", "inertia"));
            assert!((got - at).abs() < 1e-15, "{got} vs {at}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().starts_with(
            "`ro` = 0.05 m, `ri` = 0.06 m together give body `wheel` the inertia -0.00109999"
        ),
        "{e}"
    );
    assert_eq!(e.parameter(), None);
    assert_eq!(p, before, "no value of the refused settings is kept");
    // A setting refused on its own (an unknown name) undoes the ones before it.
    let e = p.set_all(&[("ro", 0.3), ("rho", 1.0)]).unwrap_err();
    assert_eq!(e, SetError::Unknown("rho".into()));
    assert_eq!(e.parameter(), Some("rho"));
    assert_eq!(p, before);
}

#[test]
fn a_quantity_broken_before_the_setting_is_not_blamed_on_it() {
    // A field written directly, past the checks: ri above ro.
    let mut p = wheel::Params {
        ri: 0.5,
        ..Default::default()
    };
    let broken = p;
    let e = p.set("m", 3.0).unwrap_err();
    match &e {
        SetError::AlreadyUnphysical {
            names,
            quantity,
            was,
        } => {
            assert_eq!(names, &["m".to_string()]);
            assert_eq!(quantity.what, "inertia");
            assert!((was - inertia(&broken)).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("was already"), "{e}");
    assert_eq!(p, broken, "the parameters stay as they were");
    // A setting that mends it is taken.
    p.set("ri", 0.05).unwrap();
    assert!(inertia(&p) > 0.0);
}

#[test]
fn the_command_line_takes_settings_in_either_order_and_names_both_when_they_break() {
    let run = |set: &str| {
        walker_cli::cli::run(
            MODELS,
            [
                "walker",
                "simulate",
                "annulus_wheel",
                "--steps",
                "2",
                "--set",
                set,
            ],
        )
    };
    for set in ["ro=0.05,ri=0.01", "ri=0.01,ro=0.05"] {
        let out = run(set).unwrap_or_else(|e| panic!("{set}: {e}"));
        assert!(out.contains("outcome:"), "{out}");
    }
    let err = run("ro=0.05,ri=0.06").unwrap_err().to_string();
    assert!(
        err.contains("`ro` = 0.05 m, `ri` = 0.06 m together give body `wheel` the inertia"),
        "{err}"
    );
    // A sweep whose fixed setting is fine only with the swept values: each point is one change.
    let out = walker_cli::cli::run(
        MODELS,
        [
            "walker",
            "sweep",
            "annulus_wheel",
            "--param",
            "ri",
            "--from",
            "0.01",
            "--to",
            "0.04",
            "--steps",
            "2",
            "--set",
            "ro=0.05",
            "--json",
        ],
    )
    .unwrap_or_else(|e| panic!("sweep: {e}"));
    // Each point's cycle has the rimless wheel's closed-form multiplier c^2, with the impact's
    // c = (m l^2 cos(2 alpha) + I) / (m l^2 + I) at ro = 0.05 m and the point's ri: both values
    // were in the walker that walked.
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    for pt in points {
        assert_eq!(pt["outcome"], "found", "{pt}");
        let ri = pt["value"].as_f64().unwrap();
        let p = wheel::Params {
            ri,
            ro: 0.05,
            ..Default::default()
        };
        let ml2 = p.m * p.l * p.l;
        let c = (ml2 * (std::f64::consts::PI / 3.0).cos() + inertia(&p)) / (ml2 + inertia(&p));
        let got = pt["max_multiplier"].as_f64().unwrap();
        assert!((got - c * c).abs() < 1e-7, "ri = {ri}: {got} vs {}", c * c);
    }
}

/// The grid commands check their corners with the settings as one change, name a corner's joint
/// break by the options that gave it, and start, like the merge of their shards, from the same
/// model where the settings alone break a rule that the grid mends.
#[test]
fn grid_commands_check_their_corners_together_and_their_merge_starts_where_the_run_did() {
    let run = |args: &[&str]| walker_cli::cli::run(MODELS, [&["walker"][..], args].concat());
    // No --set: the corner (ri, ro) = (0.1, 0.05) m is refused, named by --param alone.
    let err = run(&[
        "atlas",
        "annulus_wheel",
        "--param",
        "ri=0.01:0.1:2",
        "--param",
        "ro=0.05:0.3:2",
    ])
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with("--param ri,ro: `ri` = 0.1 m, `ro` = 0.05 m together give"),
        "{err}"
    );
    // A sharded diagram whose --set is physical only with the grid's ri: the shard runs, and
    // its merge builds the same model and takes it.
    let dir = std::env::temp_dir().join(format!("walker-set-all-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    run(&[
        "bifurcation",
        "annulus_wheel",
        "--param",
        "ri=0.01:0.04:2",
        "--set",
        "ro=0.05",
        "--transient",
        "2",
        "--keep",
        "2",
        "--shard",
        "0/1",
        "--out",
        d,
        "--quiet",
    ])
    .unwrap_or_else(|e| panic!("shard: {e}"));
    let shard = dir.join("annulus_wheel_ri.bifurcation.shard-0-of-1.jsonl");
    assert!(shard.exists(), "{}", shard.display());
    let merged = dir.join("merged");
    let out = run(&["merge", merged.to_str().unwrap(), shard.to_str().unwrap()])
        .unwrap_or_else(|e| panic!("merge: {e}"));
    assert!(!out.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
