//! Regression tests from fuzzing: every file in `fuzz_cases/` (an input the fuzzer once found,
//! named after what broke; see docs/reliability.md) must load and derive, or give a located
//! error, within the time bound.

mod common;

use common::{bounded, located};
use walker_derive::model;

/// `models/NAME.toml` for the first `name = "NAME"` in the input, as the fuzz targets use.
fn file_name(data: &[u8]) -> String {
    let text = String::from_utf8_lossy(data);
    let name = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("name = \"")?.split('"').next())
        .filter(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or("fuzz");
    format!("models/{name}.toml")
}

#[test]
fn every_fuzz_case_is_a_result_or_a_located_error() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_cases");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "case"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "no cases in {dir}");
    for path in paths {
        let data = std::fs::read(&path).unwrap();
        let file = file_name(&data);
        let outcome = bounded(move || {
            let m = model::parse_model_bytes(&file, &data)?;
            // The derivation's own failures (a singular system) are named by file.
            if let Err(e) = walker_derive::derive_equations(&m) {
                let shown = e.to_string();
                assert!(shown.starts_with(&format!("{file}:")), "{shown}");
            }
            Ok::<_, model::ModelError>(())
        });
        if let Err(e) = outcome {
            located(&e.to_string());
        }
    }
}
