//! Numerical tests of the integrator. Every check compares against a closed
//! form or a counted quantity, so a wrong coefficient or rule fails.

use super::*;
use std::f64::consts::PI;

/// Counts heap allocations per thread, so parallel tests do not interfere.
pub(super) mod alloc_count {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local! {
        static COUNT: Cell<usize> = const { Cell::new(0) };
    }

    pub struct Counting;

    // SAFETY: delegates every call to `System`; only adds a counter.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
            // SAFETY: same contract as the caller's.
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: `ptr` came from `System.alloc` with this layout.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    #[global_allocator]
    static GLOBAL: Counting = Counting;

    /// Allocations made so far on this thread.
    pub fn on_this_thread() -> usize {
        COUNT.with(|c| c.get())
    }
}

pub(super) type S2 = [f64; 2];

/// Both methods: every test that integrates runs with each.
pub(super) const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

pub(super) fn oscillator(_t: f64, y: &S2, dy: &mut S2) {
    dy[0] = y[1];
    dy[1] = -y[0];
}

/// Guards given by plain function pointers (no heap).
struct FnGuards<const K: usize> {
    f: [fn(f64, &S2) -> f64; K],
    d: [Direction; K],
}

impl<const K: usize> Guards<S2> for FnGuards<K> {
    fn count(&self) -> usize {
        K
    }
    fn values(&self, t: f64, y: &S2, out: &mut [f64]) {
        for (o, f) in out.iter_mut().zip(&self.f) {
            *o = f(t, y);
        }
    }
    fn direction(&self, i: usize) -> Direction {
        self.d[i]
    }
}

/// The rhs evaluations a solve must have counted: 1 (k_1) + 1 (initial step estimate) + per
/// trial step 6 (DOPRI5, FSAL) or 11 (DOP853) + per accepted DOP853 step 1 (f at its end) and,
/// with guards, 3 (dense output).
pub(super) fn expected_evals(method: Method, s: &Stats, guarded: bool) -> usize {
    let trials = s.accepted + s.rejected;
    if !guarded {
        assert_eq!(s.dense_steps, 0, "no guards, no dense output: {s:?}");
    }
    assert!(s.dense_steps <= s.accepted, "{s:?}");
    match method {
        Method::Dop853 => 2 + 11 * trials + s.accepted + 3 * s.dense_steps,
        _ => 2 + 6 * trials,
    }
}

fn integrator(options: Options) -> Integrator<S2> {
    Integrator::new(options)
}

fn noop(_t: f64, _y: &S2) {}

#[test]
fn harmonic_oscillator_ten_periods_default_tolerances() {
    for method in METHODS {
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let t_end = 20.0 * PI;
        let stop = int.solve(
            &oscillator,
            &NoGuards,
            0.0,
            [1.0, 0.0],
            t_end,
            Arming::all(),
            &mut noop,
        );
        let Stop::End { t, y } = stop else {
            panic!("expected End, got {stop:?}");
        };
        assert_eq!(t, t_end);
        let err = (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs());
        assert!(err < 1e-8, "error {err:e}");
        // 1 (k1) + 1 (initial step estimate) + the trial steps' evaluations.
        let s = int.stats();
        assert_eq!(s.rhs_evals, expected_evals(method, &s, false), "{s:?}");
        // Few rejections: per accepted step about the cost of one trial (+ the end stage).
        let per_accepted = s.rhs_evals as f64 / s.accepted as f64;
        let per_trial = match method {
            Method::Dop853 => 12.0,
            _ => 6.0,
        };
        assert!(
            per_accepted < 1.05 * per_trial,
            "{method:?}: {per_accepted} rhs evaluations per accepted step"
        );
        assert!(s.accepted > 50, "{s:?}");
    }
}

#[test]
fn looser_tolerance_gives_larger_error() {
    for method in METHODS {
        // Guards against a test that passes because nothing is integrated.
        let opts = Options {
            tol: Tolerances {
                rtol: 1e-5,
                atol: 1e-7,
            },
            method,
            ..Options::default()
        };
        let mut int = integrator(opts);
        let t_end = 20.0 * PI;
        let stop = int.solve(
            &oscillator,
            &NoGuards,
            0.0,
            [1.0, 0.0],
            t_end,
            Arming::all(),
            &mut noop,
        );
        let y = *stop.state().unwrap();
        let err = (y[0] - t_end.cos()).abs().max((y[1] + t_end.sin()).abs());
        assert!(err > 1e-7 && err < 1e-3, "error {err:e}");
    }
}

