//! Display text for model names: Greek letters and subscripts, as the paper writes them.
//!
//! Model files name things in ASCII (`theta1_dot`, `eps`, `phi`); a figure should read θ₁', ε,
//! φ. [`display_name`] turns one name into display text, [`symbols`] does it for every word of a
//! free text (a title, an axis label), and the drawing code passes every text it draws through
//! [`symbols`], so figures show symbols while their data files (CSV, JSON) keep the ASCII names
//! a program can look up. The SVG shows the same Unicode text as the PNG. Every character these
//! functions can produce has a glyph in the embedded font (a test checks it).

/// Greek letter names and their letters; `eps` is the paper's short name for epsilon.
const GREEK: [(&str, char); 48] = [
    ("alpha", 'α'),
    ("beta", 'β'),
    ("gamma", 'γ'),
    ("delta", 'δ'),
    ("epsilon", 'ε'),
    ("eps", 'ε'),
    ("zeta", 'ζ'),
    ("eta", 'η'),
    ("theta", 'θ'),
    ("iota", 'ι'),
    ("kappa", 'κ'),
    ("lambda", 'λ'),
    ("mu", 'μ'),
    ("nu", 'ν'),
    ("xi", 'ξ'),
    ("pi", 'π'),
    ("rho", 'ρ'),
    ("sigma", 'σ'),
    ("tau", 'τ'),
    ("upsilon", 'υ'),
    ("phi", 'φ'),
    ("chi", 'χ'),
    ("psi", 'ψ'),
    ("omega", 'ω'),
    ("Alpha", 'Α'),
    ("Beta", 'Β'),
    ("Gamma", 'Γ'),
    ("Delta", 'Δ'),
    ("Epsilon", 'Ε'),
    ("Eps", 'Ε'),
    ("Zeta", 'Ζ'),
    ("Eta", 'Η'),
    ("Theta", 'Θ'),
    ("Iota", 'Ι'),
    ("Kappa", 'Κ'),
    ("Lambda", 'Λ'),
    ("Mu", 'Μ'),
    ("Nu", 'Ν'),
    ("Xi", 'Ξ'),
    ("Pi", 'Π'),
    ("Rho", 'Ρ'),
    ("Sigma", 'Σ'),
    ("Tau", 'Τ'),
    ("Upsilon", 'Υ'),
    ("Phi", 'Φ'),
    ("Chi", 'Χ'),
    ("Psi", 'Ψ'),
    ("Omega", 'Ω'),
];

/// The Greek letter a whole word names, if it names one.
fn greek(word: &str) -> Option<char> {
    GREEK.iter().find(|(n, _)| *n == word).map(|(_, c)| *c)
}

/// A digit as a subscript digit (₀ .. ₉).
fn subscript(d: char) -> char {
    d.to_digit(10)
        .and_then(|v| char::from_u32(0x2080 + v))
        .unwrap_or(d)
}

/// The display text of one model name, or `None` when it has no Greek stem.
///
/// A name is a stem of letters, optional digits, then optional `_dot` / `_ddot` parts; the stem
/// must name a Greek letter: `theta1_dot` -> `θ₁'`, `eps` -> `ε`, `phi` -> `φ`, `eta2_ddot` ->
/// `η₂''`.
fn greek_name(name: &str) -> Option<String> {
    let mut parts = name.split('_');
    let head = parts.next()?;
    let letters = head.trim_end_matches(|c: char| c.is_ascii_digit());
    let mut out = String::new();
    out.push(greek(letters)?);
    out.extend(head[letters.len()..].chars().map(subscript));
    for part in parts {
        match part {
            "dot" => out.push('\''),
            "ddot" => out.push_str("''"),
            _ => return None,
        }
    }
    Some(out)
}

/// Display text of a model name (a coordinate, velocity, parameter or descriptor).
///
/// Greek stems become Greek letters, trailing digits subscripts and `_dot` a prime:
/// `theta1_dot` -> `θ₁'`, `nu` -> `ν`, `eps` -> `ε`, `phi` -> `φ`. A Latin stem keeps its letters
/// and gets the same subscripts and primes (`x1_dot` -> `x₁'`); any other name is returned as
/// it is (`frame2_tip0`, `m_frame`, `r`).
pub fn display_name(name: &str) -> String {
    if let Some(g) = greek_name(name) {
        return g;
    }
    let mut parts = name.split('_');
    let head = parts.next().unwrap_or_default();
    let letters = head.trim_end_matches(|c: char| c.is_ascii_digit());
    let suffix: Vec<&str> = parts.collect();
    let plain_suffix = suffix.iter().all(|p| *p == "dot" || *p == "ddot");
    if letters.is_empty() || !letters.chars().all(|c| c.is_ascii_alphabetic()) || !plain_suffix {
        return name.to_owned();
    }
    let mut out: String = letters.to_owned();
    out.extend(head[letters.len()..].chars().map(subscript));
    for p in suffix {
        out.push_str(if p == "dot" { "'" } else { "''" });
    }
    out
}

/// `text` with every word that is a Greek-stemmed model name shown as [`display_name`] shows it,
/// and the powers `^2`, `^3` as superscripts.
///
/// A word is a maximal run of ASCII letters, digits and `_`. Only lower-case Greek-stemmed words
/// change (capitalised ones are taken for English: `Panel Alpha` stays)
/// (`theta2'/theta1'` -> `θ₂'/θ₁'`, `eta = 0.1` -> `η = 0.1`); other words, units and numbers
/// stay as written (`step period T [s]`, `r [m]`); `kg m^2` reads `kg m²`.
pub fn symbols(text: &str) -> String {
    let text = text.replace("^2", "²").replace("^3", "³");
    let text = text.as_str();
    let mut out = String::with_capacity(text.len());
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if !word.is_empty() {
            // Capitalised words of a text are English ("Panel Alpha"), not symbols.
            let lower = word.starts_with(|c: char| c.is_ascii_lowercase());
            match greek_name(word).filter(|_| lower) {
                Some(g) => out.push_str(&g),
                None => out.push_str(word),
            }
            word.clear();
        }
    };
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

