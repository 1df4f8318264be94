//! Generated spring items of a model with springs: their names, lengths L(q) and rest lengths,
//! and which phases they act in, with the `Walker` methods that serve them (the simulator plots
//! and reports spring lengths and compressions from these). A model without springs gets none of
//! it, so its generated code is unchanged.

use crate::derive::Equations;
use crate::expr::Expr;
use proc_macro2::TokenStream;
use quote::quote;

use super::impact::Body;

/// The spring items and the `Walker` methods (inside its impl) that use them.
pub(crate) fn items(eq: &Equations, body: Body) -> (TokenStream, TokenStream) {
    if eq.springs.is_empty() {
        return (quote! {}, quote! {});
    }
    let ns = eq.springs.len();
    let np = eq.phases.len();
    let names = eq.springs.iter().map(|s| s.name.as_str());
    let vector = |exprs: Vec<&Expr>, with_state: bool| {
        body(&exprs, with_state, &|v: &[String]| {
            format!("[{}]", v.join(", "))
        })
    };
    let lengths = vector(eq.springs.iter().map(|s| &s.length).collect(), true);
    let rest = vector(eq.springs.iter().map(|s| &s.rest_length).collect(), false);
    let acts = eq.phases.iter().map(|ph| {
        let row = eq.springs.iter().map(|s| ph.springs.contains(&s.name));
        quote! { [#(#row),*] }
    });
    let tips = eq
        .springs
        .iter()
        .map(|s| match s.spoke.as_ref().and_then(|k| k.contact) {
            Some(c) => quote! { Some(#c) },
            None => quote! { None },
        });
    // Each leg's ground force (x, z) [N]; NaN for a spring that is no leg.
    let legs: Vec<usize> = (0..ns)
        .filter(|&i| eq.springs[i].leg_force.is_some())
        .collect();
    let leg_exprs: Vec<&Expr> = legs
        .iter()
        .flat_map(|&i| eq.springs[i].leg_force.iter().flatten())
        .collect();
    let leg_forces = body(&leg_exprs, true, &|v: &[String]| {
        let mut rows = vec!["[f64::NAN, f64::NAN]".to_string(); ns];
        for (k, &i) in legs.iter().enumerate() {
            rows[i] = format!("[{}, {}]", v[2 * k], v[2 * k + 1]);
        }
        format!("[{}]", rows.join(", "))
    });
    let items = quote! {
        /// Per spring: the contact at its tip, for a telescopic spoke that has one.
        pub const SPOKE_CONTACTS: [Option<usize>; #ns] = [#(#tips),*];
        /// The springs, in the model file's order.
        pub const SPRINGS: [&str; #ns] = [#(#names),*];
        /// Per phase, per spring: whether the spring acts in the phase.
        pub const SPRING_ACTS: [[bool; #ns]; #np] = [#(#acts),*];
        /// Each spring's length L(q) [m].
        pub fn spring_lengths(p: &Params, x: &State) -> [f64; #ns] #lengths
        /// Each spring's rest length L0 [m].
        pub fn spring_rest_lengths(p: &Params) -> [f64; #ns] #rest
        /// Each spring leg's ground force on the walker (x, z) [N] while it acts, k (L0 - L)
        /// (P - F) / L for its attachment point P and foot F (z > 0 pushes); NaN for a spring
        /// that is no leg.
        pub fn leg_forces(p: &Params, x: &State) -> [[f64; 2]; #ns] #leg_forces
    };
    let methods = quote! {
        fn spring_names(&self) -> &'static [&'static str] { &SPRINGS }
        fn spring_lengths(&self, x: &[f64], out: &mut [f64]) {
            __copy(out, &spring_lengths(self, &__array(x, f64::NAN)));
        }
        fn spring_rest_lengths(&self, out: &mut [f64]) {
            __copy(out, &spring_rest_lengths(self));
        }
        fn spoke_contact(&self, spring: usize) -> Option<usize> {
            SPOKE_CONTACTS.get(spring).copied().flatten()
        }
        fn leg_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
            let f = leg_forces(self, &__array(x, f64::NAN));
            for (k, (o, f)) in out.iter_mut().zip(f).enumerate() {
                *o = if self.spring_acts(phase, k) { f } else { [f64::NAN; 2] };
            }
        }
        fn spring_acts(&self, phase: usize, spring: usize) -> bool {
            // A model without phases has its one stance phase, where every spring acts.
            if SPRING_ACTS.is_empty() {
                return phase == 0 && spring < SPRINGS.len();
            }
            SPRING_ACTS.get(phase).and_then(|r| r.get(spring)).copied().unwrap_or(false)
        }
    };
    (items, methods)
}
