//! The crossed-frames walker with telescopic spokes (models/crossed_frames_telescopic.toml and
//! its running variant): loaded spokes as run-time constraints, the touchdown across the new
//! spoke, lift-off at rest length, flight.
//!
//! Checked against what is not the generator: the touchdown's momentum balance and constraint
//! rows written here by hand, Newton's law for the whole walker (the tip forces against the
//! momentum balance), the energy, and the rigid walker (models/crossed_frames.toml).

use walker_generated::crossed_frames_telescopic_running as run;
use walker_sim::hybrid::{self, Options, Outcome, StepOutcome};
use walker_sim::model::{State, Walker};
use walker_tests::telescopic::{damped_cycle, rigid_cycle, start_from_rigid, walker};
use walker_tests::{state, Rng};

fn first_step(w: &dyn Walker, x0: &State) -> (f64, State, State) {
    match hybrid::step(w, x0, &Options::default()) {
        StepOutcome::Strike { t, pre, post, .. } => (t, pre, post),
        other => panic!("the step does not end at the section: {other:?}"),
    }
}

/// Through the touchdown the front spoke keeps its tip, the new spoke engages across itself, the
/// impulse is a combination of those two constraint rows (written here by hand), and kinetic
/// energy is lost.
#[test]
fn touchdown_is_the_plastic_impact_across_the_new_spoke() {
    let w = walker(0.2, 10000.0, 0.0);
    let (_, pre, _) = first_step(&w, &start_from_rigid(&w));
    let mut post = [0.0; 10];
    w.impact(pre.as_ref(), &mut post);
    let (x, z, t1, t2) = (pre[0], pre[1], pre[2], pre[3]);
    let l = w.l;
    // The touchdown tip (frame 2's swing spoke at rest length) is on the ground.
    assert!(
        (z - l * t2.cos()).abs() < 1e-9,
        "tip height {}",
        z - l * t2.cos()
    );
    // Undo the relabel (theta1+ = frame2, theta2+ = frame1 - pi/2; the hub shifted along x): the
    // post-impact velocities in the pre-impact labels.
    let vpre = [pre[5], pre[6], pre[7], pre[8]];
    let vpost = [post[5], post[6], post[8], post[7]];
    // Rows in (x, z, theta1, theta2): the front spoke's no-slip row d/dq (-x cos t1 + z sin t1),
    // and the new spoke's across row with its anchor A at the tip: (c - A) x u, u = -l e(t2).
    let front = [-t1.cos(), t1.sin(), x * t1.sin() + z * t1.cos(), 0.0];
    let new = [-l * t2.cos(), l * t2.sin(), 0.0, l * l];
    let dot = |a: &[f64; 4], b: &[f64; 4]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    assert!(
        dot(&front, &vpost).abs() < 1e-9,
        "front row {}",
        dot(&front, &vpost)
    );
    assert!(
        dot(&new, &vpost).abs() < 1e-9,
        "new row {}",
        dot(&new, &vpost)
    );
    // M (q'+ - q'-) = J^T Lambda: the least-squares Lambda leaves no residual.
    let m = [2.0 * w.m, 2.0 * w.m, w.m * w.r * w.r, w.m * w.r * w.r];
    let dp: Vec<f64> = (0..4).map(|i| m[i] * (vpost[i] - vpre[i])).collect();
    let a = [
        [dot(&front, &front), dot(&front, &new)],
        [dot(&new, &front), dot(&new, &new)],
    ];
    let b = [
        front.iter().zip(&dp).map(|(p, q)| p * q).sum::<f64>(),
        new.iter().zip(&dp).map(|(p, q)| p * q).sum::<f64>(),
    ];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let lam = [
        (b[0] * a[1][1] - b[1] * a[0][1]) / det,
        (a[0][0] * b[1] - a[1][0] * b[0]) / det,
    ];
    for i in 0..4 {
        let r = dp[i] - lam[0] * front[i] - lam[1] * new[i];
        assert!(r.abs() < 1e-9, "momentum balance row {i}: residual {r}");
    }
    let kin = |v: &[f64; 4]| 0.5 * (0..4).map(|i| m[i] * v[i] * v[i]).sum::<f64>();
    assert!(
        kin(&vpost) < kin(&vpre),
        "{} -> {}",
        kin(&vpre),
        kin(&vpost)
    );
    // The symbolic map equals the run-time solve of the same constraint form.
    let mut numeric = [0.0; 10];
    assert!(w.impact_numeric(pre.as_ref(), &mut numeric));
    for i in 0..10 {
        assert!((numeric[i] - post[i]).abs() < 1e-10, "component {i}");
    }
    // After the relabel both spokes of double support hold: the new front tip at the origin
    // and the rear one at a2 (the constraint values of the model's own phase).
    let (xp, zp, t1p, t2p, a2) = (post[0], post[1], post[2], post[3], post[4]);
    assert!((-xp * t1p.cos() + zp * t1p.sin()).abs() < 1e-9);
    assert!(((xp - a2) * t2p.sin() + zp * t2p.cos()).abs() < 1e-9);
}

