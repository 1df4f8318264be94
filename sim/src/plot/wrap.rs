//! Title layout: a long title wraps onto several lines, shrinking only as a last resort.
//!
//! A title used to be shrunk to fit one line, down to about 8 px for the long captions
//! `reproduce` writes. Now it is set at [`TITLE_EM`] px and broken between words; only when
//! that needs more than [`MAX_LINES`] lines does the size step down, never below [`MIN_EM`].

use super::font::{size, FAMILY};
use plotters::style::IntoFont;

/// Preferred title size, pixels per em.
pub(crate) const TITLE_EM: f64 = 20.0;
/// Smallest title size, pixels per em.
pub(crate) const MIN_EM: f64 = 16.0;
/// Most lines a title takes before its size is reduced.
pub(crate) const MAX_LINES: usize = 3;
/// Line height, in em.
pub(crate) const LINE_HEIGHT: f64 = 1.3;

/// Breaks `text` between words into lines no wider than `width` as `measure` measures them.
/// A single word wider than `width` gets a line of its own (it is not split).
pub(crate) fn wrap_words(text: &str, width: f64, measure: impl Fn(&str) -> f64) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_owned()
        } else {
            format!("{line} {word}")
        };
        if line.is_empty() || measure(&candidate) <= width {
            line = candidate;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_owned()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Width in pixels of `text` set in the embedded font at `em` px per em.
pub(crate) fn text_width(text: &str, em: f64) -> f64 {
    (FAMILY, size(em))
        .into_font()
        .box_size(text)
        .map_or(0.6 * em * text.chars().count() as f64, |(w, _)| {
            f64::from(w)
        })
}

/// The title's size (px per em) and lines for a figure `width` pixels wide.
pub(crate) fn title_layout(title: &str, width: f64) -> (f64, Vec<String>) {
    let usable = width - 40.0;
    let mut em = TITLE_EM;
    loop {
        let lines = wrap_words(title, usable, |t| text_width(t, em));
        if lines.len() <= MAX_LINES || em <= MIN_EM {
            return (em, lines);
        }
        em = (em - 1.0).max(MIN_EM);
    }
}

/// Height in pixels of a band holding `lines` lines at `em`, with a margin.
pub(crate) fn band_height(em: f64, lines: usize) -> u32 {
    if lines == 0 {
        0
    } else {
        (LINE_HEIGHT * em * lines as f64 + 0.8 * em).ceil() as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_wrap_at_the_width_and_long_words_stand_alone() {
        let count = |t: &str| t.chars().count() as f64;
        assert_eq!(
            wrap_words("aa bb cc dd", 5.0, count),
            vec!["aa bb", "cc dd"]
        );
        assert_eq!(
            wrap_words("abcdefgh ij", 5.0, count),
            vec!["abcdefgh", "ij"]
        );
        assert!(wrap_words("   ", 5.0, count).is_empty());
        assert_eq!(wrap_words("one", 50.0, count), vec!["one"]);
    }

    #[test]
    fn long_titles_wrap_before_they_shrink() {
        crate::plot::font::ensure_registered().expect("font");
        let short = "Step period";
        assert_eq!(
            title_layout(short, 900.0),
            (TITLE_EM, vec![short.to_owned()])
        );
        let long = "Fig. 10: gait descriptors vs r, slope 0.30 rad, eta = 0.1, 0.2, 0.3 N m s/rad \
                    (the paper does not name its three eta values); filled = stable, hollow = unstable";
        let (em, lines) = title_layout(long, 900.0);
        assert_eq!(em, TITLE_EM, "wrapped at full size");
        assert!((2..=MAX_LINES).contains(&lines.len()), "{lines:?}");
        assert!(lines.iter().all(|l| text_width(l, em) <= 860.0));
        // Far too long for three lines: smaller, but never below the floor.
        let huge = long.repeat(4);
        let (em, _) = title_layout(&huge, 900.0);
        assert!((MIN_EM..TITLE_EM).contains(&em), "{em}");
    }
}
