//! Nothing printed depends on the engine's internal term order.
//!
//! The monomial order weighs each name by a hash of its text (derive/src/expr/poly.rs); the
//! printers sort by the names instead, so that the printed equations read as they always did.
//! This checks it: every model file's derivation, in all four formats (text, JSON, LaTeX and the
//! generated Rust), is byte-identical under the default weights and under weights salted by
//! `WALKER_TERM_ORDER_SALT`, a different term order. A process reads the salt once, so each
//! order runs in a process of its own: this test binary, run again as a child.

use std::path::{Path, PathBuf};
use std::process::Command;
use walker_derive::expr::name::TERM_ORDER_SALT;

/// Where a child writes what it printed.
const OUT: &str = "WALKER_TERM_ORDER_OUT";

/// Every model file of the repository: models/ and the test fixtures.
fn model_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [root.join("../models"), root.join("external/models")] {
        let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{dir:?}: {e}"));
        for entry in entries {
            let path = entry.expect("directory entry").path();
            if path.extension().is_some_and(|x| x == "toml") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// Every model's derivation in the four formats, each under a `== FILE FORMAT` line.
fn printed_derivations() -> String {
    use walker_cli::cli::derive_cmd::{to_json, to_latex, to_text};
    let mut out = String::new();
    for path in model_files() {
        let name = path
            .file_name()
            .expect("file")
            .to_string_lossy()
            .to_string();
        let model = walker_derive::model::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let eq = walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
        let rust = walker_derive::emit::emit(&eq).unwrap_or_else(|e| panic!("{name}: {e}"));
        let json = serde_json::to_string_pretty(&to_json(&eq)).expect("JSON");
        for (format, text) in [
            ("text", to_text(&eq)),
            ("json", json),
            ("latex", to_latex(&eq)),
            ("rust", rust),
        ] {
            out.push_str(&format!("== {name} {format}\n{text}\n"));
        }
    }
    out
}

/// The weights of a few names: what the salt changes (so that the test can tell it took effect).
fn weights() -> String {
    ["m", "l", "theta1", "theta2", "eta", "phi"]
        .map(|n| walker_derive::expr::name::Name::new(n).weight().to_string())
        .join(" ")
}

/// The child: prints every derivation into the file `OUT` names, after a line of name weights
/// (a no-op in a normal run).
#[test]
fn child_prints_every_derivation() {
    if let Some(file) = std::env::var_os(OUT) {
        let text = format!("{}\n{}", weights(), printed_derivations());
        std::fs::write(&file, text).expect("write the derivations");
    }
}

/// The name weights and the derivations printed by a child process whose term order is
/// salted by `salt`.
fn printed_with_salt(salt: &str) -> (String, String) {
    let file = std::env::temp_dir().join(format!(
        "walker-term-order-{}-{salt}.txt",
        std::process::id()
    ));
    let _ = std::fs::remove_file(&file);
    let child = Command::new(std::env::current_exe().expect("this test binary"))
        .args([
            "--exact",
            "child_prints_every_derivation",
            "--test-threads=1",
        ])
        .env(TERM_ORDER_SALT, salt)
        .env(OUT, &file)
        .output()
        .expect("run the child");
    assert!(
        child.status.success(),
        "the child with salt {salt} failed: {}\n{}{}",
        child.status,
        String::from_utf8_lossy(&child.stdout),
        String::from_utf8_lossy(&child.stderr)
    );
    assert!(
        String::from_utf8_lossy(&child.stdout).contains("1 passed"),
        "the child ran its test"
    );
    let text = std::fs::read_to_string(&file).expect("the child's derivations");
    let _ = std::fs::remove_file(&file);
    let (weights, printed) = text.split_once('\n').expect("a line of weights");
    (weights.to_string(), printed.to_string())
}

#[test]
fn printed_derivations_do_not_depend_on_the_term_order() {
    if std::env::var_os(OUT).is_some() {
        return; // inside a child
    }
    let (w_plain, plain) = printed_with_salt("0");
    let (w_salted, salted) = printed_with_salt("7919");
    assert_ne!(w_plain, w_salted, "the salt changes the weights");
    let sections = plain.lines().filter(|l| l.starts_with("== ")).count();
    assert_eq!(
        sections,
        4 * model_files().len(),
        "every model in every format"
    );
    if plain != salted {
        // Name the first section that differs, and its first differing line.
        let sections = |s: &str| -> Vec<(String, String)> {
            s.split("\n== ")
                .map(|sec| {
                    let (head, body) = sec.split_once('\n').unwrap_or((sec, ""));
                    (head.trim_start_matches("== ").to_string(), body.to_string())
                })
                .collect()
        };
        for ((head, a), (_, b)) in sections(&plain).iter().zip(&sections(&salted)) {
            if a != b {
                let line = a.lines().zip(b.lines()).find(|(x, y)| x != y);
                panic!("{head} differs under another term order: {line:?}");
            }
        }
        panic!("the printed derivations differ in length under another term order");
    }
}
