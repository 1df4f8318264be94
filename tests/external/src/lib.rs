//! A crate that is not walker-generated: its build script derives `models/six_spoke_wheel.toml`
//! with `walker_derive::Builder`, and the generated module names the runtime by absolute path
//! (`::walker_sim`), so it compiles here with walker-sim as the only dependency. `MODELS` is this
//! crate's registry, for `walker_sim::cli::main(MODELS)` or the simulator directly.

include!(concat!(env!("OUT_DIR"), "/models.rs"));
