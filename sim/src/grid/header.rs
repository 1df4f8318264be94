//! Shard files: a header line naming the run, then the points of one shard.
//!
//! The header makes a shard file self-describing, so `walker merge` can refuse what does not
//! belong together (another model, a changed model file, another grid or tolerance, a shard
//! twice or not at all) instead of drawing a figure from a mixture. A rerun of the same shard
//! checks the header of the file it resumes and refuses a file of another run.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// First line of a shard file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The command: `atlas`, `basin` or `bifurcation`.
    pub kind: String,
    /// Model name.
    pub model: String,
    /// [`crate::model::Walker::model_hash`] of the model, 16 hex digits.
    pub model_hash: String,
    /// The command's whole grid, settings and options.
    pub spec: Value,
    /// [I, N]: this file is shard I of N.
    pub shard: [usize; 2],
}

/// Why a grid run or merge could not go on.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    /// Bad command-line values; the text says which and why.
    #[error("{0}")]
    Usage(String),
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// Shard files that do not make one whole run; the text says what is missing or foreign.
    #[error("{0}")]
    Merge(String),
    /// No result could be computed (e.g. a basin whose cycle is not found).
    #[error("{0}")]
    NoResult(String),
}

impl From<crate::sweep::SweepError> for GridError {
    fn from(e: crate::sweep::SweepError) -> Self {
        match e {
            crate::sweep::SweepError::Io { path, message } => GridError::Io { path, message },
            e => GridError::Usage(e.to_string()),
        }
    }
}

/// A figure that could not be written: the file or folder and the reason, once each (the
/// figure's own defects, which no input causes, as a failed computation). The command line's
/// error takes it from here.
impl From<crate::plot::PlotError> for GridError {
    fn from(e: crate::plot::PlotError) -> Self {
        use crate::plot::PlotError;
        match e {
            PlotError::Io { path, source } => GridError::Io {
                path: path.display().to_string(),
                message: source.to_string(),
            },
            PlotError::Draw { path, message } => GridError::Io {
                path: path.display().to_string(),
                message: format!("drawing the figure: {message}"),
            },
            other => GridError::NoResult(other.to_string()),
        }
    }
}

/// An I/O error of `path` as a [`GridError`].
pub fn io_error(path: &Path) -> impl Fn(std::io::Error) -> GridError + '_ {
    move |e| GridError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// DIR/NAME.shard-I-of-N.jsonl.
pub fn shard_path(dir: &Path, name: &str, shard: [usize; 2]) -> PathBuf {
    dir.join(format!("{name}.shard-{}-of-{}.jsonl", shard[0], shard[1]))
}

impl Header {
    /// Creates `path` holding this header, or checks that an existing (resumed) file has it.
    pub fn prepare(&self, path: &Path) -> Result<(), GridError> {
        let io = io_error(path);
        if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            crate::folder::create(d).map_err(io_error(d))?;
        }
        let bytes = if path.exists() {
            crate::bounded_read::read_kept(path).map_err(&io)?
        } else {
            Vec::new()
        };
        let first = bytes.split(|b| *b == b'\n').next().unwrap_or_default();
        if first.iter().all(u8::is_ascii_whitespace) {
            // A new file (or one cut short before its header was written).
            let line = serde_json::to_string(self).expect("JSON of a header");
            return std::fs::write(path, format!("{line}\n")).map_err(&io);
        }
        let found =
            parse(first).map_err(|m| GridError::Usage(format!("{}: {m}", path.display())))?;
        if let Some(why) = self.difference(&found) {
            return Err(GridError::Usage(format!(
                "{} is the shard file of another run ({why}): remove it or write this run into another directory",
                path.display()
            )));
        }
        Ok(())
    }

    /// What differs between two headers, or `None` when they are of the same run and shard.
    pub fn difference(&self, other: &Header) -> Option<String> {
        let d = |f: &str, a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| {
            Some(format!("{f} {a:?} here, {b:?} there"))
        };
        if self.kind != other.kind {
            return d("kind", &self.kind, &other.kind);
        }
        if self.model != other.model {
            return d("model", &self.model, &other.model);
        }
        if self.model_hash != other.model_hash {
            return d("model hash", &self.model_hash, &other.model_hash);
        }
        if self.spec != other.spec {
            return Some(spec_difference(&self.spec, &other.spec));
        }
        if self.shard != other.shard {
            return d("shard", &self.shard, &other.shard);
        }
        None
    }
}

