//! Errors in model files, located by line and column.

use std::ops::Range;

use super::Position;

/// A problem in a model file: where it is, what is wrong, and what to fix.
///
/// Displays as `FILE:LINE:COLUMN: MESSAGE` followed by an indented `help:` line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}\n  help: {help}")]
pub struct ModelError {
    /// The model file's name as given to [`super::load`] or [`super::parse_model`].
    pub file: String,
    /// 1-based line of the offending text.
    pub line: usize,
    /// 1-based column of the offending text, counted in characters.
    pub column: usize,
    /// What is wrong, naming the offending thing.
    pub message: String,
    /// What to write instead.
    pub help: String,
}

/// A model file's text, for turning byte offsets into positions and building errors.
pub(crate) struct Source<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    /// The line and column of byte `offset` (clamped to the text, rounded down to a character).
    pub fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Position {
            line: before.matches('\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
        }
    }

    /// An error at byte `offset`.
    pub fn error(
        &self,
        offset: usize,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> ModelError {
        self.error_at(self.position(offset), message, help)
    }

    /// An error at `position`.
    pub fn error_at(
        &self,
        position: Position,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> ModelError {
        ModelError {
            file: self.file.to_string(),
            line: position.line,
            column: position.column,
            message: message.into(),
            help: help.into(),
        }
    }

    /// Where the text of a TOML string value whose token spans `span` begins, and whether byte
    /// offsets inside the string's value map one-to-one onto the file (true for basic strings
    /// without escapes and for literal strings; multi-line strings and escapes fall back to the
    /// token's start).
    pub fn string_content(&self, span: &Range<usize>) -> (usize, bool) {
        let token = self.text.get(span.clone()).unwrap_or("");
        if token.starts_with("\"\"\"") || token.starts_with("'''") {
            return (span.start, false);
        }
        if token.starts_with('\'') {
            return (span.start + 1, true);
        }
        if token.starts_with('"') {
            return (span.start + 1, !token.contains('\\'));
        }
        (span.start, false)
    }

    /// The file offset of byte `offset` inside a string value whose token spans `span`.
    pub fn in_string(&self, span: &Range<usize>, offset: usize) -> usize {
        match self.string_content(span) {
            (start, true) => start + offset,
            (start, false) => start,
        }
    }

    /// A TOML syntax or shape error, located by its span.
    pub fn toml_error(&self, e: &toml::de::Error) -> ModelError {
        let offset = e.span().map_or(0, |s| s.start);
        let message = e.message().trim().to_string();
        let first = message.lines().next().unwrap_or("").to_string();
        let help = if first.starts_with("missing field") {
            format!(
                "add the {} to this table (see models/crossed_frames.toml for the format)",
                first.trim_start_matches("missing ")
            )
        } else if first.starts_with("unknown field") {
            "remove or rename this field: the fields allowed here are the ones listed".into()
        } else if first.starts_with("invalid type") {
            "expressions are quoted strings (`mass = \"m\"`), numbers are bare (`value = 1.0`), \
             and lists use brackets"
                .into()
        } else if first.contains("recursion limit") {
            "arrays and inline tables nest too deep here: a model file needs at most two levels \
             (`points = { hub = [\"0\", \"0\"] }`)"
                .into()
        } else if first.starts_with("invalid length") {
            if first.ends_with(super::raw::PAIR) {
                "write two names, e.g. `between = [\"leg1\", \"leg2\"]`".into()
            } else if first.ends_with(super::raw::POINT) {
                "write a point as its two coordinates, e.g. `hub = [\"0\", \"0\"]`".into()
            } else {
                "write the expected number of elements".into()
            }
        } else {
            "fix the TOML syntax here (see models/crossed_frames.toml for the format)".into()
        };
        let mut message = message
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        if message.is_empty() {
            // The TOML reader gives some syntax errors no text: say what is there.
            message = match self.text.get(offset..).and_then(|t| t.chars().next()) {
                None => "TOML syntax error: the file ends here, where more is expected (a \
                         value after `=`, a closing quote or bracket)"
                    .into(),
                Some(c) => format!("TOML syntax error: unexpected {c:?} here"),
            };
        }
        self.error(offset, message, help)
    }
}
