//! Hybrid simulation of a generated walker: stance flow, heel strike, impact map, repeat.
//!
//! Everything here works through `&dyn Walker`, so it is compiled once whatever the models.
//! One step runs the stance flow of [`Walker::flow`] from a post-impact state with the
//! integrator of [`crate::integrate`], watching one guard per contact (its height z above the
//! slope, falling through 0) plus two fall guards, and ends at the first event:
//!
//! * the striking contact ([`Walker::strike`]) reaches the ground: heel strike. The symbolic
//!   impact [`Walker::impact`] gives the post-impact state, and the ground impulse on the new
//!   stance contact must push (z component > 0), otherwise [`Outcome::ImpulsePulls`]. A plastic
//!   impact cannot gain kinetic energy, and the relabelled configuration is the same physical
//!   configuration seen from the new stance contact (the same contact points, shifted by the step):
//!   a model whose impact map breaks either (a relabel that straightens a bent leg, say) ends the
//!   step with [`Outcome::ImpactGainsEnergy`] or [`Outcome::RelabelMismatch`], never a number;
//! * any other contact (except the stance contact, the one at the origin at the start of the step)
//!   reaches the ground: [`Outcome::ContactViolation`], naming the contact (as does the striking
//!   contact meeting the ground at or behind the stance contact, with `scuff`, where the model
//!   does not ignore scuffing). A contact that starts the
//!   step on the ground (|z| < 1e-9) and moves into it is reported at t = 0 of the step, since the
//!   integrator's no-re-arm rule would otherwise never arm its guard;
//! * the stance body's angle rate ([`Walker::stance_angle`], the model's root body; the first
//!   coordinate for a model that gives none) falls through 0: the walker stops and rolls back,
//!   [`Outcome::FellBackward`] (at t = 0 when the step starts with it negative, or at zero and
//!   decreasing: the guard could never arm);
//! * the stance body's angle rises through pi/2: the stance spoke lies on the slope,
//!   [`Outcome::FellForward`];
//! * with [`Options::unilateral`], the stance contact's normal force
//!   ([`Walker::stance_reaction`]) falls through 0: the ground would have to pull, the contact
//!   lifts off, and a one-phase model has no phase to go on in: [`Outcome::GroundPulls`] (at
//!   t = 0 when the step starts with it negative). [`Options::for_walker`] turns it on unless
//!   the model file declares its ground contact bilateral (`[ground] contact`), and every
//!   simulating `walker` command but `reproduce` uses that; `Options::default()` keeps the contact held (the paper's
//!   gaits are computed so, and their smallest normal force is reported instead,
//!   [`crate::analysis::min_normal_force`]);
//! * no event within `max_step_time` seconds (or the integrator's trial-step budget):
//!   [`Outcome::StepLimit`]; any other integrator failure: [`Outcome::IntegratorFailure`].
//!
//! The numeric core ([`step`]) allocates nothing; [`simulate`] allocates only its step records and,
//! if asked, the trajectory.

use crate::integrate::{
    self, Arming, Direction, Guards, Integrator, Method, OdeState, StartSample, Stats, Stop,
    Tolerances, MAX_GUARDS,
};
use crate::model::{State, Walker, MAX_EXITS};

mod phase_log;
pub use phase_log::{PhaseLog, PhaseSpan, MAX_PHASE_SPANS};

/// Settings of the hybrid simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative integrator tolerance.
    pub rtol: f64,
    /// Absolute integrator tolerance, in each state component's unit (rad or m for a coordinate,
    /// rad/s or m/s for a velocity).
    pub atol: f64,
    /// Longest stance phase \[s\] before the step counts as [`Outcome::StepLimit`].
    pub max_step_time: f64,
    /// Trial-step budget of the integrator per stance phase.
    pub max_integrator_steps: usize,
    /// Largest integrator step \[s\] (default unbounded: contact dips inside a step are found from
    /// the contact heights' interpolation, not by small steps).
    pub h_max: f64,
    /// Spacing \[s\] of the points [`step_observed`] (and so a recorded trajectory) sees between
    /// accepted integrator steps, taken on the dense output; 0: accepted steps only.
    pub record_every: f64,
    /// Runge-Kutta pair: by tolerance (the default), or DOPRI5 or DOP853 always.
    pub method: Method,
    /// The ground can only push: a stance normal force (or a loaded telescopic spoke tip's)
    /// falling through 0, or starting below 0 in a phase, ends the step
    /// ([`Outcome::GroundPulls`]). Default `false` here: the stance contact holds whatever its
    /// force; [`Options::for_walker`] takes it from the model file (`[ground] contact`), as
    /// every simulating `walker` command but `reproduce` does.
    pub unilateral: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-12,
            max_step_time: 10.0,
            max_integrator_steps: 200_000,
            h_max: f64::INFINITY,
            record_every: 0.005,
            method: Method::Auto,
            unilateral: false,
        }
    }
}

impl Options {
    /// The defaults with the model's ground contact: unilateral (the normal force watched)
    /// unless the model file declares it bilateral ([`Walker::bilateral_ground`]).
    pub fn for_walker(w: &dyn Walker) -> Self {
        Self {
            unilateral: !w.bilateral_ground(),
            ..Self::default()
        }
    }

    /// The defaults with these tolerances and ground contact: what a sharded run's spec
    /// (atlas, basin, bifurcation) records of the simulation.
    pub fn with_tolerances(rtol: f64, atol: f64, unilateral: bool) -> Self {
        Self {
            rtol,
            atol,
            unilateral,
            ..Self::default()
        }
    }

    /// The integrator's options a step's phases run with; `observed`: the caller records the
    /// trajectory.
    pub fn integrator(&self, observed: bool) -> integrate::Options {
        integrate::Options {
            tol: Tolerances {
                rtol: self.rtol,
                atol: self.atol,
            },
            h_max: self.h_max,
            max_steps: self.max_integrator_steps,
            observe_every: if observed { self.record_every } else { 0.0 },
            method: self.method,
            ..integrate::Options::default()
        }
    }
}

/// How a simulation ended. `step` counts from 0 (the step that was being taken).
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The requested number of steps was taken.
    Walking,
    /// The stance rate reached 0 at time `t` \[s\] into the step: the walker rolls back.
    FellBackward {
        /// Step in which it happened, from 0.
        step: usize,
        /// Time into the step \[s\].
        t: f64,
    },
    /// The stance coordinate reached pi/2 at time `t` \[s\] into the step.
    FellForward {
        /// Step in which it happened, from 0.
        step: usize,
        /// Time into the step \[s\].
        t: f64,
    },
    /// A fall the model file names (`[[fall]]`) fired at time `t` \[s\] into the step.
    Fall {
        /// Step in which it happened, from 0.
        step: usize,
        /// Name of the fall, as in the model file.
        fall: String,
        /// What it means, from the model file.
        doc: String,
        /// Time into the step \[s\].
        t: f64,
    },
    /// Contact `contact` reached the ground at `t` \[s\] where the model does not let it: a
    /// contact other than the stance and striking ones, the striking one in a phase without a
    /// heel strike, or the striking one at or behind the stance contact (`scuff`).
    ContactViolation {
        /// Step in which it happened, from 0.
        step: usize,
        /// Name of the contact, as in the model file.
        contact: String,
        /// Time into the step \[s\].
        t: f64,
        /// The striking contact met the ground at or behind the stance contact (within
        /// [`SCUFF_DISTANCE`] of it): a scuff, which ends the walk where the model's `scuffing`
        /// is `"violation"` (the default), or where it is `"ignore"` but the scuff is at the very
        /// start of a phase (it cannot pass through the ground from there).
        scuff: bool,
    },
    /// The ground would have to pull on the new stance contact at the heel strike.
    ImpulsePulls {
        /// Step in which it happened, from 0.
        step: usize,
    },
    /// The ground would have to pull on the stance contact through the plastic reset of a
    /// transition inside the step (a knee strike).
    TransitionPulls {
        /// Step in which it happened, from 0.
        step: usize,
        /// Name of the transition, as in the model file.
        transition: String,
        /// Time into the step \[s\].
        t: f64,
    },
    /// A pinned contact's normal force fell through 0 at `t` \[s\], but released (its lift-off
    /// transition) its height would accelerate into the ground, so it cannot lift off there. At
    /// zero normal force it still carries the tangential force `tangential` \[N\]: with Coulomb
    /// friction it would have slipped before, and slip is not modelled.
    LiftOffSlips {
        /// Step in which it happened, from 0.
        step: usize,
        /// Name of the contact, as in the model file.
        contact: String,
        /// Time into the step \[s\].
        t: f64,
        /// The ground's tangential force on it at the lift-off (x along the slope) \[N\].
        tangential: f64,
    },
    /// The stance contact's normal force fell through 0 at `t` \[s\] ([`Options::unilateral`]):
    /// the contact lifts off, and the model has no phase to go on in.
    GroundPulls {
        /// Step in which it happened, from 0.
        step: usize,
        /// Name of the stance contact, as in the model file.
        contact: String,
        /// Time into the step \[s\].
        t: f64,
    },
    /// The impact map gave more kinetic energy than before the impact (eps = K+/K- > 1): not a
    /// plastic impact, so the model's impact (its relabel, usually) is wrong.
    ImpactGainsEnergy {
        /// Step in which it happened, from 0.
        step: usize,
        /// K+ / K- of the impact (> 1).
        eps: f64,
    },
    /// The relabelled configuration is not the pre-impact one seen from the new stance contact:
    /// a contact point moved by `distance` \[m\] through the impact.
    RelabelMismatch {
        /// Step in which it happened, from 0.
        step: usize,
        /// Largest distance a contact point moved through the relabel \[m\].
        distance: f64,
    },
    /// No heel strike within `max_step_time` (or the integrator's step budget).
    StepLimit {
        /// Step in which it happened, from 0.
        step: usize,
    },
    /// The integrator failed (non-finite values, step-size underflow, bad input).
    IntegratorFailure {
        /// Step in which it happened, from 0.
        step: usize,
        /// What went wrong, in the integrator's words.
        reason: String,
    },
}

