//! Numbers read from the command line and from files written by hand: a finite `f64`, or a
//! message saying why not.
//!
//! `str::parse::<f64>` reads `1e-400` as 0 and `1e400` as infinity without a word: a parameter
//! given as 1e-400 was then refused as "0 kg is outside its range" (a value nobody typed), and a
//! slope of 1e-400 rad was taken as 0. Here a value that is not 0 as written but reads as 0 is
//! refused, as is one beyond f64's range, NaN and the infinities.

/// `text` as a finite number; `Err` says why it is not one (quoting the text; the caller names
/// the argument it was given to).
pub fn finite(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let v: f64 = t.parse().map_err(|_| format!("`{t}` is not a number"))?;
    if v.is_nan() {
        return Err(format!("`{t}` is not a number (NaN)"));
    }
    if v.is_infinite() {
        return Err(if t.to_ascii_lowercase().contains("inf") {
            format!("`{t}` is not a finite number")
        } else {
            format!("`{t}` is beyond the largest number (about 1.8e308)")
        });
    }
    if reads_as_zero(t, v) {
        return Err(format!("`{t}` {UNDERFLOW}"));
    }
    Ok(v)
}

/// What a number that [`reads_as_zero`] is, after its text.
pub const UNDERFLOW: &str =
    "is closer to 0 than the smallest number other than 0 (about 4.9e-324), and would be read as 0";

/// Whether `text`, parsed as `v`, is a number other than 0 that reads as 0 (`1e-400`).
pub fn reads_as_zero(text: &str, v: f64) -> bool {
    v == 0.0 && written_nonzero(text.trim())
}

/// Whether the digits of a decimal number's mantissa (before any exponent) are not all 0.
fn written_nonzero(t: &str) -> bool {
    let mantissa = t.split(['e', 'E']).next().unwrap_or("");
    mantissa.chars().any(|c| c.is_ascii_digit() && c != '0')
}

#[cfg(test)]
mod tests {
    use super::finite;

    #[test]
    fn finite_numbers_read_as_str_parse_reads_them() {
        for t in [
            "0", "-0", "0.0", "0e10", "1", "-2.5", " 3e-3 ", "1e308", "5e-324", "1E2",
        ] {
            assert_eq!(finite(t), Ok(t.trim().parse::<f64>().unwrap()), "{t}");
        }
    }

    #[test]
    fn what_is_no_finite_number_is_refused_with_why() {
        for (t, why) in [
            ("abc", "is not a number"),
            ("", "is not a number"),
            ("NaN", "NaN"),
            ("inf", "not a finite number"),
            ("-infinity", "not a finite number"),
            ("1e400", "beyond the largest number"),
            ("-1e400", "beyond the largest number"),
            ("1e-400", "would be read as 0"),
            ("-2.5e-330", "would be read as 0"),
        ] {
            let e = finite(t).unwrap_err();
            assert!(e.contains(why), "{t}: {e}");
        }
    }
}
