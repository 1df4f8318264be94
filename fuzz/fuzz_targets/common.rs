//! What both targets share: the file name an input is parsed under, and the located-error check.

/// `models/NAME.toml` for the first `name = "NAME"` in the input (a model's name must match its
/// file's stem, so the fuzzer can reach past that check), else `models/fuzz.toml`.
pub fn file_name(data: &[u8]) -> String {
    let text = String::from_utf8_lossy(data);
    let name = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("name = \"")?.split('"').next())
        .filter(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or("fuzz");
    format!("models/{name}.toml")
}

/// Panics (a finding) unless `shown` is `FILE:LINE:COLUMN: message` with a help line.
pub fn assert_located(file: &str, shown: &str) {
    let rest = shown
        .strip_prefix(file)
        .and_then(|r| r.strip_prefix(':'))
        .unwrap_or_else(|| panic!("error not named by file: {shown}"));
    let mut parts = rest.splitn(3, ':');
    let (line, column, message) = (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    );
    let numeric = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    assert!(
        numeric(line) && numeric(column) && message.starts_with(' '),
        "error not located: {shown}"
    );
    let first = message.lines().next().unwrap_or("").trim();
    assert!(!first.is_empty(), "empty message: {shown}");
    assert!(shown.contains("\n  help: "), "no help: {shown}");
}
