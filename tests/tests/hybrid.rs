//! Hybrid simulation and limit cycles, checked against closed forms and against themselves.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8};
use walker_generated::crossed_frames as cf;
use walker_sim::analysis::{self, CycleError, CycleOptions};
use walker_sim::hybrid::{self, Options, Outcome};
use walker_sim::model::{ParamInfo, SetError, State, Walker};
use walker_tests::state;

/// A rimless wheel with eight spokes and all its mass m at the hub, written by hand: its
/// parameters are the model value.
///
/// It tests the engine alone; `models/rimless_wheel.toml` is the same wheel derived from a file.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rimless {
    m: f64,
    l: f64,
    g: f64,
    phi: f64,
    /// The relabel's turn [rad]: pi/4 for eight spokes (another value relabels wrongly).
    turn: f64,
}

impl Default for Rimless {
    fn default() -> Self {
        Self {
            m: 1.0,
            l: 1.0,
            g: 9.81,
            phi: 0.1,
            turn: FRAC_PI_4,
        }
    }
}

const RW_ALPHA: f64 = FRAC_PI_8;

impl Rimless {
    fn post(&self, x: &[f64]) -> [f64; 2] {
        [x[0] - self.turn, (2.0 * RW_ALPHA).cos() * x[1]]
    }
}

impl Walker for Rimless {
    fn name(&self) -> &'static str {
        "rimless_wheel"
    }
    fn dof(&self) -> usize {
        1
    }
    fn ignore_scuffing(&self) -> bool {
        false
    }
    fn model_hash(&self) -> u64 {
        0
    }
    fn energy_loss(&self, _d: &[f64], _nu: f64) -> Option<f64> {
        None
    }
    fn posture(&self, d: &[f64], out: &mut [f64]) {
        out[0] = d[0];
    }
    fn parameters(&self) -> &'static [ParamInfo] {
        &[]
    }
    fn state_names(&self) -> &'static [&'static str] {
        &["theta", "theta_dot"]
    }
    fn contact_names(&self) -> &'static [&'static str] {
        &[
            "tip0", "tip1", "tip2", "tip3", "tip4", "tip5", "tip6", "tip7",
        ]
    }
    fn descriptor_names(&self) -> &'static [&'static str] {
        &["alpha"]
    }
    fn strike(&self) -> usize {
        7
    }
    fn get(&self, name: &str) -> Option<f64> {
        match name {
            "phi" => Some(self.phi),
            _ => None,
        }
    }
    fn set(&mut self, name: &str, v: f64) -> Result<(), SetError> {
        match name {
            "phi" => {
                self.phi = v;
                Ok(())
            }
            _ => Err(SetError::Unknown(name.into())),
        }
    }
    fn boxed(&self) -> Box<dyn Walker> {
        Box::new(*self)
    }
    fn flow(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.g / self.l * (x[0] + self.phi).sin();
    }
    fn energy(&self, x: &[f64]) -> [f64; 2] {
        let p = self;
        [
            0.5 * p.m * p.l * p.l * x[1] * x[1],
            p.m * p.g * p.l * (x[0] + p.phi).cos(),
        ]
    }
    fn contact_positions(&self, x: &[f64], out: &mut [[f64; 2]]) {
        let p = self;
        let (hx, hz) = (p.l * x[0].sin(), p.l * x[0].cos());
        for (k, o) in out.iter_mut().enumerate() {
            let psi = x[0] + k as f64 * FRAC_PI_4;
            *o = [hx - p.l * psi.sin(), hz - p.l * psi.cos()];
        }
        out[0] = [0.0, 0.0];
    }
    fn descriptors(&self, x: &[f64], out: &mut [f64]) {
        out[0] = x[0];
    }
    fn impact(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.post(x));
    }
    fn impact_numeric(&self, x: &[f64], out: &mut [f64]) -> bool {
        self.impact(x, out);
        true
    }
    fn ground_impulse(&self, x: &[f64]) -> [f64; 2] {
        // m (v+ - v-) of the hub; v = l theta' (cos theta, -sin theta).
        let p = self;
        let post = self.post(x);
        let v = |s: &[f64]| [p.l * s[1] * s[0].cos(), -p.l * s[1] * s[0].sin()];
        let (a, b) = (v(x), v(&post));
        [p.m * (b[0] - a[0]), p.m * (b[1] - a[1])]
    }
    fn guess(&self) -> Option<&'static [f64]> {
        None
    }
}

