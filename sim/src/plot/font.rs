//! The embedded font, registered with `plotters` once per process.
//!
//! No system font is looked up: a subset of DejaVu Sans (Basic Latin, Latin-1, Greek, sub- and
//! superscripts, general punctuation, arrows and a few mathematical operators; 45 kB) is
//! compiled into the binary from `sim/assets/fonts/DejaVuSans-subset.ttf` and registered for
//! the families `sans-serif`, `serif` and `monospace`, so whatever family a drawing asks for,
//! it gets this face. DejaVu rather than the Noto Sans used before: labels use Greek letters
//! with subscript digits (θ₁, see `label.rs`), and the Noto Sans build we had has no subscript
//! digits. The licence (Bitstream Vera licence, DejaVu changes in the public domain) is in
//! `sim/assets/fonts/LICENSE-DejaVu.txt`; the subset was made with fontTools' `pyftsubset`
//! (the licence allows modified copies whose name contains neither "Bitstream" nor "Vera").

use super::PlotError;
use plotters::style::{register_font, FontStyle};
use std::sync::OnceLock;

/// Family name used by all drawing code.
pub(crate) const FAMILY: &str = "sans-serif";

/// The font file's bytes.
pub(crate) const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// The font's line height (ascent + descent) per em: 1.164 for DejaVu Sans (hhea table:
/// ascent 1901, descent 483, 2048 units per em).
const HEIGHT_PER_EM: f64 = (1901.0 + 483.0) / 2048.0;

/// The size to give `plotters` for a font of `em` pixels per em (the CSS `font-size`).
///
/// `plotters`' `ab_glyph` renderer takes its size as the line height (ascent + descent), so a
/// plain `("sans-serif", 18)` draws letters about 15 px per em; every size in the drawing code
/// goes through this function so that the sizes written there are the usual em sizes.
pub(crate) fn size(em: f64) -> f64 {
    em * HEIGHT_PER_EM
}

/// Registers the embedded font on first call; later calls return the first result.
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        ["sans-serif", "serif", "monospace"]
            .iter()
            .all(|family| register_font(family, FontStyle::Normal, FONT_BYTES).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}
