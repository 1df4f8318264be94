//! The point-foot kneed walker of McGeer (1990) as formulated by Hsu Chen (MIT thesis, 2007),
//! derived from models/kneed_walker.toml: a phase graph (three-link phase, knee strike, two-link
//! phase, heel strike).
//!
//! Checked against what is not the generator: the independent Python implementation in
//! bench/reference/kneed_walker.py (its own sympy Lagrangian, scipy's DOP853 at 1e-12, its own
//! impact solves; its output bench/reference/kneed_walker.json is read here), angular momenta and
//! point kinematics written by hand in this file, and a fixed-step RK4 integration of the same
//! phase flows with its own event location, also in this file.

use std::sync::OnceLock;

use serde_json::Value;
use walker_generated::kneed_walker as kw;
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::Walker;
use walker_tests::reference::numbers;
use walker_tests::{assert_close, equations, state, Rng};

fn reference() -> &'static Value {
    static R: OnceLock<Value> = OnceLock::new();
    R.get_or_init(|| walker_tests::reference("kneed_walker.json"))
}

fn walker() -> kw::Params {
    kw::Params::default()
}

fn cycle() -> &'static CycleResult {
    static C: OnceLock<CycleResult> = OnceLock::new();
    C.get_or_init(|| {
        let w = walker();
        let guess = state(w.guess().expect("the model file's guess"));
        analysis::find_cycle(&w, &guess, &CycleOptions::default()).expect("the kneed gait")
    })
}

/// Point masses (mass, position, velocity) of the walker at `x`, by hand: stance foot at the
/// origin, e(theta) = (sin theta, cos theta) along each segment; order shank1, thigh1, hip,
/// thigh2, shank2.
fn masses(p: &kw::Params, x: &[f64]) -> [(f64, [f64; 2], [f64; 2]); 5] {
    let e = |t: f64| [t.sin(), t.cos()];
    let de = |t: f64, w: f64| [w * t.cos(), -w * t.sin()];
    let (l1, l2, l3) = (x[0], x[1], x[2]);
    let (w1, w2, w3) = (x[3], x[4], x[5]);
    let leg = p.a1 + p.b1 + p.a2 + p.b2;
    let at = |s: f64, t: f64, w: f64| {
        (
            [s * e(t)[0], s * e(t)[1]],
            [s * de(t, w)[0], s * de(t, w)[1]],
        )
    };
    let (shank1, v_shank1) = at(p.a1, l1, w1);
    let (thigh1, v_thigh1) = at(p.a1 + p.b1 + p.a2, l1, w1);
    let (hip, v_hip) = at(leg, l1, w1);
    let minus = |a: [f64; 2], s: f64, t: f64, w: f64| {
        let (d, v) = at(s, t, w);
        ([a[0] - d[0], a[1] - d[1]], v)
    };
    let (thigh2, dv) = minus(hip, p.b2, l2, w2);
    let v_thigh2 = [v_hip[0] - dv[0], v_hip[1] - dv[1]];
    let (knee2, dv) = minus(hip, p.a2 + p.b2, l2, w2);
    let v_knee2 = [v_hip[0] - dv[0], v_hip[1] - dv[1]];
    let (shank2, dv) = minus(knee2, p.b1, l3, w3);
    let v_shank2 = [v_knee2[0] - dv[0], v_knee2[1] - dv[1]];
    [
        (p.ms, shank1, v_shank1),
        (p.mt, thigh1, v_thigh1),
        (p.mh, hip, v_hip),
        (p.mt, thigh2, v_thigh2),
        (p.ms, shank2, v_shank2),
    ]
}

/// Swing foot position (hand kinematics).
fn swing_foot(p: &kw::Params, x: &[f64]) -> [f64; 2] {
    let leg = p.a1 + p.b1 + p.a2 + p.b2;
    let knee = [
        leg * x[0].sin() - (p.a2 + p.b2) * x[1].sin(),
        leg * x[0].cos() - (p.a2 + p.b2) * x[1].cos(),
    ];
    [
        knee[0] - (p.a1 + p.b1) * x[2].sin(),
        knee[1] - (p.a1 + p.b1) * x[2].cos(),
    ]
}