fn tight() -> Options {
    Options {
        rtol: 1e-13,
        atol: 1e-14,
        ..Options::default()
    }
}

/// Coleman, Chatterjee & Ruina 1997 / Asano & Luo 2009 (../shared/references.md, eq. 17):
/// K*- = dE / (1 - eps), eps = cos^2(2 alpha), dE = 2 m g l sin(alpha) sin(phi); multiplier eps.
fn assert_rimless_closed_form(p: &dyn Walker, start: &State, m: f64, g: f64, l: f64, phi: f64) {
    let opts = CycleOptions {
        sim: tight(),
        fd_step: 1e-5,
        tol: 1e-12,
        ..CycleOptions::default()
    };
    let c = analysis::find_cycle(p, start, &opts).expect("a cycle");
    let pre = match hybrid::step(p, &c.section, &opts.sim) {
        hybrid::StepOutcome::Strike { pre, .. } => pre,
        o => panic!("{o:?}"),
    };
    let k_pre = p.energy(&pre)[0];
    let eps = (2.0 * RW_ALPHA).cos().powi(2);
    let de = 2.0 * m * g * l * RW_ALPHA.sin() * phi.sin();
    let k_star = de / (1.0 - eps);
    println!(
        "K- = {k_pre:.15}, closed form {k_star:.15}, multipliers {:?}, residual {:e}",
        c.multipliers, c.residual
    );
    assert!(
        (k_pre - k_star).abs() < 1e-8 * k_star,
        "{k_pre} vs {k_star}"
    );
    let lead = c.multipliers[0];
    assert!(
        lead.1.abs() < 1e-12 && (lead.0 - eps).abs() < 1e-8,
        "{lead:?} vs {eps}"
    );
    assert!(c.multipliers[1].0.hypot(c.multipliers[1].1) < 1e-6);
    assert!(c.stable);
    assert!((c.descriptors[0] - RW_ALPHA).abs() < 1e-9);
    assert!(c.residual < 1e-10);
}

/// Newton stops once its residual is below its tolerance (1e-10 by default), which used to leave
/// a guess already that close to the cycle where it was, whatever the integrator's tolerance:
/// the rimless wheel's cycle was 5.7e-11 off the closed form at any `--rtol` (an independent
/// check found it). A start 3e-11 off the cycle's rate, with the default Newton tolerance and
/// the map integrated at rtol 1e-13, now gives the closed form's pre-impact energy to 1e-12
/// (3.0e-11 off without the last step).
#[test]
fn a_start_already_within_newton_s_tolerance_is_taken_to_the_map_s_own_fixed_point() {
    use walker_generated::rimless_wheel::Params as WheelParams;
    let p = WheelParams::default();
    let (eps, de) = (
        (2.0 * RW_ALPHA).cos().powi(2),
        2.0 * p.m * p.g * p.l * RW_ALPHA.sin() * p.phi.sin(),
    );
    let k_star = de / (1.0 - eps);
    // The post-impact rate on the cycle: K+ = eps K*- = m l^2 w^2 / 2.
    let w_star = (2.0 * eps * k_star / (p.m * p.l * p.l)).sqrt();
    let opts = CycleOptions {
        sim: tight(),
        ..CycleOptions::default()
    };
    let start = state(&[-RW_ALPHA, w_star * (1.0 + 3e-11)]);
    let c = analysis::find_cycle(&p, &start, &opts).expect("a cycle");
    assert_eq!(c.iterations, 0, "the start is within Newton's tolerance");
    let pre = match hybrid::step(&p, &c.section, &opts.sim) {
        hybrid::StepOutcome::Strike { pre, .. } => pre,
        o => panic!("{o:?}"),
    };
    let k_pre = p.energy(&pre)[0];
    assert!(
        (k_pre - k_star).abs() < 1e-12 * k_star,
        "{k_pre} vs {k_star}: {:e}",
        (k_pre - k_star) / k_star
    );
    assert!(
        (c.section[1] - w_star).abs() < 1e-12 * w_star,
        "{:?}",
        c.section
    );
}