impl Outcome {
    /// Whether the walker was still walking.
    pub fn is_walking(&self) -> bool {
        matches!(self, Outcome::Walking)
    }

    /// The run-level outcome of step `k` (from 0) that did not end in a heel strike; `None` for
    /// a strike.
    pub fn of_step(w: &dyn Walker, k: usize, out: &StepOutcome) -> Option<Outcome> {
        Some(match *out {
            StepOutcome::Strike { .. } => return None,
            StepOutcome::FellBackward { t } => Outcome::FellBackward { step: k, t },
            StepOutcome::FellForward { t } => Outcome::FellForward { step: k, t },
            StepOutcome::Fall { fall, t } => Outcome::Fall {
                step: k,
                fall: w.falls()[fall].name.to_string(),
                doc: w.falls()[fall].doc.to_string(),
                t,
            },
            StepOutcome::ContactViolation { contact, t, scuff } => Outcome::ContactViolation {
                step: k,
                contact: w.contact_names()[contact].to_string(),
                t,
                scuff,
            },
            StepOutcome::ImpulsePulls { .. } => Outcome::ImpulsePulls { step: k },
            StepOutcome::TransitionPulls { transition, t } => Outcome::TransitionPulls {
                step: k,
                transition: w.transitions()[transition].name.to_string(),
                t,
            },
            StepOutcome::LiftOffSlips {
                contact,
                t,
                tangential,
            } => Outcome::LiftOffSlips {
                step: k,
                contact: w
                    .contact_names()
                    .get(contact)
                    .map_or("?", |c| c)
                    .to_string(),
                t,
                tangential,
            },
            StepOutcome::GroundPulls { contact, t } => Outcome::GroundPulls {
                step: k,
                contact: w
                    .contact_names()
                    .get(contact)
                    .map_or("the ground contacts", |c| c)
                    .to_string(),
                t,
            },
            StepOutcome::ImpactGainsEnergy { eps, .. } => {
                Outcome::ImpactGainsEnergy { step: k, eps }
            }
            StepOutcome::RelabelMismatch { distance, .. } => {
                Outcome::RelabelMismatch { step: k, distance }
            }
            StepOutcome::StepLimit => Outcome::StepLimit { step: k },
            StepOutcome::IntegratorFailure { reason } => Outcome::IntegratorFailure {
                step: k,
                reason: reason.to_string(),
            },
        })
    }

    /// Every [`Outcome::kind`], for readers of files that store kinds as text (a basin's points
    /// file: a line with any other kind is not one of ours).
    pub const KINDS: [&'static str; 13] = [
        "walking",
        "fell_backward",
        "fell_forward",
        "fall",
        "contact_violation",
        "impulse_pulls",
        "transition_pulls",
        "ground_pulls",
        "lift_off_slips",
        "impact_gains_energy",
        "relabel_mismatch",
        "step_limit",
        "integrator_failure",
    ];

    /// Whether the run ended because the computation or the model failed rather than by the
    /// walker's motion: the integrator failed, a plastic impact gained energy, or the relabel
    /// did not put the contacts where they were (a falling or stopping walker is a result).
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            Outcome::IntegratorFailure { .. }
                | Outcome::ImpactGainsEnergy { .. }
                | Outcome::RelabelMismatch { .. }
        )
    }

    /// A stable machine-readable name of the variant (`"fell_backward"`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::Walking => "walking",
            Outcome::FellBackward { .. } => "fell_backward",
            Outcome::FellForward { .. } => "fell_forward",
            Outcome::Fall { .. } => "fall",
            Outcome::ContactViolation { .. } => "contact_violation",
            Outcome::ImpulsePulls { .. } => "impulse_pulls",
            Outcome::TransitionPulls { .. } => "transition_pulls",
            Outcome::GroundPulls { .. } => "ground_pulls",
            Outcome::LiftOffSlips { .. } => "lift_off_slips",
            Outcome::ImpactGainsEnergy { .. } => "impact_gains_energy",
            Outcome::RelabelMismatch { .. } => "relabel_mismatch",
            Outcome::StepLimit { .. } => "step_limit",
            Outcome::IntegratorFailure { .. } => "integrator_failure",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Walking => write!(f, "walking"),
            Outcome::FellBackward { step, t } => {
                write!(f, "fell backward in step {step} at t = {t:.6} s")
            }
            Outcome::FellForward { step, t } => {
                write!(f, "fell forward in step {step} at t = {t:.6} s")
            }
            Outcome::Fall { step, fall, doc, t } => {
                write!(f, "fall `{fall}` in step {step} at t = {t:.6} s")?;
                if doc.is_empty() {
                    Ok(())
                } else {
                    write!(f, " ({doc})")
                }
            }
            Outcome::ContactViolation {
                step,
                contact,
                t,
                scuff: false,
            } => write!(
                f,
                "contact `{contact}` reached the ground in step {step} at t = {t:.6} s"
            ),
            Outcome::ContactViolation {
                step,
                contact,
                t,
                scuff: true,
            } => write!(
                f,
                "contact `{contact}` struck the ground at or behind the stance contact in step {step} at t = {t:.6} s (a scuff)"
            ),
            Outcome::ImpulsePulls { step } => write!(
                f,
                "the ground would pull on the new stance contact at the heel strike of step {step}"
            ),
            Outcome::TransitionPulls { step, transition, t } => write!(
                f,
                "the ground would pull on the stance contact at the `{transition}` impact of step {step} (t = {t:.6} s)"
            ),
            Outcome::LiftOffSlips {
                step,
                contact,
                t,
                tangential,
            } => write!(
                f,
                "contact `{contact}` cannot lift off in step {step} at t = {t:.6} s: its normal force reaches 0 with a tangential force of {tangential:.6} N, and released it would move into the ground (it would slip, which the model does not describe)"
            ),
            Outcome::GroundPulls { step, contact, t } => {
                // (A walker with no single stance contact, such as one on spring legs, has the
                // ground's total normal force checked.)
                let on = if contact == "the ground contacts" {
                    "the walker (the ground contacts' total normal force)".to_string()
                } else {
                    format!("contact `{contact}`")
                };
                write!(
                    f,
                    "the ground would have to pull on {on} in step {step} at t = {t:.6} s: it lifts off, and the model has no phase to go on in"
                )
            }
            Outcome::ImpactGainsEnergy { step, eps } => write!(
                f,
                "the impact of step {step} gains kinetic energy (K+/K- = {eps:.6} > 1): a plastic impact cannot; check the model's relabel and impact"
            ),
            Outcome::RelabelMismatch { step, distance } => write!(
                f,
                "the relabel at the impact of step {step} moves a contact point by {distance:.3e} m: the post-impact coordinates do not describe the pre-impact configuration; check the model's [impact] relabel"
            ),
            Outcome::StepLimit { step } => {
                let d = Options::default();
                write!(
                    f,
                    "no heel strike within the step's limits in step {step}: a phase ran for its longest time (`max_step_time`, {} s by default) or used up its integrator-step budget ({} trial steps by default; a stiff phase, such as a nearly massless body's, uses it up first)",
                    d.max_step_time, d.max_integrator_steps
                )
            }
            Outcome::IntegratorFailure { step, reason } => {
                write!(f, "integrator failure in step {step}: {reason}")
            }
        }
    }
}

/// One completed step (stance phase plus heel strike).
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Duration of the stance phase \[s\].
    pub step_period: f64,
    /// x of the striking contact at impact, along the slope \[m\].
    pub step_length: f64,
    /// step_length / step_period [m/s].
    pub speed: f64,
    /// Descriptors at the pre-impact state (e.g. alpha \[rad\]).
    pub descriptors: Vec<f64>,
    /// The declared velocity ratio of eps just before impact ([`Walker::velocity_ratio`],
    /// `theta2_dot / theta1_dot` for the paper's walker); NaN for a model without one.
    pub nu: f64,
    /// Total energy K + P just before impact \[J\], P measured from the height of the step's
    /// stance contact.
    pub energy_before: f64,
    /// Total energy just after impact \[J\], P measured from the new stance contact: the
    /// reference moves at the impact, so `energy_before - energy_after` is not the impact loss
    /// (see `impact_loss`).
    pub energy_after: f64,
    /// Kinetic energy lost in the impact, K- - K+ \[J\] (the configuration, and so P, does not
    /// change through it).
    pub impact_loss: f64,
    /// K+ / K- of the impact.
    pub eps: f64,
    /// State at the start of the step (post-impact of the previous one).
    pub start: State,
    /// Pre-impact state `[q; q']` (rad or m, then per s), just before the heel strike.
    pub pre: State,
    /// Post-impact state `[q; q']` (rad or m, then per s): the start of the next step.
    pub post: State,
    /// The phases of the step in order with their times (one for a one-phase model).
    pub phases: Vec<PhaseSpan>,
}