/// An axis label: the quantity's display name and its unit, `θ₁ [rad]`; no brackets when the
/// unit is empty or `1` (a ratio).
pub fn axis_label(name: &str, unit: &str) -> String {
    let shown = display_name(name);
    match unit.trim() {
        "" | "1" | "-" => shown,
        u => format!("{shown} [{u}]"),
    }
}

/// A description up to its first `;` or sentence end (`.` then a space or the end) outside
/// parentheses: `Radius at which the mass sits (Fig. 4, right); sets I.` -> `Radius at which
/// the mass sits (Fig. 4, right)`.
fn first_clause(doc: &str) -> &str {
    let doc = doc.trim();
    let mut depth = 0i32;
    let bytes = doc.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'(' => depth += 1,
            b')' => depth -= 1,
            b';' if depth <= 0 => return doc[..i].trim_end(),
            b'.' if depth <= 0 && bytes.get(i + 1).is_none_or(|n| *n == b' ') => {
                return doc[..i].trim_end()
            }
            _ => {}
        }
    }
    doc
}

/// An axis label for a model parameter: its name, the first clause of its description and its
/// unit, e.g. `r: radius at which each frame's mass sits (Fig. 4, right) [m]` (shown `η: ...`
/// for a Greek name); the description is left out when empty.
pub fn described_label(name: &str, doc: &str, unit: &str) -> String {
    let first = first_clause(doc);
    let mut chars = first.chars();
    let doc = match (chars.next(), chars.clone().next()) {
        // "Radius at ..." -> "radius at ...", but "I of ..." or "GPS ..." stay.
        (Some(c), Some(d)) if c.is_uppercase() && d.is_lowercase() => {
            c.to_lowercase().chain(chars).collect::<String>()
        }
        _ => first.to_owned(),
    };
    let shown = display_name(name);
    let head = if doc.is_empty() {
        shown
    } else {
        format!("{shown}: {doc}")
    };
    match unit.trim() {
        "" | "1" | "-" => head,
        u => format!("{head} [{u}]"),
    }
}

/// The characters [`display_name`] and [`symbols`] may produce beyond ASCII (for the font test).
#[cfg(test)]
pub(crate) fn produced_chars() -> Vec<char> {
    let mut v: Vec<char> = GREEK.iter().map(|(_, c)| *c).collect();
    v.extend((0..10).filter_map(|d| char::from_u32(0x2080 + d)));
    v.extend(['²', '³']);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_names_become_the_papers_symbols() {
        for (name, shown) in [
            ("theta1", "θ₁"),
            ("theta2", "θ₂"),
            ("theta1_dot", "θ₁'"),
            ("theta2_ddot", "θ₂''"),
            ("nu", "ν"),
            ("eps", "ε"),
            ("phi", "φ"),
            ("eta", "η"),
            ("alpha", "α"),
            ("gamma", "γ"),
            ("Theta", "Θ"),
            ("x1_dot", "x₁'"),
            ("r", "r"),
            ("m_frame", "m_frame"),
            ("frame2_tip0", "frame2_tip0"),
            ("", ""),
            ("theta1_foo", "theta1_foo"),
            ("beta", "β"),
        ] {
            assert_eq!(display_name(name), shown, "{name}");
        }
    }

    #[test]
    fn only_greek_words_of_a_text_change() {
        assert_eq!(
            symbols("nu = theta2'/theta1' before impact"),
            "ν = θ₂'/θ₁' before impact"
        );
        assert_eq!(symbols("eta=0.1 unstable"), "η=0.1 unstable");
        assert_eq!(
            symbols("step period T [s], r [m], kg m^2"),
            "step period T [s], r [m], kg m²"
        );
        // Words that merely contain a letter name stay (beta is not in "betamax", eta not in "beta").
        assert_eq!(symbols("betamax theta beta"), "betamax θ β");
        assert_eq!(symbols("Panel Alpha, Eta"), "Panel Alpha, Eta");
        assert_eq!(symbols("Fig. 9: eps (eq. 20)"), "Fig. 9: ε (eq. 20)");
    }

    #[test]
    fn the_embedded_font_has_every_symbol_and_ascii() {
        use ab_glyph::{Font, FontRef};
        let font = FontRef::try_from_slice(crate::plot::font::FONT_BYTES).expect("font parses");
        let missing: Vec<char> = produced_chars()
            .into_iter()
            .chain((0x20u8..0x7f).map(char::from))
            .chain("|·−≤≥±°μ".chars())
            .filter(|c| font.glyph_id(*c).0 == 0)
            .collect();
        assert!(missing.is_empty(), "no glyph for {missing:?}");
    }

    #[test]
    fn axis_labels_name_quantity_and_unit() {
        assert_eq!(axis_label("theta1", "rad"), "θ₁ [rad]");
        assert_eq!(axis_label("eps", "1"), "ε");
        assert_eq!(axis_label("r", "m"), "r [m]");
        assert_eq!(axis_label("nu", ""), "ν");
        assert_eq!(
            described_label("eta", "Viscous friction of the hip (eq. 3).", "N m s/rad"),
            "η: viscous friction of the hip (eq. 3) [N m s/rad]"
        );
        assert_eq!(
            described_label("r", "Radius of the mass; sets I = m r^2.", "m"),
            "r: radius of the mass [m]"
        );
        assert_eq!(described_label("r", "", "m"), "r [m]");
    }
}
