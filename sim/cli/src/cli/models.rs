//! Finding a model: a name from `models/` or a path to a model file.

use super::CliError;
use std::path::PathBuf;

/// A model given on the command line: `crossed_frames` or `path/to/model.toml`.
pub type ModelArg = String;

/// Where model names are looked up: `WALKER_MODELS` if set; else `models/` in the current folder
/// when it has one (a checkout moved elsewhere, run from its root, finds its own models); else
/// the workspace's models folder this binary was built from.
pub fn models_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("WALKER_MODELS") {
        return PathBuf::from(dir);
    }
    let here = PathBuf::from("models");
    if here.is_dir() {
        return here;
    }
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models"))
}

/// The model file for a name or path.
pub fn model_path(arg: &str) -> Result<PathBuf, CliError> {
    let p = PathBuf::from(arg);
    if arg.ends_with(".toml") {
        if p.is_file() {
            return Ok(p);
        }
        return Err(CliError::Io {
            path: arg.to_string(),
            message: "no such model file".into(),
        });
    }
    let candidate = models_dir().join(format!("{arg}.toml"));
    if candidate.is_file() {
        return Ok(candidate);
    }
    let known = walker_derive::model_files(&models_dir())
        .unwrap_or_default()
        .iter()
        .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect::<Vec<_>>()
        .join(", ");
    Err(CliError::UnknownModel {
        name: arg.to_string(),
        known,
    })
}
