//! A malformed phase graph is a located model-file error with a help line: models/kneed_walker.toml
//! with one edit each (an unknown joint or phase, a phase with no way out, a phase never reached,
//! a step that cannot close, a transition into a phase that does not lock its joint).

use walker_derive::model::{self, ModelError, Stop};

const KNEED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/kneed_walker.toml");

fn source() -> String {
    std::fs::read_to_string(KNEED).expect("models/kneed_walker.toml")
}

/// The kneed walker with `from` replaced by `to` (occurring exactly once); must fail. Returns the
/// error and the edited source.
fn edit(from: &str, to: &str) -> (ModelError, String) {
    let good = source();
    assert_eq!(good.matches(from).count(), 1, "{from:?} must occur once");
    let src = good.replace(from, to);
    match model::parse_model("models/kneed_walker.toml", &src) {
        Ok(_) => panic!("editing {from:?} to {to:?} still loads"),
        Err(e) => (e, src),
    }
}

/// Line and column (1-based) of the first occurrence of `needle` in `src`.
fn position(src: &str, needle: &str) -> (usize, usize) {
    let at = src.find(needle).expect("needle in the edited model");
    let line_start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    (
        src[..at].matches('\n').count() + 1,
        src[line_start..at].chars().count() + 1,
    )
}

/// The edit fails at `needle` (the offending string's first character), its message containing
/// `message` and its help `help`.
#[track_caller]
fn fails_at(from: &str, to: &str, needle: &str, message: &str, help: &str) {
    let (e, src) = edit(from, to);
    assert_eq!(
        (e.line, e.column),
        position(&src, needle),
        "position of: {e}"
    );
    assert!(
        e.message.contains(message),
        "message lacks {message:?}: {e}"
    );
    assert!(e.help.contains(help), "help lacks {help:?}: {e}");
    assert!(e.to_string().contains("\n  help: "), "{e}");
}

#[test]
fn the_kneed_walker_reads_as_a_graph() {
    let m = model::load(std::path::Path::new(KNEED)).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = m.phases.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["three_link", "two_link"]);
    assert_eq!(m.phases[1].locked, ["knee2"]);
    assert_eq!(m.joints[0].between, ["thigh2", "shank2"]);
    assert_eq!(m.joints[0].stop, Stop::Min);
    assert_eq!(m.transitions[0].guard, model::Guard::Joint("knee2".into()));
    let imp = m.impact.as_ref().unwrap();
    assert_eq!(
        (imp.from.as_str(), imp.hold.as_slice()),
        ("two_link", &["knee2".to_string()][..])
    );
}

#[test]
fn a_one_phase_model_has_one_stance_phase() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    let m = model::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.phases.len(), 1);
    assert_eq!(m.phases[0].name, "stance");
    assert!(m.transitions.is_empty() && m.joints.is_empty());
    assert_eq!(m.impact.as_ref().unwrap().from, "stance");
}

#[test]
fn a_guard_naming_an_unknown_joint() {
    fails_at(
        "guard = { joint = \"knee2\" }",
        "guard = { joint = \"knee3\" }",
        "knee3",
        "unknown joint `knee3`",
        "did you mean `knee2`",
    );
}

#[test]
fn a_transition_to_an_unknown_phase() {
    fails_at(
        "to = \"two_link\"",
        "to = \"two_links\"",
        "two_links",
        "unknown phase `two_links`",
        "did you mean `two_link`",
    );
}

#[test]
fn a_phase_with_no_way_out() {
    // The heel strike now ends the three-link phase: nothing leaves the two-link phase.
    fails_at(
        "from = \"two_link\"\nstrike",
        "from = \"three_link\"\nstrike",
        "two_link\"\ndoc",
        "phase `two_link` has no way out",
        "add a `[[transition]]` with `from = \"two_link\"`",
    );
}

#[test]
fn a_phase_never_reached() {
    // A third phase with a way out but no way in.
    let extra = "[[phase]]\nname = \"flight\"\nlocked = [\"knee2\"]\n\n[[transition]]\nname = \"land\"\nfrom = \"flight\"\nto = \"two_link\"\nguard = { joint = \"knee2\" }\n\n[[transition]]\nname = \"knee_strike\"";
    let (e, src) = edit("[[transition]]\nname = \"knee_strike\"", extra);
    // `land` is guarded by a joint its `from` phase locks: that is found first.
    assert!(
        e.message.contains("already locked in phase `flight`"),
        "{e}"
    );
    assert_eq!(
        (e.line, e.column),
        position(&src, "knee2\" }\n\n[[transition]]\nname = \"knee_strike")
    );
    let extra = "[[phase]]\nname = \"flight\"\n\n[[transition]]\nname = \"land\"\nfrom = \"flight\"\nto = \"two_link\"\nguard = { joint = \"knee2\" }\n\n[[transition]]\nname = \"knee_strike\"";
    let (e, src) = edit("[[transition]]\nname = \"knee_strike\"", extra);
    assert!(e.message.contains("phase `flight` is never reached"), "{e}");
    assert!(e.help.contains("add a transition into this phase"), "{e}");
    assert_eq!((e.line, e.column), position(&src, "flight\"\n\n"));
}

#[test]
fn a_step_that_does_not_say_where_it_closes() {
    let (e, _) = edit("from = \"two_link\"\nstrike", "strike");
    assert!(
        e.message.contains("does not say which phase it ends"),
        "{e}"
    );
    assert!(e.help.contains("three_link, two_link"), "{e}");
}

#[test]
fn a_relabel_that_misses_a_coordinate() {
    let (e, _) = edit(
        "theta2 = \"thigh1.theta\", theta3 = \"shank1.theta\" }",
        "theta2 = \"thigh1.theta\" }",
    );
    assert!(e.message.contains("misses the coordinate `theta3`"), "{e}");
}

