//! Every limit on what a model file may ask of the parser, the validator and the expression
//! engine, in one place.
//!
//! Why: a model file is input, and `cargo build` runs it. Without limits a 10^4-deep expression
//! overflows the stack, `1e99999` computes a 10^99999 integer, and `(a+b+c+d+e+f)^32` expands
//! into millions of terms; the rule is that nothing runs unbounded. Every check names its limit
//! in a located error (`FILE:LINE:COLUMN: ...`), and the help says how to raise it where raising
//! makes sense: a `[limits]` table in the model file, each entry at most its [`Ceiling`].
//! The other limits are fixed by the format or by the simulator (see the docs of each field).

/// The limits one model file is checked against; [`Limits::default`] unless the file has a
/// `[limits]` table (see docs/model-format.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Deepest nesting of one expression's parse tree: each parenthesis, unary minus, call,
    /// power and each operator of a chain such as `a + b + c` adds one level. Bounds the stack
    /// the parser and the conversion use. Default 256; raisable (`[limits] depth`).
    pub depth: usize,
    /// Most `sqrt` calls nested inside each other (`sqrt(1 + sqrt(x))` is 2). Every level
    /// multiplies the work of differentiating and simplifying. Default 4; raisable
    /// (`[limits] sqrt_nesting`).
    pub sqrt_nesting: usize,
    /// Most terms in the canonical form of one model expression, estimated (an upper bound)
    /// before each operation, so that no expansion starts that could exceed it. Default 10 000;
    /// raisable (`[limits] terms`).
    pub terms: usize,
    /// Largest exponent in any term of one canonical expression (powers of symbols, the factor
    /// `k` of an angle in `sin(k*theta)`, multiplicities of denominator factors), estimated
    /// before each operation. Fixed: 1024.
    pub degree: u64,
    /// Most decimal digits of any exact coefficient of one canonical expression, estimated
    /// before each operation. Fixed: 2500.
    pub coefficient_digits: u64,
    /// Largest integer power `x^k`, `|k|` (half-integers: `|2k|` at most twice this). Fixed: 32.
    pub power: u32,
    /// Most digits in a number literal (before the exponent). Fixed: 40 (an `f64` holds 17).
    pub number_digits: usize,
    /// Largest decimal exponent of a number literal, `|e|` in `1e-3`. Fixed: 308, the range of
    /// an `f64` (`1e308` is legal, `1e309` is not; the exact engine would carry 10^|e|).
    pub number_exponent: u32,
    /// Most contact points. Fixed: 30 (the simulator's event locator watches 32 guards).
    pub contacts: usize,
    /// Most parameters. Fixed: 256.
    pub parameters: usize,
    /// Most coordinates. Each one adds a row and a column to every derived matrix. Default 24
    /// (a 20-link chain derives in under a second); raisable (`[limits] coordinates`). The
    /// simulator runs models of up to `walker_sim::model::MAX_DOF` coordinates.
    pub coordinates: usize,
    /// Most bodies. Default 24; raisable (`[limits] bodies`).
    pub bodies: usize,
    /// Most named points of one body. Fixed: 64.
    pub points: usize,
    /// Most dampers, springs and descriptors, each. Fixed: 64.
    pub elements: usize,
    /// Work allowed to each symbolic step of the impact derivation [term operations of the
    /// polynomial arithmetic]; a step that needs more is skipped, the printed derivation says so,
    /// and the generated code solves that step numerically at run time. Default 5 000 000 (a few
    /// tenths of a second of CPU); raisable (`[limits] derivation_budget`).
    pub derivation_budget: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            depth: 256,
            sqrt_nesting: 4,
            terms: 10_000,
            degree: 1024,
            coefficient_digits: 2500,
            power: 32,
            number_digits: 40,
            number_exponent: 308,
            contacts: 30,
            parameters: 256,
            coordinates: 24,
            bodies: 24,
            points: 64,
            elements: 64,
            derivation_budget: 5_000_000,
        }
    }
}

/// A limit a model file may raise in its `[limits]` table: its key, its default, and the
/// ceiling no file may raise it past (beyond it the stack or the run time is no longer safe).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ceiling {
    /// The key in `[limits]`, e.g. `depth`.
    pub key: &'static str,
    /// The value when the model file does not set it.
    pub default: usize,
    /// The highest value a model file may set.
    pub max: usize,
}

/// The raisable limits, in the order docs/model-format.md lists them.
pub const RAISABLE: &[Ceiling] = &[
    Ceiling {
        key: "depth",
        default: 256,
        max: 1024,
    },
    Ceiling {
        key: "sqrt_nesting",
        default: 4,
        max: 16,
    },
    Ceiling {
        key: "terms",
        default: 10_000,
        max: 1_000_000,
    },
    Ceiling {
        key: "coordinates",
        default: 24,
        max: 64,
    },
    Ceiling {
        key: "bodies",
        default: 24,
        max: 64,
    },
    Ceiling {
        key: "derivation_budget",
        default: 5_000_000,
        max: 5_000_000_000,
    },
];

impl Limits {
    /// The ceiling entry of a raisable limit.
    pub fn ceiling(key: &str) -> Option<&'static Ceiling> {
        RAISABLE.iter().find(|c| c.key == key)
    }

    /// Sets the raisable limit `key` (one of [`RAISABLE`]) to `value`; the caller has checked
    /// the value against its ceiling.
    pub(crate) fn set(&mut self, key: &str, value: usize) {
        match key {
            "depth" => self.depth = value,
            "sqrt_nesting" => self.sqrt_nesting = value,
            "terms" => self.terms = value,
            "coordinates" => self.coordinates = value,
            "bodies" => self.bodies = value,
            "derivation_budget" => self.derivation_budget = value,
            _ => unreachable!("`{key}` is not a raisable limit"),
        }
    }

    /// The value of a fixed (not raisable) limit by its name, e.g. `contacts`.
    pub fn fixed(&self, key: &str) -> Option<u64> {
        Some(match key {
            "degree" => self.degree,
            "coefficient_digits" => self.coefficient_digits,
            "power" => u64::from(self.power),
            "number_digits" => self.number_digits as u64,
            "number_exponent" => u64::from(self.number_exponent),
            "contacts" => self.contacts as u64,
            "parameters" => self.parameters as u64,
            "points" => self.points as u64,
            "elements" => self.elements as u64,
            _ => return None,
        })
    }

    /// The help text for exceeding a limit: how to raise it, or that it is fixed.
    pub fn raise_help(&self, key: &str, what_else: &str) -> String {
        match Self::ceiling(key) {
            Some(c) => format!(
                "{what_else}or raise the limit with `[limits] {key} = N` in the model file \
                 (default {}, at most {})",
                c.default, c.max
            ),
            None => format!("{what_else}this limit is fixed"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raisable_defaults_are_the_defaults() {
        let d = Limits::default();
        for c in RAISABLE {
            let mut l = d;
            l.set(c.key, c.default);
            assert_eq!(l, d, "{}", c.key);
            assert!(c.max >= c.default, "{}", c.key);
        }
    }
}