#[test]
fn exponential_decay_matches_exp() {
    for method in METHODS {
        let mut int: Integrator<[f64; 1]> = Integrator::new(Options {
            method,
            ..Options::default()
        });
        let decay = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
        let mut worst: f64 = 0.0;
        let mut points = 0;
        let stop = int.solve(
            &decay,
            &NoGuards,
            0.0,
            [1.0],
            10.0,
            Arming::all(),
            &mut |t, y| {
                worst = worst.max((y[0] - (-t).exp()).abs() / (-t).exp());
                points += 1;
            },
        );
        let Stop::End { t, y } = stop else {
            panic!("{stop:?}");
        };
        assert_eq!(t, 10.0);
        assert!((y[0] / (-10.0f64).exp() - 1.0).abs() < 1e-8, "{}", y[0]);
        assert!(worst < 1e-8, "worst relative error {worst:e}");
        assert_eq!(points, int.stats().accepted + 1);
    }
}

/// Error of the dense output at θ = 1/4, 1/2, 3/4 of one step of size h.
fn dense_error(h: f64) -> f64 {
    let t0: f64 = 0.3;
    let y0 = [t0.cos(), -t0.sin()];
    let mut st: Dopri5<S2> = Dopri5::new();
    st.init(&oscillator, t0, &y0);
    st.attempt(&oscillator, &NoGuards, t0, &y0, h, &Tolerances::default())
        .unwrap();
    st.prepare_dense(&y0, h);
    // End points are reproduced.
    assert_eq!(st.dense(0.0), y0);
    let y1 = st.dense(1.0);
    assert!((y1[0] - st.y_new()[0]).abs() < 1e-15 && (y1[1] - st.y_new()[1]).abs() < 1e-15);
    let mut worst: f64 = 0.0;
    for theta in [0.25, 0.5, 0.75] {
        let t = t0 + theta * h;
        let y = st.dense(theta);
        worst = worst
            .max((y[0] - t.cos()).abs())
            .max((y[1] + t.sin()).abs());
    }
    worst
}

#[test]
fn dense_output_mid_step_accuracy_and_order() {
    let e1 = dense_error(0.1);
    assert!(e1 < 1e-8, "dense error {e1:e}");
    // Local error of an order-4 interpolant is O(h^5): halving h divides it by ~32.
    let e0 = dense_error(0.2);
    let ratio = e0 / e1;
    assert!(ratio > 20.0 && ratio < 50.0, "ratio {ratio}");
    // Far better than linear interpolation between the ends (h^2/8 |y''| ~ 1e-3).
    assert!(e1 < 1e-5 * 0.1f64.powi(2) / 8.0, "dense error {e1:e}");
    eprintln!("dense error h=0.1: {e1:e}, ratio h=0.2/h=0.1: {ratio}");
}

#[test]
fn dense_output_mid_step_in_adaptive_solve() {
    for method in METHODS {
        // Steps chosen by the controller with default tolerances: the event at a
        // time inside a step is located on the interpolant; check its state.
        let guards = FnGuards {
            f: [|_t, y: &S2| y[0] - 0.3],
            d: [Direction::Falling],
        };
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let stop = int.solve(
            &oscillator,
            &guards,
            0.0,
            [1.0, 0.0],
            10.0,
            Arming::all(),
            &mut noop,
        );
        let Stop::Event { guard: 0, t, y } = stop else {
            panic!("{stop:?}");
        };
        let t_exact = 0.3f64.acos();
        assert!((t - t_exact).abs() < 1e-9, "{t} vs {t_exact}");
        assert!(
            (y[0] - t.cos()).abs() < 1e-9 && (y[1] + t.sin()).abs() < 1e-9,
            "{y:?}"
        );
    }
}

