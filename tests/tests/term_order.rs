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

/// The child: prints every derivation into the file `OUT` names (a no-op in a normal run).
#[test]
fn child_prints_every_derivation() {
    if let Some(file) = std::env::var_os(OUT) {
        std::fs::write(&file, printed_derivations()).expect("write the derivations");
    }
}

/// The derivations printed by a child process whose term order is salted by `salt`.
fn printed_with_salt(salt: &str) -> String {
    let file = std::env::temp_dir().join(format!(
        "walker-term-order-{}-{salt}.txt",
        std::process::id()
    ));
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
    let text = std::fs::read_to_string(&file).expect("the child's derivations");
    let _ = std::fs::remove_file(&file);
    text
}

#[test]
fn printed_derivations_do_not_depend_on_the_term_order() {
    if std::env::var_os(OUT).is_some() {
        return; // inside a child
    }
    let plain = printed_with_salt("0");
    let salted = printed_with_salt("7919");
    assert!(
        plain.contains("== crossed_frames.toml rust"),
        "every model printed"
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
