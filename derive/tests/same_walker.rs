//! The heel strike's posture and relabel are checked with numbers at the defaults: a posture that
//! does not put the striking foot on the ground, and a relabel after which the walker is another
//! walker (one leg of mass 2 m swapped with a leg of mass m), are refused at their lines instead
//! of giving an impact map and an eps of some other walker (eps 0.699 where this walker's kinetic
//! energies before and after the strike give 0.753). Each is the compass gait edited in one place.

use walker_derive::model::parse_model;

const FILE: &str = "compass_gait.toml";

fn compass_gait() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    std::fs::read_to_string(path).unwrap()
}

/// The compass gait with `from` (which occurs once) replaced by `to`.
fn edited(src: &str, from: &str, to: &str) -> String {
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    src.replace(from, to)
}

fn derives(src: &str) -> Result<(), String> {
    let model = parse_model(FILE, src).map_err(|e| e.to_string())?;
    walker_derive::derive_equations(&model)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// `FILE:LINE:` of the first occurrence of `needle` in `src`.
fn at_line_of(src: &str, needle: &str) -> String {
    let at = src.find(needle).expect("needle in the model");
    format!("{FILE}:{}:", src[..at].matches('\n').count() + 1)
}

const LEG1: &str = "name = \"leg1\"\nmass = \"m\"\ninertia = \"0\"";
const LEG2: &str = "name = \"leg2\"\nmass = \"m\"\ninertia = \"0\"";

#[test]
fn a_relabel_that_swaps_unequal_legs_is_refused_at_the_relabel() {
    let plain = compass_gait();
    derives(&plain).unwrap();
    // (An inertia on one leg alone is not seen: the legs' masses are equal and at mirrored
    // places, and the comparison is of the mass distribution; see the module doc of
    // derive/src/derive/same_walker.rs.)
    for (leg, says) in [
        (
            "name = \"leg1\"\nmass = \"2*m\"\ninertia = \"0\"",
            "its mass is 25 kg",
        ),
        (
            "name = \"leg1\"\nmass = \"m + 0.5\"\ninertia = \"m*0.01\"",
            "kg m^2 before the relabel",
        ),
    ] {
        let src = edited(&plain, LEG1, leg);
        let e = derives(&src).expect_err(leg);
        assert!(e.starts_with(&at_line_of(&src, "relabel = {")), "{e}");
        assert!(e.contains("is not the walker before it"), "{e}");
        assert!(e.contains(says), "{e}");
        assert!(
            e.contains("give both legs the same mass and inertia"),
            "{e}"
        );
        // Both legs alike: the same walker after the strike.
        let both = edited(&src, LEG2, &leg.replace("leg1", "leg2"));
        derives(&both).unwrap_or_else(|e| panic!("{leg}: {e}"));
    }
    // The centre of mass seen from the new stance foot moves through the relabel: the heavy
    // leg, behind before the strike, is ahead after it.
    let src = edited(
        &plain,
        LEG1,
        "name = \"leg1\"\nmass = \"2*m\"\ninertia = \"0\"",
    );
    let e = derives(&src).unwrap_err();
    let x: Vec<f64> = e
        .match_indices("x = ")
        .filter_map(|(i, _)| {
            e[i + 4..]
                .split(' ')
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .take(2)
        .collect();
    assert_eq!(x.len(), 2, "{e}");
    assert!((x[0] - x[1]).abs() > 1e-3, "{e}");
}

#[test]
fn a_posture_that_leaves_the_striking_foot_off_the_ground_is_refused_at_the_posture() {
    let plain = compass_gait();
    for posture in [
        // Both legs at one angle: the swing foot is on the stance foot.
        "posture = { theta1 = \"alpha\", theta2 = \"alpha\" }",
        // The legs not symmetric about the normal: the swing foot is on the ground only where it
        // is on the stance foot (alpha = pi/4).
        "posture = { theta1 = \"alpha\", theta2 = \"pi/2 - alpha\" }",
    ] {
        let src = edited(
            &plain,
            "posture = { theta1 = \"alpha\", theta2 = \"-alpha\" }",
            posture,
        );
        let e = derives(&src).expect_err(posture);
        assert!(e.starts_with(&at_line_of(&src, "posture = {")), "{e}");
        assert!(
            e.contains("does not put the striking contact `leg2_foot` on the ground"),
            "{e}"
        );
        assert!(e.contains("alpha = "), "{e}");
    }
}

#[test]
fn every_shipped_model_is_the_same_walker_after_its_strike() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let src = std::fs::read_to_string(&path).unwrap();
        let model = parse_model(&name, &src).unwrap_or_else(|e| panic!("{e}"));
        walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("{e}"));
        n += 1;
    }
    assert!(n >= 9, "{n} models");
}
