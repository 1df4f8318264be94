//! Bad model files give one error each, at the right line and column, naming the offending thing
//! and saying what to fix. The files in `bad_models/` are `two_legs.toml` broken in one place.

use std::path::{Path, PathBuf};

use walker_derive::model::{self, AttachTo, Model, ModelError, ParameterValue, SpringLength};

const GOOD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");

fn bad_model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_models")
        .join(format!("{name}.toml"))
}

/// Loads `bad_models/NAME.toml`, which must fail.
fn load_bad(name: &str) -> ModelError {
    let path = bad_model(name);
    match model::load(&path) {
        Ok(_) => panic!("{name}.toml loaded without error"),
        Err(e) => e,
    }
}

/// The reference model with `from` replaced by `to` (which must occur exactly once), parsed
/// under the reference model's file name; must fail.
fn edit_good(from: &str, to: &str) -> ModelError {
    let good = std::fs::read_to_string(GOOD).unwrap();
    assert_eq!(good.matches(from).count(), 1, "{from:?} must occur once");
    let src = good.replace(from, to);
    match model::parse_model("models/crossed_frames.toml", &src) {
        Ok(_) => panic!("editing {from:?} to {to:?} still loads"),
        Err(e) => e,
    }
}

/// The 1-based line and character column of the first occurrence of `needle` in the reference
/// model after the edit, plus `extra` characters.
fn position_in_good(from: &str, to: &str, needle: &str, extra: usize) -> (usize, usize) {
    let src = std::fs::read_to_string(GOOD).unwrap().replace(from, to);
    let at = src.find(needle).expect("needle in the edited model");
    let line_start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    (
        src[..at].matches('\n').count() + 1,
        src[line_start..at].chars().count() + 1 + extra,
    )
}

#[track_caller]
fn check(e: &ModelError, line: usize, column: usize, message: &[&str], help: &[&str]) {
    assert_eq!((e.line, e.column), (line, column), "position of: {e}");
    for m in message {
        assert!(e.message.contains(m), "message lacks {m:?}: {e}");
    }
    for h in help {
        assert!(e.help.contains(h), "help lacks {h:?}: {e}");
    }
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{}:{line}:{column}: ", e.file)),
        "{shown}"
    );
    assert!(shown.contains("\n  help: "), "{shown}");
}

#[test]
fn reference_model_loads() {
    let m: Model = model::load(Path::new(GOOD)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.name, "crossed_frames");
    assert_eq!(m.parameters.len(), 7);
    assert_eq!(m.coordinates.len(), 2);
    assert_eq!(m.bodies.len(), 2);
    assert_eq!(m.contacts.len(), 8);
    assert_eq!(m.dampers.len(), 1);
    assert_eq!(m.descriptors.len(), 1);
    assert!(m.springs.is_empty());
    // The limit-cycle guess: post-impact state, in state order.
    let names: Vec<&str> = m
        .guess
        .as_ref()
        .unwrap()
        .iter()
        .map(|(n, _)| n.as_str())
        .collect();
    assert_eq!(names, ["theta1", "theta2", "theta1_dot", "theta2_dot"]);

    let inertia = &m.parameters[3];
    assert_eq!(inertia.name, "I");
    let ParameterValue::Derived(e) = &inertia.value else {
        panic!("I is derived: {inertia:?}")
    };
    assert_eq!(e.source, "m*r^2");
    assert_eq!((e.position.line, e.position.column), (29, 9));
    assert_eq!(inertia.unit, "kg m^2");
    assert_eq!(m.parameters[0].value, ParameterValue::Value(1.0));

    let frame2 = &m.bodies[1];
    assert_eq!(
        frame2.attach.to,
        AttachTo::Point {
            body: "frame1".into(),
            point: "hub".into()
        }
    );
    assert_eq!(m.bodies[0].attach.to, AttachTo::Ground);
    assert_eq!(frame2.extended_reference.as_deref(), Some("tip0"));
    let points: Vec<&str> = frame2.points.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(points, ["hub", "tip0", "tip1", "tip2", "tip3"]);

    let impact = m.impact.as_ref().unwrap();
    assert_eq!(impact.strike, "frame2_tip0");
    let relabel: Vec<(&str, &str)> = impact
        .relabel
        .iter()
        .map(|(c, e)| (c.as_str(), e.source.as_str()))
        .collect();
    assert_eq!(
        relabel,
        [
            ("theta1", "frame2.theta"),
            ("theta2", "frame1.theta - pi/2")
        ]
    );
    assert_eq!(impact.posture[1].1.source, "-alpha");
}

