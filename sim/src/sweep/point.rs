//! One grid point of a sweep, typed: a period-1 cycle found (and how), or why none was.
//!
//! A point is one JSON line of a points file. Its `outcome` tag (`"found"` or `"failed"`) decides
//! which fields follow, so a line of any other shape is not a readable point: a line of an older
//! points file (a `found` flag with optional fields, no `outcome`) is skipped and its point
//! recomputed, never misread. The accessors ([`SweepPoint::step_period`] and the like) are
//! `Option` views for tables and figures, where a failed point is an empty cell.

use crate::analysis::CycleError;
use crate::hybrid::Outcome;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One grid point of a curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Key of the curve this point belongs to (see [`super::Curve::key`]).
    pub curve: String,
    /// Position of the point in the curve's grid, from 0.
    pub index: usize,
    /// Value of the swept parameter (in the parameter's own unit).
    pub value: f64,
    /// The cycle found there, or why none was.
    #[serde(flatten)]
    pub outcome: PointOutcome,
}

/// What the solve of a grid point gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum PointOutcome {
    /// A period-1 cycle.
    Found(FoundCycle),
    /// No period-1 cycle: the failure of the first attempt that says most.
    Failed(PointFailure),
}

/// How a grid point's cycle was found (the JSON names are the texts of [`Method::as_str`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    /// Newton from the neighbouring grid point's fixed point.
    #[serde(rename = "continuation")]
    Continuation,
    /// Newton from the neighbour's fixed point, with the parameter step halved.
    #[serde(rename = "bisection")]
    Bisection,
    /// A multi-start search from the neighbour's fixed point.
    #[serde(rename = "search")]
    Search,
    /// A search from the model file's `[cycle]` guess.
    #[serde(rename = "guess")]
    Guess,
    /// A multi-start search from the model's impact posture.
    #[serde(rename = "posture search")]
    PostureSearch,
    /// Continuation from the model file's own parameter values to the grid point.
    #[serde(rename = "continuation from model values")]
    FromModelValues,
}

impl Method {
    /// The method's text, as in the points file and the grid data files.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Continuation => "continuation",
            Method::Bisection => "bisection",
            Method::Search => "search",
            Method::Guess => "guess",
            Method::PostureSearch => "posture search",
            Method::FromModelValues => "continuation from model values",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A period-1 cycle at a grid point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FoundCycle {
    /// How it was found.
    pub method: Method,
    /// The fixed point, as f64 bit patterns (exact when a sweep resumes from it).
    pub section_bits: Vec<u64>,
    /// Step period \[s\].
    pub step_period: f64,
    /// Step length along the slope \[m\].
    pub step_length: f64,
    /// step_length / step_period \[m/s\].
    pub speed: f64,
    /// The model's gait descriptors at the heel strike, by name (in their own units; `alpha` in
    /// rad): a JSON object, as in `walker cycle --json`.
    pub descriptors: BTreeMap<String, f64>,
    /// Multipliers (re, im), largest modulus first.
    pub multipliers: Vec<[f64; 2]>,
    /// Largest multiplier modulus (0 for a map of no dimension).
    pub max_multiplier: f64,
    /// Most negative real multiplier (the one a flip bifurcation moves through -1), if any is
    /// real.
    pub min_real_multiplier: Option<f64>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// |P(x*) - x*|_inf of the fixed point, in state units (rad or m, then per s).
    pub residual: f64,
    /// The period-2 check, for an unstable cycle whose most negative real multiplier is at or
    /// below [`super::SweepOptions::flip_near`].
    pub period2: Option<Period2>,
}

impl FoundCycle {
    /// The fixed point.
    pub fn section(&self) -> Vec<f64> {
        self.section_bits
            .iter()
            .map(|u| f64::from_bits(*u))
            .collect()
    }

    /// The descriptor `name` at the heel strike, if the model has one.
    pub fn descriptor(&self, name: &str) -> Option<f64> {
        self.descriptors.get(name).copied()
    }

    /// Whether the record is a cycle a solve could have given: a positive finite step period,
    /// finite numbers, the speed the step's length over its period, the largest multiplier and
    /// the stability the multipliers' own. A points file edited by hand (a step period of -5 s)
    /// or damaged in a way JSON still reads fails this, and its point is solved again.
    pub fn plausible(&self) -> bool {
        let finite = |v: f64| v.is_finite();
        let moduli: Vec<f64> = self
            .multipliers
            .iter()
            .map(|[re, im]| re.hypot(*im))
            .collect();
        let largest = moduli.iter().copied().fold(0.0, f64::max);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        self.step_period > 0.0
            && finite(self.step_period)
            && finite(self.step_length)
            && close(self.speed, self.step_length / self.step_period)
            && !self.section_bits.is_empty()
            && self.section().into_iter().all(finite)
            && self.descriptors.values().all(|v| finite(*v))
            && moduli.iter().all(|m| finite(*m))
            && close(self.max_multiplier, largest)
            && self.stable == moduli.iter().all(|m| *m < 1.0)
            && self.residual >= 0.0
            && finite(self.residual)
    }
}

/// Why a grid point has no cycle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointFailure {
    /// The kind of failure.
    #[serde(rename = "failure_kind")]
    pub kind: FailureKind,
    /// The failure's text (with its numbers: step, time, residual).
    #[serde(rename = "failure")]
    pub text: String,
}

