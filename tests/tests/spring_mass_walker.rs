//! The bipedal spring-mass walker of Geyer, Seyfarth & Blickhan (2006), derived from
//! models/spring_mass_walker.toml: a point mass on two massless spring legs, a phase graph of
//! single support, touchdown without impulse (the relabel), double support with the rear foot as
//! a ground anchor, and the rear leg's lift-off.
//!
//! Checked against what is not the generator: the independent SciPy implementation in
//! bench/reference/spring_mass_walker.py (its own equations of motion, DOP853 at 1e-12, its own
//! event location, multipliers from the variational equations; its output
//! bench/reference/spring_mass_walker.json is read here), and the energy written by hand here.

use std::sync::OnceLock;

use serde_json::Value;
use walker_generated::spring_mass_walker as smw;
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::hybrid::{self, Options, Outcome, StepOutcome};
use walker_sim::model::Walker;
use walker_tests::{assert_close, state};

fn reference() -> &'static Value {
    static R: OnceLock<Value> = OnceLock::new();
    R.get_or_init(|| walker_tests::reference("spring_mass_walker.json"))
}

/// The reference's (only) fixed point.
fn fixed() -> &'static Value {
    &reference()["fixed_points"][0]
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn cycle() -> &'static CycleResult {
    static C: OnceLock<CycleResult> = OnceLock::new();
    C.get_or_init(|| {
        let w = smw::Params::default();
        let guess = state(w.guess().expect("the model file's guess"));
        analysis::find_cycle(&w, &guess, &CycleOptions::default()).expect("the walking gait")
    })
}

/// Total energy by hand [J]: kinetic, gravity from the ground, and each loaded leg's spring.
fn energy_by_hand(p: &smw::Params, x: &[f64], rear_loaded: bool) -> f64 {
    let (px, pz, xr, vx, vz) = (x[0], x[1], x[2], x[3], x[4]);
    let spring = |l: f64| 0.5 * p.k * (p.l0 - l).powi(2);
    let mut e = 0.5 * p.m * (vx * vx + vz * vz) + p.m * p.g * pz + spring(px.hypot(pz));
    if rear_loaded {
        e += spring((px - xr).hypot(pz));
    }
    e
}

#[test]
fn the_walk_matches_the_independent_reference() {
    let c = cycle();
    let r = fixed();
    // The section is mid-stance (x = 0) with the energy held at E = 816.192 J.
    assert!(
        c.section[0].abs() < 1e-12,
        "x on the section: {}",
        c.section[0]
    );
    assert_close(
        c.section[1],
        num(&r["apex_z0_m"]),
        1e-8,
        "apex height z0 [m]",
    );
    assert_close(
        c.section[3],
        num(&r["apex_vx0_m_per_s"]),
        1e-8,
        "apex speed [m/s]",
    );
    assert!(
        c.section[4].abs() < 1e-8,
        "apex vertical speed {}",
        c.section[4]
    );
    assert_close(
        c.step_period,
        num(&r["step_period_s"]),
        1e-8,
        "step period [s]",
    );
    assert_close(
        c.step_length,
        num(&r["step_length_m"]),
        1e-8,
        "step length [m]",
    );
    assert_close(
        c.speed,
        num(&r["mean_speed_m_per_s"]),
        1e-8,
        "mean speed [m/s]",
    );
    // Multipliers on the energy level: central differences here, variational equations there
    // (the reference's own second-order differences differ from those by up to 7e-7).
    let want = &r["multipliers_energy_level_2d"];
    let mut ours: Vec<(f64, f64)> = c
        .multipliers
        .iter()
        .copied()
        .filter(|m| m.0.hypot(m.1) > 1e-3)
        .collect();
    ours.sort_by(|a, b| a.1.total_cmp(&b.1));
    assert_eq!(
        ours.len(),
        2,
        "two nonzero multipliers on the energy level: {ours:?}"
    );
    for (o, w) in ours.iter().zip([&want[1], &want[0]]) {
        assert_close(o.0, num(&w["re"]), 1e-5, "multiplier (re)");
        assert_close(o.1, num(&w["im"]), 1e-5, "multiplier (im)");
    }
    let (er, ei) = c.energy_multiplier.expect("a conservative model");
    assert!((er - 1.0).hypot(ei) < 1e-5, "energy multiplier {er} {ei}");
    assert!(c.stable, "stable on the energy level (|lambda| = 0.9728)");
}