/// Without dampers (hip and spokes) the energy of each phase's flow is conserved to 1e-9
/// relative through single support, and after the touchdown through double support, across the
/// rear spoke's lift-off (a continuous switch) and through the next single support.
#[test]
fn energy_is_conserved_across_every_continuous_switch() {
    let mut w = walker(0.2, 10000.0, 0.0);
    w.set("eta", 0.0).unwrap();
    let x0 = start_from_rigid(&w);
    let mut seen: Vec<(usize, f64, f64)> = Vec::new();
    let opts = Options {
        record_every: 1e-3,
        ..Options::default()
    };
    let out = hybrid::step_observed_phases(&w, &x0, &opts, &mut |phase, t, y| {
        seen.push((phase, t, hybrid::total_energy_in(&w, phase, y)))
    });
    let StepOutcome::Strike { post, .. } = out else {
        panic!("{out:?}")
    };
    // The touchdown is where double support (phase 0) first appears.
    let first_double = seen.iter().position(|s| s.0 == 0).expect("double support");
    let (before, after) = seen.split_at(first_double);
    let single = before[0].2;
    for (_, t, e) in before {
        assert!(
            (e - single).abs() <= 1e-9 * single.abs(),
            "single support at {t}: {e} vs {single}"
        );
    }
    let loop_start = after[0].2;
    for (_, t, e) in after {
        assert!(
            (e - loop_start).abs() <= 1e-9 * loop_start.abs(),
            "double support at {t}: {e} vs {loop_start}"
        );
    }
    // The step ends at the rear spoke's lift-off (the section): the next single support goes on
    // with the same energy until the front spoke leaves the ground.
    let mut next = Vec::new();
    let out = hybrid::step_observed_phases(&w, &post, &opts, &mut |phase, t, y| {
        next.push((phase, t, hybrid::total_energy_in(&w, phase, y)))
    });
    assert!(matches!(out, StepOutcome::Fall { .. }), "{out:?}");
    assert!(next.len() > 5 && next.iter().all(|s| s.0 == 1));
    for (_, t, e) in &next {
        assert!(
            (e - loop_start).abs() <= 1e-9 * loop_start.abs(),
            "after the lift-off at {t}: {e} vs {loop_start}"
        );
    }
}

