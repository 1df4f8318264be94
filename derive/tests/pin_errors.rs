//! Pinned contacts in the model file (`pinned = [...]` in a phase, `guard = { lift_off =
//! "CONTACT" }`, `[impact] from` a list) read as the docs say, and a wrong entry is a clear,
//! located error: models/crossed_frames_flight.toml with one edit each.

use walker_derive::derive::{GuardEq, Held};
use walker_derive::model;

const FLIGHT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../models/crossed_frames_flight.toml"
);

mod common;

fn edited(from: &str, to: &str) -> String {
    common::edited_file(FLIGHT, from, to)
}

/// The edit fails when read, at the line of `needle`, with `message` and `help` in its text.
#[track_caller]
fn refused(from: &str, to: &str, needle: &str, message: &str, help: &str) {
    let src = edited(from, to);
    common::fails_at_line(
        "models/crossed_frames_flight.toml",
        &src,
        needle,
        message,
        help,
    );
}

#[test]
fn the_flight_walker_reads_as_documented() {
    let m = model::load(std::path::Path::new(FLIGHT)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.phases[0].pinned, ["frame1_tip0"]);
    assert!(m.phases[1].pinned.is_empty());
    assert_eq!(
        m.transitions[0].guard,
        model::Guard::Unpin("frame1_tip0".into())
    );
    let imp = m.impact.as_ref().unwrap();
    assert_eq!(
        (imp.from.as_str(), &imp.also_from[..]),
        ("stance", &["flight".to_string()][..])
    );
    let eq = walker_derive::derive_equations(&m).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(eq.strike_phases, [0, 1]);
    // Stance holds the tip's x and z; the tip is not watched there; flight holds nothing.
    let rows: Vec<Held> = eq.phases[0].constraints.iter().map(|c| c.held).collect();
    assert_eq!(
        rows,
        [
            Held::Pin {
                contact: 0,
                axis: 0
            },
            Held::Pin {
                contact: 0,
                axis: 1
            }
        ]
    );
    assert!(!eq.phases[0].contacts.contains(&0) && eq.phases[1].contacts.contains(&0));
    assert!(eq.phases[1].constraints.is_empty());
    assert!(matches!(eq.transitions[0].guard, GuardEq::Unpin(0)));
    assert!(
        eq.transitions[0].reset.is_none(),
        "a lift-off is continuous"
    );
}

#[test]
fn a_bad_pin_or_lift_off() {
    refused(
        "pinned = [\"frame1_tip0\"]",
        "pinned = [\"frame1_tip9\"]",
        "pinned = [\"frame1_tip9\"]",
        "unknown contact `frame1_tip9`",
        "frame1_tip0",
    );
    refused(
        "guard = { lift_off = \"frame1_tip0\" }",
        "guard = { lift_off = \"frame1_tip0\", direction = \"falling\" }",
        "direction = \"falling\" }",
        "a lift-off guard has no direction",
        "normal force",
    );
    // The lift-off names a contact that the `from` phase does not pin.
    refused(
        "from = \"stance\"\nto = \"flight\"",
        "from = \"flight\"\nto = \"stance\"",
        "lift_off = \"frame1_tip0\"",
        "lifts off `frame1_tip0`, which phase `flight` does not pin",
        "add \"frame1_tip0\" to `pinned` of phase `flight`",
    );
    // A transition into a phase that pins a contact its `from` does not.
    refused(
        "from = \"stance\"\nto = \"flight\"\n# The ground's normal force on the pinned tip falls through 0: it would have to pull.\nguard = { lift_off = \"frame1_tip0\" }",
        "from = \"flight\"\nto = \"stance\"\nguard = { expr = \"theta1\", direction = \"rising\" }",
        "to = \"stance\"",
        "pins contact `frame1_tip0`, which phase `flight` does not",
        "pinned by the heel strike",
    );
    // A transition that releases the pin some other way.
    refused(
        "guard = { lift_off = \"frame1_tip0\" }",
        "guard = { expr = \"theta1\", direction = \"rising\" }",
        "name = \"lift_off\"",
        "releases the pinned contact `frame1_tip0` without its lift-off",
        "lift_off = \"frame1_tip0\" }`",
    );
}

