//! Walker dynamics generated at build time from `models/*.toml` by walker-derive.
//!
//! One module per model (`crossed_frames`, ...), each with `Params`, `State`, the stance dynamics
//! (`mass_matrix`, `forcing`, `accelerations`, `flow`, `energy`), contact kinematics, and the
//! impact map (`impact_map`, `impact`, `impact_numeric`, `energy_loss`). Edit a model file and
//! `cargo build` regenerates its module.

mod info;
mod walker;

pub use info::{ParamInfo, SetError};
pub use walker::Walker;

include!(concat!(env!("OUT_DIR"), "/models.rs"));
