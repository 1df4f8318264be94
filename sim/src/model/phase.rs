//! The phase graph of a step as data: joints with one-sided stops, and the transitions inside a
//! step (a joint reaching its stop, locked by a plastic impact). The step starts in phase 0 (the
//! Poincare section's, just after the heel strike) and ends with the heel strike from
//! [`super::Walker::strike_phase`]. A one-phase model has no joints and no transitions.

/// A joint: a relative angle between two bodies \[rad\] with a one-sided stop at 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointInfo {
    /// Joint name, as in the model file.
    pub name: &'static str,
    /// The angle stays >= 0 (the stop is reached falling through 0); `false`: it stays <= 0.
    pub stop_min: bool,
}

/// A transition inside the step: when its guard ([`super::Walker::transition_guard`], a joint's
/// angle reaching its stop or a model-file expression) crosses 0 in phase `from`, the step goes on
/// in phase `to`, through the plastic reset of [`super::Walker::transition_reset`] when `to` adds
/// locks, continuously when it only releases them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TransitionInfo {
    /// Transition name, as in the model file.
    pub name: &'static str,
    /// Index of the phase it ends.
    pub from: usize,
    /// Index of the phase it starts.
    pub to: usize,
    /// The guard fires rising through 0 (`false`: falling).
    pub rising: bool,
    /// A plastic reset (the target adds locks); `false`: continuous.
    pub plastic: bool,
    /// The guard is a joint reaching its stop (`guard = { joint = ... }`): a state past it (on
    /// the side the guard fires into) is not one the walker can be in.
    pub joint_stop: bool,
    /// The guard is a force of the phase's run-time solve (a pinned contact's normal force,
    /// `lift_off = "CONTACT"`): it depends on the accelerations, so its rate (NaN from
    /// [`super::Walker::transition_guard`]) is taken by a central difference along the flow.
    pub force_guard: bool,
}

/// A guard that ends the step as a named fall ([`super::Walker::fall_guard`]): the walker leaves
/// the gait the model describes (a spring leg that would pull on the ground).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FallInfo {
    /// Fall name, as in the model file.
    pub name: &'static str,
    /// What it means, from the model file.
    pub doc: &'static str,
    /// Indices of the phases it is watched in.
    pub phases: &'static [usize],
    /// The guard fires rising through 0 (`false`: falling).
    pub rising: bool,
}

/// The phase names of a one-phase model.
pub const ONE_PHASE: [&str; 1] = ["stance"];

/// Most transitions out of one phase (the hybrid loop's guard arrays are fixed-size); a phase
/// with more ends its step with an integrator failure that says so.
pub const MAX_EXITS: usize = 8;
