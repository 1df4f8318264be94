//! The spring-leg additions to the model file (anchors, a phase's own springs and contacts,
//! `[[fall]]`, a continuous impact, `[cycle] energy`) read as the docs say, and a wrong entry is
//! a located error with a help line: models/spring_mass_walker.toml with one edit each.

use walker_derive::model;

const SMW: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../models/spring_mass_walker.toml"
);

fn source() -> String {
    std::fs::read_to_string(SMW).expect("models/spring_mass_walker.toml")
}

mod common;

/// The edit fails on the line of `needle`, its message containing `message` and its help `help`.
#[track_caller]
fn fails_at(from: &str, to: &str, needle: &str, message: &str, help: &str) {
    let src = common::edited_file(SMW, from, to);
    common::fails_at_line(
        "models/spring_mass_walker.toml",
        &src,
        needle,
        message,
        help,
    );
}

#[test]
fn the_spring_mass_walker_reads_as_documented() {
    let m = model::load(std::path::Path::new(SMW)).unwrap_or_else(|e| panic!("{e}"));
    let anchors: Vec<bool> = m.coordinates.iter().map(|c| c.anchor).collect();
    assert_eq!(anchors, [false, false, true]);
    assert_eq!(m.phases[0].springs, ["stance_leg", "rear_leg"]);
    assert_eq!(m.phases[1].springs, ["stance_leg"]);
    assert_eq!(m.phases[0].contacts, ["hip"]);
    // A phase without `contacts` watches them all.
    assert_eq!(m.phases[1].contacts, ["swing_foot", "hip"]);
    let falls: Vec<(&str, &[String])> = m
        .falls
        .iter()
        .map(|f| (f.name.as_str(), f.phases.as_slice()))
        .collect();
    assert_eq!(falls[0].0, "stance_leg_slack");
    assert_eq!(falls[0].1, ["single_rise", "single_fall"]);
    assert!(m.impact.as_ref().expect("an impact").continuous);
    assert!(m.cycle_energy.is_some());
}

#[test]
fn a_phase_naming_an_unknown_spring_or_contact() {
    fails_at(
        r#"springs = ["stance_leg", "rear_leg"]"#,
        r#"springs = ["stance_leg", "rear_lag"]"#,
        "rear_lag",
        "unknown spring `rear_lag`",
        "did you mean `rear_leg`?",
    );
    fails_at(
        r#"contacts = ["hip"]"#,
        r#"contacts = ["knee"]"#,
        "knee",
        "unknown contact `knee`",
        "known contacts are: swing_foot, hip",
    );
    fails_at(
        r#"contacts = ["hip"]"#,
        r#"contacts = ["hip", "hip"]"#,
        r#""hip", "hip""#,
        "listed twice in phase `double`",
        "name each contact once",
    );
}

#[test]
fn a_bad_fall() {
    fails_at(
        r#"in = ["double"]"#,
        r#"in = ["flight"]"#,
        r#""flight""#,
        "unknown phase `flight`",
        "known phases are: double, single_rise, single_fall",
    );
    fails_at(
        r#"in = ["double"]"#,
        "in = []",
        "front_leg_slack",
        "watched in no phase",
        "in = [",
    );
    fails_at(
        r#"guard = { expr = "x^2 + z^2 - l0^2", direction = "rising" }
doc = "The front leg"#,
        r#"guard = { expr = "x^2 + z^2 - l0^2", direction = "up" }
doc = "The front leg"#,
        r#""up""#,
        "unknown guard direction `up`",
        "direction = \"rising\"",
    );
}