#[test]
fn base_of_bad_models_loads() {
    let m = model::load(&bad_model("two_legs")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((m.bodies.len(), m.contacts.len()), (2, 1));
}

#[test]
fn expression_syntax_error() {
    // inertia = "m*l^"  -- the string starts at column 11; its end is 4 characters on.
    let e = load_bad("expression_syntax");
    check(
        &e,
        34,
        16,
        &["unexpected end of expression", "\"m*l^\""],
        &["after `^`"],
    );
}

#[test]
fn unknown_symbol() {
    // inertia = "mm*l^2/12"
    let e = load_bad("unknown_symbol");
    check(
        &e,
        34,
        12,
        &["unknown symbol `mm`", "\"mm*l^2/12\""],
        &[
            "did you mean `m`?",
            "known symbols here are: m, l (parameters); pi",
        ],
    );
}

#[test]
fn unknown_body() {
    // at = "swng.foot"
    let e = load_bad("unknown_body");
    check(
        &e,
        49,
        7,
        &["unknown body `swng`", "swng.foot"],
        &["did you mean `swing`?", "stance, swing"],
    );
}

#[test]
fn missing_field() {
    // The second [[coordinate]] (line 22) has no `unit`.
    let e = load_bad("missing_field");
    check(
        &e,
        22,
        1,
        &["missing field `unit`"],
        &["add the field `unit`"],
    );
}

#[test]
fn duplicate_name() {
    // The second coordinate is called `m`, like the first parameter (line 6, column 9).
    let e = load_bad("duplicate_name");
    check(
        &e,
        23,
        9,
        &["duplicate name `m`", "parameter at line 6, column 9"],
        &["rename this coordinate"],
    );
}

#[test]
fn unknown_point() {
    // attach = { point = "hip", to = "stance.knee" }: the error points at `knee`.
    let e = load_bad("unknown_point");
    check(
        &e,
        45,
        40,
        &["unknown point `knee`", "body `stance`"],
        &["com, foot, hip"],
    );
}

#[test]
fn cyclic_derived_parameter() {
    // a = "2*b", b = "l + a/2": reported at `b` inside a's expression.
    let e = load_bad("cyclic_parameter");
    check(
        &e,
        19,
        11,
        &["`a` depends on itself", "a -> b -> a"],
        &["give one of a, b a `value = NUMBER`"],
    );
}

#[test]
fn relabel_missing_a_coordinate() {
    // relabel = { q1 = "swing.theta" }: reported at the table's `{`.
    let e = load_bad("relabel_missing");
    check(
        &e,
        53,
        11,
        &["relabel misses the coordinate `q2`"],
        &["add `q2 = \"...\"`", "q1, q2"],
    );
}

#[test]
fn bad_identifier() {
    // The second coordinate is called `q-2`.
    let e = load_bad("bad_identifier");
    check(
        &e,
        23,
        9,
        &["invalid coordinate name `q-2`", "not `-`"],
        &["e.g. `q_2`"],
    );
}

#[test]
fn toml_syntax_error() {
    // angle = q1  -- a bare word is no TOML value.
    let e = load_bad("toml_syntax");
    check(&e, 35, 9, &["invalid string"], &["fix the TOML syntax"]);
}

// Further cases, each the reference model with one edit.

#[test]
fn unknown_field() {
    let (from, to) = ("unit = \"kg\"\n", "unit = \"kg\"\nunits = \"kg\"\n");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "units =", 0);
    check(
        &e,
        line,
        column,
        &["unknown field `units`"],
        &["remove or rename this field"],
    );
}

