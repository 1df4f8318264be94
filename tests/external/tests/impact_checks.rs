//! A model whose impact map is not a plastic impact of the configuration it starts from ends the
//! step with a typed outcome instead of a number: `models/kneed_walker_attempt.toml` relabels the
//! bent swing leg (thigh and shank at different angles) into a straight stance leg.

use walker_external::kneed_walker_attempt as kw;
use walker_sim::hybrid::{self, Options, Outcome};
use walker_sim::model::State;

#[test]
fn a_relabel_that_straightens_a_bent_leg_is_a_typed_outcome_not_a_step() {
    let p = kw::Params::default();
    // Stance leg behind the vertical and moving forward, the swing knee bent by 0.4 rad.
    let x = State::from_slice(&[-0.2, 0.25, 0.65, 1.0, -0.5, -0.5]).unwrap();
    let sim = hybrid::simulate(&p, &x, 3, &Options::default(), false);
    println!("{:?}: {}", sim.outcome, sim.outcome);
    match &sim.outcome {
        Outcome::ImpactGainsEnergy { step, eps } => {
            assert_eq!(*step, 0);
            assert!(*eps > 1.0, "{eps}");
        }
        Outcome::RelabelMismatch { step, distance } => {
            assert_eq!(*step, 0);
            // The hip is L = 1 m from the new stance foot after the relabel, closer before.
            assert!(*distance > 1e-3, "{distance}");
        }
        o => panic!(
            "expected a typed impact failure, got {o:?} after {} steps",
            sim.steps.len()
        ),
    }
    assert!(
        sim.steps.is_empty(),
        "no step may be recorded: {:?}",
        sim.steps
    );
}