/// Angular momentum about `o` of the masses `which` (indices into [`masses`]) [kg m^2/s].
fn momentum(p: &kw::Params, x: &[f64], o: [f64; 2], which: &[usize]) -> f64 {
    let m = masses(p, x);
    which
        .iter()
        .map(|&i| {
            let (mass, r, v) = m[i];
            mass * ((r[0] - o[0]) * v[1] - (r[1] - o[1]) * v[0])
        })
        .sum()
}

fn hip(p: &kw::Params, x: &[f64]) -> [f64; 2] {
    masses(p, x)[2].1
}

#[test]
fn the_model_is_a_phase_graph() {
    let w = walker();
    assert_eq!(w.phase_names(), ["three_link", "two_link"]);
    assert_eq!(w.strike_phase(), 1);
    assert_eq!(w.joints().len(), 1);
    assert_eq!(w.joints()[0].name, "knee2");
    let t = w.transitions();
    assert_eq!(
        (t.len(), t[0].name, t[0].from, t[0].to),
        (1, "knee_strike", 0, 1)
    );
}

/// The printed derivation of every phase and transition, for review.
#[test]
fn kneed_walker_printed_phases() {
    let eq = equations("kneed_walker");
    let mut s = String::new();
    for ph in &eq.phases {
        s.push_str(&format!(
            "phase {} (locked: [{}]), own coordinates {:?}\n",
            ph.name,
            ph.locked.join(", "),
            ph.free
                .iter()
                .map(|&i| eq.coordinates[i].as_str())
                .collect::<Vec<_>>()
        ));
        for (i, e) in &ph.slaved {
            s.push_str(&format!("  {} = {}\n", eq.coordinates[*i], e.to_text()));
        }
        s.push_str(&walker_tests::entries(
            "  M",
            &ph.mass_matrix,
            walker_derive::expr::Style::Text,
        ));
        s.push_str(&walker_tests::entries(
            "  c",
            &ph.coriolis,
            walker_derive::expr::Style::Text,
        ));
        s.push_str(&walker_tests::entries(
            "  g",
            &ph.gravity,
            walker_derive::expr::Style::Text,
        ));
    }
    for t in &eq.transitions {
        s.push_str(&format!(
            "transition {}: {} -> {}, constraints:\n",
            t.name, eq.phases[t.from].name, eq.phases[t.to].name
        ));
        for r in &t
            .reset
            .as_ref()
            .expect("a plastic knee strike")
            .extended
            .constraint_rows
        {
            s.push_str(&format!("  {r}\n"));
        }
    }
    insta::assert_snapshot!(s);
}

/// The period-1 gait against the independent Python implementation (both integrate to 1e-10 or
/// better: measured agreement 8e-12 in the state, 1e-11 s in the period).
#[test]
fn the_stable_gait_matches_the_independent_implementation() {
    let c = cycle();
    let r = reference();
    let x = numbers(&r["fixed_point"]);
    for (i, (a, b)) in c.section.iter().zip(&x).enumerate() {
        assert_close(*a, *b, 1e-9, &format!("fixed point component {i}"));
    }
    assert_close(
        c.step_period,
        r["step_period_s"].as_f64().unwrap(),
        1e-9,
        "step period",
    );
    assert_close(
        c.step_length,
        r["step_length_m"].as_f64().unwrap(),
        1e-9,
        "step length",
    );
    assert_close(
        c.descriptors[0],
        r["half_inter_leg_angle_at_heel_strike_rad"]
            .as_f64()
            .unwrap(),
        1e-9,
        "alpha",
    );
    // Multipliers: ours from central differences (step 1e-6: error ~1e-8), the reference's from
    // the variational equations.
    let mut ours: Vec<(f64, f64)> = c.multipliers.clone();
    ours.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
    let theirs = r["eigenvalues_sorted_by_modulus_desc"].as_array().unwrap();
    for (k, (o, t)) in ours.iter().zip(theirs).take(3).enumerate() {
        let (re, im) = (t["re"].as_f64().unwrap(), t["im"].as_f64().unwrap());
        assert_close(o.0, re, 1e-6, &format!("multiplier {k} re"));
        assert_close(o.1.abs(), im.abs(), 1e-6, &format!("multiplier {k} im"));
    }
    for o in &ours[3..] {
        assert!(o.0.hypot(o.1) < 1e-6, "structural zero multiplier: {o:?}");
    }
    assert!(c.stable);
}

