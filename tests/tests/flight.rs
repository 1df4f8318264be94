//! The crossed-frames walker on a ground that only pushes (models/crossed_frames_flight.toml): a
//! floating hub, the stance tip pinned by two constraint rows, its lift-off into flight when the
//! normal force falls through 0, and the heel strike from stance or from flight.
//!
//! Checked against what is not this model's constrained solve: the rigid tree of
//! models/crossed_frames.toml (its motion, its momentum-balance stance reaction and its own
//! `ground_pulls` event), free fall (the hub's parabola and the frames' conserved angular
//! momentum in flight), and a touchdown time found here by bisection on the closed-form flight.

use std::f64::consts::FRAC_PI_4;
use walker_generated::crossed_frames as rigid;
use walker_generated::crossed_frames_flight as flight;
use walker_sim::analysis::{self, CycleOptions};
use walker_sim::hybrid::{self, Options, Outcome, StepOutcome};
use walker_sim::model::{State, Walker};
use walker_tests::{assert_close, floating, state};

fn pair(phi: f64) -> (flight::Params, rigid::Params) {
    let (mut f, mut r) = (flight::Params::default(), rigid::Params::default());
    f.set("phi", phi).unwrap();
    r.set("phi", phi).unwrap();
    (f, r)
}

fn rigid_cycle(r: &rigid::Params) -> analysis::CycleResult {
    let g = state(r.guess().unwrap());
    analysis::find_cycle(r, &g, &CycleOptions::default()).expect("the rigid gait")
}

/// Where the ground pushes throughout (phi 0.2 and 0.25), the pinned walker's gait is the rigid
/// walker's: the same section, step period and multipliers, and no flight.
#[test]
fn walks_as_the_rigid_walker_where_the_ground_pushes() {
    for phi in [0.2, 0.25] {
        let (f, r) = pair(phi);
        let c = rigid_cycle(&r);
        let start = floating(f.l, c.section.as_ref());
        let cf = analysis::find_cycle(&f, &start, &CycleOptions::default()).unwrap();
        let expected = floating(f.l, c.section.as_ref());
        for i in 0..8 {
            assert_close(cf.section[i], expected[i], 1e-8, "section");
        }
        assert_close(cf.step_period, c.step_period, 1e-9, "step period");
        // The rigid walker's four multipliers are the floating one's largest four (the hub's
        // directions off the constraint are projected away: multipliers 0).
        let mag = |m: &(f64, f64)| m.0.hypot(m.1);
        let mut a: Vec<f64> = c.multipliers.iter().map(mag).collect();
        let mut b: Vec<f64> = cf.multipliers.iter().map(mag).collect();
        a.sort_by(|x, y| y.total_cmp(x));
        b.sort_by(|x, y| y.total_cmp(x));
        for k in 0..4 {
            assert_close(b[k], a[k], 1e-6, "multiplier");
        }
        assert!(b[4..].iter().all(|m| *m < 1e-6), "{b:?}");
        match hybrid::step(&f, &cf.section, &Options::for_walker(&f)) {
            StepOutcome::Strike { phases, .. } => assert_eq!(phases.len(), 1, "no flight"),
            other => panic!("{other:?}"),
        }
    }
}

