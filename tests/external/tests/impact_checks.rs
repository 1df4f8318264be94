//! A model whose impact map is not a plastic impact of the configuration it starts from ends the
//! step with a typed outcome instead of a number: `models/kneed_walker_attempt.toml` relabels the
//! bent swing leg (thigh and shank at different angles) into a straight stance leg.

use walker_external::kneed_walker_attempt as kw;
use walker_sim::hybrid::{self, Options, Outcome};
use walker_sim::model::State;

#[test]
fn a_relabel_that_straightens_a_bent_leg_is_a_typed_outcome_not_a_step() {
    let p = kw::Params::default();
    // The derivation cannot prove this relabel (it is wrong), so the strike checks it.
    assert_eq!(kw::RELABEL_PARTNERS, None);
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

/// The report: `walker cycle` on this model converged to a meaningless fixed point (step
/// length 0.034 m, multiplier -6.22). Its impacts now end in typed outcomes, so the search finds
/// no cycle and says why. (`--bilateral`: with the ground only pushing, the model file's default,
/// most starts end earlier, lifting off the stance foot, and the impacts are not reached.)
#[test]
fn the_cycle_search_on_the_attempt_finds_no_cycle_and_says_why() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/kneed_walker_attempt.toml"
    );
    let out = walker_cli::cli::run(
        walker_external::MODELS,
        ["walker", "cycle", file, "--bilateral"],
    );
    let e = out.expect_err("no cycle").to_string();
    println!("{e}");
    // It names how most starts ended: an impact that gains energy or a relabel mismatch.
    assert!(
        e.contains("gains kinetic energy") || e.contains("moves a contact point"),
        "{e}"
    );
}
