//! Numbers of the derived equations at the impact posture, for the checks of the heel strike
//! (`strike_posture.rs`, `same_walker.rs`): the posture at given descriptor values, the
//! expressions at a configuration, the walker's size, and short forms for messages.

use std::collections::HashMap;

use super::at_defaults::Values;
use super::Equations;
use crate::expr::Expr;

/// Values by name: a configuration (coordinates), or descriptor values.
pub(super) type Point = HashMap<String, f64>;

/// The equations with the parameters at their defaults.
pub(super) struct Numbers<'a> {
    pub(super) eq: &'a Equations,
    pub(super) at: Values,
}

impl Numbers<'_> {
    /// `e` at configuration `q` (parameters at their defaults); `None` where a symbol has no
    /// value or the value is not finite.
    pub(super) fn value(&self, e: &Expr, q: &Point) -> Option<f64> {
        e.eval(&|n| q.get(n).or_else(|| self.at.parameters.get(n)).copied())
            .filter(|v| v.is_finite())
    }

    /// The posture at descriptor values `d`; `None` where a value is missing or not finite.
    pub(super) fn posture_at(&self, d: &Point) -> Option<Point> {
        let imp = self.eq.impact.as_ref()?;
        imp.posture
            .iter()
            .map(|(n, e)| Some((n.clone(), self.value(e, d)?)))
            .collect()
    }

    /// Each descriptor's value at sample state `s` of `at_defaults.rs`.
    pub(super) fn descriptors_at_state(&self, s: usize) -> Option<Point> {
        self.eq
            .descriptors
            .iter()
            .map(|d| {
                let v = self.at.eval(&d.expr, s)?;
                v.is_finite().then(|| (d.name.clone(), v))
            })
            .collect()
    }

    /// Each descriptor's value at configuration `q`.
    pub(super) fn descriptors_of(&self, q: &Point) -> Option<Point> {
        self.eq
            .descriptors
            .iter()
            .map(|d| Some((d.name.clone(), self.value(&d.expr, q)?)))
            .collect()
    }

    /// A contact's place (along the slope, normal to it) [m] at `q`.
    pub(super) fn contact(&self, c: &super::ContactEq, q: &Point) -> Option<[f64; 2]> {
        Some([self.value(&c.x, q)?, self.value(&c.z, q)?])
    }

    /// The walker's size at `q` [m]: the largest distance of a contact or a centre of mass from
    /// the origin, along either axis (at least 1e-300).
    pub(super) fn size(&self, q: &Point) -> f64 {
        let points = self
            .eq
            .contacts
            .iter()
            .flat_map(|c| [&c.x, &c.z])
            .chain(self.eq.bodies.iter().flat_map(|b| &b.com));
        points
            .filter_map(|e| self.value(e, q))
            .fold(1e-300, |m, v| m.max(v.abs()))
    }
}

/// `name = value` of each of `names` in `q`, for a message.
pub(super) fn shown(q: &Point, names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    let s: Vec<String> = names
        .into_iter()
        .filter_map(|n| {
            let n = n.as_ref();
            q.get(n).map(|v| format!("{n} = {}", short(*v)))
        })
        .collect();
    s.join(", ")
}

/// A value to six decimals, or three significant digits in exponent form below 1e-4; no `-0`.
pub(super) fn short(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-4 {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6 + 0.0)
    }
}

/// Two values that differ, each with the digits that show the difference (at least six
/// decimals, up to 15 significant digits).
pub(super) fn apart(a: f64, b: f64) -> (String, String) {
    let (sa, sb) = (short(a), short(b));
    if sa != sb || a == b {
        return (sa, sb);
    }
    let digits = (1..=15)
        .find(|&d| format!("{a:.d$e}") != format!("{b:.d$e}"))
        .unwrap_or(15);
    (format!("{a:.digits$e}"), format!("{b:.digits$e}"))
}

#[cfg(test)]
mod tests {
    use super::{apart, short};

    #[test]
    fn values_print_short_without_negative_zero_and_apart_when_close() {
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(-1e-9 * 1e-3), "-1.000e-12");
        assert_eq!(short(0.1234567), "0.123457");
        assert_eq!(apart(1.0, 2.0), ("1".into(), "2".into()));
        let (a, b) = apart(12.542513, 12.5425131);
        assert_ne!(a, b);
        assert_eq!((a.as_str(), b.as_str()), ("1.25425130e1", "1.25425131e1"));
    }
}
