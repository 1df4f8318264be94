//! Derivations from a validated [`Model`](crate::model::Model): stance dynamics (eq. 1-4),
//! contact kinematics, and the heel-strike impact map (eq. 8-22).

// Matrix entries are built as `M[i][j]` from the i-th and j-th coordinate, as the equations read.
#![allow(clippy::needless_range_loop)]

mod at_defaults;
mod at_posture;
mod error;
mod floating_base;
mod impact;
mod kinematics;
mod limit;
mod phase;
mod reaction;
mod relabel;
mod relabel_motion;
mod same_walker;
mod scope;
mod stance;
mod strike_posture;

pub use error::DeriveError;
pub use impact::{EnergyLoss, ExtendedImpact, Impact, NullSpaceForm, Skipped};
pub(crate) use kinematics::time_derivative;
pub use kinematics::{BodyKinematics, Frame2d};
pub use limit::Limit;
pub(crate) use phase::linear_in;
pub use phase::{ConstraintEq, GuardEq, Held, JointEq, PhaseEq, TransitionEq};
pub use reaction::acceleration;
pub use stance::{
    derive, ContactEq, Damping, DescriptorEq, Equations, FallEq, ParameterEq, PhysicalEq, SpokeEq,
    SpringEq,
};
