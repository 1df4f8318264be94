//! The one outer function that reads `models/` and writes generated files (I/O at the edge).

use crate::{derive, emit, model};
use std::path::{Path, PathBuf};

/// Why generation failed; the message names the model file.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The models folder or an output file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A model file is malformed.
    #[error("{0}")]
    Model(#[from] model::ModelError),
    /// A model's equations could not be derived.
    #[error("{0}")]
    Derive(#[from] derive::DeriveError),
    /// The emitter produced tokens that are not a Rust file (a bug in the emitter).
    #[error("{model}: generated code does not parse: {message}")]
    Emit { model: String, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> GenerateError + '_ {
    move |source| GenerateError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Every `*.toml` in `dir`, sorted by name.
pub fn model_files(dir: &Path) -> Result<Vec<PathBuf>, GenerateError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads, derives and emits one model file: the formatted module source.
pub fn generate_model(path: &Path) -> Result<(String, String), GenerateError> {
    let (name, src, _, _) = generate(path)?;
    Ok((name, src))
}

/// Name, module source, whether the model has an impact map (and so a `Walker` impl), and the
/// file's content hash.
fn generate(path: &Path) -> Result<(String, String, bool, u64), GenerateError> {
    let m = model::load(path)?;
    let eq = derive::derive(&m)?;
    let src = emit::emit(&eq).map_err(|e| GenerateError::Emit {
        model: m.name.clone(),
        message: e.to_string(),
    })?;
    Ok((m.name, src, eq.impact.is_some(), m.source_hash))
}

/// Generates `OUT/NAME.rs` for every model in `models` and `OUT/models.rs` including them all.
/// Files are written only when their content changes. Returns the model files read.
pub fn generate_dir(models: &Path, out: &Path) -> Result<Vec<PathBuf>, GenerateError> {
    let files = model_files(models)?;
    let mut index = String::from("// @generated from models/*.toml: do not edit\n");
    let mut names: Vec<String> = Vec::new();
    let mut hashes: Vec<u64> = Vec::new();
    for f in &files {
        let (name, src, walks, hash) = generate(f)?;
        write_if_changed(&out.join(format!("{name}.rs")), &src)?;
        index.push_str(&format!(
            "include!(concat!(env!(\"OUT_DIR\"), \"/{name}.rs\"));\n"
        ));
        // Only a model with an impact map is a walker the simulator can run.
        if walks {
            names.push(name);
            hashes.push(hash);
        }
    }
    // The registry: model names, and a macro calling a generic function with a model's type.
    let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    index.push_str(&format!(
        "/// Every generated walker (model with an impact map), by name.\npub const MODELS: [&str; {}] = [{}];\n",
        names.len(),
        quoted.join(", ")
    ));
    let pairs: Vec<String> = names
        .iter()
        .zip(&hashes)
        .map(|(n, h)| format!("({n:?}, {h}u64)"))
        .collect();
    index.push_str(&format!(
        "/// Content hash of each walker's model file as it was when this code was generated.\npub const MODEL_HASHES: [(&str, u64); {}] = [{}];\n",
        names.len(),
        pairs.join(", ")
    ));
    let arms: String = names
        .iter()
        .map(|n| format!("{n:?} => Some($f::<$crate::{n}::Model>($($arg),*)),\n"))
        .collect();
    index.push_str(&format!(
        "/// `dispatch!(name, f(args))` calls `f::<M>(args)` with the model type called `name`;\n\
         /// `None` if no model has that name.\n\
         #[macro_export]\nmacro_rules! dispatch {{\n($name:expr, $f:ident($($arg:expr),*)) => {{\n\
         match $name {{\n{arms}_ => None,\n}}\n}};\n}}\n"
    ));
    write_if_changed(&out.join("models.rs"), &index)?;
    Ok(files)
}

fn write_if_changed(path: &Path, content: &str) -> Result<(), GenerateError> {
    if std::fs::read_to_string(path).ok().as_deref() == Some(content) {
        return Ok(());
    }
    std::fs::write(path, content).map_err(io(path))
}
