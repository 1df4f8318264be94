//! A parameter's valid range, written in interval notation: `range = "(0, inf)"` (a mass),
//! `range = "[0, pi/2)"` (a slope). Why in the model file: whether a value is physical is a
//! fact about the model, not the simulator; the default is checked when the file is read, and
//! the simulator checks `--set` values and sweep grids against the same range.

use std::fmt;

use crate::expr::{from_ast::from_ast_limited, parse::parse_with, Expr};

use super::limits::Limits;

/// One end of a [`Range`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// The end's value, in the parameter's unit; infinite for an open-ended range.
    pub value: f64,
    /// Whether the value itself belongs to the range (`[` or `]`).
    pub inclusive: bool,
}

/// The values a parameter may take, in its unit: from `min` to `max`.
#[derive(Clone, Debug, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: Bound,
    /// Upper end.
    pub max: Bound,
    /// The range exactly as written, e.g. `[0, pi/2)`.
    pub source: String,
}

/// The magnitudes a parameter's value may have, 0 apart [its unit]: the generated equations
/// multiply up to about ten parameters, which stays within double precision from 1e-30 to
/// 1e30. The runtime holds values set later to the same bound (`walker_sim::model::MAGNITUDES`,
/// equal to this: tested).
pub const MAGNITUDES: (f64, f64) = (1e-30, 1e30);

/// Whether `value` is 0 or of a magnitude within [`MAGNITUDES`].
pub fn within_magnitudes(value: f64) -> bool {
    value == 0.0 || (MAGNITUDES.0..=MAGNITUDES.1).contains(&value.abs())
}

impl Range {
    /// Whether `x` lies in the range (never for NaN).
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.min.inclusive {
            x >= self.min.value
        } else {
            x > self.min.value
        };
        let below = if self.max.inclusive {
            x <= self.max.value
        } else {
            x < self.max.value
        };
        above && below
    }

    /// `Ok` if parameter `name` may take `value` (in `unit`); otherwise a message naming the
    /// parameter, the value, the range and the unit, for the caller to locate.
    pub fn check(&self, name: &str, value: f64, unit: &str) -> Result<(), String> {
        if self.contains(value) {
            return Ok(());
        }
        Err(format!(
            "parameter `{name}` = {value} {unit} is outside its range {self} {unit}"
        ))
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.source)
    }
}

/// Why a range could not be read: a message, a byte offset inside the range's text, a help.
pub(crate) struct RangeError {
    pub offset: usize,
    pub message: String,
    pub help: String,
}

const FORMAT: &str = "write an interval such as `(0, inf)`, `[0, pi/2)` or `[-1, 1]`: `[`/`]` \
                      include the end, `(`/`)` exclude it; ends are constants (numbers, `pi`, \
                      `inf`)";

fn fail(offset: usize, message: impl Into<String>) -> RangeError {
    RangeError {
        offset,
        message: message.into(),
        help: FORMAT.into(),
    }
}

/// Reads one end: `inf`, `-inf`, or a constant expression of numbers and `pi`.
fn end(text: &str, offset: usize, limits: &Limits) -> Result<f64, RangeError> {
    let t = text.trim();
    let at = offset + (text.len() - text.trim_start().len());
    match t {
        "inf" | "+inf" => return Ok(f64::INFINITY),
        "-inf" => return Ok(f64::NEG_INFINITY),
        _ => {}
    }
    let ast = parse_with(t, limits).map_err(|e| RangeError {
        offset: at + e.span.start,
        message: format!("{} in the range end `{t}`", e.message),
        help: e.help.unwrap_or_else(|| FORMAT.into()),
    })?;
    let pi = |s: &str| (s == "pi").then(|| Expr::symbol("pi"));
    let e = from_ast_limited(&ast, &pi, limits).map_err(|e| RangeError {
        offset: at + e.span.start,
        message: format!("{} in the range end `{t}`", e.message),
        help: format!("a range end is a constant (numbers and `pi`); {}", e.help),
    })?;
    e.eval(&|s| (s == "pi").then_some(std::f64::consts::PI))
        .filter(|v| v.is_finite())
        .ok_or_else(|| fail(at, format!("the range end `{t}` is not a finite number")))
}