#[test]
fn phase_durations_match_the_reference() {
    let w = smw::Params::default();
    let c = cycle();
    let run = hybrid::simulate(&w, &c.section, 1, &Options::default(), false);
    let spans = &run.steps[0].phases;
    let names: Vec<&str> = spans.iter().map(|s| w.phase_names()[s.phase]).collect();
    assert_eq!(names, ["single_fall", "double", "single_rise"]);
    let r = fixed();
    let split = &r["single_support_split_s"];
    assert_close(
        spans[0].duration(),
        num(&split["midstance_to_touchdown"]),
        1e-8,
        "mid-stance to touchdown [s]",
    );
    assert_close(
        spans[1].duration(),
        num(&r["double_support_duration_s"]),
        1e-8,
        "double support [s]",
    );
    assert_close(
        spans[2].duration(),
        num(&split["liftoff_to_midstance"]),
        1e-8,
        "lift-off to mid-stance [s]",
    );
}

#[test]
fn energy_is_conserved_through_every_phase_switch() {
    let w = smw::Params::default();
    let c = cycle();
    let e0 = 816.192;
    let (mut worst, mut worst_hand, mut seen) = (0.0_f64, 0.0_f64, [false; 3]);
    let out =
        hybrid::step_observed_phases(&w, &c.section, &Options::default(), &mut |phase, _t, y| {
            let [k, v] = w.phase_energy(phase, y.as_ref());
            worst = worst.max((k + v - e0).abs());
            // The rear leg carries load only in double support (phase 0).
            worst_hand = worst_hand.max((energy_by_hand(&w, y.as_ref(), phase == 0) - e0).abs());
            seen[phase] = true;
        });
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    assert_eq!(seen, [true; 3], "every phase observed");
    assert!(
        worst / e0 < 1e-9,
        "largest relative energy error {:.3e}",
        worst / e0
    );
    assert!(worst_hand / e0 < 1e-9, "by hand: {:.3e}", worst_hand / e0);
}

#[test]
fn touchdown_relabels_and_the_rear_foot_stays_put() {
    let w = smw::Params::default();
    let c = cycle();
    let mut rear: Vec<f64> = Vec::new();
    let mut rates: Vec<f64> = Vec::new();
    // The last state of the first phase (single_fall, 2) and the first of double support (0):
    // the touchdown's pre- and post-relabel states.
    let (mut pre, mut post) = (None, None);
    let out =
        hybrid::step_observed_phases(&w, &c.section, &Options::default(), &mut |phase, _t, y| {
            if phase == 0 {
                post.get_or_insert(*y);
                rear.push(y[2]);
                rates.push(y[5]);
            } else if post.is_none() {
                pre = Some(*y);
            }
        });
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    let (pre, post) = (pre.expect("single support"), post.expect("double support"));
    // Touchdown: the swing foot at rest length and angle of attack; after the relabel the old
    // stance foot is the rear anchor, a step length behind, and the mass is where it was.
    let (a0, l0) = (w.a0, w.l0);
    assert_close(pre[1], l0 * a0.sin(), 1e-12, "touchdown height [m]");
    let step = pre[0] + l0 * a0.cos();
    assert_close(post[0], pre[0] - step, 1e-12, "x after the relabel [m]");
    assert_close(post[2], -step, 1e-12, "rear anchor [m]");
    assert_eq!(
        (post[3], post[4], post[5]),
        (pre[3], pre[4], 0.0),
        "velocities go through"
    );
    assert!(!rear.is_empty());
    assert!(
        rear.iter().all(|r| *r == rear[0]),
        "the rear foot moved in double support"
    );
    assert!(rates.iter().all(|r| *r == 0.0), "the anchor's rate is 0");
    // The reference's state at touchdown, in the stance foot's frame.
    let td = &fixed()["state_at_touchdown_frame_A"];
    for (i, k) in [0usize, 1, 3, 4].iter().enumerate() {
        assert_close(pre[*k], num(&td[i]), 1e-8, "state at touchdown");
    }
}