#[test]
fn a_lift_off_naming_an_unknown_contact() {
    refused(
        "guard = { lift_off = \"frame1_tip0\" }",
        "guard = { lift_off = \"frame1_tipO\" }",
        "lift_off = \"frame1_tipO\"",
        "neither a telescopic spoke nor a contact phase `stance` pins",
        "did you mean `frame1_tip0`",
    );
}

#[test]
fn a_lift_off_releases_exactly_its_contact() {
    // Into a phase that still pins it.
    refused(
        "name = \"flight\"\ndoc = \"No tip on the ground: the hub and both frames fly.\"",
        "name = \"flight\"\ndoc = \"No tip on the ground: the hub and both frames fly.\"\npinned = [\"frame1_tip0\"]",
        "to = \"flight\"",
        "lifts off `frame1_tip0`, but phase `flight` still pins it",
        "remove \"frame1_tip0\" from `pinned` of phase `flight`",
    );
    // Two pins released by one lift-off.
    refused(
        "pinned = [\"frame1_tip0\"]",
        "pinned = [\"frame1_tip0\", \"frame1_tip1\"]",
        "name = \"lift_off\"",
        "releases the pinned contact `frame1_tip1` without its lift-off",
        "one transition each",
    );
}

#[test]
fn a_bad_impact_from() {
    refused(
        "from = [\"stance\", \"flight\"]",
        "from = [\"stance\", \"fligth\"]",
        "from = [\"stance\", \"fligth\"]",
        "unknown phase `fligth`",
        "did you mean `flight`",
    );
    refused(
        "from = [\"stance\", \"flight\"]",
        "from = [\"stance\", 3]",
        "from = [\"stance\", 3]",
        "not a phase name",
        "from = [",
    );
    refused(
        "from = [\"stance\", \"flight\"]",
        "from = []",
        "from = []",
        "not a phase name or a list of them",
        "from = [",
    );
    // The striking contact pinned where the strike ends the phase (in stance and in flight).
    let src = edited(
        "pinned = [\"frame1_tip0\"]",
        "pinned = [\"frame1_tip0\", \"frame2_tip0\"]",
    )
    .replace(
        "the hub and both frames fly.\"",
        "the hub and both frames fly.\"\npinned = [\"frame2_tip0\"]",
    );
    let e = model::parse_model("models/crossed_frames_flight.toml", &src).expect_err("refused");
    let at = src.find("strike = \"frame2_tip0\"").unwrap();
    assert_eq!(e.line, src[..at].matches('\n').count() + 1, "{e}");
    assert!(
        e.message.contains("which phase `stance` does not watch"),
        "{e}"
    );
    assert!(e.help.contains("not to its `pinned`"), "{e}");
}

#[test]
fn a_pin_needs_a_root_free_in_x_and_z() {
    // A hub on a rail at height 1: one coordinate only.
    let src = edited("at = [\"x\", \"z\"]", "at = [\"x\", \"1\"]");
    let m = model::parse_model("models/crossed_frames_flight.toml", &src)
        .unwrap_or_else(|e| panic!("{e}"));
    let Err(e) = walker_derive::derive_equations(&m) else {
        panic!("a pinned contact on a hub on a rail derives");
    };
    assert!(e.to_string().contains("does not float"), "{e}");
}