/// Over a step: every loaded spoke's tip stays where it was put (the no-slip constraint holds
/// to 1e-9 m: the drift control works), no loaded spoke is longer than its rest length (it lifts
/// off there), no unloaded tip is below the ground, and without a damper the spring never pulls.
#[test]
fn loaded_tips_hold_and_unloaded_tips_stay_above_ground() {
    let w = walker(0.2, 10000.0, 0.0);
    let x0 = start_from_rigid(&w);
    let eq = walker_tests::equations("crossed_frames_telescopic");
    let names = w.contact_names();
    let mut checked = 0;
    let mut out = |phase: usize, t: f64, y: &State| {
        let ph = &eq.phases[phase];
        let value = |s: &str| {
            eq.coordinates
                .iter()
                .position(|q| q == s)
                .map(|i| y[i])
                .or_else(|| w.get(s))
        };
        for c in &ph.constraints {
            let drift = c.value.eval(&value).unwrap();
            assert!(drift.abs() < 1e-9, "phase {} at {t}: C = {drift}", ph.name);
            let s = &eq.springs[c.spoke().expect("a spoke row")];
            let len = s.length.eval(&value).unwrap();
            assert!(len <= w.l + 1e-9, "{} stretched to {len} at {t}", s.name);
        }
        let mut z = [0.0; 8];
        w.contact_heights(y.as_ref(), &mut z);
        for (k, h) in z.iter().enumerate() {
            if w.watches(phase, k) {
                assert!(*h > -1e-9, "{} at {h} m in {} at {t}", names[k], ph.name);
            }
        }
        checked += 1;
    };
    let r = hybrid::step_observed_phases(&w, &x0, &Options::default(), &mut out);
    assert!(matches!(r, StepOutcome::Strike { .. }), "{r:?}");
    assert!(checked > 50);
}

/// The ground's forces on the loaded tips (spring along the spoke, the multiplier across it)
/// add up to what Newton's law asks of the whole walker, sum m (a - g) (derive's momentum
/// balance), in double and in single support, at random states.
#[test]
fn tip_forces_add_up_to_the_walker_s_momentum_balance() {
    let w = walker(0.2, 10000.0, 150.0);
    let x0 = start_from_rigid(&w);
    let mut rng = Rng::new(915);
    for phase in 0..2 {
        for _ in 0..20 {
            let mut x = x0;
            for i in 0..4 {
                x[i] += 0.02 * rng.range(-1.0, 1.0);
                x[5 + i] += 0.3 * rng.range(-1.0, 1.0);
            }
            x[4] = -0.7 + 0.05 * rng.range(-1.0, 1.0);
            let mut f = [[0.0; 2]; 2];
            w.spoke_forces(phase, x.as_ref(), &mut f);
            let loaded: Vec<[f64; 2]> = f.iter().copied().filter(|g| g[0].is_finite()).collect();
            assert_eq!(loaded.len(), 2 - phase, "phase {phase}: {f:?}");
            let total = loaded
                .iter()
                .fold([0.0, 0.0], |s, g| [s[0] + g[0], s[1] + g[1]]);
            let newton = w.stance_reaction_in(phase, x.as_ref());
            for k in 0..2 {
                let scale = newton[k].abs().max(2.0 * w.m * w.g);
                assert!(
                    (total[k] - newton[k]).abs() < 1e-9 * scale,
                    "phase {phase} component {k}: tips {} N, Newton {} N",
                    total[k],
                    newton[k]
                );
            }
        }
    }
}

/// Undamped spokes give back at once what the touchdown stores in the new spoke: from the
/// rigid walker's gait the front spoke is back at rest length, extending, about half a spring
/// period after the touchdown, and the step ends in the named fall (flight).
#[test]
fn undamped_spokes_throw_the_walker_into_flight() {
    let w = walker(0.2, 10000.0, 0.0);
    let sim = hybrid::simulate(&w, &start_from_rigid(&w), 5, &Options::default(), false);
    match &sim.outcome {
        Outcome::Fall { fall, step, t, .. } => {
            assert_eq!(fall, "front_lift_off");
            assert_eq!(*step, 1);
            assert!(*t < 0.1, "{t}");
        }
        other => panic!("{other:?}"),
    }
}

/// With critically damped spokes, as the spokes stiffen the gait's half inter-leg angle at
/// touchdown and step period approach the rigid walker's (docs/reproduction.md has the table).
#[test]
fn stiff_damped_spokes_approach_the_rigid_walker() {
    let r = rigid_cycle(0.2);
    let mut last = (f64::INFINITY, f64::INFINITY);
    for k in [1e4, 1e5, 1e6] {
        let c = damped_cycle(0.2, k);
        let err = (
            (c.descriptors[0] - r.descriptors[0]).abs(),
            (c.step_period - r.step_period).abs(),
        );
        assert!(
            err.0 < last.0 && err.1 < last.1,
            "k = {k}: {err:?} after {last:?}"
        );
        last = err;
    }
}