/// The closed form with a rimless wheel written by hand here: tests the engine alone.
#[test]
fn rimless_wheel_fixed_point_matches_closed_form() {
    let p = Rimless::default();
    assert_rimless_closed_form(&p, &state(&[-RW_ALPHA, 1.5]), p.m, p.g, p.l, p.phi);
}

/// The same closed form for the rimless wheel of `models/rimless_wheel.toml`: its dynamics and
/// impact map come out of the derivation, not from code written here.
#[test]
fn rimless_wheel_model_file_matches_closed_form() {
    use walker_generated::rimless_wheel::Params as WheelParams;
    let p = WheelParams::default();
    assert_rimless_closed_form(&p, &state(&[-RW_ALPHA, 1.5]), p.m, p.g, p.l, p.phi);
}

/// First strike time against a quadrature of the energy integral,
/// t = int_{theta0}^{alpha} dtheta / sqrt(w0^2 + 2 g/l (cos(theta0 + phi) - cos(theta + phi))).
#[test]
fn rimless_wheel_strike_time_matches_quadrature() {
    let p = Rimless::default();
    let (th0, w0) = (-RW_ALPHA, 1.2);
    let f = |th: f64| {
        1.0 / (w0 * w0 + 2.0 * p.g / p.l * ((th0 + p.phi).cos() - (th + p.phi).cos())).sqrt()
    };
    let n = 20_000;
    let h = (RW_ALPHA - th0) / n as f64;
    let mut s = f(th0) + f(RW_ALPHA);
    for i in 1..n {
        s += f(th0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    let t_quad = s * h / 3.0;
    match hybrid::step(&p, &state(&[th0, w0]), &tight()) {
        hybrid::StepOutcome::Strike { t, pre, .. } => {
            println!("strike at {t:.15} s, quadrature {t_quad:.15} s");
            assert!((t - t_quad).abs() < 1e-10, "{t} vs {t_quad}");
            assert!((pre[0] - RW_ALPHA).abs() < 1e-10);
        }
        o => panic!("{o:?}"),
    }
}

/// With eta = 0 the stance flow is conservative: E(t) stays at E(0) to 1e-9 relative.
#[test]
fn crossed_frames_energy_conserved_without_damping() {
    let mut p = cf::Params::default();
    Walker::set(&mut p, "eta", 0.0).unwrap();
    let x0 = state(&[-0.3, 0.3 - FRAC_PI_2, 1.5, 1.8]);
    let sim = hybrid::simulate(&p, &x0, 1, &Options::default(), true);
    let traj = sim.trajectory.unwrap();
    assert!(traj.len() > 10);
    let e0 = traj[0].2;
    let worst = traj
        .iter()
        .take(traj.len() - 1) // the last point is after the impact
        .map(|(_, _, e)| ((e - e0) / e0).abs())
        .fold(0.0, f64::max);
    println!(
        "{} samples, worst relative energy drift {worst:e}",
        traj.len()
    );
    assert!(worst < 1e-9, "{worst}");
}

/// Two identical runs give bitwise identical records.
#[test]
fn identical_runs_are_bitwise_equal() {
    let p = cf::Params::default();
    let x0 = state(&[-0.4, 0.4 - FRAC_PI_2, 2.0, 2.4]);
    let a = hybrid::simulate(&p, &x0, 12, &Options::default(), false);
    let b = hybrid::simulate(&p, &x0, 12, &Options::default(), false);
    assert!(!a.steps.is_empty());
    assert_eq!(a.outcome, b.outcome);
    assert_eq!(a.steps.len(), b.steps.len());
    for (r, s) in a.steps.iter().zip(&b.steps) {
        assert_eq!(r.step_period.to_bits(), s.step_period.to_bits());
        assert_eq!(r.step_length.to_bits(), s.step_length.to_bits());
        for (u, v) in r.post.iter().zip(&s.post) {
            assert_eq!(u.to_bits(), v.to_bits());
        }
    }
}

/// `simulate_reporting` reports one unit per step taken, out of the steps asked for, and the
/// same walk as `simulate`: the 11 steps of a run that falls in its twelfth, none of a run
/// that falls in its first.
#[test]
fn a_simulation_reports_each_step_it_takes() {
    use std::sync::Mutex;
    #[derive(Default)]
    struct Seen(Mutex<(u64, u64, u64)>);
    impl walker_sim::progress::Progress for Seen {
        fn start(&self, _: &str, total: u64) {
            self.0.lock().unwrap().0 = total;
        }
        fn advance(&self, n: u64) {
            self.0.lock().unwrap().1 += n;
        }
        fn finish(&self) {
            self.0.lock().unwrap().2 += 1;
        }
    }
    let p = cf::Params::default();
    for (x0, walked) in [
        (state(&[-0.4, 0.4 - FRAC_PI_2, 2.0, 2.4]), 11),
        (state(&[-0.2, 0.2 - FRAC_PI_2, 0.5, 0.4]), 0),
    ] {
        let seen = Seen::default();
        let sim = hybrid::simulate_reporting(&p, &x0, 12, &Options::default(), false, &seen);
        let plain = hybrid::simulate(&p, &x0, 12, &Options::default(), false);
        assert_eq!(sim.outcome, plain.outcome);
        assert_eq!(sim.steps.len(), walked);
        assert_eq!(*seen.0.lock().unwrap(), (12, walked as u64, 1));
    }
}

/// The swing frame barely spins, so the stance frame carries the hub forward over the swing
/// frame's rear spoke (frame2_tip1), which reaches the ground before the swing spoke does.
#[test]
fn rear_spoke_run_over_is_reported() {
    let p = cf::Params::default();
    let x0 = state(&[-0.2, 0.2 - FRAC_PI_2, 0.5, 0.4]);
    let sim = hybrid::simulate(&p, &x0, 5, &Options::default(), false);
    println!("{:?}", sim.outcome);
    match sim.outcome {
        Outcome::ContactViolation {
            step,
            contact,
            t,
            scuff,
        } => {
            assert_eq!(step, 0);
            assert_eq!(contact, "frame2_tip1");
            assert!(t > 0.0);
            assert!(!scuff);
        }
        o => panic!("expected a contact violation, got {o:?}"),
    }
}

/// The symbolic impact and the numeric constraint solve agree at random pre-impact states.
#[test]
fn symbolic_impact_matches_numeric() {
    let p = cf::Params::default();
    let mut seed: u64 = 0x1234_5678_9abc_def0;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = 0.0_f64;
    for _ in 0..200 {
        let a = 0.05 + 0.7 * rnd();
        let x = [a, -a, 4.0 * rnd() - 1.0, 4.0 * rnd() - 1.0];
        let (mut s, mut n) = ([0.0; 4], [0.0; 4]);
        Walker::impact(&p, &x, &mut s);
        assert!(Walker::impact_numeric(&p, &x, &mut n), "non-singular");
        for (u, v) in s.iter().zip(&n) {
            worst = worst.max((u - v).abs() / u.abs().max(1.0));
        }
    }
    println!("worst symbolic - numeric difference {worst:e}");
    assert!(worst < 1e-12, "{worst}");
}

/// The cycle search at the default parameters finds a period-one gait (a flip-unstable one: its
/// leading multiplier is about -1.68).
#[test]
fn crossed_frames_cycle_at_defaults() {
    let p = cf::Params::default();
    let guess = state(&[-0.4, 0.4 - FRAC_PI_2, 2.0, 2.4]);
    let r = analysis::search_cycle(&p, &guess, &CycleOptions::default());
    println!("{r:?}");
    let c = match r {
        Ok(c) => c,
        Err(e @ (CycleError::NotConverged { .. } | CycleError::Fell(_))) => {
            panic!("no cycle: {e}")
        }
        Err(e) => panic!("{e}"),
    };
    assert!(c.residual < 1e-10, "{}", c.residual);
    // The fixed point is a real step: the walker takes it and comes back.
    let sim = hybrid::simulate(&p, &c.section, 1, &Options::default(), false);
    assert_eq!(sim.outcome, Outcome::Walking);
    let back = sim.steps[0].post;
    for (u, v) in back.iter().zip(&c.section) {
        assert!((u - v).abs() < 1e-10);
    }
    // Impact posture: theta1+ = -alpha, theta2+ = alpha - pi/2.
    let alpha = c.descriptors[0];
    assert!((c.section[0] + alpha).abs() < 1e-9);
    assert!((c.section[1] - (alpha - FRAC_PI_2)).abs() < 1e-9);
    assert_eq!(c.multipliers.len(), 4);
}

/// The compass-gait biped of models/compass_gait.toml at 3 degrees: Goswami, Thuilot & Espiau
/// (INRIA RR-2996, 1996), read off the report's figures (../shared/references.md): step period
/// about 0.735 s and half inter-leg angle about 0.271 rad, so to the last digit given.
#[test]
fn compass_gait_cycle_matches_goswami_1996() {
    use walker_generated::compass_gait::Params as CompassParams;
    let p = CompassParams::default();
    let opts = CycleOptions::default();
    let start = analysis::posture_start(&p, &opts.sim).expect("a walking start");
    let c = analysis::find_cycle(&p, &start, &opts).expect("a cycle");
    assert!(c.residual < 1e-10, "residual {}", c.residual);
    assert!(
        (c.step_period - 0.735).abs() <= 1e-3,
        "step period {}",
        c.step_period
    );
    assert!(
        (c.descriptors[0] - 0.271).abs() <= 1e-3,
        "alpha {}",
        c.descriptors[0]
    );
    assert!(c.stable, "multipliers {:?}", c.multipliers);
}

/// A step that starts with the stance rate negative (the walker already rolling back) is a fall at
/// t = 0: the fall guard starts on its triggering side and would never arm, so the walker used to
/// roll back through the slope unnoticed (theta1 to -10 rad).
#[test]
fn a_step_starting_with_a_negative_stance_rate_is_a_fall_at_once() {
    let p = cf::Params::default();
    let x = state(&[-0.3663, -1.2045, -2.2818, -3.0378]);
    let sim = hybrid::simulate(&p, &x, 5, &Options::default(), false);
    assert_eq!(sim.outcome, Outcome::FellBackward { step: 0, t: 0.0 });
    assert!(sim.steps.is_empty());
    // At zero rate, behind the slope normal (theta1 + phi < 0) gravity pulls the stance frame back:
    // a fall at once; ahead of it (theta1 = 0, phi = 0.3 rad) gravity pulls it forward: no fall at
    // t = 0.
    let x = state(&[-0.3663, -1.2045, 0.0, 0.0]);
    let out = hybrid::step(&p, &x, &Options::default());
    assert_eq!(out, hybrid::StepOutcome::FellBackward { t: 0.0 });
    let x = state(&[0.0, -0.5, 0.0, 0.0]);
    let out = hybrid::step(&p, &x, &Options::default());
    assert!(
        !matches!(out, hybrid::StepOutcome::FellBackward { t, .. } if t == 0.0),
        "{out:?}"
    );
}

/// With r = 0 (I = 0, the paper's limit of eq. 16, allowed by the model file for the energy-loss
/// surface) the swing frame has no inertia: the stance accelerations cannot be computed, and the
/// step says so before it starts instead of an unexplained non-finite state.
#[test]
fn a_singular_mass_matrix_at_the_start_is_a_named_failure() {
    let mut p = cf::Params::default();
    Walker::set(&mut p, "r", 0.0).unwrap();
    let x = state(&[-0.3663, -1.2045, 2.2818, 3.0378]);
    match hybrid::step(&p, &x, &Options::default()) {
        hybrid::StepOutcome::IntegratorFailure { reason } => {
            assert!(reason.contains("mass matrix is singular"), "{reason}")
        }
        o => panic!("{o:?}"),
    }
}

/// The rimless wheel in the mirrored coordinate q = -theta, declaring (or not) its stance angle
/// as `-q` through [`Walker::stance_angle`]: the simulator reads falls from the declared angle,
/// not from state component 0.
#[derive(Clone, Copy)]
struct Mirrored {
    wheel: Rimless,
    declares: bool,
}

impl Mirrored {
    fn flip(x: &[f64]) -> [f64; 2] {
        [-x[0], -x[1]]
    }
}

impl Walker for Mirrored {
    fn name(&self) -> &'static str {
        "mirrored_rimless_wheel"
    }
    fn dof(&self) -> usize {
        1
    }
    fn ignore_scuffing(&self) -> bool {
        false
    }
    fn model_hash(&self) -> u64 {
        0
    }
    fn energy_loss(&self, _d: &[f64], _nu: f64) -> Option<f64> {
        None
    }
    fn posture(&self, d: &[f64], out: &mut [f64]) {
        out[0] = -d[0];
    }
    fn parameters(&self) -> &'static [ParamInfo] {
        &[]
    }
    fn state_names(&self) -> &'static [&'static str] {
        &["q", "q_dot"]
    }
    fn contact_names(&self) -> &'static [&'static str] {
        self.wheel.contact_names()
    }
    fn descriptor_names(&self) -> &'static [&'static str] {
        &["alpha"]
    }
    fn strike(&self) -> usize {
        self.wheel.strike()
    }
    fn get(&self, name: &str) -> Option<f64> {
        self.wheel.get(name)
    }
    fn set(&mut self, name: &str, v: f64) -> Result<(), SetError> {
        self.wheel.set(name, v)
    }
    fn boxed(&self) -> Box<dyn Walker> {
        Box::new(*self)
    }
    fn flow(&self, x: &[f64], dx: &mut [f64]) {
        let mut d = [0.0; 2];
        self.wheel.flow(&Self::flip(x), &mut d);
        dx.copy_from_slice(&Self::flip(&d));
    }
    fn energy(&self, x: &[f64]) -> [f64; 2] {
        self.wheel.energy(&Self::flip(x))
    }
    fn contact_positions(&self, x: &[f64], out: &mut [[f64; 2]]) {
        self.wheel.contact_positions(&Self::flip(x), out);
    }
    fn descriptors(&self, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
    }
    fn impact(&self, x: &[f64], out: &mut [f64]) {
        let mut p = [0.0; 2];
        self.wheel.impact(&Self::flip(x), &mut p);
        out.copy_from_slice(&Self::flip(&p));
    }
    fn impact_numeric(&self, x: &[f64], out: &mut [f64]) -> bool {
        self.impact(x, out);
        true
    }
    fn ground_impulse(&self, x: &[f64]) -> [f64; 2] {
        self.wheel.ground_impulse(&Self::flip(x))
    }
    fn guess(&self) -> Option<&'static [f64]> {
        None
    }
    fn stance_angle(&self) -> Option<(&'static [f64], f64)> {
        self.declares.then_some((&[-1.0], 0.0))
    }
}