/// The allocation-free result of [`step`].
#[derive(Clone, Copy, Debug, PartialEq)]
// States are inline (no allocation per step), so the variants carrying two are large; boxing one
// would put a heap allocation into every step.
#[allow(clippy::large_enum_variant)]
pub enum StepOutcome {
    /// Heel strike after `t` seconds with pre-impact state `pre`, post-impact state `post`, and the
    /// striking contact's x at impact.
    Strike {
        /// Time into the step \[s\].
        t: f64,
        /// Pre-impact state `[q; q']` (rad or m, then per s).
        pre: State,
        /// Post-impact state `[q; q']`, relabelled to the new stance contact.
        post: State,
        /// x of the striking contact at impact, along the slope \[m\].
        step_length: f64,
        /// The phases of the step with their end times (one, ending at `t`, for a one-phase
        /// model).
        phases: PhaseLog,
    },
    /// The stance rate fell through 0: the walker rolls back.
    FellBackward {
        /// Time into the step \[s\].
        t: f64,
    },
    /// The stance coordinate rose through pi/2: the stance spoke lies on the slope.
    FellForward {
        /// Time into the step \[s\].
        t: f64,
    },
    /// The guard of the model's fall `fall` (an index of [`Walker::falls`]) fired.
    Fall {
        /// Index of the fall in [`Walker::falls`].
        fall: usize,
        /// Time into the step \[s\].
        t: f64,
    },
    /// A contact reached the ground where the model does not let it (see
    /// [`Outcome::ContactViolation`]).
    ContactViolation {
        /// Index of the contact in [`Walker::contact_names`].
        contact: usize,
        /// Time into the step \[s\].
        t: f64,
        /// The striking contact at or behind the stance contact: a scuff.
        scuff: bool,
    },
    /// The ground impulse on the new stance contact would pull (z component <= 0).
    ImpulsePulls {
        /// Time into the step \[s\].
        t: f64,
        /// Pre-impact state `[q; q']` (rad or m, then per s).
        pre: State,
    },
    /// The ground impulse on the stance contact through a transition's reset would pull.
    TransitionPulls {
        /// Index of the transition in [`Walker::transitions`].
        transition: usize,
        /// Time into the step \[s\].
        t: f64,
    },
    /// A pinned contact's lift-off would move it into the ground (see
    /// [`Outcome::LiftOffSlips`]).
    LiftOffSlips {
        /// Index of the contact in [`Walker::contact_names`].
        contact: usize,
        /// Time into the step \[s\].
        t: f64,
        /// The ground's tangential force on it at the lift-off \[N\].
        tangential: f64,
    },
    /// The stance contact's normal force fell through 0 ([`Options::unilateral`]).
    GroundPulls {
        /// Index of the stance contact in [`Walker::contact_names`].
        contact: usize,
        /// Time into the step \[s\].
        t: f64,
    },
    /// K+/K- = `eps` > 1 at the impact.
    ImpactGainsEnergy {
        /// Time into the step \[s\].
        t: f64,
        /// K+ / K- of the impact.
        eps: f64,
    },
    /// A contact point moved by `distance` \[m\] through the relabel.
    RelabelMismatch {
        /// Time into the step \[s\].
        t: f64,
        /// Largest distance a contact point moved through the relabel \[m\].
        distance: f64,
    },
    /// No heel strike within `max_step_time` (or the integrator's trial-step budget).
    StepLimit,
    /// The integrator failed (non-finite values, step-size underflow, bad input).
    IntegratorFailure {
        /// What went wrong, in the integrator's words.
        reason: &'static str,
    },
}

/// A strike closer than this to the stance contact, or behind it, is scuffing \[m\].
pub const SCUFF_DISTANCE: f64 = 1e-6;

/// Contact guards plus the two fall guards of one phase, and the guards of the transitions out
/// of it.
struct StanceGuards<'a> {
    w: &'a dyn Walker,
    contacts: usize,
    stance: usize,
    /// Whether the stance normal force is a guard ([`Options::unilateral`]).
    unilateral: bool,
    /// The phase whose flow runs.
    phase: usize,
    /// Per transition guard (after the others): the transition it fires.
    stops: [usize; MAX_EXITS],
    /// Number of transition guards.
    n_stops: usize,
    /// Per fall guard (after the transitions'): the fall it fires.
    falls: [usize; MAX_EXITS],
    /// Number of fall guards.
    n_falls: usize,
    /// Contacts the phase does not watch (bit i: contact i), their guards held at 1.
    unwatched: u32,
    /// The stance body's angle: coefficients on the coordinates and offset \[rad\].
    stance_angle: StanceAngle,
    /// The telescopic spokes loaded in the phase that have a contact at their tip (bit k:
    /// spring k): with [`Options::unilateral`] their smallest normal force is the guard.
    spokes: u32,
    /// The guards that fire rising (bit i: guard i), the others falling: fixed for the phase,
    /// so [`Guards::direction`], asked for every guard at every sample, reads a bit.
    rising: u32,
    /// The contacts pinned in the phase that no transition out of it lifts off (bit c: contact
    /// c): with [`Options::unilateral`] their normal forces join the guard.
    pins: u32,
    /// The transition guards that are forces of the phase's solve (bit i: the i-th transition
    /// out of the phase): their rates are central differences along the flow.
    force_stops: u32,
    /// The model pins contacts ([`Walker::pins_contacts`]): no contact is held but its pins.
    pins_model: bool,
}

/// The stance body's angle `sum_i a[i] q[i] + c` \[rad\], from [`Walker::stance_angle`].
#[derive(Clone, Copy)]
struct StanceAngle {
    a: Option<&'static [f64]>,
    /// The coordinate `a` picks alone (a 1 there, 0 elsewhere: the usual stance angle, one
    /// coordinate), so that the sum is that coordinate. (Only a non-finite other coordinate
    /// would tell the two apart, and the integrator stops at a non-finite state.)
    unit: Option<usize>,
    c: f64,
}

impl StanceAngle {
    fn of(w: &dyn Walker) -> Self {
        match w.stance_angle() {
            Some((a, c)) if a.len() == w.dof() => Self::from_weights(a, c),
            _ => StanceAngle {
                a: None,
                unit: Some(0),
                c: 0.0,
            },
        }
    }
    /// The angle `sum_i a[i] q[i] + c`.
    fn from_weights(a: &'static [f64], c: f64) -> Self {
        // One pass: the first 1 is the unit's coordinate if every other weight is 0.
        let (mut unit, mut others) = (None, false);
        for (k, &v) in a.iter().enumerate() {
            if v == 1.0 && unit.is_none() {
                unit = Some(k);
            } else if v != 0.0 {
                others = true;
            }
        }
        StanceAngle {
            a: Some(a),
            unit: unit.filter(|_| !others),
            c,
        }
    }
    /// `sum_i a[i] v[i]` over the coordinates' part of `v` (the first coordinate without `a`).
    fn dot(&self, v: &[f64]) -> f64 {
        match (self.unit, self.a) {
            (Some(k), _) => v[k],
            (None, Some(a)) => a.iter().zip(v).map(|(a, v)| a * v).sum(),
            (None, None) => v[0],
        }
    }
    /// The angle \[rad\] at the state `y`.
    fn angle(&self, y: &[f64]) -> f64 {
        self.dot(y) + self.c
    }
    /// Its rate \[rad/s\] at the state `y`.
    fn rate(&self, y: &[f64]) -> f64 {
        self.dot(&y[y.len() / 2..])
    }
}

