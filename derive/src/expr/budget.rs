//! A work budget for symbolic steps, so that no derivation can hang the build.
//!
//! The polynomial operations charge the number of term operations they perform to a
//! per-thread account. [`within`] runs a computation with a limit: once the account is spent,
//! every further polynomial operation returns zero at once (the computation finishes quickly with
//! a meaningless value), and `within` discards that value and returns `None`. Outside `within`
//! nothing is counted or limited. The caller then takes its fallback: the derivation skips the
//! symbolic form of that step, says so, and the generated code solves the same equations
//! numerically at run time.

use std::cell::Cell;

thread_local! {
    /// Remaining term operations of the innermost `within`, `None` outside one.
    static REMAINING: Cell<Option<u64>> = const { Cell::new(None) };
    static SPENT: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f` with at most `limit` term operations; `None` if it needed more.
pub fn within<T>(limit: u64, f: impl FnOnce() -> T) -> Option<T> {
    let outer = REMAINING.with(|r| r.replace(Some(limit)));
    let outer_spent = SPENT.with(|s| s.replace(false));
    let value = f();
    let spent = SPENT.with(|s| s.replace(outer_spent));
    let left = REMAINING.with(|r| r.replace(outer)).unwrap_or(0);
    // An enclosing budget pays for what the inner one used.
    charge(limit - left.min(limit));
    (!spent).then_some(value)
}

/// Charges `units` term operations; true when the budget is spent (the caller should stop).
#[inline]
pub(crate) fn charge(units: u64) -> bool {
    REMAINING.with(|r| match r.get() {
        None => false,
        Some(left) if left >= units => {
            r.set(Some(left - units));
            false
        }
        Some(_) => {
            r.set(Some(0));
            SPENT.with(|s| s.set(true));
            true
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Expr;

    #[test]
    fn a_computation_past_its_budget_is_abandoned() {
        let x = Expr::symbol("x").add(&Expr::symbol("y")).add(&Expr::int(1));
        let big = || x.pow(12).expect("power");
        assert!(within(10, big).is_none());
        let full = within(10_000_000, big).expect("within budget");
        assert_eq!(full, big(), "a budget does not change a result it allows");
        // Outside a budget nothing is limited.
        assert!(!big().is_zero());
    }
}
