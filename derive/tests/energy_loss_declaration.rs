//! The energy-loss coefficient is data the model file declares (`[impact] energy_loss`), not a
//! consequence of having two coordinates: without the declaration no eps is derived; with it, eps
//! is a function of the declared ratio under its declared name, for either order of the rates;
//! and a bad declaration is an error at the bad entry.

mod common;

use common::{edit, edit_err, located};
use walker_derive::derive_equations;
use walker_derive::model::{self, Model};

/// The reference model's declaration, exactly as in models/crossed_frames.toml.
const DECLARED: &str = r#"energy_loss = { ratio = "nu", rates = ["theta1", "theta2"] }"#;

fn eps_of(m: &Model) -> Option<walker_derive::derive::EnergyLoss> {
    let eq = derive_equations(m).unwrap_or_else(|e| panic!("{e}"));
    eq.impact.expect("crossed_frames has an impact").energy_loss
}

#[test]
fn a_model_without_the_declaration_derives_no_eps() {
    let m = edit(DECLARED, "", "").unwrap();
    assert_eq!(m.coordinates.len(), 2, "still two coordinates");
    assert!(m.impact.as_ref().unwrap().energy_loss.is_none());
    let eq = derive_equations(&m).unwrap();
    let imp = eq.impact.as_ref().unwrap();
    assert!(
        imp.energy_loss.is_none(),
        "eps derived without a declaration"
    );
    assert!(imp.velocity_ratio.is_none());
    // The rest of the impact is unchanged: Xi at the posture is still there.
    assert!(imp.xi_posture.is_some());
}

/// The same physics declared as `mu = theta1'/theta2'`: the pre-impact velocities are then
/// `(mu, 1)` instead of `(1, nu)`, and eps = K+/K- does not depend on their scale, so
/// eps_mu(mu) = eps_nu(1/mu) at every posture and parameter.
#[test]
fn a_renamed_reversed_ratio_gives_the_same_eps_in_its_own_name() {
    let reference = eps_of(&edit(DECLARED, DECLARED, "").unwrap()).expect("declared: eps");
    let m = edit(
        DECLARED,
        r#"energy_loss = { ratio = "mu", rates = ["theta2", "theta1"] }"#,
        "",
    )
    .unwrap();
    let vr = m.impact.as_ref().unwrap().energy_loss.clone().unwrap();
    assert_eq!((vr.ratio.as_str(), vr.rates), ("mu", [1, 0]));
    let renamed = eps_of(&m).expect("declared: eps");
    let symbols = renamed.epsilon.symbols();
    assert!(symbols.iter().any(|s| s == "mu"), "{symbols:?}");
    assert!(!symbols.iter().any(|s| s == "nu"), "{symbols:?}");
    let mut checked = 0;
    for k in 0..25 {
        let (alpha, mu, i) = (
            0.05 + 0.03 * k as f64,
            0.2 + 0.17 * k as f64,
            0.01 * k as f64,
        );
        let at = |ratio: (&'static str, f64)| {
            move |s: &str| match s {
                "m" | "l" => Some(1.0),
                "I" => Some(i),
                "alpha" => Some(alpha),
                _ if s == ratio.0 => Some(ratio.1),
                _ => None,
            }
        };
        let a = renamed.epsilon.eval(&at(("mu", mu))).unwrap();
        let b = reference.epsilon.eval(&at(("nu", 1.0 / mu))).unwrap();
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "alpha {alpha}, mu {mu}, I {i}: {a} vs {b}"
        );
        checked += 1;
    }
    assert_eq!(checked, 25);
}

#[test]
fn rates_naming_an_unknown_coordinate_is_located_at_it() {
    let e = edit_err(
        DECLARED,
        r#"energy_loss = { ratio = "nu", rates = ["theta1", "theta3"] }"#,
    );
    assert!(
        e.message
            .contains("`theta3` in energy_loss rates is not a coordinate"),
        "{e}"
    );
    assert!(
        e.help.contains("did you mean `theta1`?") || e.help.contains("theta2"),
        "{e}"
    );
    // At the bad entry itself, on the declaration's line.
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let line = good
        .lines()
        .position(|l| l.starts_with("energy_loss"))
        .unwrap()
        + 1;
    let text = good.lines().nth(line - 1).unwrap();
    let col = text.find("\"theta2\"").unwrap() + 2;
    assert_eq!((e.line, e.column), (line, col), "{e}");
}

#[test]
fn bad_declarations_are_located_errors() {
    let cases = [
        (
            r#"energy_loss = { ratio = "nu", rates = ["theta1"] }"#,
            "rates has 1 entries",
        ),
        (
            r#"energy_loss = { ratio = "nu", rates = ["theta1", "theta2", "theta1"] }"#,
            "rates has 3 entries",
        ),
        (
            r#"energy_loss = { ratio = "nu", rates = ["theta2", "theta2"] }"#,
            "names `theta2` twice",
        ),
        (
            r#"energy_loss = { ratio = "eta", rates = ["theta1", "theta2"] }"#,
            "duplicate name `eta`",
        ),
        (
            r#"energy_loss = { ratio = "alpha", rates = ["theta1", "theta2"] }"#,
            "duplicate name `alpha`",
        ),
        (
            r#"energy_loss = { ratio = "nu_dot", rates = ["theta1", "theta2"] }"#,
            "ends in `_dot`",
        ),
        (
            r#"energy_loss = { ratio = "nu", rate = ["theta1", "theta2"] }"#,
            "unknown field `rate`",
        ),
        (r#"energy_loss = { rates = ["theta1", "theta2"] }"#, "ratio"),
        (r#"energy_loss = "nu""#, "invalid type"),
    ];
    for (to, want) in cases {
        let e = edit_err(DECLARED, to);
        assert!(e.to_string().contains(want), "{to}: want {want:?}, got {e}");
    }
}

/// Only two coordinates make one ratio enough: a one-coordinate model's declaration is refused
/// at it, saying why.
#[test]
fn a_declaration_on_a_one_coordinate_model_is_refused() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/rimless_wheel.toml");
    let src = std::fs::read_to_string(path).unwrap();
    let posture = src
        .lines()
        .find(|l| l.starts_with("posture = "))
        .expect("rimless wheel posture");
    let src = src.replacen(
        posture,
        &format!("{posture}\nenergy_loss = {{ ratio = \"nu\", rates = [\"theta\", \"theta\"] }}"),
        1,
    );
    let e = model::parse_model("models/rimless_wheel.toml", &src).unwrap_err();
    located(&e.to_string());
    assert!(
        e.message
            .contains("energy_loss needs a model of two coordinates"),
        "{e}"
    );
}

/// `nu` is no longer a reserved word: a model that declares no ratio may call a parameter `nu`;
/// declaring the ratio `nu` beside it is the duplicate it is.
#[test]
fn nu_is_a_declared_name_not_a_reserved_one() {
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let src = good
        .replacen(DECLARED, "", 1)
        .replacen("name = \"eta\"", "name = \"nu\"", 1)
        .replace("coefficient = \"eta\"", "coefficient = \"nu\"");
    let m = model::parse_model(common::FILE, &src).unwrap_or_else(|e| panic!("{e}"));
    assert!(m.parameters.iter().any(|p| p.name == "nu"));
    let src = good
        .replacen("name = \"eta\"", "name = \"nu\"", 1)
        .replace("coefficient = \"eta\"", "coefficient = \"nu\"");
    let e = model::parse_model(common::FILE, &src).unwrap_err();
    located(&e.to_string());
    assert!(e.message.contains("duplicate name `nu`"), "{e}");
}
