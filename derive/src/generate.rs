//! The one outer stage that reads model files and writes generated files (I/O at the edge):
//! [`Builder`] for build scripts, [`generate_dir`] for a folder.

use crate::{derive, emit, model};
use std::path::{Path, PathBuf};

/// Why generation failed; the message names the model file.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The models folder or an output file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A model file is malformed.
    #[error("{0}")]
    Model(#[from] model::ModelError),
    /// A model's equations could not be derived.
    #[error("{0}")]
    Derive(#[from] derive::DeriveError),
    /// Two model files have the same name (file stem).
    #[error("{path}: a model named `{name}` was already generated; model names must be unique")]
    Duplicate {
        /// The model name both files have.
        name: String,
        /// The file or folder.
        path: PathBuf,
    },
    /// The emitter produced tokens that are not a Rust file (a bug in the emitter).
    #[error("{model}: generated code does not parse: {message}")]
    Emit {
        /// The model's name.
        model: String,
        /// The parser's error text.
        message: String,
    },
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
    let g = generate(path, emit::RUNTIME_CRATE)?;
    Ok((g.name, g.source))
}

/// One generated model.
struct Module {
    name: String,
    source: String,
    /// Whether the model has an impact map (and so a `Walker` impl).
    walks: bool,
    /// Symbolic steps skipped past the derivation budget (solved at run time instead).
    skipped: Vec<String>,
}

fn generate(path: &Path, runtime: &str) -> Result<Module, GenerateError> {
    let m = model::load(path)?;
    let eq = derive::derive(&m)?;
    let source = emit::emit_with(&eq, runtime).map_err(|e| GenerateError::Emit {
        model: m.name.clone(),
        message: e.to_string(),
    })?;
    let skipped = eq
        .impact
        .as_ref()
        .map(|i| i.skipped_steps())
        .unwrap_or_default();
    Ok(Module {
        name: m.name,
        source,
        walks: eq.impact.is_some(),
        skipped,
    })
}

/// Generates `OUT/NAME.rs` for every model in `models` and `OUT/models.rs` including them all,
/// naming the runtime `::walker_sim`, without printing to cargo. Returns the model files read.
pub fn generate_dir(models: &Path, out: &Path) -> Result<Vec<PathBuf>, GenerateError> {
    Ok(Builder::new()
        .model_dir(models)
        .out_dir(out)
        .cargo_metadata(false)
        .generate()?
        .files)
}

/// Generates walker modules from model files in a build script, as prost-build does for protos.
///
/// ```no_run
/// // build.rs, inside `fn main`:
/// let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
/// walker_derive::Builder::new()
///     .model_dir(std::path::Path::new(&dir).join("models"))
///     .generate()
///     .unwrap_or_else(|e| panic!("model generation failed:\n{e}"));
/// // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/models.rs"));
/// ```
///
/// `OUT/models.rs` declares one module per model (`pub mod NAME`) and
/// `pub static MODELS: &[&dyn Walker]`, the model-file defaults of every model with an impact map,
/// which is what `walker_cli::cli::main` and the simulator take. Files are written only when
/// their content changes.
#[derive(Clone, Debug)]
pub struct Builder {
    dirs: Vec<PathBuf>,
    files: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    runtime: String,
    cargo: bool,
}

/// What [`Builder::generate`] read and wrote.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generated {
    /// The model files read, in order.
    pub files: Vec<PathBuf>,
    /// Names of the models in `MODELS` (those with an impact map).
    pub walkers: Vec<String>,
    /// The index file to `include!` (`OUT/models.rs`).
    pub index: PathBuf,
    /// One line per model whose derivation skipped a symbolic step past its budget (printed
    /// once as a `cargo:warning` in a build script).
    pub warnings: Vec<String>,
}

impl Default for Builder {
    fn default() -> Self {
        Self::new()
    }
}

impl Builder {
    /// No models yet; output to `$OUT_DIR`; runtime `::walker_sim`; prints
    /// `cargo:rerun-if-changed` lines.
    pub fn new() -> Self {
        Self {
            dirs: Vec::new(),
            files: Vec::new(),
            out_dir: None,
            runtime: emit::RUNTIME_CRATE.to_string(),
            cargo: true,
        }
    }

