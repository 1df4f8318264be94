//! A parameter without a `range` can still not make a quantity that keeps a sign break its rule
//! at run time: the generated `set` checks the model file's rules (a body's mass positive, an
//! inertia not negative, ...) at every value set, as validation checks them at the defaults.
//! Before, `walker cycle --set J=-0.1` of a compass gait whose inertia parameter had no range
//! reported a "stable" cycle of a walker with a negative moment of inertia. These models declare
//! no ranges.

use walker_external::{impact_chain5 as chain, six_spoke_wheel as wheel, MODELS};
use walker_sim::model::SetError;

#[test]
fn a_negative_mass_or_inertia_is_refused_and_the_parameters_are_kept() {
    let mut p = wheel::Params::default();
    let m = p.m;
    match p.set("m", -2.0) {
        Err(SetError::Unphysical {
            name,
            value,
            quantity,
            at,
            ..
        }) => {
            assert_eq!((name.as_str(), value, at), ("m", -2.0, -2.0));
            assert_eq!((quantity.owner, quantity.what), ("body `wheel`", "mass"));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(p.m, m, "the mass before is kept");
    // Zero is no mass either; a positive value is set.
    assert!(matches!(p.set("m", 0.0), Err(SetError::Unphysical { .. })));
    p.set("m", 3.0).unwrap();
    assert_eq!(p.m, 3.0);

    let mut c = chain::Params::default();
    let e = c.set("I3", -0.01).unwrap_err();
    assert_eq!(
        e.to_string(),
        "`I3` = -0.01 kg*m^2 gives body `link3` the inertia -0.01 kg m^2, which must be zero or \
         positive (checked at every value set, as at the model file's defaults)"
    );
    // An inertia of 0 is a point mass: allowed.
    c.set("I3", 0.0).unwrap();
}

#[test]
fn the_command_refuses_a_negative_mass_with_the_quantity_it_breaks() {
    let err = walker_cli::cli::run(
        MODELS,
        ["walker", "cycle", "six_spoke_wheel", "--set", "m=-2"],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("gives body `wheel` the mass -2 kg, which must be positive"),
        "{err}"
    );
}