/// A point, a damper's or spring's bodies and a root's ground place are arrays of exactly two:
/// a longer one was read as its first two entries, the rest never checked (`["-a", "0",
/// "zeta"]` derived with `zeta` an unknown symbol nowhere reported).
#[test]
fn two_entry_arrays_hold_exactly_two() {
    // The first frame's last point, made unique by the line after it.
    let tip3 = "tip3 = [\"0\", \"l\"] }\nattach = { point = \"tip0\"";
    let between = "between = [\"frame1\", \"frame2\"]";
    let attach = "attach = { point = \"hub\", to = \"frame1.hub\" }";
    let point = "an array of 2 expressions (x and z)";
    let names = "an array of 2 names";
    for (from, to, needle, says, help) in [
        (
            tip3,
            "tip3 = [\"0\", \"l\", \"zeta\"] }\nattach = { point = \"tip0\"",
            "[\"0\", \"l\", \"zeta\"]",
            format!("invalid length 3, expected {point}"),
            "write a point as its two coordinates",
        ),
        (
            tip3,
            "tip3 = [\"0\"] }\nattach = { point = \"tip0\"",
            "[\"0\"] }\nattach",
            format!("invalid length 1, expected {point}"),
            "write a point as its two coordinates",
        ),
        (
            between,
            "between = [\"frame1\", \"frame2\", \"nosuchbody\"]",
            "[\"frame1\", \"frame2\", \"nosuchbody\"]",
            format!("invalid length 3, expected {names}"),
            "write two names",
        ),
        (
            between,
            "between = [\"frame1\"]",
            "[\"frame1\"]",
            format!("invalid length 1, expected {names}"),
            "write two names",
        ),
        (
            attach,
            "attach = { point = \"hub\", to = \"frame1.hub\", at = [\"0\", \"0\", \"junk\"] }",
            "[\"0\", \"0\", \"junk\"]",
            format!("invalid length 3, expected {point}"),
            "write a point as its two coordinates",
        ),
    ] {
        let e = edit_good(from, to);
        let (line, column) = position_in_good(from, to, needle, 0);
        check(&e, line, column, &[&says], &[help]);
    }
}

/// A joint damper with a negative coefficient feeds energy in (dE/dt = -c w^2 > 0): it derived
/// (`dE/dt = ... + theta1_dot^2`), where a spring's negative damping was refused.
#[test]
fn a_negative_damper_coefficient_is_refused() {
    let (from, to) = ("coefficient = \"eta\"", "coefficient = \"-1\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "coefficient = \"-1\"", 15);
    check(
        &e,
        line,
        column,
        &["damper `hip` has the coefficient -1 N m s/rad; a coefficient must be zero or positive"],
        &["a damper takes energy out"],
    );
}

#[test]
fn wrong_type() {
    let (from, to) = ("value = 9.81", "value = \"9.81\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "\"9.81\"", 0);
    check(&e, line, column, &["invalid type"], &["numbers are bare"]);
}

#[test]
fn name_differs_from_file() {
    let e = edit_good("name = \"crossed_frames\"", "name = \"crossed\"");
    check(
        &e,
        3,
        9,
        &["model name `crossed`", "crossed_frames.toml"],
        &["rename the model to `crossed_frames`"],
    );
}

#[test]
fn unknown_function() {
    let (from, to) = ("expr = \"(theta1 - theta2)/2\"", "expr = \"tan(theta1)\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "tan(", 0);
    check(
        &e,
        line,
        column,
        &["unknown function `tan`"],
        &["sin, cos and sqrt"],
    );
}

#[test]
fn wrong_arity() {
    let (from, to) = (
        "expr = \"(theta1 - theta2)/2\"",
        "expr = \"sin(theta1, 2)\"",
    );
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "sin(", 0);
    check(&e, line, column, &["`sin` takes one argument"], &["sin(x)"]);
}

#[test]
fn coordinate_out_of_scope() {
    // Masses may use parameters only.
    let (from, to) = (
        "mass = \"m\"\ninertia = \"I\"\nangle = \"theta2\"",
        "mass = \"m*theta1\"\ninertia = \"I\"\nangle = \"theta2\"",
    );
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "m*theta1", 2);
    check(
        &e,
        line,
        column,
        &["unknown symbol `theta1`"],
        &["(parameters); pi"],
    );
}