/// Along a stance step the pinned tip's force from the constrained solve is the rigid tree's
/// stance reaction (the balance of linear momentum over its own accelerations), x and z.
#[test]
fn pinned_force_is_the_rigid_stance_reaction() {
    let (f, r) = pair(0.25);
    let c = rigid_cycle(&r);
    let mut worst: f64 = 0.0;
    let mut samples = 0;
    let out = hybrid::step_observed(&r, &c.section, &Options::default(), &mut |_, y| {
        let reaction = r.stance_reaction(y.as_ref());
        let mut pin = [[0.0; 2]; 8];
        f.pin_forces(0, floating(f.l, y.as_ref()).as_ref(), &mut pin);
        for k in 0..2 {
            worst = worst.max((pin[0][k] - reaction[k]).abs());
        }
        samples += 1;
    });
    assert!(matches!(out, StepOutcome::Strike { .. }), "{out:?}");
    assert!(samples > 10);
    assert!(worst < 1e-9, "largest difference {worst} N");
    // The floating walker's own momentum balance over its constrained accelerations agrees.
    let x = floating(f.l, c.section.as_ref());
    let (mut pin, total) = ([[0.0; 2]; 8], f.stance_reaction_in(0, x.as_ref()));
    f.pin_forces(0, x.as_ref(), &mut pin);
    assert_close(pin[0][1], total[1], 1e-9, "normal force");
    // Only the stance tip is pinned, only in stance.
    assert!(f.pinned(0, 0) && !f.pinned(1, 0) && (1..8).all(|c| !f.pinned(0, c)));
}

/// At phi 0.3 the rigid gait needs the ground to pull near its heel strike. The pinned tip's
/// normal force falls through 0 where the rigid walker's own `ground_pulls` event is, with the
/// rigid reaction's tangential force; released, the tip would move into the ground, so the step
/// ends as `lift_off_slips`.
#[test]
fn lift_off_at_phi_0_3_would_slip() {
    let (f, r) = pair(0.3);
    let c = rigid_cycle(&r);
    let unilateral = Options {
        unilateral: true,
        ..Options::default()
    };
    let StepOutcome::GroundPulls { t: t_rigid, .. } = hybrid::step(&r, &c.section, &unilateral)
    else {
        panic!("the rigid walker's ground pulls at phi 0.3");
    };
    let x0 = floating(f.l, c.section.as_ref());
    let StepOutcome::LiftOffSlips {
        contact,
        t,
        tangential,
    } = hybrid::step(&f, &x0, &Options::for_walker(&f))
    else {
        panic!("the lift-off slips");
    };
    assert_eq!(f.contact_names()[contact], "frame1_tip0");
    assert_close(t, t_rigid, 1e-9, "lift-off time");
    // The rigid reaction there: the last stance point (the lift-off state) in the rigid
    // coordinates.
    let mut last = None;
    hybrid::step_observed_phases(&f, &x0, &Options::for_walker(&f), &mut |p, s, y| {
        if p == 0 {
            last = Some((s, *y));
        }
    });
    let (s, y) = last.unwrap();
    assert_close(s, t, 1e-12, "the last stance point is the lift-off");
    let reaction = r.stance_reaction(&[y[2], y[3], y[6], y[7]]);
    assert_close(tangential, reaction[0], 1e-9, "tangential force");
    assert!(reaction[1].abs() < 1e-8, "normal force {} N", reaction[1]);
    assert!(tangential.abs() > 0.1, "{tangential} N");
    let out = hybrid::Outcome::of_step(
        &f,
        0,
        &StepOutcome::LiftOffSlips {
            contact,
            t,
            tangential,
        },
    )
    .unwrap();
    assert_eq!(out.kind(), "lift_off_slips");
    assert!(matches!(out, Outcome::LiftOffSlips { .. }));
}

