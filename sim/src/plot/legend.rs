//! Legends that do not cover data: placement and drawing.
//!
//! The legend's size is measured from its labels; each corner of the plot area is scored by
//! the data points (and points along the lines) that a box of that size would cover there. The
//! legend goes into the first corner that covers none (upper right, upper left, lower right,
//! lower left); when every corner covers data, it goes outside, right of the plot area, and the
//! plot is narrowed to make room. The legend is drawn by hand (not by `plotters`) so that both
//! places share one drawing.

use super::colour::series_colour;
use super::draw::Scale;
use super::font::FAMILY;
use super::label::symbols;
use super::wrap::text_width;
use super::{Series, SeriesStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

/// Legend text size, px per em.
pub(crate) const LEGEND_EM: f64 = 14.0;
/// Width of the sample mark in pixels.
const SAMPLE: i32 = 26;
/// Padding inside the box in pixels.
const PAD: i32 = 7;
/// Line height in pixels.
const ROW: i32 = (LEGEND_EM * 1.45) as i32;

/// A corner of the plot area.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

/// Where a legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Place {
    /// In a corner of the plot area that covers no data.
    Inside(Corner),
    /// Right of the plot area.
    Outside,
}

/// The legend's place: the first corner (upper right, upper left, lower right, lower left)
/// where a box covering the fraction `cover = (wx, wy)` of each axis (plus a small gap) holds
/// none of `points`; [`Place::Outside`] when every corner holds some, or when the box would take
/// more than half of either axis.
pub(crate) fn choose_place(
    points: impl Iterator<Item = (f64, f64)>,
    x: &Range<f64>,
    y: &Range<f64>,
    cover: (f64, f64),
) -> Place {
    const GAP: f64 = 0.03;
    let (wx, wy) = (cover.0 + GAP, cover.1 + GAP);
    if wx > 0.5 || wy > 0.5 {
        return Place::Outside;
    }
    let frac = |v: f64, r: &Range<f64>| (v - r.start) / (r.end - r.start);
    let mut hit = [false; 4]; // upper right, upper left, lower right, lower left
    for (px, py) in points {
        let (fx, fy) = (frac(px, x), frac(py, y));
        let (right, left) = (fx >= 1.0 - wx, fx <= wx);
        let (upper, lower) = (fy >= 1.0 - wy, fy <= wy);
        hit[0] |= upper && right;
        hit[1] |= upper && left;
        hit[2] |= lower && right;
        hit[3] |= lower && left;
    }
    let corners = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ];
    (0..4)
        .find(|&i| !hit[i])
        .map_or(Place::Outside, |i| Place::Inside(corners[i]))
}

/// Points a legend must not cover: every finite point, and for lines points along each segment.
pub(crate) fn covered_points(series: &[Series]) -> Vec<(f64, f64)> {
    const STEPS: usize = 16;
    let mut out = Vec::new();
    for s in series {
        let pts: Vec<(f64, f64)> = s.x.iter().zip(&s.y).map(|(&x, &y)| (x, y)).collect();
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        out.extend(pts.iter().copied().filter(finite));
        if matches!(s.style, SeriesStyle::Line | SeriesStyle::Dashed) {
            for w in pts.windows(2) {
                if finite(&w[0]) && finite(&w[1]) {
                    out.extend((1..STEPS).map(|k| {
                        let t = k as f64 / STEPS as f64;
                        (
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        )
                    }));
                }
            }
        }
    }
    out
}

/// Box size in pixels of a legend for `series`.
pub(crate) fn box_size(series: &[Series]) -> (i32, i32) {
    let text = series
        .iter()
        .map(|s| text_width(&symbols(&s.label), LEGEND_EM))
        .fold(0.0, f64::max);
    let w = 2 * PAD + SAMPLE + 8 + text.ceil() as i32;
    let h = 2 * PAD + ROW * series.len() as i32;
    (w, h)
}

/// Dash pattern of a dashed line, in pixels: on, off.
pub(crate) const DASH: (f64, f64) = (7.0, 5.0);
/// Colour of dashed reference lines.
pub(crate) const REFERENCE: RGBColor = RGBColor(90, 90, 90);

/// The on-segments of a dashed polyline given in device pixels (the dash pattern scaled by `k`).
pub(crate) fn dashes(path: &[(i32, i32)], k: Scale) -> Vec<[(i32, i32); 2]> {
    let mut out = Vec::new();
    let mut phase = 0.0; // distance into the current on+off period
    let (on, off) = (k.f(DASH.0), k.f(DASH.1));
    let period = on + off;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let len = dx.hypot(dy);
        if len == 0.0 {
            continue;
        }
        let at = |s: f64| {
            let t = s / len;
            (a.0 + (t * dx).round() as i32, a.1 + (t * dy).round() as i32)
        };
        let mut s = 0.0;
        while s < len {
            let in_period = phase % period;
            if in_period < on {
                let end = (s + on - in_period).min(len);
                out.push([at(s), at(end)]);
                phase += end - s;
                s = end;
            } else {
                let end = (s + period - in_period).min(len);
                phase += end - s;
                s = end;
            }
        }
    }
    out
}