/// The running variant: in flight nothing holds the frames, so the hub falls with gravity and,
/// without the hip damper, the energy is conserved.
#[test]
fn flight_is_ballistic() {
    let mut w = run::Params::default();
    w.set("eta", 0.0).unwrap();
    let x = state(&[0.1, 1.2, -0.3, -1.2, 1.5, 0.2, 2.0, 3.0]);
    let flight = 1;
    let mut dx = [0.0; 8];
    w.phase_flow(flight, x.as_ref(), &mut dx);
    let (gx, gz) = (w.g * w.phi.sin(), -w.g * w.phi.cos());
    assert!(
        (dx[4] - gx).abs() < 1e-12 && (dx[5] - gz).abs() < 1e-12,
        "{dx:?}"
    );
    assert!(dx[6].abs() < 1e-12 && dx[7].abs() < 1e-12);
}

/// `walker derive` says that its S, u and dE/dt are the joints' where spokes carry dampers
/// (it said "the model has no dampers" and dE/dt = 0 for a model with spoke damping alone).
#[test]
fn walker_derive_names_the_spoke_dampers_apart_from_the_joints() {
    let text = walker_tests::cli::walker(&["derive", "crossed_frames_telescopic"]).unwrap();
    assert!(
        text.contains("dE/dt (the joint dampers'; each loaded spoke's damper adds -c L'^2) = "),
        "{text}"
    );
    let rigid = walker_tests::cli::walker(&["derive", "compass_gait"]).unwrap();
    assert!(
        rigid.contains("S, u: none (the model has no joint dampers)\ndE/dt = 0\n"),
        "{rigid}"
    );
}

/// The derived spoke terms, for review: each spring's length, each loaded spoke's constraint,
/// its Jacobian and J' q' per phase, and the touchdown's constraint rows.
#[test]
fn crossed_frames_telescopic_printed_spokes() {
    let eq = walker_tests::equations("crossed_frames_telescopic");
    let mut s = String::new();
    for sp in &eq.springs {
        s.push_str(&format!(
            "spring {}: L = {}, L0 = {}, k = {}, c = {}\n",
            sp.name,
            sp.length.to_text(),
            sp.rest_length.to_text(),
            sp.stiffness.to_text(),
            sp.damping.to_text()
        ));
    }
    for ph in &eq.phases {
        s.push_str(&format!(
            "phase {}: P = {}\n",
            ph.name,
            ph.potential.to_text()
        ));
        for c in &ph.constraints {
            s.push_str(&format!(
                "  spoke {}: C = {}\n  dC/dq = [{}]\n  J' q' = {}\n",
                eq.springs[c.spoke().expect("a spoke row")].name,
                c.value.to_text(),
                c.jacobian
                    .iter()
                    .map(|e| e.to_text())
                    .collect::<Vec<_>>()
                    .join(", "),
                c.bias.to_text()
            ));
        }
    }
    let imp = eq.impact.as_ref().expect("the touchdown");
    s.push_str("touchdown constraint rows:\n");
    for (k, r) in imp.extended.constraint_rows.iter().enumerate() {
        let row: Vec<String> = (0..imp.extended.constraint_jacobian.cols)
            .map(|j| imp.extended.constraint_jacobian.get(k, j).to_text())
            .collect();
        s.push_str(&format!("  {r}: [{}]\n", row.join(", ")));
    }
    insta::assert_snapshot!(s);
}

