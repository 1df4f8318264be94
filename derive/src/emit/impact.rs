//! Generated items of the impact map: the symbolic Xi, impulse and relabelling, the energy-loss
//! coefficient, and the run-time solve of the same extended-coordinate constraint form.

use crate::derive::{Equations, Impact};
use crate::expr::{Expr, Matrix};
use proc_macro2::TokenStream;
use quote::quote;

/// What evaluates expressions into a generated function body (`Ctx::body`).
pub(crate) type Body<'a> = &'a dyn Fn(&[&Expr], bool, &dyn Fn(&[String]) -> String) -> TokenStream;

/// A function body returning the matrix `m` as nested arrays.
pub(crate) fn matrix(body: Body, m: &Matrix, with_state: bool) -> TokenStream {
    let refs: Vec<&Expr> = m.data.iter().collect();
    let (r, c) = (m.rows, m.cols);
    body(&refs, with_state, &|v: &[String]| {
        let rows: Vec<String> = (0..r)
            .map(|i| format!("[{}]", v[i * c..(i + 1) * c].join(", ")))
            .collect();
        format!("[{}]", rows.join(", "))
    })
}

fn vector(body: Body, v: &[Expr], with_state: bool) -> TokenStream {
    let refs: Vec<&Expr> = v.iter().collect();
    body(&refs, with_state, &|v: &[String]| {
        format!("[{}]", v.join(", "))
    })
}

