//! Walker dynamics generated at build time from `models/*.toml` by walker-derive.
//!
//! One module per model (`crossed_frames`, ...), each with `Params`, `State`, the stance dynamics
//! (`mass_matrix`, `forcing`, `accelerations`, `flow`, `energy`), contact kinematics, and the
//! impact map (`impact_map`, `impact`, `impact_numeric`, `energy_loss`); a model with an impact
//! map implements `walker_sim::model::Walker` on its `Params`, and [`MODELS`] lists them all with
//! their model-file parameters. Edit a model file and `cargo build` regenerates its module: only
//! this crate and the `walker` binary recompile, the simulator does not.

#![warn(missing_docs)]

pub use walker_sim::model::{ParamInfo, SetError, Walker};

include!(concat!(env!("OUT_DIR"), "/models.rs"));