impl PointFailure {
    /// The failure of a cycle solve.
    pub fn of(e: &CycleError) -> Self {
        let kind = match e {
            CycleError::NotConverged { .. } => FailureKind::NotConverged,
            CycleError::NoWalkingStart { .. } => FailureKind::NoWalkingStart,
            CycleError::NotFinite { .. } => FailureKind::NotFinite,
            CycleError::Continuation { .. } => FailureKind::ContinuationStalled,
            CycleError::Fell(o) => FailureKind::of_outcome(o),
        };
        Self {
            kind,
            text: e.to_string(),
        }
    }
}

/// The kinds of failure of a grid point (JSON: the snake-case names of [`FailureKind::as_str`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The walker fell backward.
    FellBackward,
    /// The walker fell forward.
    FellForward,
    /// A contact left the ground or a foot scuffed.
    ContactViolation,
    /// An impact impulse would pull the ground.
    ImpulsePulls,
    /// The stance normal force fell through 0 (a unilateral contact lifts off).
    GroundPulls,
    /// An impact would add energy.
    ImpactGainsEnergy,
    /// The step's relabelling did not map the state back onto the section.
    RelabelMismatch,
    /// A step took longer than the step time limit.
    StepLimit,
    /// The integrator failed (step size underflow or a non-finite state).
    IntegratorFailure,
    /// Newton stopped without reaching the tolerance.
    NotConverged,
    /// The multi-start search found no walking run.
    NoWalkingStart,
    /// The Poincare map or its Jacobian had a NaN or infinite entry.
    NotFinite,
    /// Continuation from the model's own parameter values stalled.
    ContinuationStalled,
    /// The model rejected the point's parameter values.
    BadParameter,
    /// A fall the model file names (`[[fall]]`, such as a spring leg that would pull).
    Fall,
    /// A pinned contact reached zero normal force with a tangential force: released it would
    /// move into the ground, so it would slip (not modelled) rather than lift off.
    LiftOffSlips,
}

impl FailureKind {
    /// Every kind, in declaration order.
    pub const ALL: [FailureKind; 16] = [
        FailureKind::FellBackward,
        FailureKind::FellForward,
        FailureKind::ContactViolation,
        FailureKind::ImpulsePulls,
        FailureKind::GroundPulls,
        FailureKind::ImpactGainsEnergy,
        FailureKind::RelabelMismatch,
        FailureKind::StepLimit,
        FailureKind::IntegratorFailure,
        FailureKind::NotConverged,
        FailureKind::NoWalkingStart,
        FailureKind::NotFinite,
        FailureKind::ContinuationStalled,
        FailureKind::BadParameter,
        FailureKind::Fall,
        FailureKind::LiftOffSlips,
    ];

    /// The kind's name, as in the points file, tables and the grid data files (a simulation
    /// outcome's kind keeps the name [`Outcome::kind`] gives it).
    pub fn as_str(self) -> &'static str {
        match self {
            FailureKind::FellBackward => "fell_backward",
            FailureKind::FellForward => "fell_forward",
            FailureKind::ContactViolation => "contact_violation",
            FailureKind::ImpulsePulls => "impulse_pulls",
            FailureKind::GroundPulls => "ground_pulls",
            FailureKind::ImpactGainsEnergy => "impact_gains_energy",
            FailureKind::RelabelMismatch => "relabel_mismatch",
            FailureKind::StepLimit => "step_limit",
            FailureKind::IntegratorFailure => "integrator_failure",
            FailureKind::NotConverged => "not_converged",
            FailureKind::NoWalkingStart => "no_walking_start",
            FailureKind::NotFinite => "not_finite",
            FailureKind::ContinuationStalled => "continuation_stalled",
            FailureKind::BadParameter => "bad_parameter",
            FailureKind::Fall => "fall",
            FailureKind::LiftOffSlips => "lift_off_slips",
        }
    }

    /// The kind of a simulation outcome that ended a map evaluation.
    pub fn of_outcome(o: &Outcome) -> Self {
        match o {
            Outcome::FellBackward { .. } => FailureKind::FellBackward,
            Outcome::FellForward { .. } => FailureKind::FellForward,
            Outcome::Fall { .. } => FailureKind::Fall,
            Outcome::ContactViolation { .. } => FailureKind::ContactViolation,
            // A plastic impact that would pull, at the heel strike or inside the step.
            Outcome::ImpulsePulls { .. } | Outcome::TransitionPulls { .. } => {
                FailureKind::ImpulsePulls
            }
            Outcome::GroundPulls { .. } => FailureKind::GroundPulls,
            Outcome::LiftOffSlips { .. } => FailureKind::LiftOffSlips,
            Outcome::ImpactGainsEnergy { .. } => FailureKind::ImpactGainsEnergy,
            Outcome::RelabelMismatch { .. } => FailureKind::RelabelMismatch,
            Outcome::StepLimit { .. } => FailureKind::StepLimit,
            Outcome::IntegratorFailure { .. } => FailureKind::IntegratorFailure,
            // A map evaluation does not fail by walking; should one report it, Newton did not
            // get its answer.
            Outcome::Walking => FailureKind::NotConverged,
        }
    }
}

