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

/// Runs `f` with at most `limit` term operations, and no more than an enclosing `within` has
/// left; `None` if it needed more.
pub fn within<T>(limit: u64, f: impl FnOnce() -> T) -> Option<T> {
    let outer = REMAINING.with(|r| r.get());
    // Inside another budget, what it has left bounds this one too.
    let limit_here = outer.map_or(limit, |o| o.min(limit));
    REMAINING.with(|r| r.set(Some(limit_here)));
    let outer_spent = SPENT.with(|s| s.replace(false));
    let value = f();
    let spent = SPENT.with(|s| s.replace(outer_spent));
    let left = REMAINING.with(|r| r.replace(outer)).unwrap_or(0);
    // An enclosing budget pays for what the inner one used; one that ran out here, where the
    // enclosing budget's rest was the tighter bound, spent that one too.
    charge(limit_here - left.min(limit_here));
    if spent && limit_here < limit {
        SPENT.with(|s| s.set(true));
    }
    (!spent).then_some(value)
}

/// Whether the innermost [`within`]'s budget is spent (its value will be discarded).
pub(crate) fn spent() -> bool {
    SPENT.with(|s| s.get())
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

    /// Past its budget every polynomial operation returns zero, so a computation goes on with
    /// zeros where nonzero values were (a division's partial quotient): it must still end, and
    /// not in a panic. A model file's impact solve ended in one ("a primitive factor is
    /// nonzero") when its budget ran out at a certain point of the normalisation; every budget
    /// up to what this solve needs is tried.
    #[test]
    fn a_computation_that_runs_out_of_budget_anywhere_does_not_panic() {
        use crate::expr::matrix::Matrix;
        let s = |n: &str| Expr::symbol(n);
        let c = |a: &Expr| crate::expr::trig::cos(a).expect("cos");
        let sn = |a: &Expr| crate::expr::trig::sin(a).expect("sin");
        let (t1, t2) = (s("t1"), s("t2"));
        // Entries with denominators and common factors, so that normalising them splits and
        // cancels factors (where the panic was).
        let k = s("a").mul(&c(&t1.sub(&t2))).add(&s("b").mul(&sn(&t2)));
        let d = s("m").add(&c(&t1)).pow(2).expect("square");
        let over = |e: Expr| e.div(&d).expect("nonzero");
        let m = Matrix::from_rows(vec![
            vec![
                over(s("m").add(&s("I"))),
                k.clone(),
                over(s("b").mul(&c(&t1))),
            ],
            vec![k.clone(), s("I").mul(&d), s("a").mul(&sn(&t2))],
            vec![
                over(s("b").mul(&c(&t1))),
                s("a").mul(&sn(&t2)),
                s("m").mul(&k).mul(&k),
            ],
        ]);
        let rhs = Matrix::from_rows(vec![vec![s("u")], vec![over(c(&t2))], vec![s("v")]]);
        let solve = || m.solve(&rhs).map(|x| x.get(0, 0).clone());
        let full = within(u64::MAX, solve)
            .expect("no budget")
            .expect("regular");
        let mut budget = 1u64;
        let mut abandoned = 0;
        loop {
            match within(budget, solve) {
                None => abandoned += 1,
                Some(x) => {
                    assert_eq!(x.expect("regular"), full, "budget {budget}");
                    break;
                }
            }
            budget += budget / 20 + 1;
        }
        assert!(abandoned > 100, "{abandoned} budgets abandoned");
    }
}