#[test]
fn a_transition_into_a_phase_that_does_not_lock_its_joint() {
    fails_at(
        "locked = [\"knee2\"]",
        "locked = []",
        "two_link\"\nguard",
        "phase `two_link` does not lock it",
        "add \"knee2\" to `locked`",
    );
}

#[test]
fn a_bad_joint() {
    fails_at(
        "stop = \"min\"",
        "stop = \"straight\"",
        "straight\"\ndoc",
        "unknown joint stop `straight`",
        "stop = \"min\"",
    );
    fails_at(
        "between = [\"thigh2\", \"shank2\"]",
        "between = [\"thigh2\", \"shank3\"]",
        "shank3",
        "unknown body `shank3`",
        "known bodies are: shank1, thigh1, hip, thigh2, shank2",
    );
    fails_at(
        "hold = [\"knee2\"]",
        "hold = [\"knee\"]",
        "knee\"]",
        "unknown joint `knee`",
        "knee2",
    );
}

#[test]
fn a_section_naming_an_unknown_phase() {
    fails_at(
        "[cycle]\n",
        "[cycle]\nsection = \"flight\"\n",
        "flight\"\n",
        "unknown phase `flight`",
        "known phases are: three_link, two_link",
    );
}

#[test]
fn bad_expression_guards() {
    let joint = "guard = { joint = \"knee2\" }";
    fails_at(
        joint,
        "guard = { expr = \"theta1\" }",
        "theta1\" }",
        "an expression guard needs a direction",
        "direction = \"rising\"",
    );
    fails_at(
        joint,
        "guard = { expr = \"theta1\", direction = \"up\" }",
        "up\" }",
        "unknown guard direction `up`",
        "direction = \"falling\"",
    );
    fails_at(
        joint,
        "guard = { expr = \"theta4\", direction = \"rising\" }",
        "theta4",
        "theta4",
        "theta1",
    );
    let (e, _) = edit(
        joint,
        "guard = { joint = \"knee2\", expr = \"theta1\", direction = \"rising\" }",
    );
    assert!(e.message.contains("needs exactly one guard"), "{e}");
    // A descriptor may appear in a guard: it reads as the descriptor's expression.
    let src = source().replace(
        joint,
        "guard = { expr = \"alpha - 0.1\", direction = \"falling\" }",
    );
    model::parse_model("models/kneed_walker.toml", &src).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_phase_that_never_reaches_the_heel_strike() {
    // The impact ends the three-link phase; the two-link phase leads only into a third phase and
    // back: once in either, the step could never strike (a probe's graph, read before as valid).
    let trap = "[[phase]]\nname = \"p3\"\nlocked = [\"knee2\"]\n\n[[transition]]\nname = \"t_in\"\nfrom = \"two_link\"\nto = \"p3\"\nguard = { expr = \"theta1\", direction = \"rising\" }\n\n[[transition]]\nname = \"t_back\"\nfrom = \"p3\"\nto = \"two_link\"\nguard = { expr = \"theta1\", direction = \"falling\" }\n\n[impact]\nfrom = \"three_link\"";
    fails_at(
        "[impact]\nfrom = \"two_link\"",
        trap,
        "two_link\"\ndoc",
        "from phase `two_link` the step never reaches the heel strike (`[impact] from = \"three_link\"`): its transitions lead only among two_link, p3",
        "add a transition from one of these phases towards the phase the impact ends",
    );
}

#[test]
fn each_trapped_phase_names_its_own_trap_and_every_struck_phase() {
    // Two traps, {two_link, p3} and {p4, p5}, and a heel strike from a list of phases: the error
    // at the first trapped phase lists the phases reachable from it, not every trapped phase,
    // and the impact's `from` as the file writes it.
    let phase = |n: &str| format!("[[phase]]\nname = \"{n}\"\nlocked = [\"knee2\"]\n\n");
    let go = |n: &str, from: &str, to: &str, dir: &str| {
        format!(
            "[[transition]]\nname = \"{n}\"\nfrom = \"{from}\"\nto = \"{to}\"\nguard = {{ expr = \"theta1\", direction = \"{dir}\" }}\n\n"
        )
    };
    let graph = [
        phase("p3"),
        phase("p4"),
        phase("p5"),
        phase("p6"),
        go("t_in", "two_link", "p3", "rising"),
        go("t_back", "p3", "two_link", "falling"),
        go("t_side", "three_link", "p4", "falling"),
        go("t_45", "p4", "p5", "rising"),
        go("t_54", "p5", "p4", "falling"),
        go("t_6", "three_link", "p6", "rising"),
        "[impact]\nfrom = [\"three_link\", \"p6\"]".to_string(),
    ]
    .concat();
    fails_at(
        "[impact]\nfrom = \"two_link\"",
        &graph,
        "two_link\"\ndoc",
        "from phase `two_link` the step never reaches the heel strike (`[impact] from = [\"three_link\", \"p6\"]`): its transitions lead only among two_link, p3",
        "add a transition from one of these phases towards the phase the impact ends",
    );
}

#[test]
fn a_lift_off_in_a_model_without_spokes() {
    // A spring leg or a rigid foot has no lift_off guard: the help says what lift_off names and
    // how a leg's lift-off is written (it asked for a `[[telescopic spoke]]` table before).
    fails_at(
        "guard = { joint = \"knee2\" }",
        "guard = { lift_off = \"foot2\" }",
        "foot2\" }",
        "`lift_off = \"foot2\"` names no telescopic spoke: the model has none",
        "a `[[spring]]` with `spoke` and `anchor`",
    );
}