impl std::fmt::Display for FailureKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The period-2 check of an unstable period-1 cycle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "result", rename_all = "snake_case")]
pub enum Period2 {
    /// A period-2 cycle distinct from the period-1 one.
    Found(Cycle2),
    /// No distinct 2-cycle.
    NotFound {
        /// Why (the last attempt's failure).
        failure: String,
    },
}

impl Period2 {
    /// The 2-cycle, if one was found.
    pub fn cycle(&self) -> Option<&Cycle2> {
        match self {
            Period2::Found(c) => Some(c),
            Period2::NotFound { .. } => None,
        }
    }
}

/// A period-2 cycle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cycle2 {
    /// Whether every multiplier of DP^2 lies inside the unit circle.
    pub stable: bool,
    /// Largest multiplier modulus of the 2-cycle.
    pub max_multiplier: f64,
    /// Total time of the two steps \[s\].
    pub period: f64,
    /// Total length of the two steps along the slope \[m\].
    pub length: f64,
    /// The gait descriptor (the model's first, [`crate::model::GaitDescriptor`]; alpha \[rad\]
    /// for the paper's walker) at the two heel strikes, in its unit, when the model has one.
    pub alphas: Option<[f64; 2]>,
    /// |P^2(x*) - x*|_inf of the 2-cycle, in state units (rad or m, then per s).
    pub residual: f64,
}

impl SweepPoint {
    /// Whether the point is one a solve could have given ([`FoundCycle::plausible`]; a failure
    /// is, its kind having been read as one of [`FailureKind`]'s).
    pub fn plausible(&self) -> bool {
        self.cycle().is_none_or(FoundCycle::plausible)
    }

    /// Whether a period-1 cycle was found.
    pub fn found(&self) -> bool {
        matches!(self.outcome, PointOutcome::Found(_))
    }

    /// The cycle, if found.
    pub fn cycle(&self) -> Option<&FoundCycle> {
        match &self.outcome {
            PointOutcome::Found(c) => Some(c),
            PointOutcome::Failed(_) => None,
        }
    }

    /// Why no cycle was found, if none was.
    pub fn failure(&self) -> Option<&PointFailure> {
        match &self.outcome {
            PointOutcome::Found(_) => None,
            PointOutcome::Failed(f) => Some(f),
        }
    }

    /// The fixed point, if found.
    pub fn section(&self) -> Option<Vec<f64>> {
        self.cycle().map(FoundCycle::section)
    }

    /// Step period \[s\], if found.
    pub fn step_period(&self) -> Option<f64> {
        self.cycle().map(|c| c.step_period)
    }

    /// Step length along the slope \[m\], if found.
    pub fn step_length(&self) -> Option<f64> {
        self.cycle().map(|c| c.step_length)
    }

    /// Speed \[m/s\], if found.
    pub fn speed(&self) -> Option<f64> {
        self.cycle().map(|c| c.speed)
    }

    /// The descriptor `name` at the heel strike (in its unit), if found and the model has it;
    /// the gait's is [`crate::model::GaitDescriptor`]'s name (`alpha` \[rad\] for the paper's
    /// walker).
    pub fn descriptor(&self, name: &str) -> Option<f64> {
        self.cycle().and_then(|c| c.descriptor(name))
    }

    /// Largest multiplier modulus, if found.
    pub fn max_multiplier(&self) -> Option<f64> {
        self.cycle().map(|c| c.max_multiplier)
    }

    /// Most negative real multiplier, if found and one is real.
    pub fn min_real_multiplier(&self) -> Option<f64> {
        self.cycle().and_then(|c| c.min_real_multiplier)
    }

    /// Whether the cycle is stable, if found.
    pub fn stable(&self) -> Option<bool> {
        self.cycle().map(|c| c.stable)
    }

    /// The period-2 check, if it was made.
    pub fn period2(&self) -> Option<&Period2> {
        self.cycle().and_then(|c| c.period2.as_ref())
    }

    /// What the point is in a grid's data: `stable`, `unstable`, or its failure kind.
    pub fn kind(&self) -> &'static str {
        match &self.outcome {
            PointOutcome::Found(c) if c.stable => "stable",
            PointOutcome::Found(_) => "unstable",
            PointOutcome::Failed(f) => f.kind.as_str(),
        }
    }
}
