//! Which contact each contact is after the heel strike's relabel, proved on the symbols.
//!
//! After a heel strike the striking contact is the new stance contact, at the new origin, and the
//! relabel R renames the coordinates (eq. 5-6). The walker is the same physical object: each
//! contact point after the strike, `p_j(R(theta))`, must be a contact point before it, moved to
//! the new origin, `p_k(theta) - p_strike(theta)`. The simulator checks that at every strike
//! with numbers (a mismatch is a model error it reports). Where the canonical form shows
//! `p_j(R(theta)) - p_k(theta) + p_strike(theta)` to be zero in both x and z for every state
//! and parameter value, for a one-to-one pairing j -> k, the check cannot fail and the
//! generated code says so (`RELABEL_PARTNERS`). A constant phase in R (`theta1 - pi/2`) is a
//! power of i in the phase form (`trig::phase_of`), so the zero test is exact. Anything the
//! substitution cannot take (a relabel nonlinear inside a sine, a square root that does not
//! cancel) leaves the answer `None`, and the run-time check in place. The search runs under its
//! own work budget ([`budget::within`], the default derivation budget), so that a spent enclosing
//! budget (under which every polynomial operation returns zero, and every difference would look
//! zero) cannot make it claim a pairing; past its own budget the answer is `None`.

use super::stance::Equations;
use crate::expr::{budget, Expr};
use crate::model::Limits;
use std::collections::BTreeMap;

impl Equations {
    /// For each contact j after the heel strike, the contact k before it that it is
    /// (`p_j(R(theta)) = p_k(theta) - p_strike(theta)` identically), one-to-one; `None` when the
    /// model has no impact or the pairing is not proved (see the module doc).
    pub fn relabel_partners(&self) -> Option<Vec<usize>> {
        let limit = Limits::default().derivation_budget as u64;
        budget::within(limit, || self.prove_relabel()).flatten()
    }

    /// [`Equations::relabel_partners`] without its budget.
    fn prove_relabel(&self) -> Option<Vec<usize>> {
        let imp = self.impact.as_ref()?;
        if imp.relabel_stance.len() != self.coordinates.len() {
            return None;
        }
        let strike = self.contacts.iter().position(|c| c.name == imp.strike)?;
        let map: BTreeMap<String, Expr> = self
            .coordinates
            .iter()
            .cloned()
            .zip(imp.relabel_stance.iter().cloned())
            .collect();
        let s = &self.contacts[strike];
        // Each contact before the strike, from the new stance contact.
        let before: Vec<[Expr; 2]> = self
            .contacts
            .iter()
            .map(|c| [c.x.sub(&s.x), c.z.sub(&s.z)])
            .collect();
        let mut taken = vec![false; before.len()];
        let mut partners = Vec::with_capacity(before.len());
        for c in &self.contacts {
            let after = [c.x.subst(&map).ok()?, c.z.subst(&map).ok()?];
            let k = (0..before.len()).find(|&k| {
                !taken[k]
                    && after[0].sub(&before[k][0]).is_zero()
                    && after[1].sub(&before[k][1]).is_zero()
            })?;
            taken[k] = true;
            partners.push(k);
        }
        Some(partners)
    }
}
