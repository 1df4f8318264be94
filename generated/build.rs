//! Regenerates the dynamics of every model in ../models at build time.
use std::path::PathBuf;

fn main() {
    // Read at run time, so a checkout moved to another folder still sees its own models/.
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    walker_derive::Builder::new()
        .model_dir(PathBuf::from(dir).join("../models"))
        .runtime_crate("::walker_sim")
        .generate()
        .unwrap_or_else(|e| panic!("\n\nmodel generation failed:\n{e}\n\n"));
}
