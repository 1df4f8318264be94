//! Generates this crate's own models (models/*.toml here) with the walker-derive builder.
use std::path::PathBuf;

fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    walker_derive::Builder::new()
        .model_dir(PathBuf::from(dir).join("models"))
        .runtime_crate("::walker_sim")
        .generate()
        .unwrap_or_else(|e| panic!("\n\nmodel generation failed:\n{e}\n\n"));
}
