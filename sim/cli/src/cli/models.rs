//! Finding a model: a name from `models/` or a path to a model file.

use super::CliError;
use std::path::PathBuf;

/// A model given on the command line: `crossed_frames` or `path/to/model.toml`.
pub type ModelArg = String;

/// Where model names are looked up first: `WALKER_MODELS` if set; else `models/` in the current
/// folder when it has one (a checkout moved elsewhere, run from its root, finds its own models);
/// else the workspace's models folder this binary was built from. Without `WALKER_MODELS`,
/// [`model_path`] looks in that workspace folder too when the first lacks the name.
pub fn models_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("WALKER_MODELS") {
        return PathBuf::from(dir);
    }
    let here = PathBuf::from("models");
    if here.is_dir() {
        return here;
    }
    PathBuf::from(BUILTIN)
}

/// The workspace's models folder this binary was built from.
const BUILTIN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");

/// Whether `path` is the file `STEM.toml` of the workspace's models folder this binary was built
/// from (the file its generated code came from), however the path is written.
pub(crate) fn is_builtin_file(path: &std::path::Path, stem: &str) -> bool {
    let built = PathBuf::from(BUILTIN).join(format!("{stem}.toml"));
    match (std::fs::canonicalize(path), std::fs::canonicalize(built)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The model file for a name or path.
pub fn model_path(arg: &str) -> Result<PathBuf, CliError> {
    let p = PathBuf::from(arg);
    if arg.ends_with(".toml") {
        if p.is_file() {
            return Ok(p);
        }
        let message = if p.is_dir() {
            "a directory, not a model file"
        } else {
            "no such model file"
        };
        return Err(CliError::Io {
            path: arg.to_string(),
            message: message.into(),
        });
    }
    // A name is looked up in the models folders; one with a path in it (`../models/x`) would
    // be resolved against those folders, not against the current one as a path reads.
    if arg.contains(['/', '\\']) {
        return Err(CliError::Usage(format!(
            "`{arg}` is a path, not a model name: give the model file with its extension \
             (`{arg}.toml`), or the name of a model in models/"
        )));
    }
    // A `models/` folder in the current one that lacks the name (a user's own folder of model
    // files) does not hide the built-in models: they are looked up after it.
    let builtin = PathBuf::from(BUILTIN);
    let mut dirs = vec![models_dir()];
    if std::env::var_os("WALKER_MODELS").is_none() && dirs[0] != builtin {
        dirs.push(builtin);
    }
    if let Some(found) = dirs
        .iter()
        .map(|d| d.join(format!("{arg}.toml")))
        .find(|c| c.is_file())
    {
        return Ok(found);
    }
    let mut known: Vec<String> = dirs
        .iter()
        .flat_map(|d| walker_derive::model_files(d).unwrap_or_default())
        .filter_map(|f| f.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    known.sort();
    known.dedup();
    let known = if known.is_empty() {
        let shown: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        format!("none (no model files in {})", shown.join(" or "))
    } else {
        known.join(", ")
    };
    Err(CliError::UnknownModel {
        name: arg.to_string(),
        known,
    })
}

#[cfg(test)]
mod tests {
    use super::{is_builtin_file, BUILTIN};
    use std::path::PathBuf;

    #[test]
    fn the_built_in_file_is_known_however_its_path_is_written() {
        let through = PathBuf::from(BUILTIN).join("crossed_frames.toml");
        assert!(is_builtin_file(&through, "crossed_frames"));
        let plain = std::fs::canonicalize(&through).unwrap();
        assert!(is_builtin_file(&plain, "crossed_frames"));
        // Another model's name, or a file that is not there: not it.
        assert!(!is_builtin_file(&through, "compass_gait"));
        assert!(!is_builtin_file(
            &PathBuf::from("no/such/crossed_frames.toml"),
            "crossed_frames"
        ));
    }
}