#[test]
fn a_bad_reset_or_relabel() {
    fails_at(
        r#"reset = "continuous""#,
        r#"reset = "elastic""#,
        "elastic",
        "unknown impact reset `elastic`",
        "reset = \"continuous\"",
    );
    for field in ["y", "theta"] {
        fails_at(
            r#"xr = "-strike.x" }"#,
            &format!(r#"xr = "-strike.{field}" }}"#),
            &format!("-strike.{field}"),
            &format!("unknown coordinate `strike.{field}` of the striking contact"),
            "its place is strike.x and strike.z",
        );
    }
}

#[test]
fn a_strike_phase_that_does_not_watch_the_striking_contact() {
    fails_at(
        "doc = \"Single support from mid-stance to the swing leg's touchdown.\"\nsprings = [\"stance_leg\"]",
        "doc = \"Single support from mid-stance to the swing leg's touchdown.\"\nsprings = [\"stance_leg\"]\ncontacts = [\"hip\"]",
        "strike = \"swing_foot\"",
        "which phase `single_fall` does not watch",
        "add \"swing_foot\" to `contacts` of phase `single_fall`",
    );
}

#[test]
fn only_anchors_is_no_model() {
    let src = source();
    let all = src.replace(
        "name = \"z\"\nunit = \"m\"\n",
        "name = \"z\"\nunit = \"m\"\nanchor = true\n",
    );
    let all = all.replace(
        "name = \"x\"\nunit = \"m\"\n",
        "name = \"x\"\nunit = \"m\"\nanchor = true\n",
    );
    let e = model::parse_model("models/spring_mass_walker.toml", &all).expect_err("no freedom");
    assert!(e.message.contains("every coordinate is an anchor"), "{e}");
}

/// A one-phase point mass on a spring (no transitions, so the limit is otherwise allowed) whose
/// phase lists its springs, with a limit parameter `beta`.
const ONE_PHASE_LIMIT: &str = r#"
name = "bob"
doc = "A point mass on a spring leg, one phase."
[[parameter]]
name = "beta"
limit = 0
unit = "1"
doc = "A limit parameter."
[[parameter]]
name = "m"
expr = "1 + beta"
unit = "kg"
doc = "Mass."
[[parameter]]
name = "g"
value = 9.81
unit = "m/s^2"
doc = "Gravity."
[[coordinate]]
name = "x"
unit = "m"
doc = "Ahead of the foot."
[[coordinate]]
name = "z"
unit = "m"
doc = "Height."
[gravity]
g = "g"
slope = "0"
[[body]]
name = "mass"
mass = "m"
inertia = "0"
angle = "0"
points = { foot = ["-z", "-x"], swing_foot = ["-0.9", "0.4"] }
attach = { point = "foot", to = "ground" }
[[spring]]
name = "leg"
stiffness = "1000"
rest_length = "1"
length = "sqrt(x^2 + z^2)"
[[contact]]
name = "swing_foot"
at = "mass.swing_foot"
[[phase]]
name = "stance"
springs = []
[impact]
from = "stance"
strike = "swing_foot"
reset = "continuous"
relabel = { x = "mass.x - strike.x", z = "mass.z - strike.z" }
posture = { x = "0", z = "0.9" }
"#;

#[test]
fn own_springs_in_a_limit_model_are_refused() {
    let m = model::parse_model("bob.toml", ONE_PHASE_LIMIT).unwrap_or_else(|e| panic!("{e}"));
    let e = walker_derive::derive_equations(&m).expect_err("refused");
    let text = e.to_string();
    assert!(
        text.contains("phase `stance` has its own springs in a model declared as a limit"),
        "{text}"
    );
    assert!(
        text.contains("let every spring act in every phase"),
        "{text}"
    );
}

#[test]
fn a_spring_leg_needs_its_foot_and_a_foot_that_stays_put() {
    fails_at(
        "foot = \"xr\"",
        "",
        "name = \"rear_leg\"",
        "`leg` and `foot` go together",
        "foot = \"X\"",
    );
    fails_at(
        "leg = \"mass.com\"\nfoot = \"xr\"",
        "leg = \"mass.com\"\nfoot = \"xr\"\nlength = \"z\"",
        "name = \"rear_leg\"",
        "exactly one of `length`, `between`, `spoke` and `leg`",
        "leg = \"BODY.POINT\"",
    );
    fails_at(
        "leg = \"mass.com\"\nfoot = \"xr\"",
        "leg = \"mass.knee\"\nfoot = \"xr\"",
        "mass.knee",
        "unknown point `knee` of body `mass` in leg attachment",
        "the points of `mass` are: com, foot, swing_foot",
    );
    // A foot that moves with a degree of freedom (not an anchor): refused by the derivation,
    // located at the foot.
    let src = source().replace("foot = \"xr\"", "foot = \"xr + z\"");
    let m = model::parse_model("models/spring_mass_walker.toml", &src).expect("parses");
    let e = walker_derive::derive_equations(&m).expect_err("a moving foot");
    let text = e.to_string();
    assert!(
        text.contains("the leg's foot moves with the coordinate `z`"),
        "{text}"
    );
    let line = src[..src.find("foot = \"xr + z\"").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert!(
        text.contains(&format!(":{line}:")),
        "located at line {line}: {text}"
    );
}

#[test]
fn the_legs_are_the_springs_the_file_had_as_lengths() {
    // Written as legs, the springs have the lengths the file used to spell out.
    let eq = walker_derive::derive_equations(
        &model::load(std::path::Path::new(SMW)).unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let lengths: Vec<String> = eq.springs.iter().map(|s| s.length.to_text()).collect();
    assert_eq!(
        lengths,
        ["sqrt(x^2 + z^2)", "sqrt(-2*x*xr + x^2 + xr^2 + z^2)"]
    );
    assert!(eq.springs.iter().all(|s| s.leg_force.is_some()));
}