/// Draws the legend for `series` with its upper-left corner at `(x, y)` (device pixels in
/// `area`), every length scaled by `k`.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    (x, y): (i32, i32),
    k: Scale,
) -> Result<(), String> {
    let txt = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (w, h) = box_size(series);
    let (w, h) = (k.i(w), k.i(h));
    let (pad, row, sample) = (k.i(PAD), k.i(ROW), k.i(SAMPLE));
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(txt)?;
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        BLACK.stroke_width(k.u(1)),
    ))
    .map_err(txt)?;
    let font = (FAMILY, k.font(LEGEND_EM)).into_font().color(&BLACK);
    for (i, s) in series.iter().enumerate() {
        let cy = y + pad + row * i as i32 + row / 2;
        let (x0, x1) = (x + pad, x + pad + sample);
        let colour = series_colour(i);
        match s.style {
            SeriesStyle::Line => {
                area.draw(&PathElement::new(
                    vec![(x0, cy), (x1, cy)],
                    colour.stroke_width(k.u(2)),
                ))
                .map_err(txt)?;
            }
            SeriesStyle::Dashed => {
                for seg in dashes(&[(x0, cy), (x1, cy)], k) {
                    area.draw(&PathElement::new(
                        seg.to_vec(),
                        REFERENCE.stroke_width(k.u(2)),
                    ))
                    .map_err(txt)?;
                }
            }
            SeriesStyle::Points => {
                area.draw(&Circle::new(((x0 + x1) / 2, cy), k.i(4), colour.filled()))
                    .map_err(txt)?;
            }
            SeriesStyle::HollowPoints => {
                area.draw(&Circle::new(
                    ((x0 + x1) / 2, cy),
                    k.i(4),
                    colour.stroke_width(k.u(1)),
                ))
                .map_err(txt)?;
            }
            SeriesStyle::Shade => {
                area.draw(&Rectangle::new(
                    [(x0, cy - k.i(5)), (x1, cy + k.i(5))],
                    colour.mix(0.15).filled(),
                ))
                .map_err(txt)?;
            }
            SeriesStyle::Squares => {
                let (cx, r) = ((x0 + x1) / 2, k.i(super::draw::RING - 1));
                area.draw(&Rectangle::new(
                    [(cx - r, cy - r), (cx + r, cy + r)],
                    BLACK.stroke_width(k.u(2)),
                ))
                .map_err(txt)?;
            }
            SeriesStyle::Rings => {
                area.draw(&Circle::new(
                    ((x0 + x1) / 2, cy),
                    k.i(super::draw::RING),
                    BLACK.stroke_width(k.u(2)),
                ))
                .map_err(txt)?;
            }
        }
        let label = symbols(&s.label);
        area.draw(&Text::new(
            label,
            (x1 + k.i(8), cy),
            font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(txt)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn place(points: &[(f64, f64)]) -> Place {
        choose_place(points.iter().copied(), &(0.0..1.0), &(0.0..1.0), (0.3, 0.2))
    }

    #[test]
    fn the_legend_takes_the_first_empty_corner() {
        assert_eq!(place(&[]), Place::Inside(Corner::UpperRight));
        assert_eq!(place(&[(0.9, 0.9)]), Place::Inside(Corner::UpperLeft));
        assert_eq!(
            place(&[(0.9, 0.9), (0.1, 0.95)]),
            Place::Inside(Corner::LowerRight)
        );
        assert_eq!(
            place(&[(0.9, 0.9), (0.1, 0.95), (0.8, 0.1)]),
            Place::Inside(Corner::LowerLeft)
        );
        // The middle of the plot never blocks a corner.
        assert_eq!(place(&[(0.5, 0.5)]), Place::Inside(Corner::UpperRight));
    }

    #[test]
    fn the_legend_goes_outside_when_every_corner_has_data() {
        let corners = [(0.95, 0.95), (0.05, 0.95), (0.95, 0.05), (0.05, 0.05)];
        assert_eq!(place(&corners), Place::Outside);
        // A box too big for any corner goes outside even over an empty plot.
        let big = choose_place(std::iter::empty(), &(0.0..1.0), &(0.0..1.0), (0.6, 0.1));
        assert_eq!(big, Place::Outside);
    }

    #[test]
    fn a_line_through_a_corner_blocks_it_between_its_points() {
        // Two points outside the upper-right box; the segment between them crosses it.
        let s = Series {
            label: "l".into(),
            x: vec![0.5, 1.0],
            y: vec![1.0, 0.5],
            style: SeriesStyle::Line,
        };
        let pts = covered_points(&[s]);
        let p = choose_place(pts.into_iter(), &(0.0..1.0), &(0.0..1.0), (0.3, 0.3));
        assert_eq!(p, Place::Inside(Corner::UpperLeft));
    }

    #[test]
    fn dashes_alternate_along_a_line() {
        let d = dashes(&[(0, 0), (30, 0)], Scale(1));
        // on 0..7, off 7..12, on 12..19, off, on 24..30
        assert_eq!(
            d,
            vec![[(0, 0), (7, 0)], [(12, 0), (19, 0)], [(24, 0), (30, 0)]]
        );
    }
}