/// The items of one plastic impact (the heel strike's, or a transition's in its own module): the
/// symbolic Xi, relabel and impulse where derived, the extended-coordinate constraint form and its
/// run-time solve.
pub(crate) fn reset_items(
    eq: &Equations,
    imp: &Impact,
    body: Body,
    rt: &TokenStream,
) -> TokenStream {
    let n = eq.coordinates.len();
    let ext = &imp.extended;
    let big_n = ext.coordinates.len();
    let m_rows = ext.constraint_rows.len();
    let [sx, sz] = ext.strike_rows;
    // Symbolic where derived; otherwise the run-time solve of the same constraint form.
    let xi = match (&imp.xi, &imp.xi_factors) {
        (Some(xi), _) => matrix(body, xi, true),
        // M+ Xi = B (the null-space form): one n x n LU solve.
        (None, Some(f)) => {
            // Both factors in one body, so their sines and shared powers are computed once (as
            // M and the forcing in `__dynamics`).
            let refs: Vec<&Expr> = f.mass_after.data.iter().chain(&f.momentum.data).collect();
            let factors = body(&refs, true, &|v: &[String]| {
                let rows = |m: &[String]| {
                    let r: Vec<String> = m
                        .chunks(n)
                        .map(|row| format!("[{}]", row.join(", ")))
                        .collect();
                    format!("[{}]", r.join(", "))
                };
                format!("({}, {})", rows(&v[..n * n]), rows(&v[n * n..]))
            });
            quote! {{
                let (mp, b): ([[f64; #n]; #n], [[f64; #n]; #n]) = #factors;
                let lu = #rt::nalgebra::SMatrix::<f64, #n, #n>::from_fn(|i, j| mp[i][j]).lu();
                let rhs = #rt::nalgebra::SMatrix::<f64, #n, #n>::from_fn(|i, j| b[i][j]);
                match lu.solve(&rhs) {
                    Some(xi) => ::core::array::from_fn(|i| ::core::array::from_fn(|j| xi[(i, j)])),
                    None => [[f64::NAN; #n]; #n],
                }
            }}
        }
        (None, None) => quote! {{
            let mut xi = [[f64::NAN; #n]; #n];
            if let Some(lu) = constraint_form(p, x) {
                let (jp, dr) = (stance_jacobian(p, x), relabel_jacobian(p, x));
                let mb = extended_mass_matrix(p, x);
                for j in 0..#n {
                    let sol = lu.solve(&#rt::nalgebra::SVector::<f64, CONSTRAINT_FORM>::from_fn(|i, _| {
                        if i < #big_n { (0..#big_n).map(|k| mb[i][k] * jp[k][j]).sum() } else { 0.0 }
                    }));
                    if let Some(sol) = sol {
                        for i in 0..#n {
                            xi[i][j] = (0..#big_n).map(|k| dr[i][k] * sol[k]).sum();
                        }
                    }
                }
            }
            xi
        }},
    };
    let xi_doc = match (&imp.xi, &imp.xi_factors) {
        (Some(_), _) => " Xi(theta-): theta'+ = Xi theta'- (eq. 14), from the symbolic derivation.",
        (None, Some(_)) => {
            " Xi(theta-): theta'+ = Xi theta'- (eq. 14), solved here from its symbolic factors M+ Xi = B (the flat Xi is past the derivation budget)."
        }
        (None, None) => {
            " Xi(theta-): theta'+ = Xi theta'- (eq. 14), solved here from the constraint form (past the derivation budget)."
        }
    };
    let relabel = vector(body, &imp.relabel_stance, true);
    // lambda = L(theta) theta', where derived.
    let lambda: Option<Vec<Expr>> = imp.impulse.as_ref().map(|l| {
        (0..m_rows)
            .map(|r| {
                let terms: Vec<Expr> = (0..n)
                    .map(|j| {
                        l.get(r, j)
                            .mul(&Expr::symbol(&format!("{}_dot", eq.coordinates[j])))
                    })
                    .collect();
                Expr::sum(&terms)
            })
            .collect()
    });
    let impulse = match &lambda {
        Some(lambda) => vector(body, lambda, true),
        None => quote! {{
            let mut l = [f64::NAN; #m_rows];
            if let Some(sol) = constraint_solve(p, x) {
                for r in 0..#m_rows {
                    l[r] = sol[#big_n + r];
                }
            }
            l
        }},
    };
    // A telescopic strike's one row across the spoke: the impulse along its gradient.
    let ground_impulse = match &ext.strike_across {
        Some([ax, az]) => {
            let dir = vector(body, &[ax.clone(), az.clone()], true);
            quote! {{
                let l = impulse(p, x);
                let d: [f64; 2] = #dir;
                [-l[#sx] * d[0], -l[#sx] * d[1]]
            }}
        }
        None => quote! {{
            let l = impulse(p, x);
            [-l[#sx], -l[#sz]]
        }},
    };
    // The ground's normal impulse alone (the heel strike's check that it pushes): its own row's
    // sines where the striking contact's rows are its x and z, else from `ground_impulse`.
    let normal_impulse = match (&lambda, &ext.strike_across) {
        (Some(lambda), None) => {
            let row = body(&[&lambda[sz]], true, &|v: &[String]| v[0].clone());
            quote! {{ -#row }}
        }
        _ => quote! {{ ground_impulse(p, x)[1] }},
    };
    let mbar = matrix(body, &ext.mass_matrix_stance, true);
    let jac = matrix(body, &ext.constraint_jacobian_stance, true);
    let jphi = matrix(body, &ext.stance_jacobian, true);
    let drdq = matrix(body, &ext.relabel_jacobian_stance, true);
    let rows = &ext.constraint_rows;
    let ext_names = &ext.coordinates;
    let numeric = numeric_items(imp, n, big_n);
    // A continuous map does not use the constraint form (kept for `walker derive`'s matrices).
    let dead = if imp.continuous {
        quote! { #[allow(dead_code)] }
    } else {
        quote! {}
    };

    quote! {
        /// Extended coordinates of the impact model (eq. 10).
        pub const EXTENDED_COORDINATES: [&str; #big_n] = [#(#ext_names),*];
        /// What each impact constraint row holds (eq. 13).
        pub const CONSTRAINT_ROWS: [&str; #m_rows] = [#(#rows),*];
        #[doc = #xi_doc]
        pub fn impact_map(p: &Params, x: &State) -> [[f64; #n]; #n] #xi
        /// Post-impact coordinates theta+ (eq. 5-6).
        pub fn relabel(p: &Params, x: &State) -> [f64; #n] #relabel
        /// Impulse lambda [N s] of each constraint row (eq. 8).
        pub fn impulse(p: &Params, x: &State) -> [f64; #m_rows] #impulse
        /// Impulse of the ground on the striking contact (x, z) [N s]; z > 0 pushes.
        pub fn ground_impulse(p: &Params, x: &State) -> [f64; 2] #ground_impulse
        /// The z of `ground_impulse` [N s] alone; > 0 pushes.
        pub fn strike_normal_impulse(p: &Params, x: &State) -> f64 #normal_impulse
        /// The symbolic impact: relabelled coordinates and Xi applied to the velocities.
        pub fn impact(p: &Params, x: &State) -> State {
            let q = relabel(p, x);
            let xi = impact_map(p, x);
            let mut out = [0.0; 2 * #n];
            for i in 0..#n {
                out[i] = q[i];
                out[i + #n] = (0..#n).map(|j| xi[i][j] * x[j + #n]).sum();
            }
            out
        }
        /// M-bar at the stance configuration (eq. 11-12).
        pub fn extended_mass_matrix(p: &Params, x: &State) -> [[f64; #big_n]; #big_n] #mbar
        /// J_I at the stance configuration (eq. 13).
        pub fn constraint_jacobian(p: &Params, x: &State) -> [[f64; #big_n]; #m_rows] #jac
        /// d phi / d theta: extended velocities from stance velocities.
        pub fn stance_jacobian(p: &Params, x: &State) -> [[f64; #n]; #big_n] #jphi
        /// dR/dq: post-impact coordinate rates from extended velocities.
        pub fn relabel_jacobian(p: &Params, x: &State) -> [[f64; #big_n]; #n] #drdq
        /// Size of the constraint form `[M J^T; J 0]`: extended coordinates and constraint rows.
        const CONSTRAINT_FORM: usize = #big_n + #m_rows;
        /// LU factors of the constraint form (eq. 8-9) `[M J^T; J 0]` at the configuration of `x`.
        #dead
        fn constraint_form(p: &Params, x: &State)
            -> Option<#rt::nalgebra::LU<f64, #rt::nalgebra::Const<CONSTRAINT_FORM>, #rt::nalgebra::Const<CONSTRAINT_FORM>>>
        {
            let mb = extended_mass_matrix(p, x);
            let jb = constraint_jacobian(p, x);
            let a = #rt::nalgebra::SMatrix::<f64, CONSTRAINT_FORM, CONSTRAINT_FORM>::from_fn(|i, j| match (i < #big_n, j < #big_n) {
                (true, true) => mb[i][j],
                (true, false) => jb[j - #big_n][i],
                (false, true) => jb[i - #big_n][j],
                (false, false) => 0.0,
            });
            let lu = a.lu();
            lu.is_invertible().then_some(lu)
        }
        /// `[q'+; lambda]` from `[M J^T; J 0] [q'+; lambda] = [M q'-; 0]`, `q'- = J_phi theta'-`.
        #dead
        fn constraint_solve(p: &Params, x: &State) -> Option<#rt::nalgebra::SVector<f64, CONSTRAINT_FORM>> {
            let lu = constraint_form(p, x)?;
            let mb = extended_mass_matrix(p, x);
            let jp = stance_jacobian(p, x);
            let mut qdm = [0.0; #big_n];
            for i in 0..#big_n { qdm[i] = (0..#n).map(|j| jp[i][j] * x[j + #n]).sum(); }
            let b = #rt::nalgebra::SVector::<f64, CONSTRAINT_FORM>::from_fn(|i, _| {
                if i < #big_n { (0..#big_n).map(|j| mb[i][j] * qdm[j]).sum() } else { 0.0 }
            });
            lu.solve(&b)
        }
        #numeric
    }
}

/// The run-time solve of a plastic impact's constraint form, or (continuous: no impulse) the
/// relabel alone.
fn numeric_items(imp: &Impact, n: usize, big_n: usize) -> TokenStream {
    if imp.continuous {
        return quote! {
            /// The same map at run time: the relabel and dR/dq J_phi applied to the velocities.
            pub fn impact_numeric(p: &Params, x: &State) -> Option<State> {
                let (dr, jp, q) = (relabel_jacobian(p, x), stance_jacobian(p, x), relabel(p, x));
                let mut out = [0.0; 2 * #n];
                for i in 0..#n {
                    out[i] = q[i];
                    out[i + #n] = (0..#big_n).map(|k| dr[i][k] * (0..#n).map(|j| jp[k][j] * x[j + #n]).sum::<f64>()).sum();
                }
                Some(out)
            }
        };
    }
    quote! {
        /// The same impact solved numerically at run time from the constraint form (eq. 8-9):
        /// `[M J^T; J 0] [q'+; lambda] = [M q'-; 0]`. `None` if the system is singular.
        pub fn impact_numeric(p: &Params, x: &State) -> Option<State> {
            let sol = constraint_solve(p, x)?;
            let dr = relabel_jacobian(p, x);
            let q = relabel(p, x);
            let mut out = [0.0; 2 * #n];
            for i in 0..#n {
                out[i] = q[i];
                out[i + #n] = (0..#big_n).map(|j| dr[i][j] * sol[j]).sum();
            }
            Some(out)
        }
    }
}

pub(crate) fn items(
    eq: &Equations,
    body: Body,
    rt: &TokenStream,
    graph_methods: TokenStream,
) -> TokenStream {
    let Some(imp) = &eq.impact else {
        return quote! {
            /// This model has no impact.
            pub const HAS_IMPACT: bool = false;
        };
    };
    let n = eq.coordinates.len();
    let nd = eq.descriptors.len();
    let strike = eq
        .contacts
        .iter()
        .position(|c| c.name == imp.strike)
        .unwrap_or(0);
    let ignore_scuffing = imp.ignore_scuffing;
    // The contact whose point is the origin at every state (x and z identically zero: the stance
    // contact of a model written relative to it).
    let origin = match eq
        .contacts
        .iter()
        .position(|c| c.x.is_zero() && c.z.is_zero())
    {
        Some(k) => quote! { Some(#k) },
        None => quote! { None },
    };
    // Each contact after the strike as a contact before it, where the derivation proves the
    // pairing (the heel strike then need not check the relabel with numbers).
    let (partners, relabel_exact) = match eq.relabel_partners() {
        Some(k) => (quote! { Some([#(#k),*]) }, true),
        None => (quote! { None }, false),
    };
    let nc = eq.contacts.len();
    // A model of one phase: its phase flow is the flow, called from the integrator's stages
    // without the trait's default in between (a model with a phase graph has its own).
    let one_phase_flow = if eq.has_phase_graph() {
        quote! {}
    } else {
        quote! {
            fn phase_flow(&self, _phase: usize, x: &[f64], dx: &mut [f64]) {
                __in_place(|x, d| flow(self, x, d), x, dx)
            }
            fn phase_flow_heights(&self, _phase: usize, x: &[f64], dx: &mut [f64], z: &mut [f64], zdot: &mut [f64]) {
                __in_place_heights(|x, d, h, hd| flow_heights(self, x, d, h, hd), x, dx, z, zdot)
            }
        }
    };
    let reset = reset_items(eq, imp, body, rt);

    let xi_post = match &imp.xi_posture {
        Some(xp) => matrix(body, xp, false),
        None => quote! {{
            let q = posture(p, d);
            let mut x = [0.0; 2 * #n];
            x[..#n].copy_from_slice(&q);
            impact_map(p, &x)
        }},
    };
    let posture_exprs: Vec<Expr> = imp.posture.iter().map(|(_, e)| e.clone()).collect();
    let posture = vector(body, &posture_exprs, false);
    let eps = eps_items(eq, imp, body);
    let guess = match &eq.guess {
        Some(g) => {
            let names: Vec<String> = eq.state_names();
            let vals = names.iter().map(|nm| {
                g.iter()
                    .find(|(k, _)| k == nm)
                    .map(|(_, v)| *v)
                    .unwrap_or(0.0)
            });
            quote! { Some(&[#(#vals),*]) }
        }
        None => quote! { None },
    };
    // eps exists exactly when the model file declares its velocity ratio (symbolic, or from the
    // run-time impact when skipped).
    let (energy_loss_impl, velocity_ratio) = match &imp.velocity_ratio {
        Some(vr) => {
            let (name, [a, b]) = (&vr.ratio, vr.rates);
            (
                quote! { Some(energy_loss(self, &__array(d, 0.0), nu)) },
                quote! { Some(#rt::model::VelocityRatio { name: #name, rates: [#a, #b] }) },
            )
        }
        None => (quote! { None }, quote! { None }),
    };
    let stance_method = if super::module::has_stance_angle(eq) {
        quote! {
            fn stance_angle(&self) -> Option<(&'static [f64], f64)> {
                Some((&STANCE_ANGLE, __stance_offset(self)))
            }
        }
    } else {
        quote! {}
    };
    let continuous_method = if imp.continuous {
        quote! { fn impact_is_continuous(&self) -> bool { true } }
    } else {
        quote! {}
    };
    let bilateral_method = if eq.bilateral_ground {
        quote! { fn bilateral_ground(&self) -> bool { true } }
    } else {
        quote! {}
    };
    let cycle_energy = match &eq.cycle_energy {
        Some(e) => {
            let v = body(&[e], false, &|v: &[String]| v[0].clone());
            quote! { fn cycle_energy(&self) -> Option<f64> { let p = self; Some(#v) } }
        }
        None => quote! {},
    };
    let too_many = format!(
        "model `{}` has more coordinates than the simulator's MAX_DOF",
        eq.name
    );
    // The runtime passes slices; the generated functions take arrays. Copying in (missing entries
    // NaN) and out (extra entries untouched) keeps a wrong length from panicking.
    let walker = quote! {
        const _: () = assert!(DOF <= #rt::model::MAX_DOF, #too_many);
        /// `v` as an array of `N` (entries beyond `v` are `fill`). The usual case, `v` at least
        /// `N` long, is a copy of a length known at compile time (a few moves, no memcpy call);
        /// a short `v`, a caller's bug, takes the cold path.
        #[inline]
        fn __array<const N: usize>(v: &[f64], fill: f64) -> [f64; N] {
            match v.get(..N).and_then(|s| <&[f64; N]>::try_from(s).ok()) {
                Some(a) => *a,
                None => __array_short(v, fill),
            }
        }
        #[cold]
        #[inline(never)]
        fn __array_short<const N: usize>(v: &[f64], fill: f64) -> [f64; N] {
            let mut a = [fill; N];
            for (a, v) in a.iter_mut().zip(v) { *a = *v; }
            a
        }
        /// `v` as an array when it is exactly the model's state (the usual case).
        #[inline(always)]
        fn __exact(v: &[f64]) -> Option<&[f64; 2 * DOF]> {
            <&[f64; 2 * DOF]>::try_from(v).ok()
        }
        /// `f` of `x` as the model's state: borrowed when `x` is exactly that long (the usual
        /// case: no buffer to fill), else copied as `__array` does, on a cold path.
        #[inline(always)]
        fn __with<R>(x: &[f64], f: impl FnOnce(&State) -> R) -> R {
            match __exact(x) {
                Some(x) => f(x),
                None => __with_short(x, f),
            }
        }
        #[cold]
        #[inline(never)]
        fn __with_short<R>(x: &[f64], f: impl FnOnce(&State) -> R) -> R {
            f(&__array(x, f64::NAN))
        }
        /// A flow `f` from the slices `x` into `dx`: in place where both have the model's length
        /// (the usual case: no buffer, and no registers spilled for the copying path), else
        /// through copies on a cold path (`__array`, `__copy`).
        #[inline(always)]
        fn __in_place(f: impl FnOnce(&State, &mut State), x: &[f64], dx: &mut [f64]) {
            match (__exact(x), __out(dx)) {
                (Some(x), Some(d)) => f(x, d),
                _ => __in_place_short(f, x, dx),
            }
        }
        #[cold]
        #[inline(never)]
        fn __in_place_short(f: impl FnOnce(&State, &mut State), x: &[f64], dx: &mut [f64]) {
            let x = __array(x, f64::NAN);
            let mut d = [0.0; 2 * DOF];
            f(&x, &mut d);
            __copy(dx, &d);
        }
        /// `__in_place` for a flow with the contact heights `z` and their rates `zdot`.
        #[inline(always)]
        fn __in_place_heights(
            f: impl FnOnce(&State, &mut State, &mut [f64; CONTACTS.len()], &mut [f64; CONTACTS.len()]),
            x: &[f64],
            dx: &mut [f64],
            z: &mut [f64],
            zdot: &mut [f64],
        ) {
            match (__exact(x), __out(dx), __out(z), __out(zdot)) {
                (Some(x), Some(d), Some(h), Some(hd)) => f(x, d, h, hd),
                _ => __in_place_heights_short(f, x, dx, z, zdot),
            }
        }
        #[cold]
        #[inline(never)]
        fn __in_place_heights_short(
            f: impl FnOnce(&State, &mut State, &mut [f64; CONTACTS.len()], &mut [f64; CONTACTS.len()]),
            x: &[f64],
            dx: &mut [f64],
            z: &mut [f64],
            zdot: &mut [f64],
        ) {
            let x = __array(x, f64::NAN);
            let mut d = [0.0; 2 * DOF];
            let (mut h, mut hd) = ([0.0; CONTACTS.len()], [0.0; CONTACTS.len()]);
            f(&x, &mut d, &mut h, &mut hd);
            __copy(dx, &d);
            __copy(z, &h);
            __copy(zdot, &hd);
        }
        /// `out`'s first `N` entries as an array to write in place, when it has them.
        #[inline(always)]
        fn __out<T, const N: usize>(out: &mut [T]) -> Option<&mut [T; N]> {
            out.get_mut(..N).and_then(|o| <&mut [T; N]>::try_from(o).ok())
        }
        /// `v` into the front of `out` (as much as fits; the same fast and cold paths).
        #[inline]
        fn __copy<T: Copy, const N: usize>(out: &mut [T], v: &[T; N]) {
            match out.get_mut(..N).and_then(|o| <&mut [T; N]>::try_from(o).ok()) {
                Some(o) => *o = *v,
                None => __copy_short(out, v),
            }
        }
        #[cold]
        #[inline(never)]
        fn __copy_short<T: Copy, const N: usize>(out: &mut [T], v: &[T; N]) {
            for (o, v) in out.iter_mut().zip(v) { *o = *v; }
        }
        impl #rt::model::Walker for Params {
            fn name(&self) -> &'static str { NAME }
            fn dof(&self) -> usize { DOF }
            fn model_hash(&self) -> u64 { MODEL_HASH }
            fn ignore_scuffing(&self) -> bool { IGNORE_SCUFFING }
            fn parameters(&self) -> &'static [#rt::model::ParamInfo] { &PARAMETERS }
            fn state_names(&self) -> &'static [&'static str] { &STATE_NAMES }
            fn contact_names(&self) -> &'static [&'static str] { &CONTACTS }
            fn descriptor_names(&self) -> &'static [&'static str] { &DESCRIPTORS }
            fn descriptor_units(&self) -> &'static [&'static str] { &DESCRIPTOR_UNITS }
            fn coordinate_units(&self) -> &'static [&'static str] { &COORDINATE_UNITS }
            fn strike(&self) -> usize { STRIKE }
            fn origin_contact(&self) -> Option<usize> { ORIGIN_CONTACT }
            fn relabel_is_exact(&self) -> bool { #relabel_exact }
            fn get(&self, name: &str) -> Option<f64> { Params::get(self, name) }
            fn set(&mut self, name: &str, value: f64) -> Result<(), #rt::model::SetError> {
                Params::set(self, name, value)
            }
            fn set_all(&mut self, settings: &[(&str, f64)]) -> Result<(), #rt::model::SetError> {
                Params::set_all(self, settings)
            }
            fn boxed(&self) -> Box<dyn #rt::model::Walker> { Box::new(*self) }
            fn flow(&self, x: &[f64], dx: &mut [f64]) {
                __in_place(|x, d| flow(self, x, d), x, dx)
            }
            fn energy(&self, x: &[f64]) -> [f64; 2] {
                __with(x, |x| energy(self, x))
            }
            fn kinetic_energy(&self, x: &[f64]) -> f64 {
                __with(x, |x| kinetic_energy(self, x))
            }
            fn flow_heights(&self, x: &[f64], dx: &mut [f64], z: &mut [f64], zdot: &mut [f64]) {
                __in_place_heights(|x, d, h, hd| flow_heights(self, x, d, h, hd), x, dx, z, zdot)
            }
            fn contact_heights(&self, x: &[f64], out: &mut [f64]) {
                __copy(out, &__with(x, |x| contact_heights(self, x)));
            }
            fn contact_height(&self, c: usize, x: &[f64]) -> f64 {
                __with(x, |x| contact_height(self, x, c))
            }
            fn contact_positions(&self, x: &[f64], out: &mut [[f64; 2]]) {
                let p = __with(x, |x| contact_positions(self, x));
                __copy(out, &p);
            }
            fn contact_x(&self, c: usize, x: &[f64]) -> f64 {
                __with(x, |x| contact_x(self, x, c))
            }
            fn descriptors(&self, x: &[f64], out: &mut [f64]) {
                __copy(out, &descriptors(self, &__array(x, f64::NAN)));
            }
            fn impact(&self, x: &[f64], out: &mut [f64]) {
                __copy(out, &__with(x, |x| impact(self, x)));
            }
            fn impact_numeric(&self, x: &[f64], out: &mut [f64]) -> bool {
                match impact_numeric(self, &__array(x, f64::NAN)) {
                    Some(post) => { __copy(out, &post); true }
                    None => false,
                }
            }
            fn ground_impulse(&self, x: &[f64]) -> [f64; 2] {
                __with(x, |x| ground_impulse(self, x))
            }
            fn strike_normal_impulse(&self, x: &[f64]) -> f64 {
                __with(x, |x| strike_normal_impulse(self, x))
            }
            fn stance_reaction_with(&self, x: &[f64], qdd: &[f64]) -> [f64; 2] {
                stance_reaction(self, &__array(x, f64::NAN), &__array(qdd, f64::NAN))
            }
            fn guess(&self) -> Option<&'static [f64]> { #guess }
            fn energy_loss(&self, d: &[f64], nu: f64) -> Option<f64> { #energy_loss_impl }
            #continuous_method
            #bilateral_method
            #cycle_energy
            fn velocity_ratio(&self) -> Option<#rt::model::VelocityRatio> { #velocity_ratio }
            fn posture(&self, d: &[f64], out: &mut [f64]) {
                __copy(out, &posture(self, &__array(d, 0.0)));
            }
            #graph_methods
            #one_phase_flow
            #stance_method
        }
    };
    quote! {
        /// This model has an impact map.
        pub const HAS_IMPACT: bool = true;
        /// A strike at or behind the stance contact is ignored (scuffing), not a violation.
        pub const IGNORE_SCUFFING: bool = #ignore_scuffing;
        /// Index in [`CONTACTS`] of the contact that strikes at heel strike.
        pub const STRIKE: usize = #strike;
        /// Index in [`CONTACTS`] of the contact at the origin at every state, if one is.
        pub const ORIGIN_CONTACT: Option<usize> = #origin;
        /// For each contact after the heel strike, the contact before it that it is, moved to
        /// the new stance contact, where the derivation proves it for every state
        /// (`p_j(R(theta)) = p_k(theta) - p_strike(theta)` identically); `None` where it does not.
        pub const RELABEL_PARTNERS: Option<[usize; #nc]> = #partners;
        #reset
        /// The impact posture: coordinates at impact from the descriptors `d`.
        pub fn posture(p: &Params, d: &[f64; #nd]) -> [f64; #n] { #posture }
        /// Xi at the impact posture given by the descriptors `d` (eq. 15).
        pub fn impact_map_posture(p: &Params, d: &[f64; #nd]) -> [[f64; #n]; #n] { #xi_post }
        #eps
        #walker
    }
}

/// The energy-loss functions (eq. 18-20) for a model that declares its velocity ratio, from the
/// symbolic eps or, skipped past the derivation budget, from the run-time impact. Each takes the
/// ratio as `nu`; a ratio of another name is `__nu` in the expressions (no model name starts with
/// `__`), so no parameter or argument shadows it.
fn eps_items(eq: &Equations, imp: &Impact, body: Body) -> TokenStream {
    let Some(vr) = &imp.velocity_ratio else {
        return quote! {};
    };
    let n = eq.coordinates.len();
    let nd = eq.descriptors.len();
    let named = |e: &Expr| -> Expr {
        if vr.ratio == "nu" {
            return e.clone();
        }
        e.subst1(&vr.ratio, &Expr::symbol("__nu"))
            .unwrap_or_else(|x| panic!("renaming the ratio `{}`: {x}", vr.ratio))
    };
    let bind = (vr.ratio != "nu").then(|| quote! { let __nu = nu; });
    let ratio_doc = format!(
        " `{} = {}'/{}'` (the model file's `energy_loss`)",
        vr.ratio, eq.coordinates[vr.rates[1]], eq.coordinates[vr.rates[0]]
    );
    match &imp.energy_loss {
        Some(el) => {
            let one = |e: &Expr| body(&[&named(e)], false, &|v: &[String]| v[0].clone());
            let (e, kb, ka) = (
                one(&el.epsilon),
                one(&el.kinetic_before),
                one(&el.kinetic_after),
            );
            quote! {
                /// `2 K- / theta1'^2 = [1 nu] M [1 nu]^T` [kg m^2] (eq. 18) at the impact posture `d`.
                pub fn kinetic_before(p: &Params, d: &[f64; #nd], nu: f64) -> f64 { #bind #kb }
                /// `2 K+ / theta1'^2 = [1 nu] Xi^T M+ Xi [1 nu]^T` [kg m^2] (eq. 19) at the impact posture `d`.
                pub fn kinetic_after(p: &Params, d: &[f64; #nd], nu: f64) -> f64 { #bind #ka }
                /// Energy-loss coefficient eps = K+/K- (eq. 20) at the impact posture given by the
                /// descriptors `d`, for the pre-impact velocity ratio
                #[doc = #ratio_doc]
                pub fn energy_loss(p: &Params, d: &[f64; #nd], nu: f64) -> f64 { #bind #e }
            }
        }
        // Skipped past the derivation budget: the same quantities from the run-time impact.
        None => {
            let (a, b) = (vr.rates[0] + n, vr.rates[1] + n);
            let idx: Vec<usize> = (0..n).collect();
            quote! {
                /// The pre-impact state at the posture `d` with the declared ratio's velocities
                /// (the first rate 1, the second `nu`).
                fn posture_state(p: &Params, d: &[f64; #nd], nu: f64) -> State {
                    let q = posture(p, d);
                    let mut x = [0.0; 2 * #n];
                    #( x[#idx] = q[#idx]; )*
                    x[#a] = 1.0;
                    x[#b] = nu;
                    x
                }
                /// `v^T M(q) v` for a state `[q; v]`.
                fn twice_kinetic(p: &Params, x: &State) -> f64 {
                    let m = mass_matrix(p, x);
                    let v = &x[#n..];
                    (0..#n).map(|i| (0..#n).map(|j| v[i] * m[i][j] * v[j]).sum::<f64>()).sum()
                }
                /// `2 K- / theta1'^2 = [1 nu] M [1 nu]^T` [kg m^2] (eq. 18) at the impact posture `d`.
                pub fn kinetic_before(p: &Params, d: &[f64; #nd], nu: f64) -> f64 {
                    twice_kinetic(p, &posture_state(p, d, nu))
                }
                /// `2 K+ / theta1'^2 = [1 nu] Xi^T M+ Xi [1 nu]^T` [kg m^2] (eq. 19) at the impact posture
                /// `d`, from the run-time impact (the symbolic form was skipped).
                pub fn kinetic_after(p: &Params, d: &[f64; #nd], nu: f64) -> f64 {
                    twice_kinetic(p, &impact(p, &posture_state(p, d, nu)))
                }
                /// Energy-loss coefficient eps = K+/K- (eq. 20) at the impact posture given by the
                /// descriptors `d`, for the pre-impact velocity ratio
                #[doc = #ratio_doc]
                pub fn energy_loss(p: &Params, d: &[f64; #nd], nu: f64) -> f64 {
                    kinetic_after(p, d, nu) / kinetic_before(p, d, nu)
                }
            }
        }
    }
}