/// Reads a range written as `[a, b]`, `(a, b)`, `[a, b)` or `(a, b]`.
pub(crate) fn parse_range(text: &str, limits: &Limits) -> Result<Range, RangeError> {
    let t = text.trim();
    let start = text.len() - text.trim_start().len();
    let min_inclusive = match t.chars().next() {
        Some('[') => true,
        Some('(') => false,
        _ => {
            return Err(fail(
                start,
                format!("range `{text}` does not start with `[` or `(`"),
            ))
        }
    };
    let max_inclusive = match t.chars().last() {
        Some(']') if t.len() > 1 => true,
        Some(')') if t.len() > 1 => false,
        _ => {
            return Err(fail(
                start + t.len().saturating_sub(1),
                format!("range `{text}` does not end with `]` or `)`"),
            ))
        }
    };
    let inner = &t[1..t.len() - 1];
    let Some(comma) = inner.find(',') else {
        return Err(fail(
            start,
            format!("range `{text}` has no `,` between its ends"),
        ));
    };
    let (a, b) = (&inner[..comma], &inner[comma + 1..]);
    let min = end(a, start + 1, limits)?;
    let max = end(b, start + 1 + comma + 1, limits)?;
    if min > max || (min == max && !(min_inclusive && max_inclusive)) {
        return Err(fail(start, format!("range `{text}` is empty")));
    }
    if min_inclusive && min.is_infinite() || max_inclusive && max.is_infinite() {
        return Err(fail(
            start,
            format!("range `{text}` includes an infinite end"),
        ));
    }
    Ok(Range {
        min: Bound {
            value: min,
            inclusive: min_inclusive,
        },
        max: Bound {
            value: max,
            inclusive: max_inclusive,
        },
        source: t.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(s: &str) -> Range {
        parse_range(s, &Limits::default()).unwrap_or_else(|e| panic!("{s}: {}", e.message))
    }

    #[test]
    fn intervals_include_and_exclude_their_ends() {
        let table: &[(&str, f64, bool)] = &[
            ("(0, inf)", 0.0, false),
            ("(0, inf)", 1e-300, true),
            ("[0, inf)", 0.0, true),
            ("[0, pi/2)", std::f64::consts::FRAC_PI_2, false),
            ("[0, pi/2)", 1.5, true),
            ("[-1, 1]", 1.0, true),
            ("[-1, 1]", -1.0000001, false),
            (" ( -inf , 0 ] ", -1e300, true),
            ("(0, inf)", f64::NAN, false),
        ];
        for &(s, x, inside) in table {
            assert_eq!(range(s).contains(x), inside, "{x} in {s}");
        }
    }

    #[test]
    fn malformed_ranges_are_errors_at_their_place() {
        let table: &[(&str, usize, &str)] = &[
            ("0, 1", 0, "does not start"),
            ("[0, 1", 4, "does not end"),
            ("[0 1]", 0, "no `,`"),
            ("[1, 0]", 0, "empty"),
            ("(1, 1]", 0, "empty"),
            ("[0, x]", 4, "unknown symbol"),
            ("[0, 1e999]", 4, "exponent"),
            ("[-inf, 0]", 0, "infinite end"),
            ("[0, 1/0]", 6, "division by zero"),
            ("   ", 3, "does not start"),
            ("", 0, "does not start"),
        ];
        for &(s, offset, message) in table {
            let Err(e) = parse_range(s, &Limits::default()) else {
                panic!("{s} parsed");
            };
            assert!(e.message.contains(message), "{s}: {}", e.message);
            assert_eq!(e.offset, offset, "{s}: {}", e.message);
        }
    }

    #[test]
    fn check_names_the_unit() {
        let e = range("(0, inf)").check("m", 0.0, "kg").unwrap_err();
        assert_eq!(e, "parameter `m` = 0 kg is outside its range (0, inf) kg");
    }
}
