//! The embedded font, registered with `plotters` once per process.
//!
//! No system font is looked up: Noto Sans Regular (from the `ttf-noto-sans`
//! crate; the font is under the Apache License 2.0) is compiled into the
//! binary and registered for the families `sans-serif`, `serif` and
//! `monospace`, so whatever family a drawing asks for, it gets this face.

use super::PlotError;
use plotters::style::{register_font, FontStyle};
use std::sync::OnceLock;

/// Family name used by all drawing code.
pub(crate) const FAMILY: &str = "sans-serif";

/// The font file's bytes.
const FONT_BYTES: &[u8] = ttf_noto_sans::REGULAR;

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