#[test]
fn falls_are_read_from_the_declared_stance_angle() {
    let wheel = Rimless::default();
    let x = [-0.3, 1.5];
    let plain = hybrid::step(&wheel, &state(&x), &tight());
    let hybrid::StepOutcome::Strike { t, .. } = plain else {
        panic!("the wheel steps: {plain:?}")
    };
    let declared = Mirrored {
        wheel,
        declares: true,
    };
    match hybrid::step(&declared, &state(&Mirrored::flip(&x)), &tight()) {
        hybrid::StepOutcome::Strike { t: tm, .. } => assert!((t - tm).abs() < 1e-12),
        other => panic!("the mirrored wheel steps too: {other:?}"),
    }
    // Without the declaration its first coordinate's negative rate reads as rolling back.
    let undeclared = Mirrored {
        wheel,
        declares: false,
    };
    let out = hybrid::step(&undeclared, &state(&Mirrored::flip(&x)), &tight());
    assert_eq!(out, hybrid::StepOutcome::FellBackward { t: 0.0 });
    // And a slow start rolls back: at the same time in both coordinates.
    let slow = [-0.3, 0.2];
    let (a, b) = (
        hybrid::step(&wheel, &state(&slow), &tight()),
        hybrid::step(&declared, &state(&Mirrored::flip(&slow)), &tight()),
    );
    match (a, b) {
        (
            hybrid::StepOutcome::FellBackward { t: ta },
            hybrid::StepOutcome::FellBackward { t: tb },
        ) => {
            assert!(ta > 0.0 && (ta - tb).abs() < 1e-12)
        }
        other => panic!("both roll back: {other:?}"),
    }
}

