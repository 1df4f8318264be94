//! `[ground] contact`: the model file says whether the ground may pull. Absent, it only pushes
//! (unilateral); crossed_frames declares the paper's bilateral pin; a wrong value or key is a
//! located error with a help line.

use walker_derive::model;

const CROSSED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");
const COMPASS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");

fn read(path: &str) -> String {
    std::fs::read_to_string(path).expect("model file")
}

#[test]
fn absent_is_unilateral_and_crossed_frames_declares_bilateral() {
    let cg = model::parse_model("models/compass_gait.toml", &read(COMPASS)).unwrap();
    assert!(!cg.bilateral_ground);
    let cf = model::parse_model("models/crossed_frames.toml", &read(CROSSED)).unwrap();
    assert!(cf.bilateral_ground);
    // Written out, the default reads the same as absent.
    let src = read(CROSSED).replace("contact = \"bilateral\"", "contact = \"unilateral\"");
    let m = model::parse_model("models/crossed_frames.toml", &src).unwrap();
    assert!(!m.bilateral_ground);
}

#[test]
fn an_unknown_contact_is_a_located_error_with_both_choices() {
    let src = read(CROSSED).replace("contact = \"bilateral\"", "contact = \"sticky\"");
    let e = model::parse_model("models/crossed_frames.toml", &src).unwrap_err();
    let at = src.find("contact = \"sticky\"").unwrap();
    assert_eq!(e.line, src[..at].matches('\n').count() + 1, "{e}");
    assert!(e.message.contains("unknown ground contact `sticky`"), "{e}");
    assert!(
        e.help.contains("\"unilateral\"") && e.help.contains("\"bilateral\""),
        "{e}"
    );
}

#[test]
fn an_unknown_key_in_ground_is_refused() {
    let src = read(CROSSED).replace("contact = \"bilateral\"", "friction = 0.8");
    let e = model::parse_model("models/crossed_frames.toml", &src).unwrap_err();
    assert!(e.to_string().contains("friction"), "{e}");
}
