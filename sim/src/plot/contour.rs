//! Contour lines of a gridded field by marching squares.
//!
//! Each grid cell (four neighbouring values) is classified by which corners lie at or above
//! the level; the level line crosses an edge whose ends are on different sides, at the point
//! found by linear interpolation along that edge. A saddle cell (opposite corners on the same
//! side) is resolved by the mean of its four values. A cell with a non-finite corner (a failed
//! gait) gets no line. The result is a set of line segments, each in data coordinates; drawn
//! together they form the contour.

/// A segment of a contour line, from one cell edge to another, in data coordinates.
pub(crate) type Segment = [(f64, f64); 2];

/// The segments of the `level` contour of `z[iy][ix]` at the grid points `(x[ix], y[iy])`.
pub(crate) fn contour_segments(x: &[f64], y: &[f64], z: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    if !level.is_finite() {
        return out;
    }
    for iy in 0..y.len().saturating_sub(1) {
        for ix in 0..x.len().saturating_sub(1) {
            let at = |jx: usize, jy: usize| z.get(jy).and_then(|r| r.get(jx)).copied();
            // Corners counter-clockwise from lower left: (x0,y0), (x1,y0), (x1,y1), (x0,y1).
            let (Some(a), Some(b), Some(c), Some(d)) = (
                at(ix, iy),
                at(ix + 1, iy),
                at(ix + 1, iy + 1),
                at(ix, iy + 1),
            ) else {
                continue;
            };
            let v = [a, b, c, d];
            let (x0, x1, y0, y1) = (x[ix], x[ix + 1], y[iy], y[iy + 1]);
            if v.iter().chain(&[x0, x1, y0, y1]).any(|t| !t.is_finite()) {
                continue;
            }
            let p = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
            let above = v.map(|t| t >= level);
            // The crossing point on edge k (corner k to corner k+1), if it is crossed.
            let cross = |k: usize| -> Option<(f64, f64)> {
                let j = (k + 1) % 4;
                if above[k] == above[j] {
                    return None;
                }
                let t = (level - v[k]) / (v[j] - v[k]);
                Some((
                    p[k].0 + t * (p[j].0 - p[k].0),
                    p[k].1 + t * (p[j].1 - p[k].1),
                ))
            };
            let edges: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|k| cross(k).map(|q| (k, q))).collect();
            match edges.as_slice() {
                [(_, q), (_, r)] => out.push([*q, *r]),
                [e0, e1, e2, e3] => {
                    // Saddle: corners 0 and 2 on one side, 1 and 3 on the other. When the
                    // centre is on corner 0's side, the line keeps corners 1 and 3 apart from
                    // it: it pairs the edges around corner 1 (edges 0, 1) and corner 3 (2, 3).
                    let centre_above = (a + b + c + d) / 4.0 >= level;
                    if centre_above == above[0] {
                        out.push([e0.1, e1.1]);
                        out.push([e2.1, e3.1]);
                    } else {
                        out.push([e3.1, e0.1]);
                        out.push([e1.1, e2.1]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Round contour levels strictly inside `(lo, hi)`: multiples of a step of 1, 2, 2.5 or 5
/// times a power of ten, the smallest such step giving at most `most` levels. Empty when the
/// range is empty or not finite.
pub fn nice_levels(lo: f64, hi: f64, most: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) || most == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / most as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| ((hi - lo) / s).floor() as usize <= most)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).floor() as i64 + 1;
    // Decimals of the step (2.5 times a power of ten needs one more than the power).
    let decimals = usize::try_from(1 - step.log10().floor() as i64).unwrap_or(0);
    (first..)
        .map(|k| k as f64 * step)
        // Rounded to the step's decimals, so 0.7000000000000001 reads 0.7.
        .map(|v| format!("{v:.decimals$}").parse().unwrap_or(v))
        .take_while(|v| *v < hi)
        .filter(|v| *v > lo)
        .collect()
}

/// [`nice_levels`] over the finite values of a grid (at most `most` levels).
pub fn levels_of(z: &[Vec<f64>], most: usize) -> Vec<f64> {
    match super::range::finite_bounds(z.iter().flatten().copied()) {
        Some((lo, hi)) => nice_levels(lo, hi, most),
        None => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_levels_are_round_and_inside() {
        assert_eq!(nice_levels(0.55, 0.77, 5), vec![0.6, 0.65, 0.7, 0.75]);
        assert_eq!(
            nice_levels(0.55, 0.77, 8),
            vec![0.575, 0.6, 0.625, 0.65, 0.675, 0.7, 0.725, 0.75]
        );
        assert_eq!(nice_levels(0.0, 10.0, 5), vec![2.0, 4.0, 6.0, 8.0]);
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
        assert!(nice_levels(f64::NAN, 1.0, 5).is_empty());
        let v = nice_levels(0.3, 3.1, 6);
        assert!(
            v.len() <= 6 && v.iter().all(|x| *x > 0.3 && *x < 3.1),
            "{v:?}"
        );
    }

    #[test]
    fn the_contour_of_a_paraboloid_is_a_circle_of_the_right_radius() {
        let n = 81;
        let g: Vec<f64> = (0..n)
            .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
            .collect();
        let z: Vec<Vec<f64>> = g
            .iter()
            .map(|&y| g.iter().map(|&x| x * x + y * y).collect())
            .collect();
        for radius in [0.3, 0.5, 0.8] {
            let segs = contour_segments(&g, &g, &z, radius * radius);
            assert!(segs.len() > 40, "{} segments at r = {radius}", segs.len());
            let h = 2.0 / (n - 1) as f64;
            let mut length = 0.0;
            for [p, q] in &segs {
                for (px, py) in [p, q] {
                    // Linear interpolation of x^2 + y^2 errs by at most h^2/4 in z: r * dr.
                    let r = px.hypot(*py);
                    assert!(
                        (r - radius).abs() <= h * h / (4.0 * radius) + 1e-12,
                        "point at radius {r}, expected {radius}"
                    );
                }
                length += (q.0 - p.0).hypot(q.1 - p.1);
            }
            let circumference = 2.0 * std::f64::consts::PI * radius;
            assert!(
                (length - circumference).abs() < 0.01 * circumference,
                "length {length} vs {circumference}"
            );
        }
    }

    #[test]
    fn no_line_outside_the_range_or_through_non_finite_cells() {
        let g = [0.0, 1.0, 2.0];
        let z = vec![vec![0.0, 1.0, 2.0]; 3];
        assert!(contour_segments(&g, &g, &z, 5.0).is_empty());
        assert!(contour_segments(&g, &g, &z, f64::NAN).is_empty());
        let mut holed = z.clone();
        holed[1][1] = f64::NAN;
        assert!(contour_segments(&g, &g, &holed, 0.5).is_empty());
        // A level between the columns: one vertical segment per cell row, at x = 0.5.
        let segs = contour_segments(&g, &g, &z, 0.5);
        assert_eq!(segs.len(), 2);
        assert!(segs.iter().flatten().all(|p| (p.0 - 0.5).abs() < 1e-12));
    }

    #[test]
    fn a_saddle_gives_two_separate_segments() {
        let g = [0.0, 1.0];
        let z = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let segs = contour_segments(&g, &g, &z, 0.5);
        assert_eq!(segs.len(), 2);
    }
}
