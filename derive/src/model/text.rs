//! Checks of a model file's raw text before TOML reads it: UTF-8, and no control characters.
//!
//! Why here: the TOML reader reports an invalid byte as a failure to read the file, and a bare
//! carriage return or a form feed with an empty message; both deserve the byte's own line and
//! column and a word on what it is.

use super::error::{ModelError, Source};

/// The file's text, or an error at its first byte that is not UTF-8.
pub(crate) fn utf8<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str, ModelError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let valid = std::str::from_utf8(&bytes[..at]).expect("valid up to here");
        let source = Source { file, text: valid };
        let what = match e.error_len() {
            Some(_) => format!("byte 0x{:02X} is not valid UTF-8", bytes[at]),
            None => format!(
                "the file ends inside a UTF-8 character (byte 0x{:02X})",
                bytes[at]
            ),
        };
        source.error(
            at,
            format!("{what}: a model file is UTF-8 text"),
            "save the file as UTF-8 (an editor's \"encoding\" setting; `iconv -f latin1 -t utf-8` \
             converts Latin-1); names and expressions are ASCII, comments and docs any UTF-8",
        )
    })
}

/// The name of a control character, for messages.
fn control_name(c: char) -> String {
    let name = match c {
        '\0' => "NUL",
        '\u{7}' => "bell",
        '\u{8}' => "backspace",
        '\u{b}' => "vertical tab",
        '\u{c}' => "form feed",
        '\u{1b}' => "escape",
        '\u{7f}' => "delete",
        _ => "control character",
    };
    format!("{name} (U+{:04X})", c as u32)
}

/// An error at the first control character TOML does not allow anywhere in a file: all of
/// U+0000-U+001F and U+007F except tab and line ends (LF, or CR LF).
pub(crate) fn control_characters(source: &Source) -> Result<(), ModelError> {
    let text = source.text;
    let mut chars = text.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c == '\r' {
            if chars.peek().map(|&(_, n)| n) == Some('\n') {
                continue;
            }
            return Err(source.error(
                i,
                "carriage return (CR, U+000D) without a line feed after it",
                "end lines with LF or CR LF; a CR alone is an old Mac line ending: convert the \
                 file's line endings (e.g. `tr '\\r' '\\n'`), or remove the stray CR",
            ));
        }
        if (c.is_control() && c != '\t' && c != '\n' && (c as u32) < 0x80) || c == '\u{7f}' {
            return Err(source.error(
                i,
                format!(
                    "{} in the file: TOML allows no control characters but tab and line ends",
                    control_name(c)
                ),
                "remove it; a text editor may show it as `^L` or a box",
            ));
        }
    }
    Ok(())
}
