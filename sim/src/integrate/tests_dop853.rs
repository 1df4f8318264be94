//! DOP853: its tableau (row sums, order conditions), measured convergence orders of the method
//! and of its dense output, accuracy and cost against DOPRI5, events on its dense output, and
//! the tolerance rule of `Method::Auto`.

use super::dop853::Dop853;
use super::dop853_tableau::{A, BHH, C, D, E5};
use super::tests::{alloc_count, expected_evals, oscillator, METHODS, S2};
use super::*;
use std::f64::consts::PI;

/// A guard that never fires (x stays above -2): the solve builds the dense output every step.
struct Never;

impl Guards<S2> for Never {
    fn count(&self) -> usize {
        1
    }
    fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
        out[0] = y[0] + 2.0;
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
}

/// The oscillator from (1, 0) to `t_end`, watched by [`Never`] (`guarded`) or by no guard.
fn oscillator_solve(int: &mut Integrator<S2>, guarded: bool, t_end: f64) -> Stop<S2> {
    let y0 = [1.0, 0.0];
    let obs = &mut |_: f64, _: &S2| {};
    if guarded {
        int.solve(&oscillator, &Never, 0.0, y0, t_end, Arming::all(), obs)
    } else {
        int.solve(&oscillator, &NoGuards, 0.0, y0, t_end, Arming::all(), obs)
    }
}

/// (accepted, rejected, rhs evaluations, max error) of one oscillator period at `rtol`
/// (atol = rtol / 100), with or without guards.
fn period_cost(method: Method, rtol: f64, guarded: bool) -> (Stats, f64) {
    let opts = Options {
        tol: Tolerances {
            rtol,
            atol: rtol / 100.0,
        },
        method,
        ..Options::default()
    };
    let mut int: Integrator<S2> = Integrator::new(opts);
    let t_end = 2.0 * PI;
    let stop = oscillator_solve(&mut int, guarded, t_end);
    let Stop::End { t, y } = stop else {
        panic!("{method:?} rtol {rtol:e}: {stop:?}");
    };
    let s = int.stats();
    assert_eq!(s.rhs_evals, expected_evals(method, &s, guarded), "{s:?}");
    (s, (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs()))
}

/// Prints (run with `--nocapture`) the counts behind [`AUTO_DOP853_BELOW`]'s docs, and checks
/// each count against the formula. For comparison, SciPy 1.17's DOP853 on the same problem and
/// tolerances (no events) makes 110, 158, 266 and 446 evaluations at rtol 1e-6, 1e-8, 1e-10
/// and 1e-12 (measured by hand); this one 110, 170, 266 and 446.
#[test]
fn cost_table_for_the_auto_threshold() {
    eprintln!(
        "harmonic oscillator, one period, atol = rtol/100: accepted/rejected/rhs evals/error"
    );
    for guarded in [false, true] {
        for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12] {
            let (a, ea) = period_cost(Method::Dopri5, rtol, guarded);
            let (b, eb) = period_cost(Method::Dop853, rtol, guarded);
            eprintln!(
                "guards {guarded:5} rtol {rtol:.0e}: DOPRI5 {:4} {:3} {:5} {ea:.1e} | DOP853 {:4} {:3} {:5} {eb:.1e}",
                a.accepted, a.rejected, a.rhs_evals, b.accepted, b.rejected, b.rhs_evals
            );
        }
    }
}

/// The weights b_0..b_11 (row 12 of A).
fn b() -> &'static [f64] {
    &A[12][..12]
}

/// (A v)_i over the twelve step stages.
fn a_times(v: &[f64; 12]) -> [f64; 12] {
    let mut out = [0.0; 12];
    for (i, o) in out.iter_mut().enumerate() {
        *o = (0..i).map(|j| A[i][j] * v[j]).sum();
    }
    out
}