#[test]
fn a_stance_leg_that_would_pull_is_a_named_fall() {
    let w = smw::Params::default();
    // Fast enough at mid-stance that the stance leg reaches rest length before touchdown: the
    // walker would take off, and the model has no flight phase.
    let x0 = state(&[0.0, 0.99, 0.0, 3.0, 0.6, 0.0]);
    let run = hybrid::simulate(&w, &x0, 3, &Options::default(), false);
    match &run.outcome {
        Outcome::Fall { fall, step, .. } => {
            assert_eq!(fall, "stance_leg_slack");
            assert_eq!(*step, 0);
        }
        other => panic!("expected the stance leg's fall, got {other}"),
    }
    assert!(
        run.outcome.to_string().contains("would pull"),
        "{}",
        run.outcome
    );
}

#[test]
fn the_continuous_touchdown_equals_its_run_time_form() {
    let w = smw::Params::default();
    let c = cycle();
    let StepOutcome::Strike { pre, .. } = hybrid::step(&w, &c.section, &Options::default()) else {
        panic!("a step")
    };
    let (mut a, mut b) = ([0.0; 6], [0.0; 6]);
    w.impact(pre.as_ref(), &mut a);
    assert!(w.impact_numeric(pre.as_ref(), &mut b));
    assert_eq!(a, b);
    assert!(w.impact_is_continuous());
}

#[test]
fn a_simulation_reports_each_phase_s_energy() {
    let w = smw::Params::default();
    let c = cycle();
    let run = hybrid::simulate(&w, &c.section, 2, &Options::default(), true);
    assert!(run.outcome.is_walking(), "{}", run.outcome);
    let e0 = 816.192;
    // The recorded trajectory's energy counts only the springs of the phase each point is in
    // (the rear leg's stale anchor in single support carries no energy).
    let traj = run.trajectory.expect("recorded");
    let worst = traj
        .iter()
        .fold(0.0_f64, |m, (_, _, e)| m.max((e - e0).abs()));
    assert!(
        worst / e0 < 1e-9,
        "trajectory energy off by {:.3e} J",
        worst
    );
    // The touchdown is continuous on level ground: nothing lost, P from the same ground.
    for r in &run.steps {
        assert!(
            (r.energy_before - e0).abs() / e0 < 1e-9,
            "before {}",
            r.energy_before
        );
        assert!(
            (r.energy_after - e0).abs() / e0 < 1e-9,
            "after {}",
            r.energy_after
        );
        assert!(r.impact_loss.abs() < 1e-9, "loss {}", r.impact_loss);
    }
}

#[test]
fn the_largest_leg_compression_matches_the_reference() {
    let w = smw::Params::default();
    let c = cycle();
    let r = fixed();
    let all = analysis::spring_compressions(&w, &c.section, 1, &Options::default())
        .expect("a walking step");
    let names: Vec<&str> = all.iter().map(|k| k.spring).collect();
    assert_eq!(names, ["stance_leg", "rear_leg"]);
    // The front (stance) leg in double support carries the largest compression; sampled every
    // 1e-4 s here (missed by about k/m * 0.06 m * (1e-4 s)^2 / 8 = 1e-8 m), refined by the
    // reference.
    let front = &all[0];
    assert_close(
        front.max_compression,
        num(&r["max_leg_compression_m"]),
        1e-7,
        "largest compression [m]",
    );
    let at = &r["max_leg_compression_at"];
    assert_eq!(at["phase"], "double_support");
    assert_close(
        front.t,
        num(&at["time_from_midstance_s"]),
        1e-4,
        "its time from mid-stance [s]",
    );
    assert_eq!(front.rest_length, w.l0);
    // By symmetry the rear leg reaches the same compression, mirrored about the middle of
    // double support.
    assert_close(
        all[1].max_compression,
        front.max_compression,
        1e-7,
        "rear leg's largest compression",
    );
}