/// One step (single support, touchdown, double support, rear lift-off) against the independent
/// SciPy implementation bench/reference/crossed_frames_telescopic.py (its own equations of the
/// constrained dynamics, DOP853 at 1e-12, its own event location and touchdown impact), whose
/// output for this start is bench/reference/crossed_frames_telescopic.json.
#[test]
fn a_step_matches_the_independent_reference() {
    let r = walker_tests::reference("crossed_frames_telescopic.json");
    let step = &r["steps"][0];
    let num = |v: &serde_json::Value| v.as_f64().expect("a number");
    let vec =
        |v: &serde_json::Value| -> Vec<f64> { v.as_array().unwrap().iter().map(num).collect() };
    let w = walker(0.2, 10000.0, 0.0);
    let x0 = start_from_rigid(&w);
    // The reference ran from this start (its --state).
    let sim = hybrid::simulate(&w, &x0, 1, &Options::default(), false);
    let rec = &sim.steps[0];
    let touchdown = rec.phases[0].end;
    assert!(
        (touchdown - num(&step["events"][0]["t_step_s"])).abs() < 1e-9,
        "touchdown {touchdown}"
    );
    assert!(
        (rec.step_period - num(&step["step_time_s"])).abs() < 1e-9,
        "lift-off {}",
        rec.step_period
    );
    assert!(
        (rec.eps - num(&step["impact"]["K_plus_over_K_minus"])).abs() < 1e-9,
        "K+/K- {}",
        rec.eps
    );
    for (i, (a, b)) in rec
        .pre
        .iter()
        .zip(vec(&step["impact"]["pre_impact_state"]))
        .enumerate()
    {
        assert!((a - b).abs() < 1e-8, "pre-impact component {i}: {a} vs {b}");
    }
    let (_, _, post) = first_step(&w, &x0);
    for (i, (a, b)) in post.iter().zip(vec(&step["end_state"])).enumerate() {
        assert!(
            (a - b).abs() < 1e-8,
            "state at the lift-off, component {i}: {a} vs {b}"
        );
    }
    // The tips' smallest normal forces: both are below 0 in double support (the front one
    // just after the touchdown, the rear one at its lift-off, where its spring is unloaded and
    // the no-slip force across the spoke has a normal part that pulls).
    let forces = walker_sim::analysis::spoke_forces(&w, &x0, 1, &Options::default()).unwrap();
    let double = &step["phases"][1];
    for (name, want) in [
        (
            "front",
            num(&double["front"]["min_normal_force_N"]["value"]),
        ),
        ("rear", num(&double["rear"]["min_normal_force_N"]["value"])),
    ] {
        let got = forces
            .iter()
            .find(|f| f.spoke == name)
            .unwrap()
            .min_normal
            .value;
        assert!(
            (got - want).abs() < 1e-6,
            "{name}: smallest normal force {got} N, reference {want} N"
        );
    }
}

/// With the ground only pushing (`Options::unilateral`) the loaded tips' normal forces are
/// watched: from the rigid gait's start the new front tip's force is below 0 just after the
/// touchdown (-0.123 N, as the reference finds), so the step ends there as `GroundPulls` at
/// that tip; without it the step goes on to the rear lift-off.
#[test]
fn a_pulling_tip_ends_the_step_when_the_ground_only_pushes() {
    let w = walker(0.2, 10000.0, 0.0);
    let x0 = start_from_rigid(&w);
    // Without it: the step ends at the rear lift-off.
    let (lift_off, _, _) = first_step(&w, &x0);
    let opts = Options {
        unilateral: true,
        ..Options::default()
    };
    match hybrid::step(&w, &x0, &opts) {
        StepOutcome::GroundPulls { contact, t } => {
            assert_eq!(w.contact_names()[contact], "frame1_tip0");
            // The touchdown ends single support; the pull is at once in double support.
            let sim = hybrid::simulate(&w, &x0, 1, &Options::default(), false);
            assert!((t - sim.steps[0].phases[0].end).abs() < 1e-12, "{t}");
            assert!(t < lift_off);
        }
        other => panic!("{other:?}"),
    }
}

