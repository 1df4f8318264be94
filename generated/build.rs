//! Regenerates the dynamics of every model in ../models at build time.
use std::path::{Path, PathBuf};

fn main() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed={}", models.display());
    let files = walker_derive::generate_dir(&models, &out)
        .unwrap_or_else(|e| panic!("\n\nmodel generation failed:\n{e}\n\n"));
    for f in files {
        println!("cargo:rerun-if-changed={}", f.display());
    }
}