/// The entries two specs differ in, each as `spec: name A here, B there`, a long value shown
/// from a little before where the two first differ: the whole spec of both, its options' Debug
/// text included, was a kilobyte a side.
fn spec_difference(a: &Value, b: &Value) -> String {
    let text = |v: Option<&Value>| match v {
        None => "nothing".to_string(),
        Some(Value::String(s)) => s.clone(),
        Some(v) => v.to_string(),
    };
    let pair = |p: String, q: String| {
        if p.chars().count() <= 80 && q.chars().count() <= 80 {
            return format!("{p} here, {q} there");
        }
        let at = p
            .char_indices()
            .zip(q.chars())
            .find(|((_, c), d)| c != d)
            .map_or(p.len().min(q.len()), |((i, _), _)| i);
        // The same text up to `at` in both, so `from` is a character boundary of both.
        let from = p[..at].char_indices().rev().nth(30).map_or(0, |(i, _)| i);
        let window = |t: &str| t[from..].chars().take(60).collect::<String>();
        format!("...{}... here, ...{}... there", window(&p), window(&q))
    };
    let parts: Vec<String> = match (a.as_object(), b.as_object()) {
        (Some(x), Some(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter()
                .filter(|k| x.get(*k) != y.get(*k))
                .map(|k| format!("{k} {}", pair(text(x.get(k)), text(y.get(k)))))
                .collect()
        }
        _ => vec![pair(text(Some(a)), text(Some(b)))],
    };
    format!("spec: {}", parts.join("; "))
}

fn parse(line: &[u8]) -> Result<Header, String> {
    let text = std::str::from_utf8(line).map_err(|_| "the header line is not UTF-8".to_string())?;
    serde_json::from_str(text)
        .map_err(|e| format!("the first line is not a shard header ({e}): not a shard file"))
}

/// A shard file read whole: its header and its other (non-blank) lines.
#[derive(Clone, Debug)]
pub struct ShardFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its header.
    pub header: Header,
    /// Its point lines, as text (a line that is not UTF-8 is left out).
    pub lines: Vec<String>,
    /// How many lines were left out as not UTF-8 (a point cut short in a character).
    pub not_text: usize,
}

impl ShardFile {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, GridError> {
        let bytes = crate::bounded_read::read_kept(path).map_err(io_error(path))?;
        let mut lines = bytes.split(|b| *b == b'\n');
        let header = parse(lines.next().unwrap_or_default())
            .map_err(|m| GridError::Merge(format!("{}: {m}", path.display())))?;
        let (mut kept, mut not_text) = (Vec::new(), 0);
        for l in lines.filter(|l| !l.iter().all(u8::is_ascii_whitespace)) {
            match String::from_utf8(l.to_vec()) {
                Ok(text) => kept.push(text),
                Err(_) => not_text += 1,
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            header,
            lines: kept,
            not_text,
        })
    }
}

/// Checks that `files` are the shards 0..N-1 of one run, each once, of the compiled model whose
/// hash is `model_hash`; returns the common header (with shard [0, N]).
pub fn check_shards(files: &[ShardFile], model_hash: u64) -> Result<Header, GridError> {
    let first = files
        .first()
        .ok_or_else(|| GridError::Merge("no shard files given".into()))?;
    let h0 = &first.header;
    let n = h0.shard[1];
    let mut owner: Vec<Option<&Path>> = vec![None; n];
    for f in files {
        let h = &f.header;
        let mut same = h.clone();
        same.shard = h0.shard;
        if let Some(why) = h0.difference(&same) {
            return Err(GridError::Merge(format!(
                "{} is foreign to {}: {why}",
                f.path.display(),
                first.path.display()
            )));
        }
        if h.shard[1] != n {
            return Err(GridError::Merge(format!(
                "{} is shard {} of {}, but {} is of {n}: shards of different splits",
                f.path.display(),
                h.shard[0],
                h.shard[1],
                first.path.display()
            )));
        }
        let i = h.shard[0];
        match owner.get_mut(i) {
            None => {
                return Err(GridError::Merge(format!(
                    "{}: shard {i} of {n} does not exist",
                    f.path.display()
                )))
            }
            Some(Some(p)) => {
                return Err(GridError::Merge(format!(
                    "shard {i} of {n} given twice: {} and {}",
                    p.display(),
                    f.path.display()
                )))
            }
            Some(slot) => *slot = Some(&f.path),
        }
    }
    let missing: Vec<String> = owner
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(i, _)| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(GridError::Merge(format!(
            "shard(s) {} of {n} missing: every shard 0..{} must be given once",
            missing.join(", "),
            n - 1
        )));
    }
    let compiled = format!("{model_hash:016x}");
    if h0.model_hash != compiled {
        return Err(GridError::Merge(format!(
            "the shards were computed with model {} of hash {}, but the compiled {} has hash {compiled}: the model file changed since",
            h0.model, h0.model_hash, h0.model
        )));
    }
    let mut h = h0.clone();
    h.shard = [0, n];
    Ok(h)
}