fn powers(q: i32) -> [f64; 12] {
    let mut out = [0.0; 12];
    for (o, &c) in out.iter_mut().zip(&C) {
        *o = c.powi(q);
    }
    out
}

#[test]
fn tableau_rows_sum_to_nodes() {
    for (s, row) in A.iter().enumerate() {
        let sum: f64 = row.iter().sum();
        assert!((sum - C[s]).abs() < 1e-14, "row {s}: {sum} vs c = {}", C[s]);
        // Explicit: stage s uses only earlier stages.
        assert!(row.iter().skip(s).all(|&a| a == 0.0), "row {s}");
    }
    // Stage 12 is at t + h: its row is b and c_12 = 1.
    assert_eq!(C[12], 1.0);
}

#[test]
fn weights_satisfy_order_conditions_up_to_eight() {
    let b = b();
    let dot = |v: &[f64; 12]| -> f64 { b.iter().zip(v).map(|(x, y)| x * y).sum() };
    // Bushy trees: sum b_i c_i^(q-1) = 1/q.
    for q in 1..=8 {
        let got = dot(&powers(q - 1));
        assert!(
            (got - 1.0 / q as f64).abs() < 1e-13,
            "quadrature q = {q}: {got}"
        );
    }
    // Trees whose root has k leaves and one child with m leaves:
    // sum_i b_i c_i^k (A c^m)_i = 1 / ((m + 1)(k + m + 2)), order k + m + 2.
    for order in 3..=8 {
        for m in 0..=order - 2 {
            let k = order - 2 - m;
            let acm = a_times(&powers(m));
            let ck = powers(k);
            let mut v = [0.0; 12];
            for i in 0..12 {
                v[i] = ck[i] * acm[i];
            }
            let want = 1.0 / ((m + 1) * (k + m + 2)) as f64;
            let got = dot(&v);
            assert!(
                (got - want).abs() < 1e-12,
                "k = {k}, m = {m}: {got} vs {want}"
            );
        }
    }
    // Tall trees: b A^(p-1) 1 = 1/p!.
    let mut v = [1.0; 12];
    let mut fact = 1.0;
    for p in 1..=8 {
        fact *= p as f64;
        let got = dot(&v);
        assert!((got - 1.0 / fact).abs() < 1e-13, "tall tree p = {p}: {got}");
        v = a_times(&v);
    }
}

#[test]
fn error_estimators_vanish_on_low_order_quadrature() {
    // E5 = b - b5 with b5 of order 5; b - bhh with bhh of order 3.
    let mut e3 = [0.0; 12];
    e3.copy_from_slice(b());
    e3[0] -= BHH[0];
    e3[8] -= BHH[1];
    e3[11] -= BHH[2];
    for q in 0..5 {
        let got: f64 = E5.iter().zip(&powers(q)).map(|(e, c)| e * c).sum();
        assert!(got.abs() < 1e-13, "E5, c^{q}: {got}");
    }
    for q in 0..3 {
        let got: f64 = e3.iter().zip(&powers(q)).map(|(e, c)| e * c).sum();
        assert!(got.abs() < 1e-13, "E3, c^{q}: {got}");
    }
    // Not trivially zero: the estimators see the next power.
    let e5_next: f64 = E5.iter().zip(&powers(5)).map(|(e, c)| e * c).sum();
    assert!(e5_next.abs() > 1e-8, "{e5_next}");
    // The dense-output rows use the step's stages and the three extra ones only.
    for d in &D {
        assert!(d[1..5].iter().all(|&w| w == 0.0));
    }
}

fn growth(t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
    dy[0] = t.cos() * y[0];
}

/// Circular Kepler orbit (q, p) with |q| = 1: q = (cos t, sin t).
fn kepler(_t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
    let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
    *dy = [y[2], y[3], -y[0] / r3, -y[1] / r3];
}

fn kepler_exact(t: f64) -> [f64; 4] {
    [t.cos(), t.sin(), -t.sin(), t.cos()]
}