/// One step from the fixed point: its phases and knee-strike time, the clearance of the swing
/// foot in the three-link phase, and energy constant within each phase.
#[test]
fn the_step_passes_both_phases_with_energy_conserved_in_each() {
    let w = walker();
    let r = reference();
    let x0 = cycle().section;
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-13,
        record_every: 1e-4,
        ..Options::default()
    };
    // Energy range and the swing foot's lowest point, per phase.
    let mut energy = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    let mut foot: Vec<(f64, f64)> = Vec::new();
    let out = hybrid::step_observed_phases(&w, &x0, &opts, &mut |phase, t, y| {
        let e = hybrid::total_energy(&w, y);
        energy[phase] = (energy[phase].0.min(e), energy[phase].1.max(e));
        if phase == 0 {
            foot.push((t, swing_foot(&w, y.as_ref())[1]));
        }
    });
    let StepOutcome::Strike { phases, .. } = out else {
        panic!("no heel strike: {out:?}")
    };
    let spans: Vec<_> = phases.spans().collect();
    assert_eq!(spans.len(), 2);
    assert_eq!((spans[0].phase, spans[1].phase), (0, 1));
    assert_close(
        spans[0].end,
        r["knee_strike_time_s"].as_f64().unwrap(),
        1e-9,
        "knee strike",
    );
    for (p, (lo, hi)) in energy.iter().enumerate() {
        assert!(
            hi - lo < 1e-10,
            "phase {p}: energy varies by {:e} J",
            hi - lo
        );
    }
    // The knee strike loses energy (a plastic impact), as much as the reference says.
    let lost = energy[0].0 - energy[1].1;
    assert_close(
        lost,
        r["energy"]["lost_at_knee_strike_J"].as_f64().unwrap(),
        1e-9,
        "knee loss",
    );
    // The clearance: the lowest local minimum of the swing foot's height after lift-off.
    let lowest = foot
        .windows(3)
        .filter(|v| v[1].1 < v[0].1 && v[1].1 <= v[2].1)
        .map(|v| (v[1].1, v[1].0))
        .fold((f64::INFINITY, 0.0), |m, p| if p.0 < m.0 { p } else { m });
    let clear = &r["clearance"];
    assert!(lowest.0 > 0.0);
    assert_close(
        lowest.0,
        clear["height_m"].as_f64().unwrap(),
        1e-7,
        "clearance",
    );
    assert_close(
        lowest.1,
        clear["time_s"].as_f64().unwrap(),
        1e-3,
        "clearance time",
    );
}