#[test]
fn extended_coordinate_outside_relabel() {
    let (from, to) = ("theta2 = \"-alpha\"", "theta2 = \"-frame1.theta\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "frame1.theta\"", 0);
    check(
        &e,
        line,
        column,
        &["unknown symbol `frame1.theta`"],
        &["only allowed in [impact] relabel", "alpha (descriptors)"],
    );
}

#[test]
fn strike_is_the_stance_contact() {
    let (from, to) = ("strike = \"frame2_tip0\"", "strike = \"frame1_tip0\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "frame1_tip0\"\n#", 0);
    check(
        &e,
        line,
        column,
        &["strike `frame1_tip0` is the stance contact itself"],
        &["frame2_tip0"],
    );
}

#[test]
fn second_ground_attachment() {
    let (from, to) = ("to = \"frame1.hub\"", "to = \"ground\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(
        from,
        to,
        "ground\" }\nextended_reference = \"tip0\"\n\n[[damper]]",
        0,
    );
    check(
        &e,
        line,
        column,
        &["`frame2` is attached to ground, but `frame1` already is"],
        &["frame1.com"],
    );
}

#[test]
fn unknown_extended_reference() {
    let (from, to) = (
        "attach = { point = \"hub\", to = \"frame1.hub\" }\nextended_reference = \"tip0\"",
        "attach = { point = \"hub\", to = \"frame1.hub\" }\nextended_reference = \"tip9\"",
    );
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "tip9", 0);
    check(
        &e,
        line,
        column,
        &["unknown point `tip9` of body `frame2`"],
        &["did you mean `tip0`?", "com, hub, tip0"],
    );
}

#[test]
fn reserved_names() {
    let (from, to) = ("name = \"alpha\"", "name = \"pi\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "pi\"\nexpr", 0);
    check(
        &e,
        line,
        column,
        &["`pi` is reserved"],
        &["choose another name"],
    );

    let (from, to) = ("name = \"alpha\"", "name = \"theta1_dot\"");
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "theta1_dot", 0);
    check(
        &e,
        line,
        column,
        &["ends in `_dot`"],
        &["reserved for velocities"],
    );
}

#[test]
fn keyword_names_collide_after_sanitising() {
    let (from, to) = ("name = \"eta\"", "name = \"type\"");
    let good = std::fs::read_to_string(GOOD).unwrap();
    let src = good
        .replace(from, to)
        .replace("coefficient = \"eta\"", "coefficient = \"type\"")
        .replace("name = \"phi\"", "name = \"type_\"")
        .replace("slope = \"phi\"", "slope = \"type_\"");
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    let line = src[..src.find("name = \"type_\"").unwrap()].lines().count() + 1;
    check(
        &e,
        line,
        9,
        &["`type_` collides with `type`", "both become `type_`"],
        &["rename"],
    );
}

#[test]
fn relabel_extra_coordinate() {
    let (from, to) = (
        "relabel = { theta1 = ",
        "relabel = { theta3 = \"0\", theta1 = ",
    );
    let e = edit_good(from, to);
    let (line, column) = position_in_good(from, to, "theta3", 0);
    check(
        &e,
        line,
        column,
        &["`theta3` in impact relabel is not a coordinate"],
        &["theta1, theta2"],
    );
}

