//! `walker cycle` reports a let-through contact under the ground ahead of the stance contact
//! (`walker_sim::analysis::let_through_ahead`). With `scuffing = "ignore"` a swing foot that
//! passed under the ground at the stance foot stays there, unwatched, until it comes back up,
//! even ahead of the stance foot: a reviewer's compass gait with leg inertia, at J = 0.4 kg m^2,
//! has a cycle (found from the file's guess) whose swing foot is 0.19 mm under the ground ahead
//! of the stance foot, which nothing said. Its cycle at the file's J = 0.1 does not.

use walker_external::MODELS;

fn cycle_json(set: &[&str]) -> serde_json::Value {
    let mut args = vec!["walker", "cycle", "compass_gait_leg_inertia", "--json"];
    args.extend_from_slice(set);
    let out = walker_cli::cli::run(MODELS, args).unwrap();
    serde_json::from_str(&out).unwrap()
}

#[test]
fn a_swing_foot_under_the_ground_ahead_of_the_stance_foot_is_reported() {
    let v = cycle_json(&["--set", "J=0.4"]);
    let l = &v["let_through_ahead"];
    assert_eq!(l["contact"], "leg2_foot", "{v}");
    let depth = l["depth"].as_f64().unwrap();
    // 0.19 mm by the reviewer's own SciPy run of this cycle.
    assert!((1.5e-4..2.5e-4).contains(&depth), "{depth}");
    assert!(l["ahead"].as_f64().unwrap() > 0.0, "{l}");
    let text = walker_cli::cli::run(
        MODELS,
        [
            "walker",
            "cycle",
            "compass_gait_leg_inertia",
            "--set",
            "J=0.4",
        ],
    )
    .unwrap();
    assert!(
        text.contains(
            "let through below the ground ahead of the stance contact: leg2_foot down to"
        ) && text.contains("e-4 m, "),
        "{text}"
    );
    // At the file's values the swing foot comes up at the stance foot: nothing to report.
    let v = cycle_json(&[]);
    assert!(v["let_through_ahead"].is_null(), "{v}");
}
