//! A model without phases whose spring is declared as a leg (models/slip_leg.toml): its one
//! stance phase loads the spring, so the leg reports its force there (a table of phases is
//! empty for such a model; the spring acts in phase 0 all the same).

use walker_external::slip_leg;
use walker_sim::model::Walker;

#[test]
fn a_phaseless_models_leg_acts_in_its_stance_and_pushes_as_its_spring() {
    let w = slip_leg::Params::default();
    assert_eq!(w.spring_names(), ["leg"]);
    assert!(
        w.spring_acts(0, 0),
        "the one spring acts in the stance phase"
    );
    assert!(
        !w.spring_acts(1, 0) && !w.spring_acts(0, 1),
        "no other phase or spring"
    );
    // The mass at (x, z) over the foot at the origin, the leg compressed: k (L0 - L) (x, z) / L.
    for (x, z) in [(0.1, 0.95), (-0.2, 0.9), (0.0, 0.99)] {
        let state = [x, z, 0.3, -0.1];
        let mut f = [[f64::NAN; 2]; 1];
        w.leg_forces(0, &state, &mut f);
        let l = f64::hypot(x, z);
        let push = w.k * (w.L0 - l) / l;
        assert!(
            (f[0][0] - push * x).abs() < 1e-9 * push.abs().max(1.0),
            "{f:?}"
        );
        assert!(
            (f[0][1] - push * z).abs() < 1e-9 * push.abs().max(1.0),
            "{f:?}"
        );
        assert!(f[0][1] > 0.0, "a compressed leg pushes");
    }
}