/// Across the knee strike: angular momentum about the stance foot and of the swing leg about
/// the hip are conserved and the knee is locked; across the heel strike: about the new foot and
/// of the old stance leg about the hip. At the gait's impacts and at random states.
#[test]
fn impacts_conserve_the_angular_momenta() {
    let w = walker();
    let mut rng = Rng::new(8);
    let all = [0, 1, 2, 3, 4];
    for k in 0..20 {
        // A three-link state with the swing knee straight (theta3 = theta2), rates free.
        let th2 = rng.range(-0.5, 0.1);
        let x = [
            rng.range(-0.3, 0.3),
            th2,
            th2,
            rng.range(0.2, 2.0),
            rng.range(-3.0, 1.0),
            rng.range(-9.0, 1.0),
        ];
        let mut post = [0.0; 6];
        assert!(w.transition_reset(0, &x, &mut post));
        let what = |s: &str| format!("sample {k}: {s}");
        assert_eq!(&post[..3], &x[..3], "positions do not jump");
        assert_close(
            post[5] - post[4],
            0.0,
            1e-12,
            &what("knee locked after the knee strike"),
        );
        let o = [0.0, 0.0];
        let (b, a) = (momentum(&w, &x, o, &all), momentum(&w, &post, o, &all));
        assert_close(a, b, 1e-10, &what("momentum about the stance foot"));
        let (hb, ha) = (hip(&w, &x), hip(&w, &post));
        let (b, a) = (
            momentum(&w, &x, hb, &[3, 4]),
            momentum(&w, &post, ha, &[3, 4]),
        );
        assert_close(a, b, 1e-10, &what("swing leg about the hip"));
        assert!(w.energy(&post)[0] <= w.energy(&x)[0] * (1.0 + 1e-12));

        // A two-link state at a heel-strike posture (swing foot on the slope ahead).
        let alpha = rng.range(0.1, 0.4);
        let v2 = rng.range(-2.0, 2.0);
        let pre = [alpha, -alpha, -alpha, rng.range(0.3, 2.0), v2, v2];
        let mut post = [0.0; 6];
        w.impact(&pre, &mut post);
        let foot = swing_foot(&w, &pre);
        assert_close(foot[1], 0.0, 1e-12, &what("swing foot on the slope"));
        // After the relabel the new stance foot is the origin and the old stance leg is the swing
        // leg (thigh2, shank2 in the new labels).
        let (b, a) = (momentum(&w, &pre, foot, &all), momentum(&w, &post, o, &all));
        assert_close(a, b, 1e-10, &what("momentum about the new foot"));
        let (b, a) = (
            momentum(&w, &pre, hip(&w, &pre), &[0, 1]),
            momentum(&w, &post, hip(&w, &post), &[3, 4]),
        );
        assert_close(a, b, 1e-10, &what("old stance leg about the hip"));
        assert_close(
            post[5] - post[4],
            0.0,
            1e-12,
            &what("new swing knee straight"),
        );
        assert!(w.ground_impulse(&pre)[1] > 0.0 || w.energy(&pre)[0] < 1e-9);
    }
}

/// Each phase's flow against the reference's spot values (mass matrix and accelerations of its
/// own Lagrangian), and the energy rate of every phase zero on random states (no dampers).
#[test]
fn the_phase_flows_match_the_reference_and_conserve_energy() {
    let w = walker();
    let spot = &reference()["spot_values"];
    let three = &spot["three_link_at_fixed_point"];
    let x = numbers(&three["state"]);
    let mut dx = [0.0; 6];
    w.phase_flow(0, &x, &mut dx);
    for (i, q) in numbers(&three["qdd_rad_per_s2"]).iter().enumerate() {
        assert_close(dx[3 + i], *q, 1e-10, &format!("three-link q''[{i}]"));
    }
    let two = &spot["two_link_after_knee_strike"];
    let s = numbers(&two["state"]);
    let x = [s[0], s[1], s[1], s[2], s[3], s[3]];
    w.phase_flow(1, &x, &mut dx);
    let qdd = numbers(&two["qdd_rad_per_s2"]);
    assert_close(dx[3], qdd[0], 1e-10, "two-link stance q''");
    assert_close(dx[4], qdd[1], 1e-10, "two-link swing q''");
    assert_eq!(dx[4], dx[5], "the locked knee stays locked");

    let mut rng = Rng::new(9);
    for _ in 0..50 {
        let x: [f64; 6] = std::array::from_fn(|i| {
            if i < 3 {
                rng.range(-0.5, 0.5)
            } else {
                rng.range(-2.0, 2.0)
            }
        });
        let locked = [x[0], x[1], x[1], x[3], x[4], x[4]];
        for (phase, x) in [(0, x), (1, locked)] {
            let mut f = [0.0; 6];
            w.phase_flow(phase, &x, &mut f);
            let h = 1e-6;
            let at = |s: f64| {
                let y: [f64; 6] = std::array::from_fn(|i| x[i] + s * f[i]);
                hybrid::total_energy(&w, &state(&y))
            };
            let rate = (at(h) - at(-h)) / (2.0 * h);
            let scale = f.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            assert!(
                rate.abs() < 1e-6 * scale,
                "phase {phase}: dE/dt = {rate:e} at {x:?}"
            );
        }
    }
}