#[test]
fn guess_names_states() {
    let good = std::fs::read_to_string(GOOD).unwrap();
    // The reference model's own [cycle] table is replaced by the ones under test.
    let good = good.split("\n[cycle]").next().unwrap().to_string();
    let src = format!("{good}\n[cycle]\nguess = {{ theta2_dot = 0.5, theta1 = -0.3 }}\n");
    let m = model::parse_model("crossed_frames.toml", &src).unwrap();
    assert_eq!(
        m.guess,
        Some(vec![("theta1".into(), -0.3), ("theta2_dot".into(), 0.5)])
    );

    let src = format!("{good}\n[cycle]\nguess = {{ theta1 = -0.3, omega = 1 }}\n");
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    let lines = src.lines().count();
    check(
        &e,
        lines,
        26,
        &["`omega` in the cycle guess is not a state"],
        &["theta1, theta2, theta1_dot, theta2_dot"],
    );
}

#[test]
fn springs() {
    let good = std::fs::read_to_string(GOOD).unwrap();
    let spring = "\n[[spring]]\nname = \"s\"\nstiffness = \"eta\"\nrest_length = \"l\"\n";
    let src = good.replacen(
        "\n[[contact]]",
        &format!("{spring}between = [\"frame1.tip1\", \"frame2.com\"]\n\n[[contact]]"),
        1,
    );
    let m = model::parse_model("crossed_frames.toml", &src).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        m.springs[0].length,
        SpringLength::Between([
            ("frame1".into(), "tip1".into()),
            ("frame2".into(), "com".into())
        ])
    );

    let src = good.replacen(
        "\n[[contact]]",
        &format!("{spring}length = \"l*sin(theta1)\"\n\n[[contact]]"),
        1,
    );
    let m = model::parse_model("crossed_frames.toml", &src).unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(m.springs[0].length, SpringLength::Expression(_)));

    let src = good.replacen("\n[[contact]]", &format!("{spring}\n[[contact]]"), 1);
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    assert!(
        e.message
            .contains("exactly one of `length`, `between`, `spoke` and `leg`"),
        "{e}"
    );
}

#[test]
fn standard_table_relabel_and_escapes() {
    // `[impact.relabel]` as a standard table, and an escaped string (positions fall back to
    // the string's start).
    let good = std::fs::read_to_string(GOOD).unwrap();
    let src = good.replace(
        "relabel = { theta1 = \"frame2.theta\", theta2 = \"frame1.theta - pi/2\" }\n",
        "",
    )
        + "\n[impact.relabel]\ntheta1 = \"frame2.theta\"\ntheta2 = \"frame1.thet\\u0061 - pj\"\n";
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    let lines = src.lines().count();
    check(
        &e,
        lines,
        11,
        &["unknown symbol `pj`"],
        &["did you mean `pi`?"],
    );
}

#[test]
fn nothing_panics_on_odd_input() {
    let odd = [
        "",
        "name = 1",
        "\u{0}",
        "[[body]]\nname = \"é\"",
        "name = \"x\"\ndoc = \"\"\nparameter = []\ncoordinate = []\nbody = []\ncontact = []\n[gravity]\ng = \"1\"\nslope = \"0\"",
        "name = \"\"\"crossed_frames\"\"\"",
    ];
    for src in odd {
        let e = model::parse_model("x.toml", src).unwrap_err();
        assert!(e.line >= 1 && e.column >= 1, "{e}");
        assert!(!e.help.is_empty(), "{e}");
    }
}

/// `nu` is not reserved any more (the energy-loss ratio is a declared name,
/// energy_loss_declaration.rs), but crossed_frames declares its ratio `nu`: a parameter of that
/// name is the duplicate, reported at the ratio.
#[test]
fn the_ratio_name_is_taken_and_double_underscore_names_are_reserved() {
    let good = std::fs::read_to_string(GOOD).unwrap();
    let src = good.replacen("name = \"eta\"", "name = \"nu\"", 1);
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    assert!(e.message.contains("duplicate name `nu`"), "{e}");
    assert!(e.message.contains("already used by the parameter"), "{e}");
    let src = good.replacen("name = \"eta\"", "name = \"__eta\"", 1);
    let e = model::parse_model("crossed_frames.toml", &src).unwrap_err();
    assert!(e.message.contains("starts with `__`"), "{e}");
}
