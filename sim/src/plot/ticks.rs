//! Tick label text, and the offset an axis shows its ticks from when its span is tiny beside its
//! values (a conserved energy over a run: 815.942248 J to 1e-9 J).

/// Tick label: rounded to 10 significant digits (so `0.30000000000000004`
/// reads `0.3`), zero when negligible against the axis span (no `-0.0`),
/// exponent notation for very large or small magnitudes.
pub(crate) fn tick_label(v: f64, span: f64) -> String {
    if v.abs() <= span.abs() * 1e-9 {
        return "0".to_owned();
    }
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    if r.abs() >= 1e6 || r.abs() < 1e-4 {
        format!("{r:e}")
    } else {
        format!("{r}")
    }
}

/// An axis over [lo, hi] whose span is below 1e-5 of its values' size cannot label its ticks in
/// ten significant digits (they would all read the same): it labels them from an offset, the
/// range's middle rounded to the decade above the span's, `Some((offset, its text))`; `None`
/// otherwise.
pub(crate) fn axis_offset(lo: f64, hi: f64) -> Option<(f64, String)> {
    let span = hi - lo;
    let size = lo.abs().max(hi.abs());
    if !(span > 0.0 && span.is_finite() && size.is_finite() && span < 1e-5 * size) {
        return None;
    }
    // A decade above the span's: the offset has a digit fewer (it may lie outside the range;
    // the labels then reach a few spans, still exact).
    let decade = span.log10().floor() + 1.0;
    let unit = 10f64.powf(decade);
    let offset = (0.5 * (lo + hi) / unit).round() * unit;
    let decimals = (-decade).max(0.0) as usize;
    let text = format!("{offset:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    };
    Some((offset, text))
}

/// The label of the tick at `v` on an axis labelled from `offset` (see [`axis_offset`]): its
/// distance from the offset, rounded to the power of ten two decades below the span (the
/// subtraction leaves the rounding error of the values, 1e-13 of 816 J, which ten significant
/// digits would show).
pub(crate) fn offset_tick_label(v: f64, offset: f64, span: f64) -> String {
    let quantum = 10f64.powf(span.log10().floor() - 2.0);
    let d = ((v - offset) / quantum).round() * quantum;
    tick_label(d, span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_span_is_labelled_from_an_offset_and_an_ordinary_one_is_not() {
        // The middle, 815.9422480003, rounds to the decade above the span's (1e-9), not a tie.
        let (lo, hi) = (815.942_248_000_1, 815.942_248_000_5);
        let (offset, text) = axis_offset(lo, hi).expect("an offset");
        assert!((offset - 815.942_248).abs() < 1e-12, "{offset}");
        assert_eq!(text, "815.942248");
        // From the offset the ticks read apart.
        let labels: Vec<String> = [lo, 0.5 * (lo + hi), hi]
            .iter()
            .map(|v| offset_tick_label(*v, offset, hi - lo))
            .collect();
        assert_eq!(labels, ["1e-10", "3e-10", "5e-10"]);
        assert_eq!(axis_offset(0.0, 1.0), None);
        assert_eq!(axis_offset(-0.4, 1.2), None);
        assert_eq!(axis_offset(5.0, 5.0), None);
    }
}