    /// Every `*.toml` in `dir` (sorted by name) is a model.
    pub fn model_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.dirs.push(dir.as_ref().to_path_buf());
        self
    }

    /// One model file.
    pub fn model(mut self, file: impl AsRef<Path>) -> Self {
        self.files.push(file.as_ref().to_path_buf());
        self
    }

    /// Where the generated files go (default: the `OUT_DIR` cargo gives a build script).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// The path generated code uses for the runtime crate (default `::walker_sim`).
    pub fn runtime_crate(mut self, path: &str) -> Self {
        self.runtime = path.to_string();
        self
    }

    /// Whether to print `cargo:rerun-if-changed` for every model file and folder (default on).
    pub fn cargo_metadata(mut self, on: bool) -> Self {
        self.cargo = on;
        self
    }

    /// Derives every model and writes `OUT/NAME.rs` and `OUT/models.rs`.
    pub fn generate(&self) -> Result<Generated, GenerateError> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| GenerateError::Io {
                    path: PathBuf::from("$OUT_DIR"),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "not set: call out_dir(..) outside a build script",
                    ),
                })?,
        };
        std::fs::create_dir_all(&out).map_err(io(&out))?;
        let mut files = Vec::new();
        for d in &self.dirs {
            if self.cargo {
                // A new file in the folder reruns the build script too.
                println!("cargo:rerun-if-changed={}", d.display());
            }
            files.extend(model_files(d)?);
        }
        files.extend(self.files.iter().cloned());
        if self.cargo {
            for f in &files {
                println!("cargo:rerun-if-changed={}", f.display());
            }
            // The term-order salt changes the work of a derivation (and near its budget which
            // steps are solved symbolically): a changed salt derives again.
            println!(
                "cargo:rerun-if-env-changed={}",
                crate::expr::name::TERM_ORDER_SALT
            );
        }
        let mut index = String::from("// @generated from walker model files: do not edit\n");
        let mut walkers: Vec<String> = Vec::new();
        let mut names: Vec<String> = Vec::new();
        let mut warnings: Vec<String> = Vec::new();
        let fingerprint = generator_fingerprint();
        for f in &files {
            let Cached {
                name,
                walks,
                skipped,
            } = self.generate_cached(f, &out, fingerprint)?;
            if !skipped.is_empty() {
                let w = format!(
                    "{}: past the derivation budget ([limits] derivation_budget), solved at run \
                     time instead of symbolically: {} (a note, not an error: the generated code \
                     solves it numerically at each impact)",
                    f.display(),
                    skipped.join("; ")
                );
                if self.cargo {
                    println!("cargo:warning={w}");
                }
                warnings.push(w);
            }
            if names.contains(&name) {
                return Err(GenerateError::Duplicate {
                    name,
                    path: f.clone(),
                });
            }
            names.push(name.clone());
            // Relative to this index file, wherever the output folder is.
            index.push_str(&format!("include!(\"{name}.rs\");\n"));
            // Only a model with an impact map is a walker the simulator can run.
            if walks {
                walkers.push(name);
            }
        }
        let entries: Vec<String> = walkers.iter().map(|n| format!("&{n}::DEFAULT")).collect();
        index.push_str(&format!(
            "/// Every generated walker (model with an impact map) with its model file's parameters.\n\
             pub static MODELS: &[&dyn {}::model::Walker] = &[{}];\n",
            self.runtime,
            entries.join(", ")
        ));
        let index_path = out.join("models.rs");
        write_if_changed(&index_path, &index)?;
        Ok(Generated {
            files,
            walkers,
            index: index_path,
            warnings,
        })
    }
}

/// A model's generated module, written to `OUT/NAME.rs` (see [`Builder::generate_cached`]).
struct Cached {
    name: String,
    walks: bool,
    skipped: Vec<String>,
}

/// A content hash of the running executable (the build script, with this crate's derivation and
/// emitter compiled in): generated files made by another version of the generator are never
/// reused. `None` when it cannot be read (then nothing is reused).
fn generator_fingerprint() -> Option<u64> {
    let exe = std::env::current_exe().ok()?;
    let bytes = std::fs::read(exe).ok()?;
    Some(model::source_hash_bytes(&bytes))
}

impl Builder {
    /// The module of model file `f` in the output folder: kept when a cache note there says it
    /// was generated from the same file content by the same generator for the same runtime path,
    /// otherwise derived, emitted and written (then the note).
    ///
    /// Why: a build script reruns whenever any model file changes, and re-deriving every model
    /// then costs the sum of their derivations; with the note only the edited model is derived
    /// again. The note (`OUT/cache/STEM.note`, one value a line: key, model name, whether it
    /// walks, then the skipped steps) is written after the module, so an interrupted build leaves
    /// no note for a module it did not finish.
    fn generate_cached(
        &self,
        f: &Path,
        out: &Path,
        fingerprint: Option<u64>,
    ) -> Result<Cached, GenerateError> {
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned());
        let key = match (fingerprint, stem.as_ref(), std::fs::read(f)) {
            (Some(g), Some(_), Ok(bytes)) => Some(format!(
                "{:016x} {g:016x} {}",
                model::source_hash_bytes(&bytes),
                self.runtime
            )),
            _ => None,
        };
        let note = stem.map(|s| out.join("cache").join(format!("{s}.note")));
        if let (Some(key), Some(note)) = (&key, &note) {
            if let Some(c) = read_note(note, key, out) {
                return Ok(c);
            }
        }
        let m = generate(f, &self.runtime)?;
        // The module first, then its note.
        write_if_changed(&out.join(format!("{}.rs", m.name)), &m.source)?;
        let cached = Cached {
            name: m.name,
            walks: m.walks,
            skipped: m.skipped,
        };
        if let (Some(key), Some(note)) = (&key, &note) {
            let mut text = format!("{key}\n{}\n{}\n", cached.name, cached.walks);
            for k in &cached.skipped {
                text.push_str(k);
                text.push('\n');
            }
            let dir = out.join("cache");
            std::fs::create_dir_all(&dir).map_err(io(&dir))?;
            write_if_changed(note, &text)?;
        }
        Ok(cached)
    }
}

/// The module a cache note describes, if the note's key is `key` and the module file exists.
fn read_note(note: &Path, key: &str, out: &Path) -> Option<Cached> {
    let text = std::fs::read_to_string(note).ok()?;
    let mut lines = text.lines();
    if lines.next()? != key {
        return None;
    }
    let name = lines.next()?.to_string();
    let walks = lines.next()?.parse().ok()?;
    if !out.join(format!("{name}.rs")).is_file() {
        return None;
    }
    Some(Cached {
        name,
        walks,
        skipped: lines.map(str::to_string).collect(),
    })
}

fn write_if_changed(path: &Path, content: &str) -> Result<(), GenerateError> {
    if std::fs::read_to_string(path).ok().as_deref() == Some(content) {
        return Ok(());
    }
    std::fs::write(path, content).map_err(io(path))
}
