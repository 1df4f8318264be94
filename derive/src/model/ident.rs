//! The one place where model names become Rust identifiers.

/// Every Rust keyword, strict or reserved, in any edition up to 2024.
const KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "Self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "union", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Turns a model name into the Rust identifier generated code uses for it.
///
/// A valid name is `[A-Za-z_][A-Za-z0-9_]*` (and not `_` alone). Rust keywords get a trailing
/// underscore (`self` becomes `self_`, `type` becomes `type_`); every other valid name is
/// returned unchanged. An invalid name is an error whose text says why.
pub fn rust_ident(name: &str) -> Result<String, String> {
    let Some(first) = name.chars().next() else {
        return Err("a name cannot be empty".into());
    };
    if !(first.is_ascii_alphabetic() || first == '_') {
        return Err(format!(
            "a name must start with an ASCII letter or `_`, not `{first}`"
        ));
    }
    if let Some(bad) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_'))
    {
        return Err(format!(
            "a name may contain only ASCII letters, digits and `_`, not `{bad}`"
        ));
    }
    if name == "_" {
        return Err("`_` alone is not a usable name".into());
    }
    if KEYWORDS.contains(&name) {
        return Ok(format!("{name}_"));
    }
    Ok(name.to_string())
}

/// Whether `name` is a valid model name (see [`rust_ident`]).
pub fn is_ident(name: &str) -> bool {
    rust_ident(name).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table() {
        let ok = [
            ("theta1", "theta1"),
            ("I", "I"),
            ("_x", "_x"),
            ("frame_2", "frame_2"),
            ("self", "self_"),
            ("Self", "Self_"),
            ("type", "type_"),
            ("fn", "fn_"),
            ("match", "match_"),
            ("async", "async_"),
            ("gen", "gen_"),
            ("self_", "self_"),
            ("types", "types"),
        ];
        for (name, want) in ok {
            assert_eq!(rust_ident(name).as_deref(), Ok(want), "{name:?}");
        }
        let bad = [
            ("", "empty"),
            ("theta-1", "not `-`"),
            ("1x", "start with"),
            ("a.b", "not `.`"),
            ("θ", "start with"),
            ("x y", "not ` `"),
            ("_", "alone"),
        ];
        for (name, why) in bad {
            let e = rust_ident(name).expect_err(name);
            assert!(e.contains(why), "{name:?}: {e}");
            assert!(!is_ident(name));
        }
    }
}