impl<'a> StanceGuards<'a> {
    /// The guards of phase `phase`; `None` when they do not fit the integrator's guard arrays
    /// (more than [`MAX_EXITS`] transitions out of the phase, or [`MAX_GUARDS`] guards in all).
    fn new(
        w: &'a dyn Walker,
        contacts: usize,
        stance: usize,
        unilateral: bool,
        phase: usize,
    ) -> Option<Self> {
        // The transitions and falls out of the phase, and which of them fire rising.
        let (mut stops_rising, mut falls_rising) = (0u32, 0u32);
        let mut stops = [0; MAX_EXITS];
        let (mut n_stops, mut force_stops) = (0, 0u32);
        for (k, t) in w.transitions().iter().enumerate() {
            if t.from == phase {
                *stops.get_mut(n_stops)? = k;
                stops_rising |= u32::from(t.rising) << n_stops;
                force_stops |= u32::from(t.force_guard) << n_stops;
                n_stops += 1;
            }
        }
        // A pinned contact whose lift-off is a transition leaves the ground through it; the
        // others are watched by the unilateral guard. (The generated lift-off guards of a phase
        // are its pinned contacts' only force guards.)
        let lifted = |c: usize| {
            w.transitions()
                .iter()
                .any(|t| t.from == phase && t.force_guard && !w.pinned(t.to, c))
        };
        let pins_model = w.pins_contacts();
        let pins = if pins_model {
            (0..contacts.min(32))
                .filter(|&c| w.pinned(phase, c) && !lifted(c))
                .fold(0u32, |m, c| m | (1 << c))
        } else {
            0
        };
        let mut falls = [0; MAX_EXITS];
        let mut n_falls = 0;
        for (k, f) in w.falls().iter().enumerate() {
            if f.phases.contains(&phase) {
                *falls.get_mut(n_falls)? = k;
                falls_rising |= u32::from(f.rising) << n_falls;
                n_falls += 1;
            }
        }
        let unwatched = w.unwatched_contacts(phase);
        let mut guards = StanceGuards {
            w,
            contacts,
            stance,
            unilateral,
            phase,
            stops,
            n_stops,
            falls,
            n_falls,
            unwatched,
            stance_angle: StanceAngle::of(w),
            spokes: (0..w.spring_names().len().min(32))
                .filter(|&k| w.spring_acts(phase, k) && w.spoke_contact(k).is_some())
                .fold(0u32, |m, k| m | (1 << k)),
            rising: 0,
            pins,
            force_stops,
            pins_model,
        };
        let count = guards.first_stop() + guards.n_stops + guards.n_falls;
        if count > MAX_GUARDS {
            return None;
        }
        // Rising: the forward fall (the stance angle passing pi/2) and the transitions and falls
        // the model file declares rising.
        let first = guards.first_stop();
        let shifted = |bits: u32, by: usize| bits.checked_shl(by as u32).unwrap_or(0);
        guards.rising = shifted(1, guards.fell_forward())
            | shifted(stops_rising, first)
            | shifted(falls_rising, first + n_stops);
        Some(guards)
    }
    /// The first transition guard's index.
    fn first_stop(&self) -> usize {
        self.contacts + 2 + usize::from(self.unilateral)
    }
    /// The transition guard `guard` fires, if it is one.
    fn transition_of(&self, guard: usize) -> Option<usize> {
        let i = guard.checked_sub(self.first_stop())?;
        (i < self.n_stops).then(|| self.stops[i])
    }
    /// The fall `guard` fires, if it is a fall's.
    fn fall_of(&self, guard: usize) -> Option<usize> {
        let i = guard.checked_sub(self.first_stop() + self.n_stops)?;
        (i < self.n_falls).then(|| self.falls[i])
    }
    /// The transition and fall guards' values into `out`, and with the flow `dy` at `y` their
    /// rates into `rates`.
    fn stop_values(&self, y: &[f64], out: &mut [f64], mut rates: Option<(&mut [f64], &[f64])>) {
        let first = self.first_stop();
        for i in 0..self.n_stops {
            let k = self.stops[i];
            let [g, r] = self.w.transition_guard(k, y);
            out[first + i] = g;
            if let Some((rates, dy)) = rates.as_mut() {
                rates[first + i] = if self.force_stops & (1 << i) != 0 {
                    let force = |y: &[f64]| self.w.transition_guard(k, y)[0];
                    central_rate(y, dy, force)
                } else {
                    r
                };
            }
        }
        let first = first + self.n_stops;
        for i in 0..self.n_falls {
            let [g, r] = self.w.fall_guard(self.falls[i], y);
            out[first + i] = g;
            if let Some((rates, _)) = rates.as_mut() {
                rates[first + i] = r;
            }
        }
    }
    /// The guard of a lift-off transition out of the phase whose pinned contact's normal force
    /// is already below 0 at `y` (or at 0 and falling): it fires at once.
    fn lifts_at_once(&self, y: &State) -> Option<usize> {
        if self.force_stops == 0 {
            return None;
        }
        let mut dy = y.zeros_like();
        self.w.phase_flow(self.phase, y.as_ref(), dy.as_mut());
        (0..self.n_stops)
            .filter(|i| self.force_stops & (1 << i) != 0)
            .find(|&i| {
                let k = self.stops[i];
                let force = |y: &[f64]| self.w.transition_guard(k, y)[0];
                let f = force(y.as_ref());
                f < 0.0 || (f == 0.0 && central_rate(y.as_ref(), dy.as_ref(), force) <= 0.0)
            })
            .map(|i| self.first_stop() + i)
    }
    /// Whether the phase watches contact `c`.
    fn watched(&self, c: usize) -> bool {
        c >= 32 || self.unwatched & (1 << c) == 0
    }
    /// `f` of each contact the phase does not watch (its set bits only: nothing per guard
    /// evaluation for a phase that watches all).
    fn for_each_unwatched(&self, mut f: impl FnMut(usize)) {
        let mut bits = self.unwatched;
        while bits != 0 {
            f(bits.trailing_zeros() as usize);
            bits &= bits - 1;
        }
    }
    fn fell_backward(&self) -> usize {
        self.contacts
    }
    fn fell_forward(&self) -> usize {
        self.contacts + 1
    }
    /// The stance normal force's guard, after the falls (present when unilateral).
    fn ground_force(&self) -> usize {
        self.contacts + 2
    }
    /// The stance normal force \[N\] at `y` (one evaluation of the phase's flow).
    fn normal_force(&self, y: &[f64]) -> f64 {
        if self.spokes != 0 || self.pins != 0 {
            return self.spoke_normal(y).0;
        }
        if self.pins_model {
            // Nothing held here that the guard watches: it is held at 1 (a lifted pin is a
            // transition's guard, a phase without pins has no ground force).
            return 1.0;
        }
        self.w.stance_reaction_in(self.phase, y)[1]
    }
    /// The smallest normal force \[N\] of the loaded spokes' tips at `y`, and the contact at
    /// that tip (from the phase's constrained solve).
    fn spoke_normal(&self, y: &[f64]) -> (f64, usize) {
        let mut f = [[f64::NAN; 2]; 32];
        let ns = self.w.spring_names().len().min(32);
        self.w.spoke_forces(self.phase, y, &mut f[..ns]);
        let mut p = [[f64::NAN; 2]; 32];
        if self.pins != 0 {
            self.w
                .pin_forces(self.phase, y, &mut p[..self.contacts.min(32)]);
        }
        (0..ns)
            .filter(|k| self.spokes & (1 << k) != 0)
            .map(|k| (f[k][1], self.w.spoke_contact(k).unwrap_or(self.stance)))
            .chain(
                (0..self.contacts.min(32))
                    .filter(|c| self.pins & (1 << c) != 0)
                    .map(|c| (p[c][1], c)),
            )
            .fold((f64::INFINITY, self.stance), |best, c| {
                if c.0 < best.0 || c.0.is_nan() {
                    c
                } else {
                    best
                }
            })
    }
    /// Whether the phase has a normal force to watch: a stance contact at the origin, or loaded
    /// telescopic spokes.
    fn has_normal_force(&self) -> bool {
        self.stance < self.contacts || self.spokes != 0 || self.pins != 0
    }
    /// The contact whose normal force is the guard at `y`.
    fn pulling_contact(&self, y: &[f64]) -> usize {
        if self.spokes != 0 || self.pins != 0 {
            return self.spoke_normal(y).1;
        }
        self.stance
    }
    /// The stance normal force \[N\] at `y` whose flow `dy` is known (no flow evaluation; the
    /// loaded spokes' forces solve their phase's constrained dynamics again).
    fn normal_force_with(&self, y: &[f64], dy: &[f64]) -> f64 {
        if self.spokes != 0 || self.pins != 0 || self.pins_model {
            return self.normal_force(y);
        }
        let n = y.len() / 2;
        self.w.stance_reaction_with(y, &dy[n..])[1]
    }
    /// The normal force's rate \[N/s\] along the flow `dy` at `y`: a central difference over
    /// +-`NORMAL_FORCE_DT` of time (the force depends on the accelerations, so its exact rate
    /// would need the jerk).
    fn normal_force_rate(&self, y: &[f64], dy: &[f64]) -> f64 {
        central_rate(y, dy, |y| self.normal_force(y))
    }
    /// The guards after the contact heights: the stance contact's (never fires) and the falls.
    fn fall_guards(&self, y: &[f64], out: &mut [f64]) {
        if self.stance < self.contacts {
            out[self.stance] = 1.0;
        }
        self.for_each_unwatched(|c| out[c] = 1.0);
        out[self.fell_backward()] = self.stance_angle.rate(y);
        out[self.fell_forward()] = self.stance_angle.angle(y) - std::f64::consts::FRAC_PI_2;
    }
}

fn contact_points(w: &dyn Walker, x: &[f64], out: &mut [[f64; 2]; MAX_GUARDS]) {
    let n = w.contact_names().len();
    w.contact_positions(x, &mut out[..n]);
}

impl<S: OdeState> Guards<S> for StanceGuards<'_> {
    fn count(&self) -> usize {
        self.first_stop() + self.n_stops + self.n_falls
    }
    fn values(&self, _t: f64, y: &S, out: &mut [f64]) {
        self.w
            .contact_heights(y.as_ref(), &mut out[..self.contacts]);
        self.fall_guards(y.as_ref(), out);
        if self.unilateral {
            out[self.ground_force()] = self.normal_force(y.as_ref());
        }
        self.stop_values(y.as_ref(), out, None);
    }
    fn rhs_and_values(
        &self,
        _t: f64,
        y: &S,
        dy: &mut S,
        out: &mut [f64],
        rates: &mut [f64],
    ) -> bool {
        let n = self.contacts;
        let (y, dy) = (y.as_ref(), dy.as_mut());
        self.w
            .phase_flow_heights(self.phase, y, dy, &mut out[..n], &mut rates[..n]);
        self.fall_guards(y, out);
        // The stance guard is constant; the fall guards are the stance rate (its rate: the
        // stance acceleration) and the stance angle past pi/2 (its rate: the stance rate).
        if self.stance < n {
            rates[self.stance] = 0.0;
        }
        self.for_each_unwatched(|c| rates[c] = 0.0);
        rates[self.fell_backward()] = self.stance_angle.rate(dy);
        rates[self.fell_forward()] = self.stance_angle.rate(y);
        if self.unilateral {
            out[self.ground_force()] = self.normal_force_with(y, dy);
            rates[self.ground_force()] = self.normal_force_rate(y, dy);
        }
        self.stop_values(y, out, Some((rates, dy)));
        true
    }
    fn value(&self, i: usize, _t: f64, y: &S) -> f64 {
        let y = y.as_ref();
        if i < self.contacts {
            // The stance contact's and the unwatched contacts' guards are held at 1.
            return if i == self.stance || !self.watched(i) {
                1.0
            } else {
                self.w.contact_height(i, y)
            };
        }
        let mut g = [f64::NAN; MAX_GUARDS];
        let m = <Self as Guards<S>>::count(self).min(MAX_GUARDS);
        self.fall_guards(y, &mut g[..m]);
        if self.unilateral && i == self.ground_force() {
            return self.normal_force(y);
        }
        self.stop_values(y, &mut g[..m], None);
        g.get(i).copied().unwrap_or(f64::NAN)
    }
    fn direction(&self, i: usize) -> Direction {
        if i < MAX_GUARDS && self.rising & (1 << i) != 0 {
            Direction::Rising
        } else {
            Direction::Falling
        }
    }
}

/// The rate of `force` along the flow `dy` at `y`: a central difference over +-`NORMAL_FORCE_DT`
/// of time (a force depends on the accelerations, so its exact rate would need the jerk).
fn central_rate(y: &[f64], dy: &[f64], force: impl Fn(&[f64]) -> f64) -> f64 {
    let n = y.len();
    let (mut yp, mut ym) = (
        [0.0; crate::model::MAX_STATE],
        [0.0; crate::model::MAX_STATE],
    );
    for i in 0..n {
        yp[i] = y[i] + NORMAL_FORCE_DT * dy[i];
        ym[i] = y[i] - NORMAL_FORCE_DT * dy[i];
    }
    (force(&yp[..n]) - force(&ym[..n])) / (2.0 * NORMAL_FORCE_DT)
}

/// Time step \[s\] of the normal force's central-difference rate (its truncation error ~ dt^2
/// F''' / 6, rounding ~ 1e-16 F / dt: both far below what locating its zero needs).
const NORMAL_FORCE_DT: f64 = 1e-6;

/// Relative excess of K+ over K- beyond which an impact counts as gaining energy (rounding in the
/// impact map and the energies is ~1e-15).
const IMPACT_ENERGY_TOL: f64 = 1e-9;