/// A step of the simulator against a fixed-step RK4 integration of the same phase flows written
/// here (h = 2e-5 s, events located by bisection on the RK4 step, resets by the run-time solve).
#[test]
fn a_step_matches_a_fixed_step_integration() {
    let w = walker();
    let x0 = cycle().section;
    let flow = |phase: usize, x: &[f64; 6]| {
        let mut d = [0.0; 6];
        w.phase_flow(phase, x, &mut d);
        d
    };
    let rk4 = |phase: usize, x: &[f64; 6], h: f64| {
        let add = |a: &[f64; 6], b: &[f64; 6], s: f64| -> [f64; 6] {
            std::array::from_fn(|i| a[i] + s * b[i])
        };
        let k1 = flow(phase, x);
        let k2 = flow(phase, &add(x, &k1, h / 2.0));
        let k3 = flow(phase, &add(x, &k2, h / 2.0));
        let k4 = flow(phase, &add(x, &k3, h));
        std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    // Integrates until `g` (a guard, crossing from positive to <= 0) fires; returns (t, x).
    let run = |phase: usize, x: [f64; 6], t: f64, g: &dyn Fn(&[f64; 6]) -> f64| {
        let h = 2e-5;
        let (mut t, mut x) = (t, x);
        loop {
            let y = rk4(phase, &x, h);
            if g(&x) > 0.0 && g(&y) <= 0.0 {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if g(&rk4(phase, &x, mid)) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return (t + hi, rk4(phase, &x, hi));
            }
            (t, x) = (t + h, y);
            assert!(t < 2.0, "no event");
        }
    };
    let start: [f64; 6] = std::array::from_fn(|i| x0[i]);
    // The knee angle theta3 - theta2 falls to 0 once it has opened.
    let (tk, xk) = run(0, start, 0.0, &|x| {
        if x[5] - x[4] < 0.0 {
            x[2] - x[1]
        } else {
            1.0
        }
    });
    let mut after = [0.0; 6];
    assert!(w.transition_reset_numeric(0, &xk, &mut after));
    // The swing foot reaches the slope ahead of the stance foot.
    let (th, xh) = run(1, after, tk, &|x| {
        let f = swing_foot(&w, x);
        if f[0] > 0.0 {
            f[1]
        } else {
            1.0
        }
    });
    let mut post = [0.0; 6];
    assert!(w.impact_numeric(&xh, &mut post));

    let out = hybrid::step(&w, &x0, &Options::default());
    let StepOutcome::Strike {
        t,
        post: sim,
        phases,
        ..
    } = out
    else {
        panic!("no heel strike: {out:?}")
    };
    let knee = phases.spans().next().unwrap().end;
    assert_close(knee, tk, 1e-8, "knee strike time");
    assert_close(t, th, 1e-8, "heel strike time");
    for i in 0..6 {
        assert_close(sim[i], post[i], 1e-8, &format!("post-impact component {i}"));
    }
}

/// The smallest normal force over the step, from each phase's own accelerations, against the
/// reference's; the gait needs no pull from the ground.
#[test]
fn the_gait_needs_no_pull() {
    let w = walker();
    let x0 = cycle().section;
    let m = analysis::min_normal_force(&w, &x0, 1, &Options::default()).expect("a force");
    let r = &reference()["min_normal_force"];
    assert_close(m.value, r["N"].as_f64().unwrap(), 1e-8, "min normal force");
    assert!(m.value > 0.0);
    assert_eq!(m.contact, "foot1");
}

/// The command line reports the phases: `walker cycle --json` with each phase's duration,
/// `walker simulate --json` with each step's phase spans, `walker derive --format json` with
/// every phase and transition.
#[test]
fn the_commands_report_the_phases() {
    use walker_tests::cli::{json, walker};
    let r = reference();
    let v = json(&walker(&["cycle", "kneed_walker", "--json"]).unwrap());
    let phases = v["phases"].as_array().unwrap();
    let names: Vec<&str> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["three_link", "two_link"]);
    let knee = r["knee_strike_time_s"].as_f64().unwrap();
    let two = r["two_link_phase_duration_s"].as_f64().unwrap();
    assert_close(
        phases[0]["duration"].as_f64().unwrap(),
        knee,
        1e-9,
        "three-link phase",
    );
    assert_close(
        phases[1]["duration"].as_f64().unwrap(),
        two,
        1e-9,
        "two-link phase",
    );
    // A one-phase model has its one phase, lasting the whole step.
    let v = json(&walker(&["cycle", "compass_gait", "--json"]).unwrap());
    let p = &v["phases"].as_array().unwrap()[0];
    assert_eq!(p["name"], "stance");
    assert_eq!(p["duration"], v["step_period"]);

    let v = json(&walker(&["simulate", "kneed_walker", "--steps", "2", "--json"]).unwrap());
    for step in v["steps"].as_array().unwrap() {
        let spans = step["phases"].as_array().unwrap();
        assert_eq!(spans.len(), 2);
        assert_eq!(spans[0]["end"], spans[1]["start"]);
        assert_eq!(spans[1]["end"], step["step_period"]);
    }

    let v = json(&walker(&["derive", "kneed_walker", "--format", "json"]).unwrap());
    let phases = v["phases"].as_array().unwrap();
    assert_eq!(phases[1]["eliminated"]["theta3"], "theta2");
    assert_eq!(phases[1]["mass_matrix"].as_array().unwrap().len(), 2);
    let t = v["transitions"].as_array().unwrap();
    let names: Vec<&str> = t.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["knee_strike", "heel_strike"]);
    assert_eq!(t[0]["guard"]["joint"], "knee2");
    assert!(t[0]["constraint_rows"]
        .as_array()
        .unwrap()
        .iter()
        .any(|r| r == "lock knee2"));
    // The one-phase models print no phase graph.
    let v = json(&walker(&["derive", "compass_gait", "--format", "json"]).unwrap());
    assert!(v.get("phases").is_none() && v.get("transitions").is_none());
}

#[test]
fn the_locked_phase_s_contact_points_are_the_model_s_where_the_knee_holds() {
    // The two-link phase's contact positions, emitted in its own coordinates (the locked knee's
    // angle substituted), against the model's at the same configuration with the knee held: the
    // generated function reads only the free coordinates, so a state whose locked entry is wrong
    // gives the same points.
    let w = walker();
    let mut rng = Rng::new(17);
    for _ in 0..50 {
        let x: [f64; 6] = std::array::from_fn(|_| rng.range(-0.6, 0.6));
        let held = [x[0], x[1], x[1], x[3], x[4], x[4]];
        let mut model = [[0.0; 2]; 2];
        w.contact_positions(&held, &mut model);
        let phase = kw::phase_two_link::contact_positions(&w, &x);
        assert_eq!(phase.len(), w.contact_names().len());
        for (c, (a, b)) in phase.iter().zip(&model).enumerate() {
            for k in 0..2 {
                assert!(
                    (a[k] - b[k]).abs() < 1e-14,
                    "contact {c} axis {k}: {a:?} against {b:?} at {x:?}"
                );
            }
        }
    }
}
