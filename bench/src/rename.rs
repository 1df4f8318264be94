//! Renaming every name of a model, to check that the derivation's time and equations do not
//! depend on the names in the file.
//!
//! The renamed names reverse the alphabetical order of the originals and change their lengths
//! (`m1` -> `kabz`), so any choice the engine makes by comparing names (a main variable, a term
//! order, a pivot) comes out the other way round.

use std::collections::BTreeMap;

/// A map from the names a model is written in to the names a file uses.
#[derive(Clone, Debug, Default)]
pub struct Names {
    map: BTreeMap<String, String>,
}

impl Names {
    /// Keeps every name as written.
    pub fn identity() -> Self {
        Self::default()
    }

    /// A new name for each of `names`, in reverse alphabetical order of the originals:
    /// the first name in sorted order gets the last new name.
    pub fn reversed<'a>(names: impl IntoIterator<Item = &'a str>) -> Self {
        let mut sorted: Vec<&str> = names.into_iter().collect();
        sorted.sort_unstable();
        sorted.dedup();
        let n = sorted.len();
        let map = sorted
            .iter()
            .enumerate()
            .map(|(i, s)| (s.to_string(), code(n - 1 - i)))
            .collect();
        Self { map }
    }

    /// The file's name for `name` (unchanged when it is not renamed: `pi`, `com`, `theta`); a
    /// velocity `NAME_dot` follows its coordinate.
    pub fn get(&self, name: &str) -> String {
        if let Some(n) = self.map.get(name) {
            return n.clone();
        }
        match name.strip_suffix("_dot").and_then(|b| self.map.get(b)) {
            Some(n) => format!("{n}_dot"),
            None => name.to_string(),
        }
    }

    /// The map back from the new names to the originals.
    pub fn inverse(&self) -> Names {
        let map = self
            .map
            .iter()
            .map(|(o, r)| (r.clone(), o.clone()))
            .collect();
        Names { map }
    }

    /// `text` with every identifier (letters, digits, `_`) replaced by its file name; dotted
    /// names (`link2.theta`) are renamed part by part.
    pub fn expr(&self, text: &str) -> String {
        let mut out = String::with_capacity(text.len());
        let mut word = String::new();
        let flush = |word: &mut String, out: &mut String| {
            if !word.is_empty() {
                let starts_alpha = word.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
                out.push_str(&if starts_alpha {
                    self.get(word)
                } else {
                    word.clone()
                });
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
}

/// The `i`-th new name: `k` and three letters (`kaa`, `kab`, ...), so that new names sort as
/// their indices; a different length and first letter from every original.
fn code(i: usize) -> String {
    let letter = |d: usize| char::from(b'a' + (d % 26) as u8);
    format!("k{}{}{}", letter(i / (26 * 26)), letter(i / 26), letter(i))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renaming_reverses_the_order_and_keeps_other_words() {
        let n = Names::reversed(["m1", "l1", "q1", "link1"]);
        // Sorted: l1, link1, m1, q1 -> kaad, kaac, kaab, kaaa.
        assert_eq!(n.get("l1"), "kaad");
        assert_eq!(n.get("q1"), "kaaa");
        assert!(n.get("l1") > n.get("q1"));
        assert_eq!(n.expr("-l1/2 + sin(q1)"), "-kaad/2 + sin(kaaa)");
        assert_eq!(n.expr("link1.theta + pi"), "kaac.theta + pi");
        assert_eq!(n.expr("1e-3*m1"), "1e-3*kaab");
        assert_eq!(n.get("q1_dot"), "kaaa_dot");
        assert_eq!(n.inverse().expr("kaab*kaaa_dot^2"), "m1*q1_dot^2");
    }

    #[test]
    fn identity_keeps_every_name() {
        let n = Names::identity();
        assert_eq!(n.expr("(q1 - q2)/2"), "(q1 - q2)/2");
    }
}