#[test]
fn simulate_plots_the_spring_lengths_while_they_act() {
    let dir = std::env::temp_dir().join(format!("smw_plot_{}", std::process::id()));
    let out = walker_tests::cli::walker(&[
        "simulate",
        "spring_mass_walker",
        "--steps",
        "2",
        "--plot",
        dir.to_str().expect("a UTF-8 path"),
    ])
    .expect("simulate --plot");
    assert!(out.contains("spring_mass_walker_simulation.png"), "{out}");
    let fig = std::fs::read_to_string(dir.join("spring_mass_walker_simulation.json"))
        .expect("figure JSON");
    let fig = walker_tests::cli::json(&fig);
    let text = fig.to_string();
    assert!(
        text.contains("spring lengths while they act"),
        "no spring panel"
    );
    // The rear leg is drawn only in double support: its points in single support are breaks.
    let w = smw::Params::default();
    let (tr, steps) = {
        let run = hybrid::simulate(&w, &cycle().section, 2, &Options::default(), true);
        (run.trajectory.expect("recorded"), run.steps)
    };
    let mut f = walker_cli::reproduce::history_figure(&w, "f", "f", &tr);
    walker_cli::reproduce::add_spring_lengths(&mut f, &w, &tr, &steps);
    let walker_sim::plot::Chart::Panels(panels) = &f.chart else {
        panic!("panels")
    };
    let panel = |title: &str| {
        panels
            .iter()
            .find(|p| p.title.contains(title))
            .unwrap_or_else(|| panic!("no panel {title:?}"))
    };
    let springs = panel("spring lengths while they act");
    let rear = springs
        .series
        .iter()
        .find(|s| s.label == "rear_leg")
        .expect("rear leg");
    let drawn = rear.y.iter().filter(|v| v.is_finite()).count();
    assert!(
        drawn > 0 && drawn < rear.y.len(),
        "{drawn} of {}",
        rear.y.len()
    );
    for (t, l) in rear.x.iter().zip(&rear.y) {
        if l.is_finite() {
            assert!(
                *l <= w.l0 + 1e-9,
                "a loaded rear leg longer than its rest length at t = {t}"
            );
        }
    }
    // The legs' normal forces: drawn exactly where the lengths are (while each leg acts), never
    // a pull, and the largest that of the most compressed leg (k (l0 - L) z / L grows as L
    // shrinks: at its shortest, L = 0.9395 m, about 845 N).
    assert!(
        text.contains("normal force through each leg"),
        "no leg panel"
    );
    let forces = panel("normal force through each leg");
    for (lengths, pushes) in springs.series.iter().zip(&forces.series) {
        assert_eq!(lengths.label, pushes.label);
        let finite = |v: &[f64]| v.iter().map(|x| x.is_finite()).collect::<Vec<_>>();
        assert_eq!(finite(&lengths.y), finite(&pushes.y), "{}", lengths.label);
        let drawn: Vec<f64> = pushes.y.iter().copied().filter(|f| f.is_finite()).collect();
        assert!(!drawn.is_empty(), "{}", lengths.label);
        assert!(
            drawn.iter().all(|f| *f >= -1e-9),
            "{}: a pull",
            lengths.label
        );
        let peak = drawn.iter().fold(0.0_f64, |m, f| m.max(*f));
        assert!(
            (800.0..900.0).contains(&peak),
            "{}: peak {peak} N",
            lengths.label
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The ground's smallest total normal force over the step (no foot is pinned at the origin, so
/// `min_normal_force` is the whole walker's momentum balance): the reference's 402.8809 N at
/// mid-stance, where the single stance leg carries the mass alone (its smallest leg force).
#[test]
fn the_smallest_ground_force_matches_the_reference() {
    let c = cycle();
    let w = smw::Params::default();
    let f = analysis::min_normal_force(&w, &c.section, 1, &Options::default()).expect("a force");
    assert_eq!(f.contact, analysis::TOTAL);
    let want = num(&fixed()["min_total_vertical_ground_force_N"]);
    assert!(
        (f.value - want).abs() < 1e-6 * want,
        "{} N against the reference's {want} N",
        f.value
    );
    // At mid-stance: the section.
    assert!(f.t.abs() < 1e-9, "at {} s", f.t);
}

#[test]
fn each_legs_ground_force_is_its_springs_push_and_they_sum_to_the_total() {
    let w = smw::Params::default();
    let c = cycle();
    let names = w.spring_names();
    assert_eq!(names, ["stance_leg", "rear_leg"]);
    let (mut worst_hand, mut worst_total, mut samples) = (0.0_f64, 0.0_f64, [0usize; 3]);
    let out =
        hybrid::step_observed_phases(&w, &c.section, &Options::default(), &mut |phase, _t, y| {
            let mut f = [[f64::NAN; 2]; 2];
            w.leg_forces(phase, y.as_ref(), &mut f);
            // By hand: a leg from the foot (a, 0) to the mass at (x, z) pushes k (l0 - L) along
            // itself, L = |(x - a, z)|; the rear leg acts in double support (phase 0) only.
            let (x, z, xr) = (y[0], y[1], y[2]);
            let push = |a: f64| {
                let l = (x - a).hypot(z);
                let s = w.k * (w.l0 - l) / l;
                [s * (x - a), s * z]
            };
            let by_hand = [Some(push(0.0)), (phase == 0).then(|| push(xr))];
            let mut sum = [0.0, 0.0];
            for (k, want) in by_hand.iter().enumerate() {
                match want {
                    Some(want) => {
                        for i in 0..2 {
                            worst_hand = worst_hand.max((f[k][i] - want[i]).abs());
                            sum[i] += f[k][i];
                        }
                    }
                    None => assert!(f[k].iter().all(|v| v.is_nan()), "{phase}: {f:?}"),
                }
            }
            // Newton for the whole walker: the ground's total force m (a - g).
            let total = w.stance_reaction_in(phase, y.as_ref());
            for i in 0..2 {
                worst_total = worst_total.max((sum[i] - total[i]).abs());
            }
            samples[phase] += 1;
        });
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    assert!(samples.iter().all(|&n| n > 3), "{samples:?}");
    assert!(
        worst_hand < 1e-9,
        "against the hand-written push: {worst_hand:.3e} N"
    );
    assert!(
        worst_total < 1e-8,
        "against the momentum balance: {worst_total:.3e} N"
    );
}

#[test]
fn walker_cycle_reports_each_legs_force_and_friction_ratio() {
    let w = smw::Params::default();
    let out = walker_tests::cli::walker(&["cycle", "spring_mass_walker", "--json"]);
    let v = walker_tests::cli::json(&out.expect("walker cycle"));
    let legs = v["legs"].as_array().expect("legs");
    assert_eq!(legs.len(), 2);
    for leg in legs {
        // A leg touches down and lifts off at rest length: no force there, and never a pull.
        let n = num(&leg["min_normal_force"]["value"]);
        assert!((0.0..1e-6).contains(&n), "{leg}");
        // Its steepest incline is at touchdown and lift-off, the angle of attack a0 from the
        // ground: |F_x / F_z| = cot(a0) there. The largest ratio is sampled just inside the
        // phase (the ratio is 0/0 at rest length), within 0.1 % of it.
        let r = num(&leg["max_friction_ratio"]["value"]);
        let cot = 1.0 / w.a0.tan();
        assert!((r / cot - 1.0).abs() < 1e-3, "{r} against cot(a0) = {cot}");
    }
}

/// The derived spring-leg terms, for review: each leg's length, potential and the ground's force
/// through it, and each phase's potential.
#[test]
fn spring_mass_walker_printed_legs() {
    let eq = walker_tests::equations("spring_mass_walker");
    let mut s = String::new();
    for sp in &eq.springs {
        let [fx, fz] = sp.leg_force.as_ref().expect("a leg");
        s.push_str(&format!(
            "leg {}: L = {}, L0 = {}, k = {}\n  V = {}\n  F_x = {}\n  F_z = {}\n",
            sp.name,
            sp.length.to_text(),
            sp.rest_length.to_text(),
            sp.stiffness.to_text(),
            sp.potential.to_text(),
            fx.to_text(),
            fz.to_text()
        ));
    }
    for ph in &eq.phases {
        s.push_str(&format!(
            "phase {} (springs {}): P = {}\n",
            ph.name,
            ph.springs.join(", "),
            ph.potential.to_text()
        ));
    }
    insta::assert_snapshot!(s);
}

#[test]
fn walker_derive_prints_the_legs_forces_in_every_format() {
    let run = |format: &str| {
        walker_tests::cli::walker(&["derive", "spring_mass_walker", "--format", format])
            .unwrap_or_else(|e| panic!("{format}: {e}"))
    };
    let text = run("text");
    assert!(text.contains("spring legs:"), "{text}");
    assert!(text.contains("  stance_leg: F_x = ") && text.contains("  rear_leg: F_x = "));
    let json = walker_tests::cli::json(&run("json"));
    let legs = json["legs"].as_array().expect("legs");
    let names: Vec<&str> = legs.iter().map(|l| l["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["stance_leg", "rear_leg"]);
    assert!(legs
        .iter()
        .all(|l| l["force"].as_array().is_some_and(|f| f.len() == 2)));
    let latex = run("latex");
    assert!(latex.contains(r"F_{z,\mathrm{rear\_leg}} = "), "{latex}");
    let rust = run("rust");
    assert!(rust.contains("pub fn leg_forces("), "generated leg_forces");
}