/// A start whose stance angle is already past pi/2 (the compass gait's cycle with theta1 a whole
/// turn on) has fallen forward at once, as one with a negative stance rate has fallen backward;
/// it used to walk on with its fall guard disarmed and alpha a half turn off.
#[test]
fn a_start_past_the_fall_line_falls_forward_at_once() {
    let w = walker_generated::compass_gait::Params::default();
    let turned = state(&[-0.271 + std::f64::consts::TAU, 0.271, 1.0924, 0.3774]);
    let out = hybrid::step(&w, &turned, &Options::for_walker(&w));
    assert!(
        matches!(out, hybrid::StepOutcome::FellForward { t } if t == 0.0),
        "{out:?}"
    );
    // The same state a turn back walks.
    let start = state(&[-0.271, 0.271, 1.0924, 0.3774]);
    let out = hybrid::step(&w, &start, &Options::for_walker(&w));
    assert!(matches!(out, hybrid::StepOutcome::Strike { .. }), "{out:?}");
}

/// A relabel that does not put the contacts where they were ends the step with a typed outcome,
/// not a step: the wheel relabelled by pi/4 + 0.3 rad instead of pi/4 turns every spoke 0.3 rad
/// off its place at the strike. (A model file with such a relabel is refused when it is derived,
/// `derive/tests/same_walker.rs`; the strike's check stands for walkers the derivation did not
/// check, such as this hand-written one, and for states off the postures it tried.)
#[test]
fn a_relabel_that_moves_the_contacts_is_a_typed_outcome_not_a_step() {
    let wrong = Rimless {
        turn: FRAC_PI_4 + 0.3,
        ..Rimless::default()
    };
    let sim = hybrid::simulate(&wrong, &state(&[-0.3, 1.5]), 3, &tight(), false);
    match &sim.outcome {
        hybrid::Outcome::RelabelMismatch { step, distance } => {
            assert_eq!(*step, 0);
            // The wheel turns 0.3 rad about the new stance tip: the hub moves by
            // 2 l sin(0.15) = 0.30 m, and some tip is farther from every place a tip was.
            assert!(*distance > 2.0 * 0.15f64.sin() - 1e-9, "{distance}");
        }
        o => panic!("expected a relabel mismatch, got {o:?}"),
    }
    assert!(sim.steps.is_empty(), "{:?}", sim.steps);
    // The right turn steps.
    let right = hybrid::simulate(
        &Rimless::default(),
        &state(&[-0.3, 1.5]),
        3,
        &tight(),
        false,
    );
    assert_eq!(right.steps.len(), 3, "{:?}", right.outcome);
}
