//! The ground's force on the stance contact (`Walker::stance_reaction`, derived from the balance
//! of linear momentum) against an independent computation: Newton's second law with the centre
//! of mass's acceleration taken by a central second difference of the bodies' positions along
//! the simulated motion (RK4 on the generated flow, forwards and backwards), on random states of
//! every model in models/.

use walker_sim::model::{Walker, MAX_STATE};
use walker_tests::{equations, model_file, Rng};

/// One RK4 step of the walker's flow in its first phase (the one `stance_reaction` reads)
/// over `h` \[s\] (negative: backwards).
fn rk4(w: &dyn Walker, x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    let f = |y: &[f64]| {
        let mut d = [0.0; MAX_STATE];
        w.phase_flow(0, y, &mut d[..n]);
        d[..n].to_vec()
    };
    let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let k1 = f(x);
    let k2 = f(&add(x, &k1, h / 2.0));
    let k3 = f(&add(x, &k2, h / 2.0));
    let k4 = f(&add(x, &k3, h));
    (0..n)
        .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// The state after `t` \[s\] of motion, in 10 RK4 steps.
fn after(w: &dyn Walker, x: &[f64], t: f64) -> Vec<f64> {
    (0..10).fold(x.to_vec(), |y, _| rk4(w, &y, t / 10.0))
}

#[test]
fn the_stance_reaction_is_newton_s_law_for_the_whole_walker() {
    let mut rng = Rng::new(20261215);
    for w in walker_generated::MODELS {
        let name = w.name();
        let eq = equations(name);
        let model = walker_derive::model::load(&model_file(name)).expect("model loads");
        let param = |s: &str| {
            // A parameter, or a number (the spring-mass walker's level ground, slope "0").
            w.get(s.trim())
                .or_else(|| s.trim().parse().ok())
                .unwrap_or_else(|| panic!("{name}: gravity `{s}` is a parameter or a number"))
        };
        let (g, slope) = (
            param(&model.gravity.g.source),
            param(&model.gravity.slope.source),
        );
        let gravity = [g * slope.sin(), -g * slope.cos()];
        let n = w.dof();
        let coords = &eq.coordinates;
        // sum m_i c_i(q) [kg m] and sum m_i [kg], evaluated from the derived body positions.
        let moment = |x: &[f64], k: usize| -> f64 {
            let value = |s: &str| {
                coords
                    .iter()
                    .position(|q| q == s)
                    .map(|i| x[i])
                    .or_else(|| w.get(s))
            };
            eq.bodies
                .iter()
                .map(|b| b.mass.eval(&value).unwrap() * b.com[k].eval(&value).unwrap())
                .sum()
        };
        let total_mass: f64 = eq
            .bodies
            .iter()
            .map(|b| b.mass.eval(&|s: &str| w.get(s)).unwrap())
            .sum();
        let stiffness: f64 = eq
            .springs
            .iter()
            .map(|s| s.stiffness.eval(&|p: &str| w.get(p)).unwrap())
            .sum();
        // Near the model's cycle guess, or its impact posture at descriptors 0.3 moving at -1 /s.
        let start: Vec<f64> = match w.guess() {
            Some(g) => g.to_vec(),
            None => {
                let mut q = vec![0.0; n];
                w.posture(&vec![0.3; w.descriptor_names().len()], &mut q);
                q.extend(std::iter::repeat_n(-1.0, n));
                q
            }
        };
        let mut checked = 0;
        for _ in 0..20 {
            let mut x: Vec<f64> = start.clone();
            for (i, v) in x.iter_mut().enumerate() {
                *v += if i < n { 0.05 } else { 0.3 } * rng.range(-1.0, 1.0);
            }
            // An anchor (a foot's place on the ground) does not move.
            for i in (0..n).filter(|&i| eq.anchors[i]) {
                x[n + i] = 0.0;
            }
            let f = w.stance_reaction(&x);
            // Second differences at h and h/2, Richardson-extrapolated (error O(h^4)).
            let second = |h: f64, k: usize| {
                let (xp, xm) = (after(*w, &x, h), after(*w, &x, -h));
                (moment(&xp, k) - 2.0 * moment(&x, k) + moment(&xm, k)) / (h * h)
            };
            // (The spring-mass walker's legs, sqrt(2 k / m) = 19 rad/s, need the smaller step;
            // stiffer springs a step that keeps h * omega below 0.005, omega^2 = sum k / sum m:
            // the telescopic walker's spokes turn its frames, of small inertia, faster still.)
            let omega = (stiffness / total_mass).sqrt();
            let h = 1e-3_f64.min(0.005 / omega.max(1e-9));
            for k in 0..2 {
                let a = (4.0 * second(h / 2.0, k) - second(h, k)) / 3.0;
                let expected = a - total_mass * gravity[k];
                let scale = (total_mass * g).max(expected.abs());
                // The differences' own rounding: the Richardson pair sums about 24 rounded
                // moments of size |sum m c| over (h/2)^2.
                let moment_size = moment(&x, k).abs() + total_mass;
                let rounding = 24.0 * f64::EPSILON * moment_size / (h * h / 4.0);
                assert!(
                    (f[k] - expected).abs() <= 1e-8 * scale + rounding,
                    "{name} at {x:?}: component {k}: derived {} N, Newton by differences {expected} N",
                    f[k]
                );
            }
            checked += 1;
        }
        assert_eq!(checked, 20, "{name}");
    }
}

/// Standing still upright (every coordinate and rate zero) the ground carries the weight's
/// component normal to the slope and the one along it: F = -M g_vec.
#[test]
fn at_rest_the_ground_carries_the_weight() {
    for name in ["compass_gait", "crossed_frames"] {
        let w = walker_generated::MODELS
            .iter()
            .find(|w| w.name() == name)
            .unwrap();
        let eq = equations(name);
        let total_mass: f64 = eq
            .bodies
            .iter()
            .map(|b| b.mass.eval(&|s: &str| w.get(s)).unwrap())
            .sum();
        let x = vec![0.0; 2 * w.dof()];
        let f = w.stance_reaction(&x);
        assert!(f[1] > 0.0, "{name}: the ground pushes: {f:?}");
        // At rest the accelerations are not zero (the walker starts to fall), so only the sign and
        // the bound |F_z| <= M g (a falling body presses less) are exact.
        let g = w.get("g").unwrap();
        assert!(f[1] <= total_mass * g * (1.0 + 1e-12), "{name}: {f:?}");
    }
}

/// The paper's walker's ground force, for review: the walker's centre of mass is the hub, at l
/// from the stance tip, so F = 2 m (a_hub - g_vec).
#[test]
fn crossed_frames_printed_stance_reaction() {
    let eq = equations("crossed_frames");
    let [fx, fz] = &eq.stance_reaction;
    insta::assert_snapshot!(format!("F_x = {}\nF_z = {}\n", fx.to_text(), fz.to_text()));
}

/// `walker cycle --json` reports the smallest normal force over the step: the compass gait's
/// ground always pushes; the paper's Fig. 7 gait (crossed frames, phi 0.3 rad) would need the
/// ground to pull at the end of each stance (docs/reproduction.md), at its own stance tip.
#[test]
fn the_cycle_reports_its_smallest_normal_force() {
    let force = |model: &str| {
        let out = walker_tests::cli::walker(&["cycle", model, "--json"]).unwrap();
        walker_tests::cli::json(&out)["min_normal_force"].clone()
    };
    let cg = force("compass_gait");
    assert!(cg["value"].as_f64().unwrap() > 0.0, "{cg}");
    assert_eq!(cg["contact"], "leg1_foot");
    let cf = force("crossed_frames");
    let (value, t) = (cf["value"].as_f64().unwrap(), cf["t"].as_f64().unwrap());
    assert!(value < 0.0, "{cf}");
    assert_eq!(cf["contact"], "frame1_tip0");
    // At the end of the stance (the step period is 0.2924 s).
    assert!((0.25..=0.2925).contains(&t), "{cf}");
}

/// With `unilateral` the step ends where the stance normal force falls through 0: the located
/// time agrees with the sign change of the force sampled every 1e-5 s along the same stance run
/// with a holding contact, and the state there has no normal force left.
#[test]
fn a_unilateral_contact_lifts_off_where_the_normal_force_vanishes() {
    use walker_sim::analysis::{search_cycle, CycleOptions};
    use walker_sim::hybrid::{step, step_observed, Options, StepOutcome};
    let w = *walker_generated::MODELS
        .iter()
        .find(|w| w.name() == "crossed_frames")
        .unwrap();
    let x0 = walker_tests::state(w.guess().unwrap());
    let cycle = search_cycle(w, &x0, &CycleOptions::default()).unwrap();
    let lifted = step(
        w,
        &cycle.section,
        &Options {
            unilateral: true,
            ..Options::default()
        },
    );
    let StepOutcome::GroundPulls { contact, t } = lifted else {
        panic!("expected a lift-off, got {lifted:?}");
    };
    assert_eq!(w.contact_names()[contact], "frame1_tip0");
    let sampled = Options {
        record_every: 1e-5,
        ..Options::default()
    };
    let mut first_negative = None;
    let mut at_t = (f64::INFINITY, f64::NAN);
    step_observed(w, &cycle.section, &sampled, &mut |s, y| {
        let fz = w.stance_reaction(y.as_ref())[1];
        if fz < 0.0 && first_negative.is_none() {
            first_negative = Some(s);
        }
        if (s - t).abs() < at_t.0 {
            at_t = ((s - t).abs(), fz);
        }
    });
    let first_negative = first_negative.expect("the holding run's force turns negative");
    assert!(
        (first_negative - t).abs() <= 1.5e-5,
        "located {t} s, sampled sign change at {first_negative} s"
    );
    // Within 1e-5 s of the zero the force is within 1e-5 s times its rate (~100 N/s) of 0.
    assert!(at_t.1.abs() < 2e-3, "force near the located time: {at_t:?}");
    // The compass gait's ground always pushes: its cycle is the same with the option.
    let cg = *walker_generated::MODELS
        .iter()
        .find(|w| w.name() == "compass_gait")
        .unwrap();
    let x = walker_sim::analysis::posture_start(cg, &Options::default()).unwrap();
    let (a, b) = (
        step(cg, &x, &Options::default()),
        step(
            cg,
            &x,
            &Options {
                unilateral: true,
                ..Options::default()
            },
        ),
    );
    assert_eq!(a, b);
}