/// Largest displacement of a contact point through the relabel, relative to the size of the
/// walker's contact layout (max(1 m, largest coordinate)), that counts as none.
const RELABEL_TOL: f64 = 1e-9;

/// How far the relabel moves the contact points [m]: the pre-impact points `pre` (from the old
/// stance contact) shifted to the new stance contact, the striking one, against the points of the
/// post-impact state, matched as sets (the relabel permutes the contacts' names): the largest
/// distance from a point of either set to the nearest point of the other.
fn relabel_mismatch(w: &dyn Walker, pre: &[[f64; 2]; MAX_GUARDS], post: &State) -> f64 {
    let n = w.contact_names().len();
    let mut after = [[0.0; 2]; MAX_GUARDS];
    contact_points(w, post, &mut after);
    let o = pre[w.strike()];
    let before = |i: usize| [pre[i][0] - o[0], pre[i][1] - o[1]];
    // Squared distances; one square root at the end.
    let nearest = |p: [f64; 2], set: &dyn Fn(usize) -> [f64; 2]| {
        (0..n).fold(f64::INFINITY, |m, j| {
            let q = set(j);
            let (dx, dz) = (p[0] - q[0], p[1] - q[1]);
            m.min(dx * dx + dz * dz)
        })
    };
    let mut worst = 0.0_f64;
    for i in 0..n {
        worst = worst.max(nearest(after[i], &before));
        worst = worst.max(nearest(before(i), &|j| after[j]));
    }
    worst.sqrt()
}

/// Whether [`relabel_mismatch`] is certainly at most `tol` \[m\]: every point of either set has
/// a point of the other within `tol * sqrt(1 - 1e-12)` (squared distances, the search for each
/// point stopping at the first such neighbour). True implies `relabel_mismatch <= tol` (a square
/// root is rounded correctly, so the margin covers it); false says only that the mismatch must
/// be computed.
///
/// The usual case is settled in one direction: each point after the relabel takes the first
/// point before it that is near and not yet taken. When all n find one, the pairs are a
/// bijection between the two sets of n points, so every point before has its partner after
/// within the distance too, and the second search is not needed. Only when that greedy pairing
/// fails (which proves nothing: two points after may be near one point before) are both
/// directions searched as described above.
fn relabel_within(w: &dyn Walker, pre: &[[f64; 2]; MAX_GUARDS], post: &State, tol: f64) -> bool {
    let n = w.contact_names().len();
    let mut after = [[0.0; 2]; MAX_GUARDS];
    contact_points(w, post, &mut after);
    let o = pre[w.strike()];
    // Point j before the relabel, shifted to the new stance contact (computed where compared:
    // each is compared about once).
    let before = |j: usize| [pre[j][0] - o[0], pre[j][1] - o[1]];
    let t2 = tol * tol * (1.0 - 1e-12);
    let close = |p: &[f64; 2], q: &[f64; 2]| {
        let (dx, dz) = (p[0] - q[0], p[1] - q[1]);
        dx * dx + dz * dz <= t2
    };
    let after = &after[..n];
    // Bit j: point j before is taken (n <= MAX_GUARDS = 32). Each search starts after the
    // previous partner and wraps around: a relabel that renumbers the contacts by a shift (the
    // frames exchanged) then finds each next partner at the first try.
    let (mut taken, mut next) = (0u32, 0usize);
    let paired = after.iter().all(|p| {
        let free = (next..n)
            .chain(0..next)
            .find(|&j| taken & (1 << j) == 0 && close(p, &before(j)));
        free.map(|j| {
            taken |= 1 << j;
            next = j + 1;
        })
        .is_some()
    });
    paired
        || (after.iter().all(|p| (0..n).any(|j| close(p, &before(j))))
            && (0..n).all(|j| after.iter().any(|q| close(&before(j), q))))
}

/// Index of the contact at the origin (the stance contact), if any.
pub fn stance_contact(w: &dyn Walker, x: &State) -> Option<usize> {
    let n = w.contact_names().len();
    if n > MAX_GUARDS {
        return None;
    }
    // The first contact, where the derivation shows it to be at the origin at every state: what
    // the search of the points below would find, without computing them.
    if n > 0 && w.origin_contact() == Some(0) {
        return Some(0);
    }
    let mut c = [[0.0; 2]; MAX_GUARDS];
    contact_points(w, x, &mut c);
    at_origin(&c[..n])
}

/// Index of the contact point at the origin, if any.
fn at_origin(c: &[[f64; 2]]) -> Option<usize> {
    c.iter()
        .position(|p| p[0].abs() < 1e-12 && p[1].abs() < 1e-12)
}

/// Kinetic plus potential energy \[J\] (the model's, every spring counted).
pub fn total_energy(w: &dyn Walker, x: &State) -> f64 {
    let [k, v] = w.energy(x);
    k + v
}

/// Kinetic plus potential energy \[J\] in phase `phase`: only the springs acting there
/// ([`Walker::phase_energy`]; a spring leg whose foot is up has no energy).
pub fn total_energy_in(w: &dyn Walker, phase: usize, x: &State) -> f64 {
    let [k, v] = w.phase_energy(phase, x.as_ref());
    k + v
}

/// One stance phase from `x0` and its heel strike; `observer` sees every accepted integrator
/// point and the dense output every [`Options::record_every`] seconds (t from 0).
/// Allocation-free.
pub fn step_observed(
    w: &dyn Walker,
    x0: &State,
    opts: &Options,
    observer: &mut impl FnMut(f64, &State),
) -> StepOutcome {
    let mut see = |_: usize, t: f64, y: &State| observer(t, y);
    step_counted(w, x0, opts, Some(&mut see), &mut Stats::default())
}

/// [`step_observed`] with the observer also told the phase (an index of
/// [`Walker::phase_names`]) whose flow produced each point; a reset's pre- and post-reset states
/// both appear, at the same time, with their phases. Allocation-free.
pub fn step_observed_phases(
    w: &dyn Walker,
    x0: &State,
    opts: &Options,
    observer: &mut impl FnMut(usize, f64, &State),
) -> StepOutcome {
    step_counted(w, x0, opts, Some(observer), &mut Stats::default())
}

/// One step as [`step`], also returning the integrator's work: accepted and rejected steps and
/// right-hand-side evaluations over the whole stance phase (summed over the restarts after an
/// ignored scuff). Allocation-free.
pub fn step_with_stats(w: &dyn Walker, x0: &State, opts: &Options) -> (StepOutcome, Stats) {
    let mut stats = Stats::default();
    let out = step_counted(w, x0, opts, None::<&mut fn(usize, f64, &State)>, &mut stats);
    (out, stats)
}

fn step_counted<F: FnMut(usize, f64, &State)>(
    w: &dyn Walker,
    x0: &State,
    opts: &Options,
    observer: Option<&mut F>,
    stats: &mut Stats,
) -> StepOutcome {
    run_phases(w, x0, w.section_phase(), false, opts, observer, stats)
}

/// From the post-heel-strike state `x0` (phase 0) to the model's Poincare section
/// ([`Walker::section_phase`]): the state just after the reset into that phase, or how the
/// partial step ended. The state itself for a section just after the heel strike (the default).
pub fn to_section(w: &dyn Walker, x0: &State, opts: &Options) -> Result<State, Box<StepOutcome>> {
    if w.section_phase() == 0 {
        return Ok(*x0);
    }
    let none = None::<&mut fn(usize, f64, &State)>;
    match run_phases(w, x0, 0, true, opts, none, &mut Stats::default()) {
        StepOutcome::Strike { post, .. } => Ok(post),
        other => Err(Box::new(other)),
    }
}

