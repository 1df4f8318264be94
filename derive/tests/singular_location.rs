//! "impact constraint form singular" named no line:column: a body with no inertia, points off
//! its centre of mass and only its centre of mass held by the constraints is now located.

use walker_derive::model::parse_model;

#[test]
fn a_spinless_body_is_located_at_its_inertia() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    let src = std::fs::read_to_string(path).unwrap();
    // The hip, a point mass held at its centre of mass, gets a point off it: an angle that no
    // constraint and no inertia sets.
    let at = src.find("name = \"hip\"").unwrap();
    let angle = at + src[at..].find("angle = \"0\"").unwrap() + "angle = \"0\"".len();
    let edited = format!(
        "{}\npoints = {{ top = [\"0.1\", \"0\"] }}{}",
        &src[..angle],
        &src[angle..]
    );
    let inertia = at + edited[at..].find("inertia = ").unwrap();
    let line = edited[..inertia].matches('\n').count() + 1;
    let model = parse_model("compass_gait.toml", &edited).unwrap();
    let e = walker_derive::derive_equations(&model)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&format!("compass_gait.toml:{line}:")), "{e}");
    assert!(e.contains("body `hip` has no inertia"), "{e}");
    assert!(e.contains("help: give `hip` an inertia"), "{e}");
}
