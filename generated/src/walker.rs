//! The interface every generated model offers the simulator.

use crate::{ParamInfo, SetError};

/// A generated walker model: stance dynamics, contacts and impact map, all allocation-free.
pub trait Walker: Send + Sync + 'static {
    /// Model name (the model file's stem).
    const NAME: &'static str;
    /// Number of generalized coordinates n.
    const DOF: usize;
    /// Content hash of the model file the code was generated from.
    const MODEL_HASH: u64;
    /// A strike at or behind the stance contact (scuffing) is ignored rather than a violation.
    const IGNORE_SCUFFING: bool;
    /// Stance state `[q; q']` of length 2n.
    type State: Copy
        + Default
        + AsRef<[f64]>
        + AsMut<[f64]>
        + Send
        + Sync
        + std::fmt::Debug
        + PartialEq;
    /// Parameters; `Default` gives the model file's values.
    type Params: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq;
    fn parameters() -> &'static [ParamInfo];
    /// Coordinates, then velocities `NAME_dot`.
    fn state_names() -> &'static [&'static str];
    fn contact_names() -> &'static [&'static str];
    fn descriptor_names() -> &'static [&'static str];
    /// Index of the striking contact in `contact_names`.
    fn strike() -> usize;
    fn get(p: &Self::Params, name: &str) -> Option<f64>;
    fn set(p: &mut Self::Params, name: &str, value: f64) -> Result<(), SetError>;
    /// d/dt [q; q'].
    fn flow(p: &Self::Params, x: &Self::State, dx: &mut Self::State);
    /// Kinetic and potential energy [J].
    fn energy(p: &Self::Params, x: &Self::State) -> [f64; 2];
    /// Contact points (x along the slope, z above it) [m]; `out.len()` = number of contacts.
    fn contact_positions(p: &Self::Params, x: &Self::State, out: &mut [[f64; 2]]);
    /// Gait descriptors; `out.len()` = number of descriptors.
    fn descriptors(p: &Self::Params, x: &Self::State, out: &mut [f64]);
    /// The symbolic impact map: post-impact state from the pre-impact state.
    fn impact(p: &Self::Params, x: &Self::State) -> Self::State;
    /// The same impact solved numerically from the constraint form; `None` if singular.
    fn impact_numeric(p: &Self::Params, x: &Self::State) -> Option<Self::State>;
    /// Ground impulse on the striking contact (x, z) [N s]; z > 0 pushes.
    fn ground_impulse(p: &Self::Params, x: &Self::State) -> [f64; 2];
    /// Limit-cycle guess from the model file (post-impact state), if any.
    fn guess() -> Option<Self::State>;
    /// Coordinates at the impact posture for descriptor values `d` (`d.len()` = descriptors,
    /// `out.len()` = DOF).
    fn posture(p: &Self::Params, d: &[f64], out: &mut [f64]);
    /// Energy-loss coefficient eps = K+/K- (eq. 20) at the posture of descriptors `d` for the
    /// velocity ratio `nu`; `None` for a model without one (not two coordinates).
    fn energy_loss(p: &Self::Params, d: &[f64], nu: f64) -> Option<f64>;
}
