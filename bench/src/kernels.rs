//! The generated code against baselines measured in the same process (never as absolute timed
//! assertions). Run: `cargo run --release -p walker-bench`.
//!
//! 1. Stance accelerations: the generated closed form vs evaluating the derived canonical
//!    expressions (an interpreter: what a symbolic tool that evaluates its equations does).
//! 2. Impact: the generated symbolic Xi vs the run-time solve of the constraint form (a 10 x 10 LU).
//! 3. Limit cycle: one Poincare map (a full step with event location) per second, and the same
//!    step with the interpreted accelerations as the right-hand side.

use std::hint::black_box;
use std::time::Instant;
use walker_generated::crossed_frames as cf;
use walker_sim::integrate::{Arming, Integrator, NoGuards, Options};

fn time<F: FnMut() -> f64>(iters: usize, mut f: F) -> f64 {
    let mut acc = 0.0;
    let t0 = Instant::now();
    for _ in 0..iters {
        acc += f();
    }
    black_box(acc);
    t0.elapsed().as_secs_f64() / iters as f64
}

/// Accelerations from the derived canonical expressions (M is diagonal for this model), evaluated
/// by the expression interpreter at the state `y`.
fn interpreted_accelerations(
    eq: &walker_derive::Equations,
    p: &cf::Params,
    y: &cf::State,
) -> [f64; 2] {
    let v = |s: &str| -> Option<f64> {
        match s {
            "theta1" => Some(y[0]),
            "theta2" => Some(y[1]),
            "theta1_dot" => Some(y[2]),
            "theta2_dot" => Some(y[3]),
            "I" => Some(p.I()),
            _ => p.get(s),
        }
    };
    let e = |x: &walker_derive::expr::Expr| x.eval(&v).unwrap_or(f64::NAN);
    let mut a = [0.0; 2];
    for (i, ai) in a.iter_mut().enumerate() {
        let f = -e(eq.gravity.get(i, 0)) - e(eq.coriolis.get(i, 0))
            + e(eq.damping.input.get(i, 0)) * e(eq.damping.torque.get(0, 0));
        *ai = f / e(eq.mass_matrix.get(i, i));
    }
    a
}

/// Runs the three measurements and prints each as a ratio.
pub fn run() {
    let model = walker_derive::model::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/crossed_frames.toml"
    )))
    .expect("model loads");
    let eq = walker_derive::derive_equations(&model).expect("derives");
    let p = cf::Params::default();
    let x: cf::State = [0.1, -0.9, 2.0, 2.5];
    let interp = || -> f64 {
        let a = interpreted_accelerations(&eq, black_box(&p), black_box(&x));
        a[0] + a[1]
    };
    let generated = || -> f64 {
        let a = cf::accelerations(black_box(&p), black_box(&x));
        a[0] + a[1]
    };
    let ti = time(20_000, interp);
    let tg = time(2_000_000, generated);
    println!("accelerations: generated {:.1} ns, interpreted expressions {:.1} ns: generated is {:.0}x faster", tg * 1e9, ti * 1e9, ti / tg);

    let xi = || -> f64 { cf::impact(black_box(&p), black_box(&x))[2] };
    let num = || -> f64 { cf::impact_numeric(black_box(&p), black_box(&x)).map_or(0.0, |y| y[2]) };
    let ts = time(1_000_000, xi);
    let tn = time(200_000, num);
    println!("impact: symbolic Xi {:.1} ns, run-time constraint solve {:.1} ns: symbolic is {:.1}x faster", ts * 1e9, tn * 1e9, tn / ts);

    // One stance phase of fixed duration, generated vs interpreted right-hand side.
    let opts = Options::default();
    let y0: cf::State = [-0.366, -1.204, 2.28, 3.04];
    // One stance phase of 0.29 s from y0 with the given right-hand side.
    let phase = |integ: &mut Integrator<cf::State>,
                 rhs: &dyn Fn(f64, &cf::State, &mut cf::State)| {
        let ode = |t: f64, y: &cf::State, dy: &mut cf::State| rhs(t, y, dy);
        integ
            .solve(
                &ode,
                &NoGuards,
                0.0,
                y0,
                0.29,
                Arming::all(),
                &mut |_, _| {},
            )
            .state()
            .map_or(0.0, |y| y[0])
    };
    let gen_rhs = |_t: f64, y: &cf::State, dy: &mut cf::State| cf::flow(&p, y, dy);
    let interp_rhs = |_t: f64, y: &cf::State, dy: &mut cf::State| {
        let a = interpreted_accelerations(&eq, &p, y);
        *dy = [y[2], y[3], a[0], a[1]];
    };
    let mut integ = Integrator::<cf::State>::new(opts);
    let tgen = time(200, || phase(&mut integ, &gen_rhs));
    let steps = integ.stats();
    let tint = time(5, || phase(&mut integ, &interp_rhs));
    println!(
        "one stance phase of 0.29 s (rtol 1e-10, {steps:?}): generated {:.1} us, interpreted {:.1} us: generated is {:.0}x faster",
        tgen * 1e6,
        tint * 1e6,
        tint / tgen
    );
}
