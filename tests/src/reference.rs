//! Reading the committed outputs of the independent references (bench/reference/*.json) and
//! comparing a `walker cycle --json` with them.

use serde_json::Value;
use std::path::PathBuf;

/// The committed output of an independent reference implementation, bench/reference/FILE (the
/// scripts there are written apart from derive/ and sim/; the tests compare with their numbers).
pub fn reference(file: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../bench/reference")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A JSON array of numbers.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Complex numbers written `[re, im]` or `{"re", "im"}`, largest modulus first, the upper
/// half-plane's first of a pair.
pub fn by_modulus(v: &Value) -> Vec<(f64, f64)> {
    let mut z: Vec<(f64, f64)> = v
        .as_array()
        .expect("an array")
        .iter()
        .map(|m| match m {
            Value::Array(a) => (a[0].as_f64().unwrap(), a[1].as_f64().unwrap()),
            _ => (m["re"].as_f64().unwrap(), m["im"].as_f64().unwrap()),
        })
        .collect();
    z.sort_by(|a, b| {
        (b.0.hypot(b.1))
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    });
    z
}

/// Asserts that two lists of multipliers (as [`by_modulus`] reads them) agree, each pair to
/// `tol` in the complex plane; `at` names the point in the message.
#[track_caller]
pub fn assert_multipliers(ours: &Value, theirs: &Value, tol: f64, at: &str) {
    let (ours, theirs) = (by_modulus(ours), by_modulus(theirs));
    assert_eq!(ours.len(), theirs.len(), "{at}: multipliers");
    for (k, (o, t)) in ours.iter().zip(&theirs).enumerate() {
        assert!(
            (o.0 - t.0).hypot(o.1 - t.1) < tol,
            "{at}: multiplier {k}, ours {o:?}, the reference's {t:?}"
        );
    }
}
