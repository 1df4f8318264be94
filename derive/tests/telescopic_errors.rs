//! The telescopic-spoke additions to the model file (`spoke`/`anchor`/`damping` on a spring, a
//! root's `at`, `guard = { lift_off = ... }`, `[impact] reset = "telescopic"`) read as the docs
//! say, and a wrong entry is a clear error: models/crossed_frames_telescopic.toml with one edit
//! each.

use walker_derive::model::{self, SpringLength};

const TEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../models/crossed_frames_telescopic.toml"
);

mod common;

fn edited(from: &str, to: &str) -> String {
    common::edited_file(TEL, from, to)
}

/// The edit fails when read, at the line of `needle`, with `message` and `help` in its text.
#[track_caller]
fn refused(from: &str, to: &str, needle: &str, message: &str, help: &str) {
    let src = edited(from, to);
    common::fails_at_line(
        "models/crossed_frames_telescopic.toml",
        &src,
        needle,
        message,
        help,
    );
}

/// The edit reads but does not derive, with `message` in the error.
#[track_caller]
fn underivable(from: &str, to: &str, message: &str) {
    let src = edited(from, to);
    let m = model::parse_model("models/crossed_frames_telescopic.toml", &src)
        .unwrap_or_else(|e| panic!("{e}"));
    let e = walker_derive::derive_equations(&m)
        .err()
        .unwrap_or_else(|| panic!("editing {from:?} to {to:?} still derives"));
    assert!(e.to_string().contains(message), "{e}");
}

#[test]
fn the_telescopic_walker_reads_as_documented() {
    let m = model::load(std::path::Path::new(TEL)).unwrap_or_else(|e| panic!("{e}"));
    let SpringLength::Spoke { body, point, .. } = &m.springs[1].length else {
        panic!("the rear spring is a spoke")
    };
    assert_eq!((body.as_str(), point.as_str()), ("frame2", "tip1"));
    assert!(m.springs[0].damping.is_some());
    assert!(m.bodies[0].ground_at.is_some() && m.bodies[1].ground_at.is_none());
    let imp = m.impact.as_ref().unwrap();
    assert!(imp.telescopic && !imp.continuous);
    assert_eq!(m.transitions[0].guard, model::Guard::LiftOff("rear".into()));
    let eq = walker_derive::derive_equations(&m).unwrap();
    // Double support holds both spokes, single support the front one; a loaded tip is not
    // watched (its rest-length point is below the ground while the spring is compressed).
    let held: Vec<usize> = eq.phases.iter().map(|p| p.constraints.len()).collect();
    assert_eq!(held, [2, 1]);
    let watched = |p: usize, c: &str| {
        let k = eq.contacts.iter().position(|x| x.name == c).unwrap();
        eq.phases[p].contacts.contains(&k)
    };
    assert!(!watched(0, "frame1_tip0") && !watched(0, "frame2_tip1"));
    assert!(!watched(1, "frame1_tip0") && watched(1, "frame2_tip1"));
}

#[test]
fn a_bad_spoke() {
    refused(
        "anchor = \"a2\"\n",
        "",
        "name = \"rear\"",
        "`spoke` and `anchor` go together",
        "anchor = \"X\"",
    );
    refused(
        "spoke = \"frame2.tip1\"",
        "spoke = \"frame2.com\"",
        "spoke = \"frame2.com\"",
        "cannot be `com`",
        "tip at rest length",
    );
    refused(
        "spoke = \"frame2.tip1\"",
        "spoke = \"frame2.tip9\"",
        "spoke = \"frame2.tip9\"",
        "tip9",
        "",
    );
    refused(
        "spoke = \"frame2.tip1\"\nanchor = \"a2\"",
        "length = \"z\"",
        "damping = \"c\"\n\n[[contact]]",
        "`damping` is for telescopic spokes",
        "[[damper]]",
    );
}

#[test]
fn a_bad_lift_off_or_floating_base() {
    refused(
        "guard = { lift_off = \"rear\" }",
        "guard = { lift_off = \"hip\" }",
        "lift_off = \"hip\"",
        "hip",
        "",
    );
    refused(
        "guard = { lift_off = \"rear\" }",
        "guard = { lift_off = \"rear\", direction = \"rising\" }",
        "direction = \"rising\" }",
        "a lift-off guard has no direction",
        "rest length",
    );
    refused(
        "attach = { point = \"hub\", to = \"frame1.hub\" }",
        "attach = { point = \"hub\", to = \"frame1.hub\", at = [\"x\", \"z\"] }",
        "at = [\"x\", \"z\"] }\n\n[[damper]]",
        "has no `at`",
        "only the root",
    );
    refused(
        "reset = \"telescopic\"",
        "reset = \"springy\"",
        "reset = \"springy\"",
        "unknown impact reset `springy`",
        "telescopic",
    );
}

#[test]
fn spokes_are_loaded_by_the_heel_strike_and_released_by_a_lift_off() {
    // An anchor that moves with a degree of freedom.
    underivable(
        "anchor = \"a2\"",
        "anchor = \"a2 + x\"",
        "anchor moves with the coordinate `x`",
    );
    // A transition into a phase that loads a spoke the other does not.
    underivable(
        "[[transition]]\nname = \"rear_lift_off\"",
        "[[transition]]\nname = \"reload\"\nfrom = \"single\"\nto = \"double\"\n\
         guard = { expr = \"theta1\", direction = \"rising\" }\n\n\
         [[transition]]\nname = \"rear_lift_off\"",
        "loads the telescopic spoke `rear`",
    );
    // A lift-off of a spoke the target phase still loads.
    underivable(
        "springs = [\"front\"]",
        "springs = [\"front\", \"rear\"]",
        "lifts off `rear`",
    );
}

/// Springs no walker can have are refused at their line, with the value at the defaults: a
/// negative stiffness, rest length or damper, a spoke whose tip is not at its rest length from
/// the hub (the derivation's unit vector along it would be wrong: every length was halved), and
/// a guess that is not a number.
#[test]
fn impossible_springs_and_guesses() {
    refused(
        "stiffness = \"k\"\nrest_length = \"l\"\nspoke = \"frame1.tip0\"",
        "stiffness = \"-k\"\nrest_length = \"l\"\nspoke = \"frame1.tip0\"",
        "stiffness = \"-k\"",
        "spring `front` has the stiffness -10000 N/m",
        "positive stiffness",
    );
    refused(
        "rest_length = \"l\"\nspoke = \"frame1.tip0\"",
        "rest_length = \"-l\"\nspoke = \"frame1.tip0\"",
        "rest_length = \"-l\"",
        "spring `front` has the rest length -1 m",
        "a length of 0 or more",
    );
    refused(
        "damping = \"c\"\n\n[[spring]]",
        "damping = \"-1\"\n\n[[spring]]",
        "damping = \"-1\"",
        "spring `front` has the damping coefficient -1 N s/m",
        "zero or a positive coefficient",
    );
    refused(
        "guess = { x = -0.35793",
        "guess = { x = nan",
        "guess = { x = nan",
        "`x` in the cycle guess is NaN",
        "give every component a number",
    );
    underivable(
        "rest_length = \"l\"\nspoke = \"frame1.tip0\"",
        "rest_length = \"2*l\"\nspoke = \"frame1.tip0\"",
        "the spoke's tip `frame1.tip0` is not at the rest length from the hub",
    );
}
