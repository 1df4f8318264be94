//! A crate that is not walker-generated: its build script derives `models/six_spoke_wheel.toml`
//! with `walker_derive::Builder`, and the generated module names the runtime by absolute path
//! (`::walker_sim`), so it compiles here with walker-sim as the only dependency. `MODELS` is this
//! crate's registry, for the simulator directly or the `walker` command over it
//! (`walker_cli::cli::main(MODELS)`, walker-cli; its tests use `walker_cli::cli::run`).

include!(concat!(env!("OUT_DIR"), "/models.rs"));
