//! The walker step against its integration alone: the same stance flow, tolerances and method
//! integrated from the same state to the step's strike time with no guards, so no dense output,
//! no event location and no impact. What the step takes beyond it is the hybrid machinery: the
//! guards (every contact height with each flow sample at a step's end, the hull tests, the
//! strike's refinement), the dense output for the strike, the impact map and the step's checks.
//! It bounds the guards' share of the step in time, where instruction counts overstate what
//! saving instructions gives (docs/simulation-speed.md, the eleventh session).

use crate::step::{middle, per_call, strike_time};
use std::hint::black_box;
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::integrate::{Arming, Integrator, NoGuards};
use walker_sim::model::{State, Walker};

/// A state of two angles and their rates (the crossed frames', the compass gait's).
type Y = [f64; 4];

/// Prints, per model (from its cycle's post-impact state) and rtol, the step's CPU time, the
/// plain integration's and the difference. The compass gait is there beside the crossed frames
/// because its flow is not one sine: a 2 x 2 mass matrix in cos(theta1 - theta2), gravity in
/// both angles, and contact heights that share those sines, where the crossed frames' heights
/// need sines its flow does not.
pub fn report(
    models: &[(&str, &dyn Walker, &State)],
    rtols: &[f64],
    atol: f64,
    min_seconds: f64,
) -> Result<(), String> {
    println!("\n## The step against its integration alone (same flow, rtol, method; no guards)\n");
    println!("| model | rtol | step [us] (evals) | integration to the strike time [us] (evals) | the rest: guards, event, impact [us] | its share of the step |");
    println!("|---|---|---|---|---|---|");
    for &(name, w, x) in models {
        for &rtol in rtols {
            row(name, w, x, rtol, atol, min_seconds)?;
        }
    }
    Ok(())
}

/// One row of [`report`].
fn row(
    name: &str,
    w: &dyn Walker,
    x: &State,
    rtol: f64,
    atol: f64,
    min_seconds: f64,
) -> Result<(), String> {
    let y0: Y = x
        .as_ref()
        .try_into()
        .map_err(|_| format!("{name}'s state is not two angles and their rates"))?;
    let opts = Options {
        rtol,
        atol,
        ..Options::default()
    };
    let (out, stats) = hybrid::step_with_stats(w, x, &opts);
    let StepOutcome::Strike { t, .. } = out else {
        return Err(format!(
            "the cycle's step does not end in a heel strike: {out:?}"
        ));
    };
    let mut integ = Integrator::<Y>::new(opts.integrator(false));
    let ode = |_t: f64, y: &Y, dy: &mut Y| w.phase_flow(0, y, dy);
    let integrate = |integ: &mut Integrator<Y>| {
        integ
            .solve(
                &ode,
                &NoGuards,
                0.0,
                black_box(y0),
                t,
                Arming::all(),
                &mut |_, _| {},
            )
            .state()
            .map_or(f64::NAN, |y| y[0])
    };
    if !integrate(&mut integ).is_finite() {
        return Err("the plain integration did not reach the strike time".into());
    }
    let evals = integ.stats().rhs_evals;
    // Alternating, so that both see the same machine.
    let (mut steps, mut plains) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        steps.push(per_call(min_seconds / 3.0, || strike_time(w, x, &opts)));
        plains.push(per_call(min_seconds / 3.0, || integrate(&mut integ)));
    }
    let (step, plain) = (middle(&mut steps), middle(&mut plains));
    println!(
        "| {name} | {rtol:.0e} | {:.2} ({}) | {:.2} ({evals}) | {:.2} | {:.0} % |",
        step * 1e6,
        stats.rhs_evals,
        plain * 1e6,
        (step - plain) * 1e6,
        100.0 * (step - plain) / step
    );
    Ok(())
}
