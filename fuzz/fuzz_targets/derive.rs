//! Any bytes as a model file, parsed and, when it loads, derived: a located error or equations,
//! never a panic, a stack overflow or a hang. The derivation's own failures (a singular system)
//! are named by file.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let file = common::file_name(data);
    match walker_derive::model::parse_model_bytes(&file, data) {
        Err(e) => common::assert_located(&file, &e.to_string()),
        Ok(model) => {
            if let Err(e) = walker_derive::derive_equations(&model) {
                let shown = e.to_string();
                assert!(shown.starts_with(&format!("{file}:")), "{shown}");
            }
        }
    }
});