const G: f64 = 9.81;

fn ball(_t: f64, y: &S2, dy: &mut S2) {
    dy[0] = y[1];
    dy[1] = -G;
}

#[test]
fn bouncing_ball_five_bounces_closed_form() {
    for method in METHODS {
        let (h0, e): (f64, f64) = (1.0, 0.8);
        let guards = FnGuards {
            f: [|_t, y: &S2| y[0]],
            d: [Direction::Falling],
        };
        let t1 = (2.0 * h0 / G).sqrt();
        let v1 = G * t1;
        let mut expected = [0.0; 5];
        expected[0] = t1;
        for k in 1..5 {
            expected[k] = expected[k - 1] + 2.0 * e.powi(k as i32) * v1 / G;
        }

        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let (mut t, mut y, mut arming) = (0.0, [h0, 0.0], Arming::all());
        for (k, &t_k) in expected.iter().enumerate() {
            let stop = int.solve(&ball, &guards, t, y, 100.0, arming, &mut noop);
            let Stop::Event {
                guard: 0,
                t: te,
                y: ye,
            } = stop
            else {
                panic!("bounce {k}: {stop:?}");
            };
            assert!((te - t_k).abs() < 1e-9, "bounce {k}: {te} vs {t_k}");
            // A true root on the triggering side, with the closed-form speed.
            assert!(
                ye[0] <= 0.0 && ye[0] > -1e-12,
                "bounce {k}: z = {:e}",
                ye[0]
            );
            let v_k = e.powi(k as i32) * v1;
            assert!((ye[1] + v_k).abs() < 1e-9, "bounce {k}: v = {}", ye[1]);
            // Reset and restart from the ground: the guard is at zero, so it
            // must be disarmed or it would fire again at once.
            t = te;
            y = [ye[0], -e * ye[1]];
            arming = Integrator::arming(&guards, t, &y);
            assert!(!arming.is_armed(0));
        }
    }
}

#[test]
fn no_rearm_until_cleared() {
    for method in METHODS {
        // z'' = -z, z(0) = eps, z'(0) = -1: z ≈ eps cos t - sin t goes below zero
        // at once (a "scuffing" foot), rises above zero after t ≈ π, and falls
        // through zero again at t ≈ 2π + eps.
        let eps = 1e-12;
        let guards = FnGuards {
            f: [|_t, y: &S2| y[0]],
            d: [Direction::Falling],
        };
        let y0 = [eps, -1.0];
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let armed = int.solve(
            &oscillator,
            &guards,
            0.0,
            y0,
            10.0,
            Arming::all(),
            &mut noop,
        );
        assert!(armed.time().unwrap() < 1e-11, "{armed:?}");
        let arming = Arming::after_reset(&guards, 0.0, &y0);
        assert!(!arming.is_armed(0));
        let stop = int.solve(&oscillator, &guards, 0.0, y0, 10.0, arming, &mut noop);
        let Stop::Event { guard: 0, t, .. } = stop else {
            panic!("{stop:?}");
        };
        let t_exact = 2.0 * PI + eps.atan();
        assert!((t - t_exact).abs() < 1e-9, "{t} vs {t_exact}");
        // The reset's arming left to the solve (from the guard values it takes at its start)
        // ends the same way, to the bit.
        let deferred = Arming::after_reset_in_solve(&y0);
        assert!(!deferred.is_armed(0));
        assert_eq!(deferred.threshold(), arming.threshold());
        let again = int.solve(&oscillator, &guards, 0.0, y0, 10.0, deferred, &mut noop);
        assert_eq!(again, stop);
        // A reset clear of zero: armed at the solve's start, the same first crossing.
        let y1 = [0.5, -1.0];
        assert!(Arming::after_reset(&guards, 0.0, &y1).is_armed(0));
        let now = Arming::after_reset(&guards, 0.0, &y1);
        let want = int.solve(&oscillator, &guards, 0.0, y1, 10.0, now, &mut noop);
        assert!(matches!(want, Stop::Event { guard: 0, .. }), "{want:?}");
        let deferred = Arming::after_reset_in_solve(&y1);
        let got = int.solve(&oscillator, &guards, 0.0, y1, 10.0, deferred, &mut noop);
        assert_eq!(got, want);
    }
}

