//! `[cycle] section`: models/kneed_walker.toml with its Poincare section just after the knee
//! strike (tests/external/models/kneed_walker_midstep.toml). A return map on another section of
//! the same gait has the same period and the same nonzero multipliers, and its fixed point is the
//! gait's state just after the knee strike.

use walker_external::kneed_walker_midstep as mid;
use walker_generated::kneed_walker as kw;
use walker_sim::analysis::{self, CycleOptions};
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::{State, Walker};

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * a.abs().max(1.0),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn the_section_after_the_knee_strike_sees_the_same_gait() {
    let (w, m) = (kw::Params::default(), mid::Params::default());
    assert_eq!(m.section_phase(), 1);
    let opts = CycleOptions::default();
    let g = |w: &dyn Walker| State::from_slice(w.guess().unwrap()).unwrap();
    let a = analysis::find_cycle(&w, &g(&w), &opts).expect("the gait on the heel-strike section");
    let b = analysis::find_cycle(&m, &g(&m), &opts).expect("the gait on the knee-strike section");
    close(a.step_period, b.step_period, 1e-9, "period");
    close(a.step_length, b.step_length, 1e-9, "step length");
    close(
        a.descriptors[0],
        b.descriptors[0],
        1e-9,
        "alpha at heel strike",
    );
    // The fixed point on the later section is where the gait is just after its knee strike.
    let StepOutcome::Strike { phases, .. } = hybrid::step(&w, &a.section, &Options::default())
    else {
        panic!("a step");
    };
    let knee = phases.spans().next().unwrap().end;
    let mut after = a.section;
    let out = hybrid::step_observed_phases(&w, &a.section, &Options::default(), &mut |p, t, y| {
        if p == 1 && (t - knee).abs() < 1e-12 {
            after = *y;
        }
    });
    assert!(matches!(out, StepOutcome::Strike { .. }));
    for i in 0..6 {
        close(
            b.section[i],
            after[i],
            1e-8,
            &format!("section component {i}"),
        );
    }
    // The same nonzero multipliers (DP on two sections of one orbit are conjugate).
    let big = |c: &analysis::CycleResult| {
        let mut v: Vec<f64> = c
            .multipliers
            .iter()
            .map(|(r, i)| r.hypot(*i))
            .filter(|m| *m > 1e-6)
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let (ma, mb) = (big(&a), big(&b));
    assert_eq!(ma.len(), 3, "{ma:?}");
    assert_eq!(ma.len(), mb.len(), "{ma:?} vs {mb:?}");
    for (x, y) in ma.iter().zip(&mb) {
        close(*x, *y, 1e-6, "multiplier modulus");
    }
    // A step from this section: two-link phase, heel strike, three-link phase, knee strike.
    let StepOutcome::Strike { phases, .. } = hybrid::step(&m, &b.section, &Options::default())
    else {
        panic!("a step from the knee-strike section");
    };
    let order: Vec<usize> = phases.spans().map(|s| s.phase).collect();
    assert_eq!(order, [1, 0]);
}

/// An expression guard and a continuous release (tests/external/models/kneed_walker_latched.toml):
/// the swing knee is held straight after the heel strike until theta1 rises through -0.2 rad, then
/// released without a reset; the knee strike and the heel strike follow as in the kneed walker.
#[test]
fn an_expression_guard_releases_the_knee_continuously() {
    use walker_external::kneed_walker_latched as lw;
    let (k, w) = (kw::Params::default(), lw::Params::default());
    assert_eq!(w.phase_names(), ["early", "three_link", "two_link"]);
    let t = w.transitions();
    assert!(!t[0].plastic && t[0].rising && t[1].plastic);
    let x0 = analysis::find_cycle(
        &k,
        &State::from_slice(k.guess().unwrap()).unwrap(),
        &CycleOptions::default(),
    )
    .expect("the kneed gait")
    .section;
    // Every point of the step with its phase; the release's two sides at the same time.
    let mut seen: Vec<(usize, f64, State)> = Vec::new();
    let out = hybrid::step_observed_phases(&w, &x0, &Options::default(), &mut |p, t, y| {
        seen.push((p, t, *y))
    });
    let StepOutcome::Strike { phases, .. } = out else {
        panic!("a step: {out:?}")
    };
    let order: Vec<usize> = phases.spans().map(|s| s.phase).collect();
    assert_eq!(order, [0, 1, 2]);
    let t_release = phases.spans().next().unwrap().end;
    let before = seen
        .iter()
        .rev()
        .find(|(p, t, _)| *p == 0 && *t == t_release)
        .expect("the release's pre-state");
    let after = seen
        .iter()
        .find(|(p, t, _)| *p == 1 && *t == t_release)
        .expect("the release's post-state");
    close(before.2[0], -0.2, 1e-10, "theta1 at the release");
    for i in 0..6 {
        assert_eq!(
            before.2[i], after.2[i],
            "a continuous release keeps component {i}"
        );
    }
    // Until then the knee was held: theta3 = theta2 and equal rates.
    for (p, _, y) in seen.iter().filter(|(p, _, _)| *p == 0) {
        assert!(
            (y[2] - y[1]).abs() < 1e-12 && (y[5] - y[4]).abs() < 1e-9,
            "phase {p}: {y:?}"
        );
    }
    // Energy is conserved through the release (no impact) and lost at the knee strike.
    let e = |x: &State| hybrid::total_energy(&w, x);
    close(
        e(&before.2),
        e(&after.2),
        1e-14,
        "energy through the release",
    );
}