/// A step from `x0` in phase `start` to the reset into the section phase after a heel strike
/// (`struck`: the heel strike already happened, as for [`to_section`]).
fn run_phases<F: FnMut(usize, f64, &State)>(
    w: &dyn Walker,
    x0: &State,
    start: usize,
    struck: bool,
    opts: &Options,
    observer: Option<&mut F>,
    stats: &mut Stats,
) -> StepOutcome {
    let n = w.contact_names().len();
    if n + 3 > MAX_GUARDS {
        return StepOutcome::IntegratorFailure {
            reason: "too many contacts for the integrator's guard limit",
        };
    }
    let dof = w.dof();
    if x0.len() != 2 * dof {
        return StepOutcome::IntegratorFailure {
            reason: "the state's length is not twice the model's number of coordinates",
        };
    }
    // A start in a phase with locks is moved onto its manifold (the return map's perturbations
    // in Newton's differences may leave it).
    // (Projected where the phases start from, `y0`: one copy of the state, not two.)
    let mut y0 = *x0;
    w.phase_project(start, &mut y0);
    let x0 = &y0;
    // The start's contact points, in the buffer the heel strike's points later take (one
    // zeroed array, not two): they are not valid as those until a strike writes them.
    let mut strike_points = StrikePoints::none();
    let (strike, ignore_scuffing) = (w.strike(), w.ignore_scuffing());
    let strikes_first = w.strikes_in(start);
    // The points are needed here only for the scuff rule (where the striking contact is).
    let scuff_rule = ignore_scuffing && strikes_first;
    let c0: &[[f64; 2]] = if scuff_rule {
        let c = strike_points.all_points();
        contact_points(w, x0, c);
        &c[..n]
    } else {
        &[]
    };
    // A model that pins contacts holds one only where a phase pins it.
    let stance = if w.pins_contacts() {
        usize::MAX
    } else if scuff_rule {
        at_origin(c0).unwrap_or(usize::MAX)
    } else {
        stance_contact(w, x0).unwrap_or(usize::MAX)
    };
    let section = w.section_phase();
    let Some(mut guards) = StanceGuards::new(w, n, stance, opts.unilateral, start) else {
        return TOO_MANY_GUARDS;
    };

    // Contacts that start on the ground: one moving into it is a violation right away (its guard
    // would stay disarmed by the no-re-arm rule). One evaluation gives the flow and every
    // guard's value and rate (the contacts' heights first); the first phase's solve starts from
    // it rather than evaluating the same point again.
    let mut dx0 = x0.zeros_like();
    let (mut z0, mut zdot0) = ([0.0; MAX_GUARDS], [0.0; MAX_GUARDS]);
    let m = Guards::<State>::count(&guards);
    guards.rhs_and_values(0.0, x0, &mut dx0, &mut z0[..m], &mut zdot0[..m]);
    stats.rhs_evals += 1;
    for i in 0..n {
        let scuff_allowed = scuff_rule && i == strike && c0[i][0] <= 0.0;
        if i != stance
            && guards.watched(i)
            && !scuff_allowed
            && z0[i].abs() < 1e-9
            && zdot0[i] < -1e-9
        {
            return StepOutcome::ContactViolation {
                contact: i,
                t: 0.0,
                scuff: false,
            };
        }
    }

    // Accelerations that cannot be computed at the start (a mass matrix without inverse, such as
    // crossed_frames with r = 0: the swing frame has no inertia and its damper torque no
    // finite effect) end the step before it starts, saying why.
    if !dx0.iter().all(|v| v.is_finite()) {
        return StepOutcome::IntegratorFailure {
            reason: "the stance accelerations are not finite at the start state: the mass matrix is singular (a body without mass or inertia, such as a zero radius or inertia parameter), or a parameter or the start state is out of scale (a rate of 1e300 rad/s squares to infinity)",
        };
    }

    // A stance rate that starts negative, or at zero and decreasing, is a fall at once: the
    // fall guard starts on its triggering side and could never arm.
    let (rate0, acc0) = (guards.stance_angle.rate(x0), guards.stance_angle.rate(&dx0));
    if rate0 < 0.0 || (rate0 == 0.0 && acc0 <= 0.0) {
        return StepOutcome::FellBackward { t: 0.0 };
    }
    // Likewise a stance angle already at or past pi/2 is a fall forward at once (a start a
    // whole turn off, theta1 = -0.271 + 2 pi, walked on with its fall guard disarmed and its
    // descriptors a half turn off).
    if guards.stance_angle.angle(x0) >= std::f64::consts::FRAC_PI_2 {
        return StepOutcome::FellForward { t: 0.0 };
    }
    // Likewise a normal force that starts negative (or at zero and falling) lifts off at once.
    if guards.unilateral && guards.has_normal_force() {
        let f = guards.normal_force_with(x0, &dx0);
        if f < 0.0 || (f == 0.0 && guards.normal_force_rate(x0, &dx0) <= 0.0) {
            return StepOutcome::GroundPulls {
                contact: guards.pulling_contact(x0.as_ref()),
                t: 0.0,
            };
        }
    }

    // Phase by phase: each runs its flow until an event; a joint stop's transition resets the
    // state and the next phase starts where it ended; the heel strike ends the step.
    let mut obs = observer.map(|o| o as &mut Observer<'_>);
    // (The guards stay where they were built: no move into a tuple.)
    let (mut t_start, mut log) = (0.0, PhaseLog::default());
    // The heel strike's pre-impact state and step length, once it happened (a section inside the
    // step: the step goes on past it to the section).
    let mut strike_done: Option<(State, f64)> = if struck { Some((*x0, 0.0)) } else { None };
    // The start's sample, for the first phase's solve only.
    let mut first = Some(StartSample {
        dy: dx0.as_ref(),
        values: &z0,
        rates: &zdot0,
    });
    loop {
        // The phase in a state type of the model's own size where there is one: a fixed
        // array is copied and looped over at its compile-time length (the fixed-capacity State of
        // 32 values costs about three times as much per integrator step).
        let o = obs.as_deref_mut();
        let sp = &mut strike_points;
        sp.known = Known::Nothing;
        let f = first.take();
        let phase = match dof {
            1 => stance_phase(w, &guards, array::<2>(&y0), t_start, f, opts, o, stats, sp),
            2 => stance_phase(w, &guards, array::<4>(&y0), t_start, f, opts, o, stats, sp),
            3 => stance_phase(w, &guards, array::<6>(&y0), t_start, f, opts, o, stats, sp),
            4 => stance_phase(w, &guards, array::<8>(&y0), t_start, f, opts, o, stats, sp),
            _ => stance_phase(w, &guards, y0, t_start, f, opts, o, stats, sp),
        };
        let stop = match phase {
            Ok(stop) => stop,
            Err((contact, t)) => {
                return StepOutcome::ContactViolation {
                    contact,
                    t,
                    scuff: true,
                }
            }
        };
        // (The event's state borrowed where it lies, not moved out.)
        let (guard, t, y) = match &stop {
            &Stop::Event { guard, t, ref y } => (guard, t, y),
            Stop::End { .. } | Stop::StepLimit { .. } => return StepOutcome::StepLimit,
            Stop::StepSizeUnderflow { .. } => {
                return StepOutcome::IntegratorFailure {
                    reason: "step size underflow",
                }
            }
            Stop::NonFinite { .. } => {
                return StepOutcome::IntegratorFailure {
                    reason: "non-finite state or guard",
                }
            }
            Stop::InvalidInput { reason } => return StepOutcome::IntegratorFailure { reason },
        };
        if guard == guards.fell_backward() {
            return StepOutcome::FellBackward { t };
        } else if guard == guards.fell_forward() {
            return StepOutcome::FellForward { t };
        } else if guards.unilateral && guard == guards.ground_force() {
            return StepOutcome::GroundPulls {
                contact: guards.pulling_contact(y.as_ref()),
                t,
            };
        } else if let Some(fall) = guards.fall_of(guard) {
            return StepOutcome::Fall { fall, t };
        }
        if !log.push(guards.phase, t) {
            return StepOutcome::IntegratorFailure {
                reason: "more phases in one step than the simulator records (a phase graph that cycles inside the step)",
            };
        }
        if let Some(k) = guards.transition_of(guard) {
            let mut post = y.zeros_like();
            if let Some(end) = transition(w, k, t, y, &mut post) {
                return end;
            }
            let to = w.transitions()[k].to;
            if w.transitions()[k].force_guard {
                if let Some(end) = slips_at_lift_off(w, guards.phase, to, t, &post) {
                    return end;
                }
            }
            let Some(next) = StanceGuards::new(w, n, guards.stance, opts.unilateral, to) else {
                return TOO_MANY_GUARDS;
            };
            // Exactly on the new phase's manifold (the guard left the lock within the event
            // tolerance).
            w.phase_project(to, post.as_mut());
            if let Some(end) = pulls_at_once(&next, &post, t) {
                return end;
            }
            if let (true, Some((pre, step_length))) = (to == section, strike_done) {
                return StepOutcome::Strike {
                    t,
                    pre,
                    post,
                    step_length,
                    phases: log,
                };
            }
            (guards, t_start, y0) = (next, t, post);
            continue;
        }
        if guard != strike || !w.strikes_in(guards.phase) {
            return StepOutcome::ContactViolation {
                contact: guard,
                t,
                scuff: false,
            };
        }
        log.mark_strike();
        let out = heel_strike(w, t, y, &strike_points, log);
        if section == 0 {
            return out;
        }
        // A section inside the step: on from the heel strike in the first phase, the new stance
        // contact at the origin.
        let StepOutcome::Strike {
            pre,
            post,
            step_length,
            ..
        } = out
        else {
            return out;
        };
        strike_done = Some((pre, step_length));
        let stance = stance_contact(w, &post)
            .filter(|_| !w.pins_contacts())
            .unwrap_or(usize::MAX);
        let Some(first) = StanceGuards::new(w, n, stance, opts.unilateral, 0) else {
            return TOO_MANY_GUARDS;
        };
        if let Some(end) = pulls_at_once(&first, &post, t) {
            return end;
        }
        (guards, t_start, y0) = (first, t, post);
    }
}

/// The plastic reset of transition `k` at `t` from `y` into `post`; the step's end when the reset
/// is singular, pulls on the ground or gains energy.
fn transition(
    w: &dyn Walker,
    k: usize,
    t: f64,
    y: &State,
    post: &mut State,
) -> Option<StepOutcome> {
    if !w.transitions()[k].plastic {
        // Constraints released: the state goes on.
        *post = *y;
        return None;
    }
    if !w.transition_reset(k, y, post) {
        return Some(StepOutcome::IntegratorFailure {
            reason: "a transition's reset is singular or not finite",
        });
    }
    if w.transition_impulse(k, y)[1] < 0.0 {
        return Some(StepOutcome::TransitionPulls { transition: k, t });
    }
    gains_energy(w, t, y, post)
}

/// [`StepOutcome::ImpactGainsEnergy`] when the plastic impact at `t` from `pre` to `post` gains
/// kinetic energy (K+/K- > 1 beyond rounding).
fn gains_energy(w: &dyn Walker, t: f64, pre: &State, post: &State) -> Option<StepOutcome> {
    let (k_pre, k_post) = (w.kinetic_energy(pre), w.kinetic_energy(post));
    let eps = k_post / k_pre;
    (eps > 1.0 + IMPACT_ENERGY_TOL).then_some(StepOutcome::ImpactGainsEnergy { t, eps })
}

/// The released contacts' height acceleration \[m/s^2\] below which a lift-off would press a
/// contact into the ground: the central difference of its height rate is good to about 1e-9, and
/// a released contact that leaves the ground tangentially starts with 0.
const LIFT_OFF_TOL: f64 = 1e-6;

/// At a lift-off at `t` from phase `from` into `to` (state `y`, continuous): each contact `from`
/// pins and `to` releases must move up, or at least not into the ground (its height's
/// acceleration in `to` at least `-LIFT_OFF_TOL`); otherwise the step ends as
/// [`StepOutcome::LiftOffSlips`].
fn slips_at_lift_off(
    w: &dyn Walker,
    from: usize,
    to: usize,
    t: f64,
    y: &State,
) -> Option<StepOutcome> {
    let n = w.contact_names().len().min(MAX_GUARDS);
    let mut dy = y.zeros_like();
    let (mut z, mut zdot) = ([0.0; MAX_GUARDS], [0.0; MAX_GUARDS]);
    w.phase_flow_heights(to, y.as_ref(), dy.as_mut(), &mut z[..n], &mut zdot[..n]);
    let mut forces = [[f64::NAN; 2]; MAX_GUARDS];
    w.pin_forces(from, y.as_ref(), &mut forces[..n]);
    for c in (0..n).filter(|&c| w.pinned(from, c) && !w.pinned(to, c)) {
        let rate = |y: &[f64]| {
            let (mut d, mut z, mut zdot) = (
                [0.0; crate::model::MAX_STATE],
                [0.0; MAX_GUARDS],
                [0.0; MAX_GUARDS],
            );
            w.phase_flow_heights(to, y, &mut d[..y.len()], &mut z[..n], &mut zdot[..n]);
            zdot[c]
        };
        let zdd = central_rate(y.as_ref(), dy.as_ref(), rate);
        if zdd < -LIFT_OFF_TOL || zdd.is_nan() {
            return Some(StepOutcome::LiftOffSlips {
                contact: c,
                t,
                tangential: forces[c][0],
            });
        }
    }
    None
}

/// With [`Options::unilateral`], a phase entered at `t` from `y` whose watched normal force
/// starts below 0 (or at 0 and falling): the ground would pull at once, an event the guard
/// (armed by a crossing) could not see.
fn pulls_at_once(guards: &StanceGuards, y: &State, t: f64) -> Option<StepOutcome> {
    if !(guards.unilateral && guards.has_normal_force()) {
        return None;
    }
    let mut dy = y.zeros_like();
    guards.w.phase_flow(guards.phase, y.as_ref(), dy.as_mut());
    let f = guards.normal_force_with(y.as_ref(), dy.as_ref());
    (f < 0.0 || (f == 0.0 && guards.normal_force_rate(y.as_ref(), dy.as_ref()) <= 0.0)).then(|| {
        StepOutcome::GroundPulls {
            contact: guards.pulling_contact(y.as_ref()),
            t,
        }
    })
}

/// A phase's guards do not fit the integrator's arrays (see [`StanceGuards::new`]).
const TOO_MANY_GUARDS: StepOutcome = StepOutcome::IntegratorFailure {
    reason: "too many contacts and transition guards in a phase for the integrator's guard limit",
};

/// The heel strike at `t` from the pre-impact state `y` (its contact points in `known`, as far
/// as the scuff test computed them), ending the step.
fn heel_strike(
    w: &dyn Walker,
    t: f64,
    y: &State,
    known: &StrikePoints,
    phases: PhaseLog,
) -> StepOutcome {
    // The points the strike needs (every contact's where `needs_all_points`, else the striking
    // contact's distance along the slope alone), filled here only where the scuff test did not
    // leave them.
    let own;
    let known = if known.known == Known::Nothing {
        let mut filled = StrikePoints::none();
        filled.fill(w, y);
        own = filled;
        &own
    } else {
        known
    };
    let step_length = known.strike_x;
    let points = known.all.as_ref().filter(|_| known.known == Known::All);
    // A continuous event (a massless leg touching down) has no impulse to check.
    let impulse_z = if w.impact_is_continuous() {
        None
    } else {
        Some(w.strike_normal_impulse(y))
    };
    if impulse_z.is_some_and(|z| z <= 0.0) {
        return StepOutcome::ImpulsePulls { t, pre: *y };
    }
    let mut post = y.zeros_like();
    w.impact(y, &mut post);
    // (A NaN impulse passes the test above: parameters that overflow, such as
    // r = 1e160 m, make the impact itself non-finite.)
    if !impulse_z.is_none_or(f64::is_finite) || !post.as_ref().iter().all(|v| v.is_finite()) {
        return StepOutcome::IntegratorFailure {
            reason: "the impact map gave a non-finite state",
        };
    }
    if let Some(gains) = gains_energy(w, t, y, &post) {
        return gains;
    }
    // The relabel's checks, which need every point (`needs_all_points`).
    if let Some(c) = points {
        if let Some(mismatch) = relabel_checks(w, t, c, &post) {
            return mismatch;
        }
    }
    StepOutcome::Strike {
        t,
        pre: *y,
        post,
        step_length,
        phases,
    }
}

/// The heel strike's relabel checks at `t` from the contact points `c` before the impact to
/// the state `post` after it: [`StepOutcome::RelabelMismatch`] where the relabel does not put
/// the contacts where they were (pinned contacts at the origin; every contact on a contact's
/// point unless the derivation proves the relabel).
fn relabel_checks(
    w: &dyn Walker,
    t: f64,
    c: &[[f64; 2]; MAX_GUARDS],
    post: &State,
) -> Option<StepOutcome> {
    let n = w.contact_names().len();
    let tol = || {
        let scale = c[..n]
            .iter()
            .fold(1.0_f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        RELABEL_TOL * scale
    };
    // The contacts the first phase pins must be where the relabel puts the striking one: at the
    // origin (the next step's start is projected onto them, which would drag any other there).
    if w.pins_contacts() {
        let mut after = [[0.0; 2]; MAX_GUARDS];
        contact_points(w, post, &mut after);
        let off = (0..n)
            .filter(|&k| w.pinned(0, k))
            .fold(0.0_f64, |m, k| m.max(after[k][0].hypot(after[k][1])));
        if off > tol() {
            return Some(StepOutcome::RelabelMismatch { t, distance: off });
        }
    }
    // The quick test settles every strike whose relabel is right; only the others need the
    // mismatch itself (the same decision: see `relabel_within`). Where the derivation proves
    // the relabel (`Walker::relabel_is_exact`), the points match to rounding at every finite
    // state and the test is skipped.
    if !w.relabel_is_exact() && !relabel_within(w, c, post, tol()) {
        let distance = relabel_mismatch(w, c, post);
        if distance > tol() {
            return Some(StepOutcome::RelabelMismatch { t, distance });
        }
    }
    None
}

/// What sees the integrator's points of a stance phase: (time into the step [s], state).
type Observer<'a> = dyn FnMut(usize, f64, &State) + 'a;

/// `x` as an array of `N` (its length is N: the model's 2n).
fn array<const N: usize>(x: &State) -> [f64; N] {
    let mut a = [0.0; N];
    for (a, v) in a.iter_mut().zip(x.iter()) {
        *a = *v;
    }
    a
}

/// `y` as a [`State`] (its length is at most `MAX_STATE`: it came from one).
fn to_state<S: OdeState>(y: &S) -> State {
    State::from_slice(y.as_ref()).unwrap_or_default()
}

/// The integrator's stop in the simulator's [`State`].
fn stop_to_state<S: OdeState>(stop: Stop<S>) -> Stop<State> {
    match stop {
        Stop::Event { guard, t, y } => Stop::Event {
            guard,
            t,
            y: to_state(&y),
        },
        Stop::End { t, y } => Stop::End { t, y: to_state(&y) },
        Stop::StepLimit { t, y } => Stop::StepLimit { t, y: to_state(&y) },
        Stop::StepSizeUnderflow { t, y } => Stop::StepSizeUnderflow { t, y: to_state(&y) },
        Stop::NonFinite { t } => Stop::NonFinite { t },
        Stop::InvalidInput { reason } => Stop::InvalidInput { reason },
    }
}

/// The contact points at a heel strike \[m\] (the scuff test computes them; the strike needs them
/// again), as far as `known` says, once computed at the phase's final stop.
struct StrikePoints {
    /// Every contact's point, where a strike needs them ([`needs_all_points`]) or the scuff
    /// rule does: not built (512 zeroed bytes) in a step that needs only `strike_x`.
    all: Option<[[f64; 2]; MAX_GUARDS]>,
    /// The striking contact's distance along the slope [m].
    strike_x: f64,
    known: Known,
}

impl StrikePoints {
    /// Nothing known yet.
    fn none() -> Self {
        Self {
            all: None,
            strike_x: f64::NAN,
            known: Known::Nothing,
        }
    }

    /// The buffer of every contact's point (zeroed the first time).
    fn all_points(&mut self) -> &mut [[f64; 2]; MAX_GUARDS] {
        self.all.get_or_insert([[0.0; 2]; MAX_GUARDS])
    }

    /// The points a heel strike needs at `y`: every contact's, or the striking contact's
    /// distance along the slope alone ([`needs_all_points`]). Returns that distance [m].
    fn fill(&mut self, w: &dyn Walker, y: &[f64]) -> f64 {
        let strike = w.strike();
        if needs_all_points(w) {
            let c = self.all_points();
            contact_points(w, y, c);
            self.strike_x = c[strike][0];
            self.known = Known::All;
        } else {
            self.strike_x = w.contact_x(strike, y);
            self.known = Known::Strike;
        }
        self.strike_x
    }
}

/// Which of [`StrikePoints`]' points hold the strike's.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Known {
    Nothing,
    /// The striking contact's distance along the slope alone.
    Strike,
    All,
}

/// Whether a heel strike needs every contact point, not the striking one's alone: for the
/// relabel check, unless the derivation proves the relabel, and for the pinned contacts.
fn needs_all_points(w: &dyn Walker) -> bool {
    w.pins_contacts() || !w.relabel_is_exact()
}

/// The stance flow from `x0` to the first event that ends the step, in the state type `S`:
/// restarted after an ignored scuff, `Err((contact, t))` for a scuff that is a violation.
#[allow(clippy::too_many_arguments)]
fn stance_phase<S: OdeState>(
    w: &dyn Walker,
    guards: &StanceGuards<'_>,
    x0: S,
    t_start: f64,
    mut first: Option<StartSample<'_>>,
    opts: &Options,
    mut observer: Option<&mut Observer<'_>>,
    stats: &mut Stats,
    strike_points: &mut StrikePoints,
) -> Result<Stop<State>, (usize, f64)> {
    let (strike, ignore_scuffing) = (w.strike(), w.ignore_scuffing());
    let mut integ = Integrator::<S>::new(opts.integrator(observer.is_some()));
    let phase = guards.phase;
    let ode = |_t: f64, y: &S, dy: &mut S| w.phase_flow(phase, y.as_ref(), dy.as_mut());
    let (mut t0, mut y0) = (t_start, x0);
    // Only the phase the heel strike ends has the strike guard; elsewhere the striking contact
    // must clear the ground.
    let strikes_here = w.strikes_in(phase);
    // A pinned contact whose normal force is already below 0 where the phase starts (a heel
    // strike into a stance the ground cannot hold) lifts off at once.
    if guards.force_stops != 0 {
        if let Some(guard) = guards.lifts_at_once(&to_state(&x0)) {
            return Ok(Stop::Event {
                guard,
                t: t_start,
                y: to_state(&x0),
            });
        }
    }
    loop {
        // The guards' values at (t0, y0) come with the solve's first flow evaluation.
        let arming = Arming::after_reset_in_solve(&y0);
        // The caller's sample is at (t_start, x0): only the first solve starts there.
        let f = first.take();
        let end = opts.max_step_time;
        let stop = match observer.as_deref_mut() {
            Some(obs) => {
                let mut see = |t: f64, y: &S| obs(phase, t, &to_state(y));
                integ.solve_from(&ode, guards, t0, y0, f.as_ref(), end, arming, &mut see)
            }
            None => integ.solve_from(
                &ode,
                guards,
                t0,
                y0,
                f.as_ref(),
                end,
                arming,
                &mut |_, _| {},
            ),
        };
        let s = integ.stats();
        stats.accepted += s.accepted;
        stats.rejected += s.rejected;
        stats.rhs_evals += s.rhs_evals;
        stats.dense_steps += s.dense_steps;
        // A strike at or behind the stance contact is scuffing: by the model's convention either
        // ignored (the contact passes through the ground and must come back up and land in
        // front) or a contact violation.
        if let Stop::Event { guard, t, y } = &stop {
            if *guard == strike && strikes_here {
                // Within 1 um of the stance contact counts as at it: the striking contact then
                // meets the ground where the stance contact already is (a spoke passing another).
                if strike_points.fill(w, y.as_ref()) <= SCUFF_DISTANCE {
                    strike_points.known = Known::Nothing;
                    if ignore_scuffing && *t > t0 {
                        (t0, y0) = (*t, *y);
                        continue;
                    }
                    return Err((*guard, *t));
                }
            }
        }
        return Ok(stop_to_state(stop));
    }
}

/// One stance phase and heel strike from the post-impact state `x0` (allocation-free).
pub fn step(w: &dyn Walker, x0: &State, opts: &Options) -> StepOutcome {
    step_counted(
        w,
        x0,
        opts,
        None::<&mut fn(usize, f64, &State)>,
        &mut Stats::default(),
    )
}

/// The phase a step's heel strike ended, from its log (the model's [`Walker::strike_phase`]
/// where the log has none).
pub fn strike_phase(w: &dyn Walker, phases: &PhaseLog) -> usize {
    phases.strike_phase().unwrap_or(w.strike_phase())
}

/// A multi-step run.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Completed steps, in order.
    pub steps: Vec<StepRecord>,
    /// How the run ended.
    pub outcome: Outcome,
    /// (global time \[s\], state, total energy \[J\]) at every accepted integrator point, if
    /// recorded; at each impact both the pre- and the post-impact state appear at the same time.
    pub trajectory: Option<Vec<(f64, State, f64)>>,
}

