//! A pinned stance contact without a lift-off (models/crossed_frames_pinned.toml: the flight
//! walker's stance alone, one phase): with the ground that only pushes, its normal force from the
//! constrained solve is the unilateral guard, and the step ends as `ground_pulls` where the rigid
//! tree's own momentum-balance force falls through 0 (models/crossed_frames.toml).

use walker_external::crossed_frames_pinned as pinned;
use walker_generated::crossed_frames as rigid;
use walker_sim::analysis::{self, CycleOptions};
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::{State, Walker};

fn floating(l: f64, s: &[f64]) -> State {
    let (t1, w1) = (s[0], s[2]);
    State::from_slice(&[
        l * t1.sin(),
        l * t1.cos(),
        t1,
        s[1],
        l * w1 * t1.cos(),
        -l * w1 * t1.sin(),
        w1,
        s[3],
    ])
    .unwrap()
}

#[test]
fn a_pinned_contact_without_lift_off_ends_the_step_where_the_ground_would_pull() {
    let (mut p, mut r) = (pinned::Params::default(), rigid::Params::default());
    p.set("phi", 0.3).unwrap();
    r.set("phi", 0.3).unwrap();
    assert!(p.pins_contacts() && p.pinned(0, 0));
    let g = State::from_slice(r.guess().unwrap()).unwrap();
    let c = analysis::find_cycle(&r, &g, &CycleOptions::default()).unwrap();
    let unilateral = Options {
        unilateral: true,
        ..Options::default()
    };
    let StepOutcome::GroundPulls { t: t_rigid, .. } = hybrid::step(&r, &c.section, &unilateral)
    else {
        panic!("the rigid gait pulls at phi 0.3");
    };
    let x0 = floating(p.l, c.section.as_ref());
    match hybrid::step(&p, &x0, &Options::for_walker(&p)) {
        StepOutcome::GroundPulls { contact, t } => {
            assert_eq!(p.contact_names()[contact], "frame1_tip0");
            assert!((t - t_rigid).abs() < 1e-9, "{t} against {t_rigid}");
        }
        other => panic!("{other:?}"),
    }
    // Held whatever its force, the step is the rigid walker's.
    let StepOutcome::Strike { t, .. } = hybrid::step(&p, &x0, &Options::default()) else {
        panic!("a bilateral step");
    };
    assert!(
        (t - c.step_period).abs() < 1e-9,
        "{t} against {}",
        c.step_period
    );
}