/// With the Poincare section inside the step (just after the rear lift-off), the step goes on
/// past the heel strike; the strike's phase is the one it ended (single support), not the last
/// phase of the log, and the step record's energy before the strike is that phase's.
#[test]
fn the_strike_phase_is_the_one_the_heel_strike_ended() {
    let w = damped_walker(0.25, 1000.0);
    let c = walker_tests::telescopic::damped_cycle(0.25, 1000.0);
    let StepOutcome::Strike { pre, phases, .. } = hybrid::step(&w, &c.section, &Options::default())
    else {
        panic!("a step");
    };
    let single = w.phase_names().iter().position(|p| *p == "single").unwrap();
    assert_eq!(hybrid::strike_phase(&w, &phases), single);
    let names: Vec<usize> = phases.spans().map(|s| s.phase).collect();
    assert_ne!(
        *names.last().unwrap(),
        single,
        "the log goes on past the strike: {names:?}"
    );
    let double = w.phase_names().iter().position(|p| *p == "double").unwrap();
    let (e_single, e_double) = (
        hybrid::total_energy_in(&w, single, &pre),
        hybrid::total_energy_in(&w, double, &pre),
    );
    assert!(
        (e_single - e_double).abs() > 1.0,
        "the phases' energies differ at the strike: {e_single} J, {e_double} J"
    );
    let sim = hybrid::simulate(&w, &c.section, 1, &Options::default(), false);
    assert_eq!(sim.steps.len(), 1);
    assert_eq!(
        sim.steps[0].energy_before,
        hybrid::total_energy_in(&w, single, &pre)
    );
}