fn record(
    w: &dyn Walker,
    start: &State,
    t: f64,
    pre: &State,
    post: &State,
    step_length: f64,
    phases: &PhaseLog,
) -> StepRecord {
    let mut d = vec![0.0; w.descriptor_names().len()];
    w.descriptors(pre, &mut d);
    let nu = w.velocity_ratio().map_or(f64::NAN, |r| r.of(w.dof(), pre));
    // The heel strike's own post-impact state: `post` unless the section is inside the step.
    let mut struck = *post;
    if w.section_phase() != 0 {
        w.impact(pre, &mut struck);
    }
    let [k0, _] = w.energy(pre);
    let [k1, _] = w.energy(&struck);
    StepRecord {
        step_period: t,
        step_length,
        speed: step_length / t,
        descriptors: d,
        nu,
        energy_before: total_energy_in(w, strike_phase(w, phases), pre),
        energy_after: total_energy_in(w, 0, &struck),
        impact_loss: k0 - k1,
        eps: k1 / k0,
        start: *start,
        pre: *pre,
        post: *post,
        phases: phases.spans().collect(),
    }
}

/// Takes up to `steps` steps from the post-impact state `x0`.
pub fn simulate(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
    record_trajectory: bool,
) -> Simulation {
    simulate_reporting(
        w,
        x0,
        steps,
        opts,
        record_trajectory,
        &crate::progress::NoProgress,
    )
}

