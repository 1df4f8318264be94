//! Growth with N: the exponent b of `t ~ N^b`, fitted by least squares on log t against log N.

/// Point-mass chains shorter than this are left out of their fit: there the process start-up and
/// the model parse weigh, not the derivation's growth.
pub const FIT_FROM: usize = 6;

/// The fitted exponent over the points `(N, value)` with `N >= from` and a positive value, with
/// the number of points used; `None` with fewer than two.
pub fn exponent(points: &[(usize, f64)], from: usize) -> Option<(f64, usize)> {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .filter(|(n, v)| *n >= from && *v > 0.0)
        .map(|(n, v)| ((*n as f64).ln(), v.ln()))
        .collect();
    let k = xy.len();
    if k < 2 {
        return None;
    }
    let mx = xy.iter().map(|p| p.0).sum::<f64>() / k as f64;
    let my = xy.iter().map(|p| p.1).sum::<f64>() / k as f64;
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| (sxy / sxx, k))
}

/// The local exponent between two points: d log v / d log N.
pub fn local(a: (usize, f64), b: (usize, f64)) -> Option<f64> {
    let ok = a.0 != b.0 && a.1 > 0.0 && b.1 > 0.0;
    ok.then(|| (b.1 / a.1).ln() / (b.0 as f64 / a.0 as f64).ln())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_power_law_gives_its_exponent() {
        let pts: Vec<(usize, f64)> = [2, 6, 8, 12, 20]
            .iter()
            .map(|&n| (n, 0.003 * (n as f64).powi(4)))
            .collect();
        let (b, k) = exponent(&pts, FIT_FROM).unwrap();
        assert!((b - 4.0).abs() < 1e-12, "{b}");
        assert_eq!(k, 4, "N = 2 is left out");
        assert!((local(pts[1], pts[2]).unwrap() - 4.0).abs() < 1e-12);
        assert_eq!(exponent(&pts[..2], FIT_FROM), None);
    }
}