#[test]
fn a_pin_needs_a_floating_root() {
    let src = edited(
        "attach = { point = \"hub\", to = \"ground\", at = [\"x\", \"z\"] }",
        "attach = { point = \"tip0\", to = \"ground\" }",
    )
    .replace("[[coordinate]]\nname = \"x\"\nunit = \"m\"\ndoc = \"Hub position along the slope, from the stance tip (the origin).\"\n\n", "")
    .replace("[[coordinate]]\nname = \"z\"\nunit = \"m\"\ndoc = \"Hub height above the slope.\"\n\n", "")
    .replace("relabel = { x = \"frame2.x - strike.x\", z = \"frame2.z\", ", "relabel = { ")
    .replace("posture = { x = \"l*sin(alpha)\", z = \"l*cos(alpha)\", ", "posture = { ")
    .replace("guess = { x = -0.35593, z = 0.93451, ", "guess = { ")
    .replace("x_dot = 1.75643, z_dot = 0.66899, ", "");
    let m = model::parse_model("models/crossed_frames_flight.toml", &src)
        .unwrap_or_else(|e| panic!("{e}"));
    let Err(e) = walker_derive::derive_equations(&m) else {
        panic!("a pinned contact on a pinned root derives");
    };
    let text = e.to_string();
    assert!(
        text.contains("pins a contact, but the model's root does not float"),
        "{text}"
    );
    assert!(text.contains("(two coordinates)"), "{text}");
}

/// Whether a root floats is read from its ground point's Jacobian: `at = ["x + z", "x - z"]`
/// floats; `["x + z", "z + x"]` and `["x", "x*x"]` move along one line or curve only. (With the
/// hub at (x + z, x - z), the relabel, posture and guess are written in those coordinates: the
/// model's own put the walker elsewhere after the strike, which is refused.)
#[test]
fn a_floating_root_moves_in_two_directions() {
    let derives = |at: &str| {
        let src = edited("at = [\"x\", \"z\"]", at)
            .replace(
                "x = \"frame2.x - strike.x\", z = \"frame2.z\"",
                "x = \"(frame2.x - strike.x + frame2.z)/2\", z = \"(frame2.x - strike.x - frame2.z)/2\"",
            )
            .replace(
                "x = \"l*sin(alpha)\", z = \"l*cos(alpha)\"",
                "x = \"l*(sin(alpha) + cos(alpha))/2\", z = \"l*(sin(alpha) - cos(alpha))/2\"",
            )
            .replace(
                "x = -0.35593, z = 0.93451,",
                "x = 0.28929, z = -0.64522,",
            )
            .replace(
                "x_dot = 1.75643, z_dot = 0.66899,",
                "x_dot = 1.21271, z_dot = 0.54372,",
            );
        let m = model::parse_model("models/crossed_frames_flight.toml", &src)
            .unwrap_or_else(|e| panic!("{e}"));
        walker_derive::derive_equations(&m).map_err(|e| e.to_string())
    };
    assert!(derives("at = [\"x + z\", \"x - z\"]").is_ok());
    for at in ["at = [\"x + z\", \"z + x\"]", "at = [\"x\", \"x*x\"]"] {
        let e = derives(at).expect_err(at);
        assert!(e.contains("does not float"), "{at}: {e}");
    }
}

/// Each pinned contact is held at the origin, so a phase pins one (here the stance alone, with
/// two).
#[test]
fn a_phase_pins_one_contact() {
    let good = edited(
        "pinned = [\"frame1_tip0\"]",
        "pinned = [\"frame1_tip0\", \"frame1_tip1\"]",
    );
    let (a, b) = (
        good.find("[[phase]]\nname = \"flight\"").unwrap(),
        good.find("[impact]").unwrap(),
    );
    let src = format!("{}{}", &good[..a], &good[b..])
        .replace("from = [\"stance\", \"flight\"]", "from = \"stance\"");
    let m = model::parse_model("models/crossed_frames_flight.toml", &src)
        .unwrap_or_else(|e| panic!("{e}"));
    let Err(e) = walker_derive::derive_equations(&m) else {
        panic!("two pinned contacts derive");
    };
    assert!(e.to_string().contains("pins 2 contacts"), "{e}");
}