/// [`simulate`], reporting each step taken to `progress` (stage "simulate", `steps` units; a
/// fall ends the stage early).
pub fn simulate_reporting(
    w: &dyn Walker,
    x0: &State,
    steps: usize,
    opts: &Options,
    record_trajectory: bool,
    progress: &dyn crate::progress::Progress,
) -> Simulation {
    progress.start("simulate", steps as u64);
    // Capacity grows with the walk: `steps` is a limit, not a promise (a walker may fall at once).
    let mut records = Vec::with_capacity(steps.min(1024));
    let mut traj: Option<Vec<(f64, State, f64)>> = record_trajectory.then(Vec::new);
    let mut x = *x0;
    let mut t_global = 0.0;
    let mut outcome = Outcome::Walking;
    for k in 0..steps {
        let out = match traj.as_mut() {
            Some(v) => step_observed_phases(w, &x, opts, &mut |phase, t, y| {
                v.push((t_global + t, *y, total_energy_in(w, phase, y)))
            }),
            None => step(w, &x, opts),
        };
        let StepOutcome::Strike {
            t,
            pre,
            post,
            step_length,
            phases,
        } = out
        else {
            outcome = Outcome::of_step(w, k, &out).unwrap_or(Outcome::Walking);
            break;
        };
        records.push(record(w, &x, t, &pre, &post, step_length, &phases));
        t_global += t;
        if let Some(v) = traj.as_mut() {
            v.push((t_global, post, total_energy_in(w, w.section_phase(), &post)));
        }
        x = post;
        progress.advance(1);
    }
    progress.finish();
    Simulation {
        steps: records,
        outcome,
        trajectory: traj,
    }
}

#[cfg(test)]
mod tests {
    use super::{Outcome, StanceAngle};

    /// `Outcome::KINDS` lists every variant's kind, once.
    #[test]
    fn every_outcome_kind_is_listed() {
        let (s, c, t) = (0, String::new(), 0.0);
        let all = [
            Outcome::Walking,
            Outcome::FellBackward { step: s, t },
            Outcome::FellForward { step: s, t },
            Outcome::Fall {
                step: s,
                fall: c.clone(),
                doc: c.clone(),
                t,
            },
            Outcome::ContactViolation {
                step: s,
                contact: c.clone(),
                t,
                scuff: false,
            },
            Outcome::ImpulsePulls { step: s },
            Outcome::TransitionPulls {
                step: s,
                transition: c.clone(),
                t,
            },
            Outcome::LiftOffSlips {
                step: s,
                contact: c.clone(),
                t,
                tangential: t,
            },
            Outcome::GroundPulls {
                step: s,
                contact: c.clone(),
                t,
            },
            Outcome::ImpactGainsEnergy { step: s, eps: t },
            Outcome::RelabelMismatch {
                step: s,
                distance: t,
            },
            Outcome::StepLimit { step: s },
            Outcome::IntegratorFailure { step: s, reason: c },
        ];
        // This match has no wildcard, so a new variant does not compile until it has an arm
        // here; the arm's index is the variant's place in `KINDS`, which must hold its kind,
        // and every place must be hit once by `all`: so the variant is in `all` and `KINDS` too.
        let mut seen = [0usize; Outcome::KINDS.len()];
        for o in &all {
            let i = match o {
                Outcome::Walking => 0,
                Outcome::FellBackward { .. } => 1,
                Outcome::FellForward { .. } => 2,
                Outcome::Fall { .. } => 3,
                Outcome::ContactViolation { .. } => 4,
                Outcome::ImpulsePulls { .. } => 5,
                Outcome::TransitionPulls { .. } => 6,
                Outcome::GroundPulls { .. } => 7,
                Outcome::LiftOffSlips { .. } => 8,
                Outcome::ImpactGainsEnergy { .. } => 9,
                Outcome::RelabelMismatch { .. } => 10,
                Outcome::StepLimit { .. } => 11,
                Outcome::IntegratorFailure { .. } => 12,
            };
            assert_eq!(Outcome::KINDS[i], o.kind());
            seen[i] += 1;
        }
        assert!(seen.iter().all(|n| *n == 1), "each kind once: {seen:?}");
    }

    /// The shortcut for a stance angle that is one coordinate gives the weighted sum's value, and
    /// is taken only where the weights are a single 1 among 0s.
    #[test]
    fn a_stance_angle_of_one_coordinate_reads_it_and_others_sum() {
        let cases: [(&'static [f64], Option<usize>); 6] = [
            (&[1.0, 0.0], Some(0)),
            (&[0.0, 1.0], Some(1)),
            (&[0.0, 0.0, 1.0], Some(2)),
            (&[1.0, 1.0], None),
            (&[1.0, -0.5, 0.0], None),
            (&[0.0, 0.0], None),
        ];
        let y = [0.3, -1.2, 0.7, 2.5, -3.0, 0.25];
        for (a, unit) in cases {
            let s = StanceAngle::from_weights(a, 0.1);
            assert_eq!(s.unit, unit, "{a:?}");
            let n = a.len();
            let sum: f64 = a.iter().zip(&y).map(|(a, v)| a * v).sum();
            let rate: f64 = a.iter().zip(&y[n..]).map(|(a, v)| a * v).sum();
            assert_eq!(s.angle(&y[..2 * n]), sum + 0.1, "{a:?}");
            assert_eq!(s.rate(&y[..2 * n]), rate, "{a:?}");
        }
    }
}