/// A fast start at phi 0.3 lifts off in the first half of its stance (where the tip's flight
/// acceleration points up) and flies: the hub on a parabola, the frames' total angular momentum
/// kept (the hip damper is internal), the released tip above the ground, then a heel strike from
/// flight with a pushing impulse and the new tip at rest.
#[test]
fn a_fast_start_lifts_off_and_flies() {
    let (f, _) = pair(0.3);
    let x0 = floating(f.l, &[-0.37, -1.2, 3.0, 3.9]);
    let mut flight_points: Vec<(f64, State)> = Vec::new();
    let out = hybrid::step_observed_phases(&f, &x0, &Options::for_walker(&f), &mut |p, t, y| {
        if p == 1 {
            flight_points.push((t, *y));
        }
    });
    let StepOutcome::Strike {
        t,
        pre,
        post,
        phases,
        ..
    } = out
    else {
        panic!("{out:?}");
    };
    let spans: Vec<_> = phases.spans().collect();
    assert_eq!(spans.len(), 2);
    let lift = spans[0].end;
    assert!(lift > 0.05 && lift < t, "lift-off at {lift} s");
    // At the lift-off the stance spoke still leans back (theta1 < 0).
    let (t0, y0) = flight_points[0];
    assert_close(t0, lift, 1e-12, "flight starts at the lift-off");
    assert!(y0[2] < 0.0);
    let (gx, gz) = (f.g * f.phi.sin(), -f.g * f.phi.cos());
    let spin = |y: &State| y[6] + y[7];
    let mut tip = [[0.0; 2]; 8];
    for (s, y) in &flight_points {
        let dt = s - t0;
        assert_close(y[4], y0[4] + gx * dt, 1e-9, "hub x velocity");
        assert_close(y[5], y0[5] + gz * dt, 1e-9, "hub z velocity");
        assert_close(y[0], y0[0] + y0[4] * dt + gx * dt * dt / 2.0, 1e-9, "hub x");
        assert_close(y[1], y0[1] + y0[5] * dt + gz * dt * dt / 2.0, 1e-9, "hub z");
        assert_close(spin(y), spin(&y0), 1e-9, "angular momentum / I");
        f.contact_positions(y.as_ref(), &mut tip);
        assert!(tip[0][1] >= -1e-12, "released tip at {} m", tip[0][1]);
    }
    // The heel strike from flight: a pushing impulse, the new stance tip at rest after it.
    assert_eq!(spans[1].phase, 1);
    assert!(f.ground_impulse(pre.as_ref())[1] > 0.0);
    let (t1, w1) = (post[2], post[6]);
    assert_close(post[4] - f.l * w1 * t1.cos(), 0.0, 1e-9, "tip x velocity");
    assert_close(post[5] + f.l * w1 * t1.sin(), 0.0, 1e-9, "tip z velocity");
}