/// Max error at t_end of `steps` fixed DOP853 steps from (0, y0).
fn fixed_step_error<const N: usize>(
    f: &impl Ode<[f64; N]>,
    y0: [f64; N],
    exact: [f64; N],
    t_end: f64,
    steps: usize,
) -> f64
where
    [f64; N]: Default,
{
    let mut st: Dop853<[f64; N]> = Dop853::new();
    st.init(f, 0.0, &y0);
    let h = t_end / steps as f64;
    let mut y = y0;
    for k in 0..steps {
        let t = k as f64 * h;
        st.attempt(f, t, &y, h, &Tolerances::default()).unwrap();
        assert!(st.finish(f, &NoGuards, t, h));
        st.accept();
        y = *st.y_new();
    }
    y.iter()
        .zip(&exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn fixed_step_convergence_order_is_eight() {
    let t_end = 2.0 * PI;
    // Errors after 12 and 24 steps over one period. The oscillator is linear (it checks the
    // stability polynomial only); y' = cos(t) y is not autonomous, the Kepler orbit not linear.
    let osc_exact = [t_end.cos(), -t_end.sin()];
    let cases = [
        (
            "y' = cos(t) y",
            [12, 24].map(|n| fixed_step_error(&growth, [1.0], [t_end.sin().exp()], t_end, n)),
        ),
        (
            "oscillator",
            [12, 24].map(|n| fixed_step_error(&oscillator, [1.0, 0.0], osc_exact, t_end, n)),
        ),
        (
            "Kepler, circular",
            [12, 24].map(|n| {
                fixed_step_error(&kepler, kepler_exact(0.0), kepler_exact(t_end), t_end, n)
            }),
        ),
    ];
    for (name, [e1, e2]) in cases {
        let slope = (e1 / e2).log2();
        eprintln!("{name}: error {e1:.2e} (12 steps), {e2:.2e} (24 steps), order {slope:.2}");
        assert!(e2 > 1e-14, "{name}: still above rounding");
        assert!((7.5..8.8).contains(&slope), "{name}: order {slope}");
    }
}

/// Max dense-output error at θ = 1/4, 1/2, 3/4 of one step of size h of the Kepler orbit.
fn dense_error(h: f64) -> f64 {
    let t0 = 0.3;
    let y0 = kepler_exact(t0);
    let mut st: Dop853<[f64; 4]> = Dop853::new();
    st.init(&kepler, t0, &y0);
    st.attempt(&kepler, t0, &y0, h, &Tolerances::default())
        .unwrap();
    assert!(st.finish(&kepler, &NoGuards, t0, h));
    assert!(st.prepare_dense(&kepler, t0, &y0, h));
    assert_eq!(st.dense(0.0), y0);
    let y1 = st.dense(1.0);
    for (a, b) in y1.iter().zip(st.y_new()) {
        assert!((a - b).abs() < 1e-15, "θ = 1: {a} vs {b}");
    }
    let mut worst: f64 = 0.0;
    for theta in [0.25, 0.5, 0.75] {
        let exact = kepler_exact(t0 + theta * h);
        for (a, b) in st.dense(theta).iter().zip(&exact) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

#[test]
fn dense_output_order_is_seven() {
    // Local error of an order-7 interpolant is O(h^8): halving h divides it by ~256.
    let (e1, e2) = (dense_error(0.8), dense_error(0.4));
    let slope = (e1 / e2).log2();
    eprintln!("DOP853 dense error {e1:.2e} (h = 0.8), {e2:.2e} (h = 0.4), order {slope:.2}");
    assert!(e2 > 1e-14, "above rounding");
    assert!((7.3..8.7).contains(&slope), "local order {slope}");
}

#[test]
fn oscillator_ten_periods_at_rtol_1e10_costs_less_than_dopri5() {
    let t_end = 20.0 * PI;
    let mut evals = [0usize; 2];
    for (k, method) in METHODS.into_iter().enumerate() {
        for guarded in [false, true] {
            let opts = Options {
                method,
                ..Options::default()
            };
            assert_eq!(opts.tol.rtol, 1e-10);
            let mut int: Integrator<S2> = Integrator::new(opts);
            let stop = oscillator_solve(&mut int, guarded, t_end);
            let Stop::End { t, y } = stop else {
                panic!("{method:?}: {stop:?}");
            };
            let err = (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs());
            let s = int.stats();
            eprintln!("{method:?} guards {guarded}: error {err:.2e} over 10 periods, {s:?}");
            // Ten periods of local errors at rtol 1e-10 (atol 1e-12): a few 1e-10 each.
            assert!(err < 10.0 * opts.tol.rtol, "{method:?}: error {err:e}");
            assert_eq!(s.rhs_evals, expected_evals(method, &s, guarded));
            if guarded {
                evals[k] = s.rhs_evals;
            }
        }
    }
    // Counted with the dense output's extra stages: DOP853 needs well under half of DOPRI5's.
    let ratio = evals[1] as f64 / evals[0] as f64;
    eprintln!("rhs evaluations DOP853 / DOPRI5 at rtol 1e-10 with a guard: {ratio:.3}");
    assert!(ratio < 0.5, "{evals:?}");
}

#[test]
fn dense_output_mid_step_in_adaptive_dop853_solve() {
    // Long DOP853 steps: an event inside one is located on the order-7 interpolant.
    struct Level;
    impl Guards<S2> for Level {
        fn count(&self) -> usize {
            1
        }
        fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
            out[0] = y[0] - 0.3;
        }
        fn direction(&self, _i: usize) -> Direction {
            Direction::Falling
        }
    }
    let opts = Options {
        method: Method::Dop853,
        ..Options::default()
    };
    let mut int: Integrator<S2> = Integrator::new(opts);
    let mut ts = [0.0; 2];
    let stop = int.solve(
        &oscillator,
        &Level,
        0.0,
        [1.0, 0.0],
        10.0,
        Arming::all(),
        &mut |t, _| {
            ts = [ts[1], t];
        },
    );
    let Stop::Event { guard: 0, t, y } = stop else {
        panic!("{stop:?}");
    };
    let t_exact = 0.3f64.acos();
    eprintln!(
        "event {:.3e} off, inside a step from {}",
        t - t_exact,
        ts[0]
    );
    assert!(ts[0] < t, "the event lies inside a step");
    // Within the integration error at that time (global error at rtol 1e-10 after a few
    // steps: a fraction of rtol); the interpolant adds nothing visible.
    let rtol = opts.tol.rtol;
    assert!((t - t_exact).abs() < rtol, "{t} vs {t_exact}");
    assert!(
        (y[0] - t.cos()).abs() < rtol && (y[1] + t.sin()).abs() < rtol,
        "{y:?}"
    );
}

#[test]
fn bouncing_ball_on_dop853_dense_output() {
    const G: f64 = 9.81;
    struct Floor;
    impl Guards<S2> for Floor {
        fn count(&self) -> usize {
            1
        }
        fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
            out[0] = y[0];
        }
        fn direction(&self, _i: usize) -> Direction {
            Direction::Falling
        }
    }
    let ball = |_t: f64, y: &S2, dy: &mut S2| *dy = [y[1], -G];
    let (h0, e): (f64, f64) = (1.0, 0.8);
    let t1 = (2.0 * h0 / G).sqrt();
    let v1 = G * t1;
    let mut int: Integrator<S2> = Integrator::new(Options {
        method: Method::Dop853,
        ..Options::default()
    });
    let (mut t, mut y, mut arming) = (0.0, [h0, 0.0], Arming::all());
    let mut t_k = t1;
    let mut worst: f64 = 0.0;
    for k in 0..8 {
        let stop = int.solve(&ball, &Floor, t, y, 100.0, arming, &mut |_, _| {});
        let Stop::Event {
            guard: 0,
            t: te,
            y: ye,
        } = stop
        else {
            panic!("bounce {k}: {stop:?}");
        };
        let v_k = e.powi(k) * v1;
        worst = worst.max((te - t_k).abs());
        assert!((te - t_k).abs() < 1e-12, "bounce {k}: {te} vs {t_k}");
        assert!(
            ye[0] <= 0.0 && ye[0] > -1e-12,
            "bounce {k}: z = {:e}",
            ye[0]
        );
        assert!((ye[1] + v_k).abs() < 1e-11, "bounce {k}: v = {}", ye[1]);
        t = te;
        y = [ye[0], -e * ye[1]];
        arming = Integrator::arming(&Floor, t, &y);
        t_k += 2.0 * e.powi(k + 1) * v1 / G;
    }
    eprintln!("DOP853 bounce times: worst error {worst:.1e} s");
}

#[test]
fn auto_picks_dop853_below_the_threshold() {
    let tol = |rtol: f64| Tolerances { rtol, atol: 1e-12 };
    assert_eq!(Method::Auto.pick(&tol(1e-4)), Method::Dopri5);
    assert_eq!(Method::Auto.pick(&tol(AUTO_DOP853_BELOW)), Method::Dopri5);
    assert_eq!(
        Method::Auto.pick(&tol(AUTO_DOP853_BELOW * 0.99)),
        Method::Dop853
    );
    assert_eq!(Method::Auto.pick(&tol(1e-10)), Method::Dop853);
    for m in METHODS {
        assert_eq!(m.pick(&tol(1e-3)), m);
        assert_eq!(m.pick(&tol(1e-12)), m);
    }
    assert_eq!(Options::default().method, Method::Auto);
    // A solve with Auto is exactly the solve with the method it picks.
    for (rtol, picked) in [(1e-4, Method::Dopri5), (1e-10, Method::Dop853)] {
        let run = |method: Method| {
            let mut int: Integrator<S2> = Integrator::new(Options {
                tol: tol(rtol),
                method,
                ..Options::default()
            });
            let stop = oscillator_solve(&mut int, true, 5.0);
            (int.method(), stop, int.stats())
        };
        let (m, stop, stats) = run(Method::Auto);
        assert_eq!(m, picked);
        assert_eq!((picked, stop, stats), run(picked), "rtol {rtol:e}");
        assert_eq!(stats.rhs_evals, expected_evals(picked, &stats, true));
    }
    // Changing the options switches the stepper of an existing integrator.
    let mut int: Integrator<S2> = Integrator::new(Options::default());
    assert_eq!(int.method(), Method::Dop853);
    int.set_options(Options {
        tol: tol(1e-4),
        ..Options::default()
    });
    assert_eq!(int.method(), Method::Dopri5);
    let _ = int.solve(
        &oscillator,
        &NoGuards,
        0.0,
        [1.0, 0.0],
        5.0,
        Arming::all(),
        &mut |_, _| {},
    );
    assert_eq!(
        int.stats().rhs_evals,
        expected_evals(Method::Dopri5, &int.stats(), false)
    );
}

#[test]
fn no_heap_allocation_in_a_dop853_solve_with_guards() {
    fn assert_copy<T: Copy>() {}
    assert_copy::<Dop853<[f64; 8]>>();
    let mut int: Integrator<S2> = Integrator::new(Options {
        method: Method::Dop853,
        ..Options::default()
    });
    let before = alloc_count::on_this_thread();
    let stop = oscillator_solve(&mut int, true, 50.0);
    let after = alloc_count::on_this_thread();
    assert!(matches!(stop, Stop::End { .. }), "{stop:?}");
    assert!(int.stats().accepted > 10);
    assert_eq!(after - before, 0, "heap allocations during a DOP853 solve");
}