#[test]
fn arming_rule_per_direction() {
    let guards = FnGuards {
        f: [
            |_t, y: &S2| y[0],
            |_t, y: &S2| y[0],
            |_t, y: &S2| y[0],
            |_t, y: &S2| -y[0],
        ],
        d: [
            Direction::Falling,
            Direction::Rising,
            Direction::Either,
            Direction::Falling,
        ],
    };
    // Clearly positive: falling guard armed, rising one (on its triggering
    // side) not, either armed; -y[0] is on its triggering side.
    let a = Arming::after_reset(&guards, 0.0, &[0.5, 0.0]);
    assert_eq!(
        [0, 1, 2, 3].map(|i| a.is_armed(i)),
        [true, false, true, false]
    );
    // Within the clearance of zero: nothing armed.
    let a = Arming::after_reset(&guards, 0.0, &[1e-10, 0.0]);
    assert_eq!([0, 1, 2, 3].map(|i| a.is_armed(i)), [false; 4]);
}

#[test]
fn dip_inside_one_step_is_found() {
    for method in METHODS {
        // y = t; g = (y - 1)^2 - 1e-4 dips below zero on (0.99, 1.01) only. One
        // step of size 2 strides over the whole dip; both ends have g > 0.
        let guards = FnGuards {
            f: [|_t, y: &S2| (y[0] - 1.0).powi(2) - 1e-4],
            d: [Direction::Falling],
        };
        let line = |_t: f64, _y: &S2, dy: &mut S2| *dy = [1.0, 0.0];
        let opts = Options {
            h_init: Some(2.0),
            method,
            ..Options::default()
        };
        let mut int = integrator(opts);
        let stop = int.solve(
            &line,
            &guards,
            0.0,
            [0.0, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        assert_eq!(int.stats().accepted, 1, "the test needs a single step");
        let Stop::Event { guard: 0, t, y } = stop else {
            panic!("{stop:?}");
        };
        assert!((t - 0.99).abs() < 1e-12, "{t}");
        assert!((y[0] - 0.99).abs() < 1e-12);
        let g = (y[0] - 1.0).powi(2) - 1e-4;
        assert!(g <= 0.0 && g > -1e-15, "g = {g:e}");
        // Only the sub-samples see the dip: with step ends alone it is missed.
        int.set_options(Options {
            samples_per_step: 1,
            ..opts
        });
        let stop = int.solve(
            &line,
            &guards,
            0.0,
            [0.0, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        assert!(matches!(stop, Stop::End { .. }), "{stop:?}");
    }
}

#[test]
fn earliest_guard_in_a_step_wins() {
    for method in METHODS {
        // y = t, one step [0, 2] with samples at 0.5, 1, 1.5, 2. Guard 0 crosses
        // at 0.4, guard 1 at 0.3 (same sub-interval), guard 2 at 1.2.
        let guards = FnGuards {
            f: [
                |_t, y: &S2| 0.4 - y[0],
                |_t, y: &S2| 0.3 - y[0],
                |_t, y: &S2| 1.2 - y[0],
            ],
            d: [Direction::Falling; 3],
        };
        let line = |_t: f64, _y: &S2, dy: &mut S2| *dy = [1.0, 0.0];
        let opts = Options {
            h_init: Some(2.0),
            method,
            ..Options::default()
        };
        let mut int = integrator(opts);
        let stop = int.solve(
            &line,
            &guards,
            0.0,
            [0.0, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        let Stop::Event { guard, t, .. } = stop else {
            panic!("{stop:?}");
        };
        assert_eq!(guard, 1);
        assert!((t - 0.3).abs() < 1e-12, "{t}");
        assert_eq!(int.stats().accepted, 1);

        // Same root for two guards: the lowest index wins.
        let tie = FnGuards {
            f: [
                |_t, y: &S2| 1.2 - y[0],
                |_t, y: &S2| 0.3 - y[0],
                |_t, y: &S2| 0.3 - y[0],
            ],
            d: [Direction::Falling; 3],
        };
        let stop = int.solve(&line, &tie, 0.0, [0.0, 0.0], 2.0, Arming::all(), &mut noop);
        assert!(matches!(stop, Stop::Event { guard: 1, .. }), "{stop:?}");
    }
}

#[test]
fn rising_guard_ignores_falling_crossing() {
    for method in METHODS {
        let fall = |_t: f64, _y: &S2, dy: &mut S2| *dy = [-1.0, 0.0];
        let y0 = [1.0, 0.0];
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        for (dir, fires) in [
            (Direction::Rising, false),
            (Direction::Falling, true),
            (Direction::Either, true),
        ] {
            let guards = FnGuards {
                f: [|_t, y: &S2| y[0] - 0.5],
                d: [dir],
            };
            let stop = int.solve(&fall, &guards, 0.0, y0, 2.0, Arming::all(), &mut noop);
            match stop {
                Stop::Event { t, .. } if fires => assert!((t - 0.5).abs() < 1e-12, "{t}"),
                Stop::End { t, .. } if !fires => assert_eq!(t, 2.0),
                other => panic!("{dir:?}: {other:?}"),
            }
        }
    }
}

#[test]
fn observer_sees_start_steps_and_event() {
    for method in METHODS {
        let guards = FnGuards {
            f: [|_t, y: &S2| y[0]],
            d: [Direction::Falling],
        };
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let mut seen = [(f64::NAN, [f64::NAN; 2]); 2]; // first and last
        let mut count = 0usize;
        let stop = int.solve(
            &ball,
            &guards,
            0.0,
            [1.0, 0.0],
            10.0,
            Arming::all(),
            &mut |t, y| {
                if count == 0 {
                    seen[0] = (t, *y);
                }
                seen[1] = (t, *y);
                count += 1;
            },
        );
        let Stop::Event { t, y, .. } = stop else {
            panic!("{stop:?}");
        };
        assert_eq!(seen[0], (0.0, [1.0, 0.0]));
        assert_eq!(seen[1], (t, y));
        // start + accepted steps, the last one replaced by the event point
        assert_eq!(count, int.stats().accepted + 1);
    }
}

#[test]
fn non_finite_rhs_is_reported() {
    for method in METHODS {
        let blows = |t: f64, y: &S2, dy: &mut S2| {
            dy[0] = if t > 0.5 { f64::NAN } else { y[1] };
            dy[1] = -y[0];
        };
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let stop = int.solve(
            &blows,
            &NoGuards,
            0.0,
            [1.0, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        let Stop::NonFinite { t } = stop else {
            panic!("{stop:?}");
        };
        assert!((0.0..=0.5).contains(&t), "{t}");
        // Non-finite at the start and in the initial state.
        let stop = int.solve(
            &blows,
            &NoGuards,
            1.0,
            [1.0, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        assert_eq!(stop, Stop::NonFinite { t: 1.0 });
        let stop = int.solve(
            &oscillator,
            &NoGuards,
            0.0,
            [f64::NAN, 0.0],
            2.0,
            Arming::all(),
            &mut noop,
        );
        assert_eq!(stop, Stop::NonFinite { t: 0.0 });
    }
}

#[test]
fn step_limit_is_reported() {
    for method in METHODS {
        let opts = Options {
            max_steps: 10,
            method,
            ..Options::default()
        };
        let mut int = integrator(opts);
        let stop = int.solve(
            &oscillator,
            &NoGuards,
            0.0,
            [1.0, 0.0],
            100.0,
            Arming::all(),
            &mut noop,
        );
        let Stop::StepLimit { t, y } = stop else {
            panic!("{stop:?}");
        };
        let s = int.stats();
        assert_eq!(s.accepted + s.rejected, 10);
        assert!(t > 0.0 && t < 100.0);
        assert!(
            (y[0] - t.cos()).abs() < 1e-9,
            "the state is the accepted one at t"
        );
    }
}

#[test]
fn step_size_underflow_at_blow_up() {
    for method in METHODS {
        // y' = y^2, y(0) = 1 blows up at t = 1; the steps shrink to nothing.
        let quad = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0] * y[0];
        let mut int: Integrator<[f64; 1]> = Integrator::new(Options {
            method,
            ..Options::default()
        });
        let stop = int.solve(
            &quad,
            &NoGuards,
            0.0,
            [1.0],
            2.0,
            Arming::all(),
            &mut |_, _| {},
        );
        match stop {
            Stop::StepSizeUnderflow { t, .. } => assert!((t - 1.0).abs() < 1e-6, "{t}"),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn invalid_input_is_reported() {
    for method in METHODS {
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let stop = int.solve(
            &oscillator,
            &NoGuards,
            1.0,
            [1.0, 0.0],
            0.0,
            Arming::all(),
            &mut noop,
        );
        assert!(matches!(stop, Stop::InvalidInput { .. }), "{stop:?}");
        struct Many;
        impl Guards<S2> for Many {
            fn count(&self) -> usize {
                MAX_GUARDS + 1
            }
            fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
                out.fill(y[0]);
            }
            fn direction(&self, _i: usize) -> Direction {
                Direction::Falling
            }
        }
        let stop = int.solve(
            &oscillator,
            &Many,
            0.0,
            [1.0, 0.0],
            1.0,
            Arming::all(),
            &mut noop,
        );
        assert!(matches!(stop, Stop::InvalidInput { .. }), "{stop:?}");
    }
}

#[test]
fn no_heap_allocation_during_solve() {
    for method in METHODS {
        fn assert_copy<T: Copy>() {}
        assert_copy::<Integrator<[f64; 8]>>();
        assert_copy::<Stop<[f64; 8]>>();
        assert_copy::<Arming>();

        let guards = FnGuards {
            f: [|_t, y: &S2| y[0], |_t, y: &S2| y[1] - 100.0],
            d: [Direction::Falling, Direction::Rising],
        };
        let mut int = integrator(Options {
            method,
            ..Options::default()
        });
        let before = alloc_count::on_this_thread();
        let mut t = 0.0;
        let mut y = [1.0, 0.0];
        let mut arming = Arming::all();
        let mut last_t = 0.0;
        for _ in 0..3 {
            if let Stop::Event { t: te, y: ye, .. } =
                int.solve(&ball, &guards, t, y, 100.0, arming, &mut |t, _y| last_t = t)
            {
                t = te;
                y = [ye[0], -0.8 * ye[1]];
                arming = Arming::after_reset(&guards, t, &y);
            }
        }
        let _ = int.solve(
            &oscillator,
            &NoGuards,
            0.0,
            [1.0, 0.0],
            50.0,
            Arming::all(),
            &mut noop,
        );
        let after = alloc_count::on_this_thread();
        assert!(int.stats().accepted > 10);
        assert!(last_t > 0.0);
        assert_eq!(after - before, 0, "heap allocations during solve");
        // The counter works: a Vec allocates.
        let v = std::hint::black_box(vec![1u8; 16]);
        assert!(alloc_count::on_this_thread() > after);
        drop(v);
    }
}

/// The oscillator with a call counter, and guards that offer `rhs_and_values` (counted too).
struct Counted {
    calls: std::cell::Cell<usize>,
    /// Right-hand side is NaN from this time on.
    nan_after: f64,
}

impl Counted {
    fn new(nan_after: f64) -> Self {
        Self {
            calls: std::cell::Cell::new(0),
            nan_after,
        }
    }
    fn eval(&self, t: f64, y: &S2, dy: &mut S2) {
        self.calls.set(self.calls.get() + 1);
        oscillator(t, y, dy);
        if t > self.nan_after {
            dy[0] = f64::NAN;
        }
    }
}

impl Ode<S2> for Counted {
    fn rhs(&self, t: f64, y: &S2, dy: &mut S2) {
        self.eval(t, y, dy);
    }
}

/// A guard x + 2 (never fires) that hands out f with its value at step ends.
struct CountedGuards<'a>(&'a Counted);

impl Guards<S2> for CountedGuards<'_> {
    fn count(&self) -> usize {
        1
    }
    fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
        out[0] = y[0] + 2.0;
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn rhs_and_values(
        &self,
        t: f64,
        y: &S2,
        dy: &mut S2,
        out: &mut [f64],
        rates: &mut [f64],
    ) -> bool {
        self.0.eval(t, y, dy);
        self.values(t, y, out);
        rates[0] = dy[0];
        true
    }
}

#[test]
fn rhs_evaluations_counted_are_those_made() {
    for method in METHODS {
        for rtol in [1e-6, 1e-10] {
            for nan_after in [f64::INFINITY, 3.0] {
                for guarded in [false, true] {
                    let f = Counted::new(nan_after);
                    let guards = CountedGuards(&f);
                    let mut int = integrator(Options {
                        tol: Tolerances {
                            rtol,
                            atol: rtol / 100.0,
                        },
                        method,
                        ..Options::default()
                    });
                    let stop = if guarded {
                        int.solve(&f, &guards, 0.0, [1.0, 0.0], 10.0, Arming::all(), &mut noop)
                    } else {
                        int.solve(
                            &f,
                            &NoGuards,
                            0.0,
                            [1.0, 0.0],
                            10.0,
                            Arming::all(),
                            &mut noop,
                        )
                    };
                    let case =
                        format!("{method:?} rtol {rtol:e} NaN after {nan_after} guards {guarded}");
                    let s = int.stats();
                    assert_eq!(s.rhs_evals, f.calls.get(), "{case}: {s:?} {stop:?}");
                    if nan_after.is_finite() {
                        assert!(matches!(stop, Stop::NonFinite { .. }), "{case}: {stop:?}");
                    } else {
                        assert!(matches!(stop, Stop::End { .. }), "{case}: {stop:?}");
                        assert_eq!(s.rhs_evals, expected_evals(method, &s, guarded), "{case}");
                    }
                }
            }
        }
    }
}

/// Guards that give their rates with the flow (as a walker's do), so the scan interpolates
/// instead of sampling: g = cos t + 1 - depth on y = cos t, which dips below zero only for
/// |t - pi| < sqrt(2 depth), far inside one step.
struct DipWithRates {
    depth: f64,
}

impl Guards<S2> for DipWithRates {
    fn count(&self) -> usize {
        1
    }
    fn values(&self, _t: f64, y: &S2, out: &mut [f64]) {
        out[0] = y[0] + 1.0 - self.depth;
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn rhs_and_values(
        &self,
        t: f64,
        y: &S2,
        dy: &mut S2,
        out: &mut [f64],
        rates: &mut [f64],
    ) -> bool {
        oscillator(t, y, dy);
        self.values(t, y, out);
        rates[0] = dy[0];
        true
    }
}

#[test]
fn a_narrow_shallow_dip_is_found_by_the_interpolating_scan() {
    // Depth 1e-7 (0.9 ms wide) and 1e-9 (89 us wide), against steps of about 0.3 (DOP853)
    // and 0.05 (DOPRI5) at these tolerances.
    for method in METHODS {
        for depth in [1e-7, 1e-9] {
            let mut int = integrator(Options {
                method,
                ..Options::default()
            });
            let stop = int.solve(
                &oscillator,
                &DipWithRates { depth },
                0.0,
                [1.0, 0.0],
                5.0,
                Arming::all(),
                &mut noop,
            );
            let want = PI - (1.0 - depth).acos();
            // A state error of 1e-9 moves the root by 1e-9 over the guard's slope there,
            // sin(want) (4.5e-4 and 4.5e-5: a slow, nearly tangent crossing).
            let tol = 1e-9 / want.sin();
            match stop {
                Stop::Event { guard: 0, t, .. } => {
                    assert!(
                        (t - want).abs() < tol,
                        "{method:?} depth {depth:e}: {t} vs {want}"
                    )
                }
                s => panic!("{method:?} depth {depth:e}: the dip was missed: {s:?}"),
            }
            // Found by interpolation, not by small steps: the steps are many times the dip's
            // width, and the dense output was built only near it.
            let s = int.stats();
            let width = 2.0 * (2.0 * depth).sqrt();
            assert!(want / s.accepted as f64 > 10.0 * width, "{method:?}: {s:?}");
            assert!(s.dense_steps <= 3, "{method:?}: {s:?}");
        }
    }
}