/// A running gait: at phi 0.3 a fast start settles, by Newton, on a period-1 cycle without
/// stance (the tip lifts off as it lands) in which the two frames turn together a quarter of a
/// right angle apart: an eight-spoke wheel bounding from spoke to spoke. Its flight time is the
/// root, found here by bisection, of the next tip's height along the closed-form flight.
#[test]
fn the_bounding_gait_is_all_flight() {
    let (f, _) = pair(0.3);
    let x0 = floating(f.l, &[-0.37, -1.2, 3.5, 4.55]);
    let c = analysis::find_cycle(&f, &x0, &CycleOptions::default()).unwrap();
    let s = c.section;
    assert_close(
        s[2] - s[3],
        FRAC_PI_4,
        1e-9,
        "frames a quarter right angle apart",
    );
    assert_close(s[6], s[7], 1e-9, "frames turning together");
    assert_close(s[2], -f.phi, 1e-9, "the touching spoke upright");
    let StepOutcome::Strike { phases, .. } = hybrid::step(&f, &s, &Options::for_walker(&f)) else {
        panic!();
    };
    let spans: Vec<_> = phases.spans().collect();
    assert_eq!(spans.len(), 2);
    assert_eq!(spans[0].duration(), 0.0, "no stance");
    // Flight: hub (x, z) + v t + g t^2/2, frame 2 at theta2 + w t; frame 2's swing tip is at
    // height z_hub - l cos(theta2). It starts on its way down from above the ground.
    let (gx, gz) = (f.g * f.phi.sin(), -f.g * f.phi.cos());
    let height = |t: f64| {
        let z = s[1] + s[5] * t + gz * t * t / 2.0;
        z - f.l * (s[3] + s[7] * t).cos()
    };
    let (mut lo, mut hi) = (0.01, c.step_period * 1.5);
    assert!(height(lo) > 0.0 && height(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if height(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert_close(c.step_period, lo, 1e-10, "flight time");
    // Step length: the hub's travel plus the change of its offset from the tips.
    let x = s[0] + s[4] * lo + gx * lo * lo / 2.0;
    let strike_x = x - f.l * (s[3] + s[7] * lo).sin();
    assert_close(c.step_length, strike_x, 1e-9, "step length");
}

/// The derived equations, for review: the floating tree, the stance phase's two pinned rows
/// (C, dC/dq, J' q'), the lift-off transition and the heel strike from stance or flight.
#[test]
fn crossed_frames_flight_printed_derivation() {
    let eq = walker_tests::equations("crossed_frames_flight");
    insta::assert_snapshot!(walker_cli::cli::derive_cmd::to_text(&eq));
}

/// `walker cycle --json` reports the pinned tip's smallest normal force (as the rigid walker's
/// stance reaction gives it) and the phases; `walker simulate` lists the lift-off into flight.
#[test]
fn cli_reports_the_pinned_force_and_the_flight() {
    let out = walker_tests::cli::walker(&["cycle", "crossed_frames_flight", "--json"]).unwrap();
    let v = walker_tests::cli::json(&out);
    let rigid =
        walker_tests::cli::walker(&["cycle", "crossed_frames", "--set", "phi=0.2", "--json"])
            .unwrap();
    let r = walker_tests::cli::json(&rigid);
    let (a, b) = (&v["min_normal_force"], &r["min_normal_force"]);
    assert_eq!(a["contact"], "frame1_tip0");
    assert_close(
        a["value"].as_f64().unwrap(),
        b["value"].as_f64().unwrap(),
        1e-8,
        "smallest normal force",
    );
    assert_eq!(v["ground_contact"], "unilateral");
    // The friction ratio the pinned tip needs, largest just after the heel strike: the rigid
    // walker's reaction there.
    let pin = &v["pins"][0];
    assert_eq!(pin["name"], "frame1_tip0");
    assert_eq!(pin["max_friction_ratio"]["t"].as_f64(), Some(0.0));
    let (_, r) = pair(0.2);
    let c = rigid_cycle(&r);
    let reaction = r.stance_reaction(c.section.as_ref());
    assert_close(
        pin["max_friction_ratio"]["value"].as_f64().unwrap(),
        (reaction[0] / reaction[1]).abs(),
        1e-7,
        "friction ratio",
    );
    assert_close(
        pin["min_normal_force"]["value"].as_f64().unwrap(),
        a["value"].as_f64().unwrap(),
        1e-12,
        "the pin's smallest normal force is min_normal_force",
    );
    assert_eq!(v["phases"][0]["name"], "stance");
    let sim = walker_tests::cli::walker(&[
        "simulate",
        "crossed_frames_flight",
        "--set",
        "phi=0.3",
        "--steps",
        "1",
        "--init",
        "x=-0.36162,z=0.93233,theta1=-0.37,theta2=-1.2,x_dot=2.79699,z_dot=1.08486,theta1_dot=3,theta2_dot=3.9",
    ])
    .unwrap();
    assert!(sim.contains("stance 0.000000-0.1"), "{sim}");
    assert!(sim.contains("flight 0.1"), "{sim}");
    let slips = walker_tests::cli::walker(&[
        "simulate",
        "crossed_frames_flight",
        "--set",
        "phi=0.3",
        "--json",
        "--init",
        "x=-0.35817,z=0.93366,theta1=-0.36632,theta2=-1.20263,x_dot=2.13035,z_dot=0.81725,theta1_dot=2.28178,theta2_dot=3.03779",
    ])
    .unwrap();
    let o = &walker_tests::cli::json(&slips)["outcome"];
    assert_eq!(o["kind"], "lift_off_slips", "{o}");
    assert!(o["tangential_force"].as_f64().unwrap() < 0.0);
}

/// Invariants on random states: in stance (on the pin's manifold) and in flight the energy's
/// rate along the flow is the hip damper's power, -eta (theta1' - theta2')^2 (the pin's force
/// does no work); through the heel strike the new stance tip comes to rest and the angular
/// momentum about it is kept (the impulse acts there; the hip's is internal).
#[test]
fn invariants_on_random_states() {
    let mut rng = walker_tests::Rng::new(8);
    let f = flight::Params::default();
    let l = f.l;
    for _ in 0..200 {
        let s = [
            rng.range(-0.6, 0.6),
            rng.range(-1.6, 0.2),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        ];
        let free = state(&[
            rng.range(-1.0, 1.0),
            rng.range(0.2, 1.5),
            s[0],
            s[1],
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            s[2],
            s[3],
        ]);
        for (phase, x) in [(0, floating(l, &s)), (1, free)] {
            let mut dx = [0.0; 8];
            f.phase_flow(phase, x.as_ref(), &mut dx);
            let h = 1e-6;
            let e = |k: f64| {
                let y: Vec<f64> = (0..8).map(|i| x[i] + k * h * dx[i]).collect();
                let [kin, pot] = f.phase_energy(phase, &y);
                kin + pot
            };
            let rate = (e(1.0) - e(-1.0)) / (2.0 * h);
            let power = -f.eta * (s[2] - s[3]).powi(2);
            assert_close(rate, power, 1e-6 * (1.0 + power.abs()), "energy rate");
        }
        // The heel strike from a flight state: frame 2's swing tip is p.
        let pre = free;
        let mut post = [0.0; 8];
        f.impact(pre.as_ref(), &mut post);
        let p = [pre[0] - l * pre[3].sin(), pre[1] - l * pre[3].cos()];
        // Angular momentum about a point o: the hub (mass 2m) and each frame's spin, the angles
        // turning clockwise in the (x, z) plane.
        let momentum = |y: &[f64], o: [f64; 2]| {
            let (rx, rz) = (y[0] - o[0], y[1] - o[1]);
            2.0 * f.m * (rx * y[5] - rz * y[4]) - f.I() * (y[6] + y[7])
        };
        assert_close(
            // The relabel shifts x by the strike's x, not z (it is at z = 0 at a real strike).
            momentum(&post, [0.0, p[1]]),
            momentum(pre.as_ref(), p),
            1e-9,
            "angular momentum about the new tip",
        );
        let (t1, w1) = (post[2], post[6]);
        assert_close(post[4] - l * w1 * t1.cos(), 0.0, 1e-9, "new tip x velocity");
        assert_close(post[5] + l * w1 * t1.sin(), 0.0, 1e-9, "new tip z velocity");
    }
}

/// A start whose pinned tip is far from the origin is refused by the command line (the
/// simulator would move it onto the pin); the heel strike's relabel puts the pinned contact at
/// the origin (else `relabel_mismatch`).
#[test]
fn a_start_off_its_pin_is_refused() {
    let e = walker_tests::cli::walker(&["simulate", "crossed_frames_flight", "--init", "z=1.5"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("pins it at the origin"), "{e}");
    let f = flight::Params::default();
    let StepOutcome::Strike { post, .. } =
        hybrid::step(&f, &state(f.guess().unwrap()), &Options::for_walker(&f))
    else {
        panic!("a step");
    };
    let mut c = [[0.0; 2]; 8];
    f.contact_positions(post.as_ref(), &mut c);
    assert!(c[0][0].hypot(c[0][1]) < 1e-12, "{:?}", c[0]);
}

/// The flight walker with its stance pin named on another contact (frame1_tip1) than the one the
/// relabel puts at the origin: everything else delegated. The heel strike then leaves the first
/// phase's pinned contact off the origin, and the step ends as `relabel_mismatch` rather than
/// dragging the walker onto it at the next start.
#[derive(Clone)]
struct PinsAnother(flight::Params);

impl Walker for PinsAnother {
    fn name(&self) -> &'static str {
        "pins_another"
    }
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn model_hash(&self) -> u64 {
        0
    }
    fn ignore_scuffing(&self) -> bool {
        self.0.ignore_scuffing()
    }
    fn parameters(&self) -> &'static [walker_sim::model::ParamInfo] {
        self.0.parameters()
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.0.state_names()
    }
    fn contact_names(&self) -> &'static [&'static str] {
        self.0.contact_names()
    }
    fn descriptor_names(&self) -> &'static [&'static str] {
        self.0.descriptor_names()
    }
    fn strike(&self) -> usize {
        self.0.strike()
    }
    fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name)
    }
    fn set(&mut self, name: &str, value: f64) -> Result<(), walker_sim::model::SetError> {
        self.0.set(name, value)
    }
    fn boxed(&self) -> Box<dyn Walker> {
        Box::new(self.clone())
    }
    fn flow(&self, x: &[f64], dx: &mut [f64]) {
        self.0.flow(x, dx)
    }
    fn energy(&self, x: &[f64]) -> [f64; 2] {
        self.0.energy(x)
    }
    fn contact_positions(&self, x: &[f64], out: &mut [[f64; 2]]) {
        self.0.contact_positions(x, out)
    }
    fn descriptors(&self, x: &[f64], out: &mut [f64]) {
        self.0.descriptors(x, out)
    }
    fn impact(&self, x: &[f64], out: &mut [f64]) {
        self.0.impact(x, out)
    }
    fn impact_numeric(&self, x: &[f64], out: &mut [f64]) -> bool {
        self.0.impact_numeric(x, out)
    }
    fn ground_impulse(&self, x: &[f64]) -> [f64; 2] {
        self.0.ground_impulse(x)
    }
    fn guess(&self) -> Option<&'static [f64]> {
        self.0.guess()
    }
    fn posture(&self, d: &[f64], out: &mut [f64]) {
        self.0.posture(d, out)
    }
    fn energy_loss(&self, d: &[f64], nu: f64) -> Option<f64> {
        self.0.energy_loss(d, nu)
    }
    fn stance_angle(&self) -> Option<(&'static [f64], f64)> {
        self.0.stance_angle()
    }
    fn phase_names(&self) -> &'static [&'static str] {
        self.0.phase_names()
    }
    fn transitions(&self) -> &'static [walker_sim::model::TransitionInfo] {
        self.0.transitions()
    }
    fn strikes_in(&self, phase: usize) -> bool {
        self.0.strikes_in(phase)
    }
    fn pins_contacts(&self) -> bool {
        true
    }
    fn pinned(&self, phase: usize, contact: usize) -> bool {
        phase == 0 && contact == 1
    }
    fn phase_flow_heights(
        &self,
        p: usize,
        x: &[f64],
        dx: &mut [f64],
        z: &mut [f64],
        zd: &mut [f64],
    ) {
        self.0.phase_flow_heights(p, x, dx, z, zd)
    }
    fn phase_flow(&self, phase: usize, x: &[f64], dx: &mut [f64]) {
        self.0.phase_flow(phase, x, dx)
    }
    fn phase_project(&self, phase: usize, x: &mut [f64]) {
        self.0.phase_project(phase, x)
    }
    fn transition_guard(&self, k: usize, x: &[f64]) -> [f64; 2] {
        self.0.transition_guard(k, x)
    }
    fn watches(&self, phase: usize, contact: usize) -> bool {
        self.0.watches(phase, contact)
    }
    fn phase_energy(&self, phase: usize, x: &[f64]) -> [f64; 2] {
        self.0.phase_energy(phase, x)
    }
}

#[test]
fn a_relabel_that_misses_the_pinned_contact_is_a_mismatch() {
    let w = PinsAnother(flight::Params::default());
    let x0 = state(w.guess().unwrap());
    match hybrid::step(&w, &x0, &Options::for_walker(&w)) {
        StepOutcome::RelabelMismatch { distance, .. } => assert!(distance > 0.1, "{distance}"),
        other => panic!("{other:?}"),
    }
    // The model itself pins the contact the relabel puts at the origin.
    assert!(matches!(
        hybrid::step(&w.0, &x0, &Options::for_walker(&w.0)),
        StepOutcome::Strike { .. }
    ));
}
