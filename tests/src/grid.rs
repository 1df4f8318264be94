//! Helpers of the grid-command tests (atlas, basin): temporary directories, running every shard
//! of a grid, comparing output files byte for byte.

use crate::cli::walker;
use crate::TempDir;
use std::path::{Path, PathBuf};

/// A fresh, empty directory under the system's temporary directory, removed when dropped.
pub fn temp_dir(name: &str) -> TempDir {
    TempDir::new(&format!("grid-test-{name}"))
}

/// `walker ARGS... --out DIR --quiet --shard I/N` for every I; the shard files, in shard order.
pub fn run_shards(args: &[&str], dir: &Path, n: usize) -> Vec<PathBuf> {
    let out = dir.to_str().unwrap();
    (0..n)
        .map(|i| {
            let shard = format!("{i}/{n}");
            let mut a = args.to_vec();
            a.extend(["--out", out, "--quiet", "--shard", &shard]);
            let printed = walker(&a).unwrap();
            let path = PathBuf::from(printed.trim());
            assert!(path.exists(), "{printed}");
            assert!(
                path.to_str()
                    .unwrap()
                    .ends_with(&format!(".shard-{i}-of-{n}.jsonl")),
                "{printed}"
            );
            path
        })
        .collect()
}

/// `walker merge OUT FILES...`.
pub fn merge(out: &Path, files: &[PathBuf]) -> Result<String, walker_cli::cli::CliError> {
    let mut a = vec!["merge".to_string(), out.display().to_string()];
    a.extend(files.iter().map(|f| f.display().to_string()));
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    walker(&a)
}

/// Asserts DIR_A/STEM.EXT and DIR_B/STEM.EXT are byte-identical for every extension.
pub fn assert_same_files(a: &Path, b: &Path, stem: &str, exts: &[&str]) {
    for e in exts {
        let (fa, fb) = (a.join(format!("{stem}.{e}")), b.join(format!("{stem}.{e}")));
        let (da, db) = (std::fs::read(&fa).unwrap(), std::fs::read(&fb).unwrap());
        assert!(da == db, "{} and {} differ", fa.display(), fb.display());
    }
}

/// Replaces the first occurrence of `from` in the first line (the header) of a shard file.
pub fn edit_header(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    let (head, rest) = text.split_once('\n').unwrap();
    assert!(head.contains(from), "{head} has no {from}");
    std::fs::write(path, format!("{}\n{rest}", head.replacen(from, to, 1))).unwrap();
}

/// Rewrites the spec of a shard file's header (its first line, JSON) with `edit`.
pub fn edit_spec(path: &Path, edit: impl Fn(&mut serde_json::Value)) {
    let text = std::fs::read_to_string(path).unwrap();
    let (head, rest) = text.split_once('\n').unwrap();
    let mut h: serde_json::Value = serde_json::from_str(head).unwrap();
    edit(&mut h["spec"]);
    std::fs::write(path, format!("{h}\n{rest}")).unwrap();
}

/// Copies of the shard files `files` into `dir` (named TAG0.jsonl, ...), each then edited by
/// `edit` (its path): shards that agree with each other on an edited header.
pub fn edited_copies(
    files: &[PathBuf],
    dir: &Path,
    tag: &str,
    edit: impl Fn(&Path),
) -> Vec<PathBuf> {
    files
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let p = dir.join(format!("{tag}{i}.jsonl"));
            std::fs::copy(f, &p).unwrap();
            edit(&p);
            p
        })
        .collect()
}

/// [`edited_copies`] with every header's spec rewritten alike by `edit`: shards that agree with
/// each other on a spec no command builds.
pub fn with_spec(
    files: &[PathBuf],
    dir: &Path,
    tag: &str,
    edit: impl Fn(&mut serde_json::Value),
) -> Vec<PathBuf> {
    edited_copies(files, dir, tag, |p| edit_spec(p, &edit))
}
