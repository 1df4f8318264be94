//! The simulator's step at its default settings against a fine-step reference of the same
//! equations, over many random starts: the same outcome (strike, fall, which contact touched the
//! ground), the same strike time and post-impact state. The reference is DOPRI5 at rtol 1e-13
//! with steps of at most 0.2 ms, so its guards are sampled every 50 us: a contact that dips below
//! the ground for longer than that is seen by it, and must be seen by the default step too
//! (a dip of depth d under a contact moving with vertical acceleration a lasts 2 sqrt(d / a):
//! 50 us at d = 6e-9 m for a = 10 m/s^2).

use walker_generated::{compass_gait as cg, crossed_frames as cf};
use walker_sim::analysis::{self, CycleOptions};
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::{State, Walker};

fn reference() -> Options {
    Options {
        rtol: 1e-13,
        atol: 1e-14,
        h_max: 2e-4,
        ..Options::default()
    }
}

/// The reference outcome and the smallest |height| [m] of any contact but the stance one over
/// the reference run's accepted points (every <= 0.2 ms) before its last (the event itself).
fn reference_step(w: &dyn Walker, x: &State) -> (StepOutcome, f64) {
    let n = w.contact_names().len();
    let stance = hybrid::stance_contact(w, x);
    let (mut lowest, mut at_last) = (f64::INFINITY, f64::INFINITY);
    let mut c = [[0.0; 2]; 32];
    let out = hybrid::step_observed(w, x, &reference(), &mut |t, y| {
        lowest = lowest.min(at_last);
        at_last = f64::INFINITY;
        if t > 0.0 {
            w.contact_positions(y, &mut c[..n]);
            for (i, &[xi, zi]) in c[..n].iter().enumerate() {
                // A compass gait's swing foot passes through the ground behind the stance foot
                // by design (scuffing is ignored): not a tangency.
                let scuff = w.ignore_scuffing() && i == w.strike() && xi <= hybrid::SCUFF_DISTANCE;
                if Some(i) != stance && !scuff {
                    at_last = at_last.min(zi.abs());
                }
            }
        }
    });
    (out, lowest)
}

/// Same kind of outcome, same contact; strike times within `t_tol` relative and post-impact
/// states within `x_tol`; returns the largest differences seen.
fn compare(w: &dyn Walker, starts: &[State], t_tol: f64, x_tol: f64) -> (usize, usize, f64, f64) {
    let (mut strikes, mut skipped, mut dt_max, mut dx_max) = (0, 0, 0.0_f64, 0.0_f64);
    for (k, x) in starts.iter().enumerate() {
        let (r, lowest) = reference_step(w, x);
        // A contact grazing the ground within 1 nm is a tangency: which side it is on depends on
        // the last digits (the states carry errors of about 1e-10), so the runs may differ.
        if lowest < 1e-9 {
            skipped += 1;
            continue;
        }
        let f = hybrid::step(w, x, &Options::default());
        match (&r, &f) {
            (
                StepOutcome::Strike {
                    t: tr, post: pr, ..
                },
                StepOutcome::Strike {
                    t: tf, post: pf, ..
                },
            ) => {
                strikes += 1;
                let dt = ((tr - tf) / tr).abs();
                let dx = pr
                    .iter()
                    .zip(pf.iter())
                    .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(dt <= t_tol, "start {k} {x:?}: strike times {tr} and {tf}");
                assert!(
                    dx <= x_tol,
                    "start {k} {x:?}: post-impact states {pr:?} and {pf:?}"
                );
                dt_max = dt_max.max(dt);
                dx_max = dx_max.max(dx);
            }
            (
                StepOutcome::ContactViolation {
                    contact: a, t: ta, ..
                },
                StepOutcome::ContactViolation {
                    contact: b, t: tb, ..
                },
            ) => {
                assert_eq!(a, b, "start {k} {x:?}: different contacts touched");
                assert!(
                    (ta - tb).abs() <= t_tol * ta.max(1e-3),
                    "start {k}: touch at {ta} and {tb}"
                );
            }
            _ => assert_eq!(
                std::mem::discriminant(&r),
                std::mem::discriminant(&f),
                "start {k} {x:?}: reference {r:?}, default {f:?}"
            ),
        }
    }
    (strikes, skipped, dt_max, dx_max)
}

/// `count` starts around `centre`, each component moved by up to `spread[i]`.
fn starts(centre: &[f64], spread: &[f64], count: usize, seed: u64) -> Vec<State> {
    let mut rng = walker_tests::Rng::new(seed);
    (0..count)
        .map(|_| {
            let v: Vec<f64> = centre
                .iter()
                .zip(spread)
                .map(|(c, s)| c + s * rng.range(-1.0, 1.0))
                .collect();
            State::from_slice(&v).expect("state fits")
        })
        .collect()
}

// Tolerances: both runs solve to rtol 1e-10 or tighter over one step of about 0.3-0.8 s, so the
// states at the strike agree to about 1e-9 (a few hundred steps' local errors, each ~1e-10 of a
// state of order 1-5); the strike time differs by that over the contact's speed (~1 m/s).

#[test]
fn crossed_frames_default_step_agrees_with_a_fine_step_reference_over_1000_starts() {
    let p = cf::Params::default();
    let x0 = [-0.3663, -1.2045, 2.2818, 3.0378];
    let s = starts(&x0, &[0.05, 0.3, 1.0, 2.0], 1000, 1);
    let (strikes, skipped, dt, dx) = compare(&p, &s, 1e-8, 1e-7);
    eprintln!("crossed_frames: {strikes} strikes of 1000, {skipped} grazing starts skipped, largest strike-time difference {dt:.1e} (relative), post-impact state {dx:.1e}");
    assert!(
        strikes >= 300 && strikes < 1000 - skipped,
        "the starts must mix strikes and other outcomes: {strikes}"
    );
    assert!(skipped < 50, "{skipped} grazing starts");
}

#[test]
fn compass_gait_default_step_agrees_with_a_fine_step_reference_over_1000_starts() {
    let p = cg::Params::default();
    let opts = CycleOptions::default();
    let start = analysis::posture_start(&p, &opts.sim).expect("a walking start");
    let x0 = analysis::find_cycle(&p, &start, &opts)
        .expect("a cycle")
        .section
        .as_ref()
        .to_vec();
    let spread: Vec<f64> = x0.iter().map(|v| 0.3 * v.abs().max(0.1)).collect();
    let s = starts(&x0, &spread, 1000, 2);
    let (strikes, skipped, dt, dx) = compare(&p, &s, 1e-8, 1e-7);
    eprintln!("compass_gait: {strikes} strikes of 1000, {skipped} grazing starts skipped, largest strike-time difference {dt:.1e} (relative), post-impact state {dx:.1e}");
    assert!(strikes >= 300, "{strikes} strikes");
    assert!(skipped < 50, "{skipped} grazing starts");
}
