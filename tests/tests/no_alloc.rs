//! The simulator's numeric core allocates nothing through `&dyn Walker`: one whole stance phase
//! and heel strike of a generated model, counted with a counting global allocator.

use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::Walker;
use walker_tests::{alloc_count, state};

#[global_allocator]
static GLOBAL: alloc_count::Counting = alloc_count::Counting;

#[test]
fn a_step_through_dyn_walker_allocates_nothing() {
    let w: &dyn Walker = &walker_generated::crossed_frames::DEFAULT;
    let x0 = state(w.guess().expect("crossed_frames has a [cycle] guess"));
    let opts = Options::default();
    let before = alloc_count::on_this_thread();
    let out = hybrid::step(w, &x0, &opts);
    let after = alloc_count::on_this_thread();
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    assert_eq!(after - before, 0, "heap allocations during one step");
    // The counter does see an allocation on this thread.
    let v = std::hint::black_box(vec![1u8; 8]);
    assert!(alloc_count::on_this_thread() > after, "{}", v.len());
}

#[test]
fn a_poincare_map_evaluation_allocates_nothing() {
    // P^2 of crossed_frames and P of the compass gait (an ignored scuff restarts the integrator
    // inside the step).
    let cf: &dyn Walker = &walker_generated::crossed_frames::DEFAULT;
    let cg: &dyn Walker = &walker_generated::compass_gait::DEFAULT;
    let opts = Options::default();
    let x_cf = state(cf.guess().expect("crossed_frames has a [cycle] guess"));
    let x_cg = walker_sim::analysis::posture_start(cg, &opts).expect("a compass-gait start");
    for (w, x, k) in [(cf, x_cf, 2), (cg, x_cg, 1)] {
        let before = alloc_count::on_this_thread();
        let out = walker_sim::analysis::poincare(w, &x, k, &opts);
        let after = alloc_count::on_this_thread();
        assert!(out.is_ok(), "{}: {out:?}", w.name());
        assert_eq!(
            after - before,
            0,
            "heap allocations during P^{k} of {}",
            w.name()
        );
    }
}

/// A step of the telescopic walker (single support, touchdown, double support solved as the
/// constrained dynamics at run time, lift-off) allocates nothing either.
#[test]
fn a_constrained_step_allocates_nothing() {
    let w = walker_tests::telescopic::walker(0.2, 10000.0, 0.0);
    let x0 = walker_tests::telescopic::start_from_rigid(&w);
    let w: &dyn Walker = &w;
    let opts = Options::default();
    let before = alloc_count::on_this_thread();
    let out = hybrid::step(w, &x0, &opts);
    let after = alloc_count::on_this_thread();
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    assert_eq!(
        after - before,
        0,
        "heap allocations during one constrained step"
    );
}
