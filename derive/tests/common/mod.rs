//! Helpers shared by the hostile-input tests: edits of the reference model, the located-error
//! check, and the time bound.

#![allow(dead_code)]

use std::sync::mpsc;
use std::time::Duration;

use walker_derive::model::{self, Model, ModelError};

pub const GOOD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");

/// The file name the edited reference model is parsed under.
pub const FILE: &str = "models/crossed_frames.toml";

/// How long any one model may take to parse (and derive): the bound is the property.
pub const BOUND: Duration = Duration::from_secs(10);

/// The reference model with `from` (which must occur once) replaced by `to`, and `append`
/// added at the end, parsed.
pub fn edit(from: &str, to: &str, append: &str) -> Result<Model, ModelError> {
    let good = std::fs::read_to_string(GOOD).unwrap();
    assert_eq!(good.matches(from).count(), 1, "{from:?} must occur once");
    let src = good.replace(from, to) + append;
    bounded(move || model::parse_model(FILE, &src))
}

/// Like [`edit`], but the edit must fail; the error must be located.
#[track_caller]
pub fn edit_err(from: &str, to: &str) -> ModelError {
    match edit(from, to, "") {
        Ok(_) => panic!("the edit to {:?} loads", &to[..to.len().min(60)]),
        Err(e) => {
            located(&e.to_string());
            e
        }
    }
}

/// Asserts that `shown` is `FILE:LINE:COLUMN: message` with a non-empty message and a help.
#[track_caller]
pub fn located(shown: &str) {
    let mut parts = shown.splitn(4, ':');
    let (file, line, column, rest) = (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    );
    let numeric = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    assert!(
        !file.is_empty() && numeric(line) && numeric(column) && rest.starts_with(' '),
        "not located: {shown}"
    );
    let message = rest.lines().next().unwrap_or("").trim();
    assert!(!message.is_empty(), "empty message: {shown}");
    assert!(shown.contains("\n  help: "), "no help: {shown}");
}

/// Runs `f` on a thread of its own with a 2 MiB stack; fails if it takes longer than [`BOUND`]
/// or panics.
pub fn bounded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let _ = tx.send(f());
        })
        .unwrap();
    match rx.recv_timeout(BOUND) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("ran for more than {BOUND:?}"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("panicked"),
    }
}

/// The model file at `path` (under the workspace) with `from` (which must occur once) replaced
/// by `to`.
pub fn edited_file(path: &str, from: &str, to: &str) -> String {
    let good = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(good.matches(from).count(), 1, "{from:?} must occur once");
    good.replace(from, to)
}

/// The edited source `src` (shown as `file`) fails to load at the line of `needle`, with
/// `message` in its message and `help` in its help.
#[track_caller]
pub fn fails_at_line(file: &str, src: &str, needle: &str, message: &str, help: &str) {
    let e = match model::parse_model(file, src) {
        Ok(_) => panic!("the edit still loads (needle {needle:?})"),
        Err(e) => e,
    };
    let at = src.find(needle).expect("needle in the edited model");
    assert_eq!(e.line, src[..at].matches('\n').count() + 1, "line of: {e}");
    assert!(
        e.message.contains(message),
        "message lacks {message:?}: {e}"
    );
    assert!(e.help.contains(help), "help lacks {help:?}: {e}");
}