/// The two damped gaits of docs/reproduction.md's table that bear most on the paper's question
/// (the least unstable one, phi 0.25 and k 1000 N/m, and phi 0.2, k 10000 N/m, both with
/// critically damped spokes) against the SciPy implementation
/// bench/reference/crossed_frames_telescopic.py: its own Newton search on its own 5-D section
/// chart, its own central-difference multipliers (its output is
/// bench/reference/crossed_frames_telescopic_cycle_phi*.json, from `cycle --guess` at our fixed
/// point). The fixed point, period, phase durations, alpha, the multipliers, the largest
/// compression and the tips' smallest normal forces must agree.
#[test]
fn damped_gaits_match_the_independent_reference() {
    let num = |v: &serde_json::Value| v.as_f64().expect("a number");
    for (file, phi, k) in [
        (
            "crossed_frames_telescopic_cycle_phi0.25_k1000.json",
            0.25,
            1000.0,
        ),
        (
            "crossed_frames_telescopic_cycle_phi0.2_k10000.json",
            0.2,
            10000.0,
        ),
    ] {
        let r = walker_tests::reference(file);
        let w = damped_walker(phi, k);
        let params = [
            ("phi", w.phi),
            ("k", w.k),
            ("c", w.c),
            ("eta", w.eta),
            ("m", w.m),
            ("l", w.l),
            ("r", w.r),
            ("g", w.g),
        ];
        for (name, ours) in params {
            assert_eq!(
                num(&r["parameters"][name]),
                ours,
                "{file}: parameter {name}"
            );
        }
        let r = &r["cycle"];
        assert_eq!(r["exists"], true, "{file}");
        let ours = walker_tests::telescopic::damped_cycle(phi, k);
        let close = |what: &str, a: f64, b: f64, tol: f64| {
            assert!(
                (a - b).abs() <= tol,
                "{file}: {what}: ours {a}, reference {b}"
            );
        };
        // The fixed point: the reference's state is (q, q') without a2's rate; both orders are
        // x, z, theta1, theta2, a2, then the rates. (Measured: 2.2e-10 at most; the times and
        // alpha to 3e-11.)
        let fixed = r["fixed_point_state"].as_array().unwrap();
        assert_eq!(fixed.len(), 9, "{file}: the reference's state");
        for (i, b) in fixed.iter().enumerate() {
            close(
                &format!("section component {i}"),
                ours.section[i],
                num(b),
                1e-9,
            );
        }
        close(
            "step period [s]",
            ours.step_period,
            num(&r["step_period_s"]),
            2e-10,
        );
        close(
            "alpha [rad]",
            ours.descriptors[0],
            num(&r["step"]["impact"]["alpha_rad"]),
            2e-10,
        );
        let sim = hybrid::simulate(&w, &ours.section, 1, &Options::default(), false);
        let spans = &sim.steps[0].phases;
        close(
            "single support [s]",
            spans[0].duration(),
            num(&r["single_s"]),
            2e-10,
        );
        close(
            "double support [s]",
            spans[1].duration(),
            num(&r["double_s"]),
            2e-10,
        );
        // Multipliers: the reference's chart has 5 dimensions, our state 10 (the rest are the
        // section's and the constraints' zeros). Both are central differences (the reference's
        // Jacobians at steps 1e-6 and 1e-5 differ by 4.3e-8 at most). The ones above 1e-5 (four
        // at phi 0.25, three at phi 0.2) agree to 4.3e-8; the others are zeros of rounding on
        // both sides (below 3.3e-7).
        let theirs: Vec<(f64, f64)> = r["multipliers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| (num(&m["re"]), num(&m["im"])))
            .collect();
        assert_eq!(theirs.len(), 5, "{file}: the reference's multipliers");
        let big = |m: &[(f64, f64)]| m.iter().filter(|(re, im)| re.hypot(*im) > 1e-5).count();
        let n = big(&theirs);
        assert!(n >= 3, "{file}: {theirs:?}");
        assert_eq!(big(&ours.multipliers), n, "{file}: {:?}", ours.multipliers);
        for (i, (a, b)) in ours.multipliers.iter().zip(&theirs).take(n).enumerate() {
            let d = (a.0 - b.0).hypot(a.1 - b.1);
            assert!(
                d < 2e-7,
                "{file}: multiplier {i}: ours {a:?}, reference {b:?}"
            );
        }
        for (re, im) in ours
            .multipliers
            .iter()
            .chain(&theirs)
            .filter(|m| big(&[**m]) == 0)
        {
            assert!(
                re.hypot(*im) < 1e-6,
                "{file}: a zero multiplier ({re}, {im})"
            );
        }
        assert!(!ours.stable && r["stable"] == false, "{file}: unstable");
        // The front spring's largest compression and the tips' smallest normal forces. The
        // reference refines each extremum on its dense output; ours are sampled every 1e-4 s
        // (analysis::NORMAL_FORCE_SAMPLE), which misses an interior extremum by f'' 1e-8 / 8
        // (measured: 5e-8 m and 2.3e-5 N at phi 0.2). The rear tip's is at its lift-off, an
        // event both locate (measured: 4e-8 N).
        let phases = r["step"]["phases"].as_array().unwrap();
        let extreme = |leg: &str, what: &str, pick: fn(f64, f64) -> f64, start: f64| {
            phases
                .iter()
                .filter_map(|p| p.get(leg))
                .map(|l| num(&l[what]["value"]))
                .fold(start, pick)
        };
        let springs =
            walker_sim::analysis::spring_compressions(&w, &ours.section, 1, &Options::default())
                .unwrap();
        let front = springs.iter().find(|s| s.spring == "front").unwrap();
        close(
            "front spring's largest compression [m]",
            front.max_compression,
            extreme("front", "max_compression_m", f64::max, f64::NEG_INFINITY),
            2e-7,
        );
        let forces =
            walker_sim::analysis::spoke_forces(&w, &ours.section, 1, &Options::default()).unwrap();
        for (leg, tol) in [("front", 1e-4), ("rear", 1e-6)] {
            let got = forces
                .iter()
                .find(|f| f.spoke == leg)
                .unwrap()
                .min_normal
                .value;
            let want = extreme(leg, "min_normal_force_N", f64::min, f64::INFINITY);
            close(
                &format!("{leg} tip's smallest normal force [N]"),
                got,
                want,
                tol,
            );
        }
    }
}

/// The model at `phi`, `k` with critically damped spokes, as [`walker_tests::telescopic::damped_cycle`].
fn damped_walker(phi: f64, k: f64) -> walker_generated::crossed_frames_telescopic::Params {
    let m = walker_generated::crossed_frames_telescopic::Params::default().m;
    walker(phi, k, 2.0 * (2.0 * m * k).sqrt())
}

/// The running variant with damped spokes has a period-1 running gait on a steep slope (phi
/// 0.5, k 1000 N/m, damping ratio 1), found from the rigid gait's start at rest length as in
/// bench/study: single support, take-off, flight, touchdown. Its numbers are docs/
/// reproduction.md's (to the digits printed there): unstable, and the ground pulls on the front
/// tip at take-off, where the spring is unloaded and the damper pulls.
#[test]
fn a_damped_running_gait_on_a_steep_slope() {
    let mut w = run::Params::default();
    let m = w.m;
    for (n, v) in [
        ("phi", 0.5),
        ("k", 1000.0),
        ("c", 2.0 * (2.0 * m * 1000.0_f64).sqrt()),
    ] {
        w.set(n, v).unwrap();
    }
    let guess = walker_tests::floating(w.l, rigid_cycle(0.5).section.as_ref());
    let c = walker_sim::analysis::find_cycle(&w, &guess, &Default::default()).unwrap();
    let close = |what: &str, got: f64, want: f64, tol: f64| {
        assert!((got - want).abs() <= tol, "{what}: {got}, the docs {want}");
    };
    close("period [s]", c.step_period, 0.17371, 5e-6);
    close("alpha [rad]", c.descriptors[0], 0.38971, 5e-6);
    let largest = c.multipliers[0].0.hypot(c.multipliers[0].1);
    close("largest |multiplier|", largest, 1.1481, 5e-5);
    assert!(!c.stable);
    let sim = hybrid::simulate(&w, &c.section, 1, &Options::default(), false);
    let spans = &sim.steps[0].phases;
    let names: Vec<&str> = spans.iter().map(|s| w.phase_names()[s.phase]).collect();
    assert_eq!(names, ["single", "flight"]);
    close("single support [s]", spans[0].duration(), 0.13557, 5e-6);
    close("flight [s]", spans[1].duration(), 0.03814, 5e-6);
    let f = walker_sim::analysis::spoke_forces(&w, &c.section, 1, &Options::default()).unwrap();
    let front = f.iter().find(|s| s.spoke == "front").unwrap();
    close(
        "front tip's smallest normal force [N]",
        front.min_normal.value,
        -32.861,
        5e-4,
    );
    close("at take-off [s]", front.min_normal.t, spans[0].end, 1e-9);
}

/// The model's ground only pushes, as the issue's tips never pull: the least unstable damped
/// gait (phi 0.25, k 1000 N/m, damping ratio 1) does not exist with it, its rear tip would have
/// to pull at its lift-off; with the tips held (`--bilateral`) it does, and `walker cycle` says
/// how hard the ground pulls (the number docs/reproduction.md and the reference give).
#[test]
fn the_tips_never_pull_by_default_and_are_held_on_request() {
    use walker_tests::cli::{json, walker};
    let sets = [
        "--set",
        "c=89.44271909999159",
        "--set",
        "phi=0.25",
        "--set",
        "k=1000",
    ];
    let mut args = vec!["cycle", "crossed_frames_telescopic"];
    args.extend(sets);
    let e = walker(&args).unwrap_err().to_string();
    assert!(
        e.contains(
            "the ground would have to pull on contact `frame2_tip1` in step 0 at t = 0.2926"
        ),
        "{e}"
    );
    args.extend(["--bilateral", "--json"]);
    let v = json(&walker(&args).unwrap());
    assert_eq!(v["ground_contact"], "bilateral");
    let rear = v["spokes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "rear")
        .unwrap();
    let pull = rear["min_normal_force"]["value"].as_f64().unwrap();
    assert!(
        (pull + 45.343616).abs() < 1e-5,
        "rear tip's smallest normal force {pull} N"
    );
}
