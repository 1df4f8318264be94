//! The interface every model offers the simulator, object-safe so the simulator is compiled once.

use super::{FallInfo, JointInfo, ParamInfo, SetError, TransitionInfo};

/// A walker model with its parameters: stance dynamics, contacts and impact map.
///
/// Generated code implements it on each model's `Params`; a test may implement it by hand. The
/// simulator only ever sees `&dyn Walker`. A state `x` is `[q; q']` with `x.len() == 2 * dof()`
/// (a shorter or longer slice is a caller's bug and may panic); the numeric methods must not
/// allocate and must not fail (NaN for a value that cannot be computed).
pub trait Walker: Send + Sync {
    /// Model name (the model file's stem).
    fn name(&self) -> &'static str;
    /// Number of generalized coordinates n (at most [`super::MAX_DOF`]).
    fn dof(&self) -> usize;
    /// Content hash of the model file the code was generated from (0 for a hand-written model).
    fn model_hash(&self) -> u64;
    /// A strike at or behind the stance contact (scuffing) is ignored rather than a violation.
    fn ignore_scuffing(&self) -> bool;
    /// Every parameter with unit, doc and default.
    fn parameters(&self) -> &'static [ParamInfo];
    /// Coordinates, then velocities `NAME_dot`.
    fn state_names(&self) -> &'static [&'static str];
    /// Names of the contact points, in the model file's order (the guards' order).
    fn contact_names(&self) -> &'static [&'static str];
    /// Names of the gait descriptors evaluated at heel strike (e.g. `alpha`), in the order of
    /// [`Walker::descriptors`].
    fn descriptor_names(&self) -> &'static [&'static str];
    /// The descriptors' units as the model file writes them, in the order of
    /// [`Walker::descriptor_names`] (default: none known).
    fn descriptor_units(&self) -> &'static [&'static str] {
        &[]
    }
    /// The coordinates' units as the model file writes them (`rad` for an angle, `m` for a
    /// length), in state order (default: none known).
    fn coordinate_units(&self) -> &'static [&'static str] {
        &[]
    }
    /// Index of the striking contact in `contact_names`.
    fn strike(&self) -> usize;
    /// The contact whose point is the origin at every state (the stance contact of a model
    /// whose contact points are written relative to it, as the derivation finds), if any. The
    /// default says none.
    fn origin_contact(&self) -> Option<usize> {
        None
    }
    /// Whether the derivation proves that the heel strike's relabel maps the contact points
    /// onto themselves (each after the strike is one before it, moved to the new stance
    /// contact) at every state, so that the strike need not check it with numbers. The default
    /// says no: the strike checks.
    fn relabel_is_exact(&self) -> bool {
        false
    }
    /// A parameter by name (base or derived), in its unit.
    fn get(&self, name: &str) -> Option<f64>;
    /// Sets a base parameter by name, in its unit.
    fn set(&mut self, name: &str, value: f64) -> Result<(), SetError>;
    /// Sets several base parameters by name, in their units, as one change: generated models
    /// check each value's range as it is set and the quantities that keep a sign once all are
    /// in, so that the order of the settings does not matter, and on any error keep the values
    /// they had. The default sets them one by one with [`Walker::set`] and stops at the first
    /// error (the settings before it stay set).
    fn set_all(&mut self, settings: &[(&str, f64)]) -> Result<(), SetError> {
        settings.iter().try_for_each(|&(n, v)| self.set(n, v))
    }
    /// A copy of this model with its parameters.
    fn boxed(&self) -> Box<dyn Walker>;
    /// d/dt [q; q'] into `dx`.
    fn flow(&self, x: &[f64], dx: &mut [f64]);
    /// The flow into `dx`, the contact heights z \[m\] into `z` and their rates dz/dt [m/s] into
    /// `zdot` (`z.len() == zdot.len()` = number of contacts) in one evaluation; generated code
    /// shares their sines and cosines. The default calls [`Walker::flow`] and
    /// [`Walker::contact_heights`] and takes the rates by a central difference along q'.
    fn flow_heights(&self, x: &[f64], dx: &mut [f64], z: &mut [f64], zdot: &mut [f64]) {
        self.flow(x, dx);
        self.contact_heights(x, z);
        let n = self.dof();
        let h = 1e-6;
        let (mut xp, mut xm) = ([0.0; super::MAX_STATE], [0.0; super::MAX_STATE]);
        let (mut zp, mut zm) = ([0.0; super::MAX_CONTACTS], [0.0; super::MAX_CONTACTS]);
        let k = z.len().min(super::MAX_CONTACTS);
        xp[..2 * n].copy_from_slice(&x[..2 * n]);
        xm[..2 * n].copy_from_slice(&x[..2 * n]);
        for i in 0..n {
            xp[i] += h * x[n + i];
            xm[i] -= h * x[n + i];
        }
        self.contact_heights(&xp[..2 * n], &mut zp[..k]);
        self.contact_heights(&xm[..2 * n], &mut zm[..k]);
        for (r, (p, m)) in zdot.iter_mut().zip(zp.iter().zip(&zm)) {
            *r = (p - m) / (2.0 * h);
        }
    }
    /// Heights z of the contact points above the slope \[m\]; `out.len()` = number of contacts
    /// (at most [`super::MAX_CONTACTS`]). The default takes them from
    /// [`Walker::contact_positions`].
    fn contact_heights(&self, x: &[f64], out: &mut [f64]) {
        let n = out.len().min(super::MAX_CONTACTS);
        let mut c = [[0.0; 2]; super::MAX_CONTACTS];
        self.contact_positions(x, &mut c[..n]);
        for (o, c) in out.iter_mut().zip(&c[..n]) {
            *o = c[1];
        }
    }
    /// Height of contact `c` above the slope \[m\] alone (NaN for no such contact): the event
    /// refinement's guard, which needs one contact's sines only. The default evaluates them all.
    fn contact_height(&self, c: usize, x: &[f64]) -> f64 {
        let n = self.contact_names().len().min(super::MAX_CONTACTS);
        let mut z = [f64::NAN; super::MAX_CONTACTS];
        self.contact_heights(x, &mut z[..n]);
        z.get(c).copied().unwrap_or(f64::NAN)
    }
    /// Kinetic and potential energy \[J\].
    fn energy(&self, x: &[f64]) -> [f64; 2];
    /// Kinetic energy \[J\] alone (the first of [`Walker::energy`], which the default takes).
    fn kinetic_energy(&self, x: &[f64]) -> f64 {
        self.energy(x)[0]
    }
    /// Contact points (x along the slope, z above it) \[m\]; `out.len()` = number of contacts.
    fn contact_positions(&self, x: &[f64], out: &mut [[f64; 2]]);
    /// Distance along the slope of contact `c` from the stance contact \[m\] alone (the `x` of
    /// [`Walker::contact_positions`]; NaN for no such contact): what the heel strike needs of the
    /// points where the derivation proves its relabel. The default evaluates them all.
    fn contact_x(&self, c: usize, x: &[f64]) -> f64 {
        let n = self.contact_names().len().min(super::MAX_CONTACTS);
        let mut p = [[f64::NAN; 2]; super::MAX_CONTACTS];
        self.contact_positions(x, &mut p[..n]);
        if c < n {
            p[c][0]
        } else {
            f64::NAN
        }
    }
    /// Gait descriptors; `out.len()` = number of descriptors.
    fn descriptors(&self, x: &[f64], out: &mut [f64]);
    /// The symbolic impact map: post-impact state from the pre-impact state `x` into `out`.
    fn impact(&self, x: &[f64], out: &mut [f64]);
    /// The same impact solved numerically from the constraint form; `false` if singular.
    fn impact_numeric(&self, x: &[f64], out: &mut [f64]) -> bool;
    /// Ground impulse on the striking contact (x, z) [N s]; z > 0 pushes.
    fn ground_impulse(&self, x: &[f64]) -> [f64; 2];
    /// The normal (z) part of [`Walker::ground_impulse`] \[N s\] alone, > 0 pushing: the heel
    /// strike's check. The default takes it from `ground_impulse`.
    fn strike_normal_impulse(&self, x: &[f64]) -> f64 {
        self.ground_impulse(x)[1]
    }
    /// The ground's force on the stance contact (x along the slope, z normal to it) \[N\] at the
    /// state `x` moving with the accelerations `qdd` (`qdd.len()` = dof, the stance flow's
    /// q''); z > 0 pushes (the ground can only push). From the balance of linear momentum of the
    /// whole walker (derive's `reaction.rs`). NaN for a model that does not provide it (the
    /// default).
    fn stance_reaction_with(&self, x: &[f64], qdd: &[f64]) -> [f64; 2] {
        let _ = (x, qdd);
        [f64::NAN; 2]
    }
    /// [`Walker::stance_reaction_with`] at the accelerations of phase `phase`'s flow at `x` (one
    /// flow evaluation).
    fn stance_reaction_in(&self, phase: usize, x: &[f64]) -> [f64; 2] {
        let n = self.dof();
        let mut dx = [0.0; super::MAX_STATE];
        self.phase_flow(phase, x, &mut dx[..2 * n]);
        self.stance_reaction_with(x, &dx[n..2 * n])
    }
    /// [`Walker::stance_reaction_in`] the first phase (a one-phase model's stance).
    fn stance_reaction(&self, x: &[f64]) -> [f64; 2] {
        self.stance_reaction_in(0, x)
    }
    /// The stance body's angle \[rad\] as `sum_i a[i] q[i] + c`, `Some((a, c))`: the simulator
    /// reads a fall backward from its rate reaching 0 and a fall forward from it passing pi/2.
    /// `None` (the default): the first coordinate.
    fn stance_angle(&self) -> Option<(&'static [f64], f64)> {
        None
    }
    /// The phases of a step, the first just after the heel strike (default: one, `stance`).
    fn phase_names(&self) -> &'static [&'static str] {
        &super::ONE_PHASE
    }
    /// The phase whose start is the Poincare section (default 0: just after the heel strike, the
    /// step's last reset). A step runs from there through the heel strike back to it.
    fn section_phase(&self) -> usize {
        0
    }
    /// The phase the heel strike ([`Walker::impact`]) ends (default 0).
    fn strike_phase(&self) -> usize {
        0
    }
    /// Whether the heel strike ends phase `phase` (`[impact] from` may list several; default:
    /// [`Walker::strike_phase`] only).
    fn strikes_in(&self, phase: usize) -> bool {
        phase == self.strike_phase()
    }
    /// Whether some phase pins contacts at the origin ([`Walker::pinned`]): the model's root
    /// floats, and a contact at the origin is held only where a phase pins it. Default `false`:
    /// the contact at the origin at a step's start is the stance contact of every phase.
    fn pins_contacts(&self) -> bool {
        false
    }
    /// Whether phase `phase` pins contact `contact` at the origin (two constraint rows of its
    /// run-time solve). Default `false`.
    fn pinned(&self, phase: usize, contact: usize) -> bool {
        let _ = (phase, contact);
        false
    }
    /// The ground's force (x along the slope, z normal to it) \[N\] on each contact pinned in
    /// phase `phase` at `x` into `out` (`out.len()` = contacts; z > 0 pushes), from the phase's
    /// constrained solve. NaN for a contact not pinned there (the default: every entry).
    fn pin_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
        let _ = (phase, x);
        out.fill([f64::NAN; 2]);
    }
    /// Joints whose stops guard transitions (default none).
    fn joints(&self) -> &'static [JointInfo] {
        &[]
    }
    /// Transitions inside the step (default none).
    fn transitions(&self) -> &'static [TransitionInfo] {
        &[]
    }
    /// The flow of phase `phase` (its locked joints held) into `dx`, with the contact heights
    /// and rates as [`Walker::flow_heights`]. The state stays the full `[q; q']`: a locked
    /// coordinate follows the free ones. The default (one phase): [`Walker::flow_heights`].
    fn phase_flow_heights(
        &self,
        phase: usize,
        x: &[f64],
        dx: &mut [f64],
        z: &mut [f64],
        zdot: &mut [f64],
    ) {
        let _ = phase;
        self.flow_heights(x, dx, z, zdot);
    }
    /// `x` moved onto phase `phase`'s manifold: its locked coordinates and their rates set from
    /// the free ones (the default, and a phase without locks: unchanged).
    fn phase_project(&self, phase: usize, x: &mut [f64]) {
        let _ = (phase, x);
    }
    /// The flow of phase `phase` into `dx` (the default: [`Walker::flow`]).
    fn phase_flow(&self, phase: usize, x: &[f64], dx: &mut [f64]) {
        let _ = phase;
        self.flow(x, dx);
    }
    /// The plastic reset of transition `k` (symbolic where derived, else the run-time solve of
    /// the same constraint form) from `x` into `out`; `false` if its constraint form is singular
    /// (or the model has no transition `k`).
    fn transition_reset(&self, k: usize, x: &[f64], out: &mut [f64]) -> bool {
        let _ = (k, x, out);
        false
    }
    /// The same reset from the run-time solve of the constraint form; `false` if singular.
    fn transition_reset_numeric(&self, k: usize, x: &[f64], out: &mut [f64]) -> bool {
        self.transition_reset(k, x, out)
    }
    /// Transition `k`'s guard function and its rate along the flow at `x` (the transition fires
    /// as it crosses 0 in [`TransitionInfo::rising`]'s direction); NaN without one.
    fn transition_guard(&self, k: usize, x: &[f64]) -> [f64; 2] {
        let _ = (k, x);
        [f64::NAN; 2]
    }
    /// The ground's impulse on the stance contact through transition `k` (x, z) [N s]; z > 0
    /// pushes.
    fn transition_impulse(&self, k: usize, x: &[f64]) -> [f64; 2] {
        let _ = (k, x);
        [f64::NAN; 2]
    }
    /// Guards that end the step as named falls (default none).
    fn falls(&self) -> &'static [FallInfo] {
        &[]
    }
    /// Fall `k`'s guard function and its rate along the flow at `x`; NaN without one.
    fn fall_guard(&self, k: usize, x: &[f64]) -> [f64; 2] {
        let _ = (k, x);
        [f64::NAN; 2]
    }
    /// Whether phase `phase` watches contact `contact` (it must stay above ground there; the
    /// striking contact strikes there). Default: every contact in every phase.
    fn watches(&self, phase: usize, contact: usize) -> bool {
        let _ = (phase, contact);
        true
    }
    /// The contacts phase `phase` does not watch ([`Walker::watches`]), bit c for contact c
    /// (the first 32 contacts): one call where a step's set-up would make one per contact.
    fn unwatched_contacts(&self, phase: usize) -> u32 {
        (0..self.contact_names().len().min(32))
            .filter(|&c| !self.watches(phase, c))
            .fold(0u32, |m, c| m | (1 << c))
    }
    /// Kinetic and potential energy \[J\] in phase `phase` (its springs' potential; default
    /// [`Walker::energy`]).
    fn phase_energy(&self, phase: usize, x: &[f64]) -> [f64; 2] {
        let _ = phase;
        self.energy(x)
    }
    /// Whether the heel strike is continuous: no impulse, the map is the relabel alone (a
    /// massless spring leg touching down). Default: plastic.
    fn impact_is_continuous(&self) -> bool {
        false
    }
    /// Whether the model's ground contact is bilateral (`[ground] contact = "bilateral"`): a
    /// stance contact holds whatever its normal force, as the crossed-frames paper assumes.
    /// Default `false`: the ground only pushes, and [`crate::hybrid::Options::for_walker`] watches
    /// the normal force.
    fn bilateral_ground(&self) -> bool {
        false
    }
    /// The total energy \[J\] a cycle search holds on the section (`[cycle] energy` of a
    /// conservative model, whose cycles form a family by energy); `None` (the default): none.
    fn cycle_energy(&self) -> Option<f64> {
        None
    }
    /// The springs' names, in the model file's order (default none).
    fn spring_names(&self) -> &'static [&'static str] {
        &[]
    }
    /// Each spring's length L \[m\] at `x` into `out` (`out.len()` = springs).
    fn spring_lengths(&self, x: &[f64], out: &mut [f64]) {
        let _ = (x, out);
    }
    /// Each spring's rest length L0 \[m\] into `out` (`out.len()` = springs).
    fn spring_rest_lengths(&self, out: &mut [f64]) {
        let _ = out;
    }
    /// Whether spring `spring` acts in phase `phase` (its potential counts there).
    fn spring_acts(&self, phase: usize, spring: usize) -> bool {
        let _ = (phase, spring);
        true
    }
    /// The ground's force (x along the slope, z normal to it) \[N\] on each loaded telescopic
    /// spoke's tip in phase `phase` at `x` into `out` (`out.len()` = springs, in
    /// [`Walker::spring_names`]' order; z > 0 pushes): its spring's force along the spoke and
    /// the no-slip constraint's across it. NaN for a spring that is not a spoke loaded there
    /// (the default: every entry).
    fn spoke_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
        let _ = (phase, x);
        out.fill([f64::NAN; 2]);
    }
    /// Each loaded telescopic spoke's no-slip constraint C \[m\] in phase `phase` at `x` into
    /// `out` (`out.len()` = springs, in [`Walker::spring_names`]' order): the hub's distance
    /// (signed) from the line through the spoke's anchored tip along the spoke, 0 on the
    /// constraint. NaN for a spring that is not a spoke loaded there (the default: every entry).
    fn spoke_offsets(&self, phase: usize, x: &[f64], out: &mut [f64]) {
        let _ = (phase, x);
        out.fill(f64::NAN);
    }
    /// The ground's force (x along the slope, z normal to it) \[N\] through each spring leg
    /// (`leg = "BODY.POINT"`, `foot = "X"` in the model file) that acts in phase `phase` at `x`
    /// into `out` (`out.len()` = springs, in [`Walker::spring_names`]' order; z > 0 pushes): the
    /// spring's push `k (L0 - L)` along the leg. NaN for a spring that is no leg or does not act
    /// there (the default: every entry).
    fn leg_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
        let _ = (phase, x);
        out.fill([f64::NAN; 2]);
    }
    /// The contact (an index of [`Walker::contact_names`]) at the tip of spring `spring` when it
    /// is a telescopic spoke with a contact declared there (default: none).
    fn spoke_contact(&self, spring: usize) -> Option<usize> {
        let _ = spring;
        None
    }
    /// Limit-cycle guess from the model file (post-impact state), if any.
    fn guess(&self) -> Option<&'static [f64]>;
    /// Coordinates at the impact posture for descriptor values `d` (`d.len()` = descriptors,
    /// `out.len()` = dof).
    fn posture(&self, d: &[f64], out: &mut [f64]);
    /// Energy-loss coefficient eps = K+/K- (eq. 20) at the posture of descriptors `d` for the
    /// velocity ratio `nu` ([`Walker::velocity_ratio`]); `None` for a model whose file declares
    /// no ratio (`[impact] energy_loss`).
    fn energy_loss(&self, d: &[f64], nu: f64) -> Option<f64>;
    /// The velocity ratio the model file declares for eps (`nu = theta2'/theta1'`); `None`
    /// (the default) without one.
    fn velocity_ratio(&self) -> Option<super::VelocityRatio> {
        None
    }
}

impl std::fmt::Debug for dyn Walker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Walker({})", self.name())
    }
}
