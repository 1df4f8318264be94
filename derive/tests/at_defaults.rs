//! A model whose equations are no numbers at its parameters' defaults is refused with the cause,
//! not compiled into a simulator that returns NaN: a gravity `sqrt(-g)`, a negative or infinite
//! gravity or slope, a descriptor `sqrt(-1)`, a coordinate no body moves with (a zero row of the
//! mass matrix). Each is the compass gait edited in one place.

use walker_derive::model::parse_model;

const FILE: &str = "compass_gait.toml";

fn compass_gait() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    std::fs::read_to_string(path).unwrap()
}

/// The compass gait with `from` (which occurs once) replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let src = compass_gait();
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    src.replace(from, to)
}

/// The error the edited model gives, from loading or from the derivation.
fn error_of(src: &str) -> String {
    match parse_model(FILE, src) {
        Err(e) => e.to_string(),
        Ok(model) => match walker_derive::derive_equations(&model) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("the edited model derives"),
        },
    }
}

/// `FILE:LINE:` of the first occurrence of `needle` in `src`.
fn at_line_of(src: &str, needle: &str) -> String {
    let at = src.find(needle).expect("needle in the model");
    format!("{FILE}:{}:", src[..at].matches('\n').count() + 1)
}

#[test]
fn a_gravity_that_is_no_number_or_negative_at_the_defaults_is_refused_at_its_line() {
    for (g, says) in [
        ("sqrt(-g)", "gravitational acceleration g NaN m/s^2"),
        ("-g", "gravitational acceleration g -9.81 m/s^2"),
    ] {
        let src = edited("g = \"g\"", &format!("g = \"{g}\""));
        let e = error_of(&src);
        assert!(e.starts_with(&at_line_of(&src, "g = \"")), "{e}");
        assert!(e.contains(says), "{e}");
        assert!(e.contains("with g = 9.81"), "{e}");
        assert!(e.contains("help: give g as a number"), "{e}");
    }
    // Zero gravity is a model (a walker in orbit does not walk, but its equations are numbers).
    let src = edited("g = \"g\"", "g = \"0\"");
    let model = parse_model(FILE, &src).unwrap();
    walker_derive::derive_equations(&model).unwrap();
}

#[test]
fn an_infinite_slope_is_refused_at_its_line() {
    let src = edited(
        "slope = \"gamma\"",
        "slope = \"1/(gamma - 0.05235987755982988)\"",
    );
    let e = error_of(&src);
    assert!(e.starts_with(&at_line_of(&src, "slope = ")), "{e}");
    assert!(
        e.contains("slope `1/(gamma - 0.05235987755982988)` is inf"),
        "{e}"
    );
}

#[test]
fn a_descriptor_that_is_no_number_at_any_state_tried_is_refused_and_one_that_is_somewhere_is_not() {
    let src = edited(
        "expr = \"(theta1 - theta2)/2\"",
        "expr = \"sqrt(-1 - theta1^2)\"",
    );
    let e = error_of(&src);
    assert!(e.starts_with(&at_line_of(&src, "expr = \"sqrt")), "{e}");
    assert!(
        e.contains("descriptor `alpha` = `sqrt(-1 - theta1^2)` is not a finite number"),
        "{e}"
    );
    // NaN for a negative stance angle only: a number where the walker may walk.
    let src = edited("expr = \"(theta1 - theta2)/2\"", "expr = \"sqrt(theta1)\"");
    passes_the_finite_check(&src, FILE);
}

/// The edited model is not refused for a descriptor that is no number: it derives, or is refused
/// only later, because its posture (written for the model's own descriptor) is not at the
/// edited descriptor (`strike_posture.rs`).
fn passes_the_finite_check(src: &str, file: &str) {
    let model = parse_model(file, src).unwrap();
    if let Err(e) = walker_derive::derive_equations(&model) {
        let e = e.to_string();
        assert!(
            e.contains("the impact posture is not at its descriptors"),
            "{e}"
        );
    }
}

/// A descriptor is evaluated at the pre-impact state, which the relabel mirrors: one that is
/// a number only there (NaN around the post-impact cycle guess) is not refused as no number,
/// as its mirror image and states around zero are tried too. (The edit leaves the posture
/// written for the model's own descriptor, which the posture check then refuses.)
#[test]
fn a_descriptor_that_is_a_number_only_before_the_impact_passes_the_finite_check() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");
    let src = std::fs::read_to_string(path).unwrap();
    // The guess has theta1 - theta2 = 0.83 rad: the root's argument is -1.33 there, and
    // 0.33 at the guess's mirror image.
    let from = "expr = \"(theta1 - theta2)/2\"";
    assert_eq!(src.matches(from).count(), 1);
    let src = src.replace(from, "expr = \"sqrt(theta2 - theta1 - 0.5)\"");
    passes_the_finite_check(&src, "crossed_frames.toml");
}

#[test]
fn a_coordinate_no_body_moves_with_is_named() {
    let phi =
        "[[coordinate]]\nname = \"phi\"\nunit = \"rad\"\ndoc = \"Moves nothing.\"\n\n[gravity]";
    // Without an impact, and with one whose relabel gives phi a body's angle (the impact's
    // constraint form is singular too, but the cause is named first).
    let src = compass_gait();
    let without_impact = src[..src.find("[impact]").unwrap()].replace("[gravity]", phi);
    let with_impact = src
        .replace("[gravity]", phi)
        .replace(
            "theta2 = \"leg1.theta\" }",
            "theta2 = \"leg1.theta\", phi = \"hip.theta\" }",
        )
        .replace(
            "theta2 = \"-alpha\" }",
            "theta2 = \"-alpha\", phi = \"0\" }",
        )
        .replace(
            "energy_loss = { ratio = \"nu\", rates = [\"theta1\", \"theta2\"] }",
            "",
        );
    assert!(with_impact.contains("phi = \"hip.theta\"") && with_impact.contains("phi = \"0\""));
    for src in [without_impact, with_impact] {
        let e = error_of(&src);
        assert!(
            e.starts_with(&format!("{FILE}: the stance mass matrix is singular")),
            "{e}"
        );
        assert!(e.contains("no body moves with the coordinate `phi`"), "{e}");
    }
}

#[test]
fn every_model_of_the_project_passes_the_check() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let model = walker_derive::model::load(&path).unwrap();
            if let Err(e) = walker_derive::derive_equations(&model) {
                panic!("{}: {e}", path.display());
            }
        }
    }
}

/// A slope written as a number (`"0.05"`, `"pi/60"`) cannot stay exact inside the sines the
/// equations keep it in: refused at the slope, with how to declare it as a parameter (a
/// reviewer read the table's "expressions" and wrote numbers). A multiple of pi/2 derives.
#[test]
fn a_slope_written_as_a_number_is_refused_with_how_to_declare_it() {
    for (slope, value) in [
        ("0.05", "value = 0.05`"),
        ("pi/60", "value = 0.05235987755982988`"),
    ] {
        let src = edited("slope = \"gamma\"", &format!("slope = \"{slope}\""));
        let e = error_of(&src);
        assert!(e.starts_with(&at_line_of(&src, "slope = ")), "{e}");
        assert!(
            e.contains("declare it as a parameter") && e.contains(value),
            "{slope}: {e}"
        );
    }
    let flat = edited("slope = \"gamma\"", "slope = \"0\"");
    let model = parse_model(FILE, &flat).unwrap();
    walker_derive::derive_equations(&model).unwrap();
}
