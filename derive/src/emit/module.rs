//! One generated Rust module per model: parameters, state, stance dynamics, contacts, impact.
//!
//! Every function takes `&Params` and a state `x = [q; q']` and allocates nothing: the
//! accelerations use a closed form when M is diagonal and a fixed-size nalgebra LU otherwise.

use super::rust_expr::{to_rust, Cse};
use crate::derive::Equations;
use crate::expr::{Expr, Matrix};
use crate::model::rust_ident;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::str::FromStr;

/// Parses Rust source produced here into tokens (the sources are ours, so failure is a bug).
fn tokens(src: &str) -> TokenStream {
    TokenStream::from_str(src)
        .unwrap_or_else(|e| panic!("emitter produced invalid Rust ({e}):\n{src}"))
}

struct Ctx<'a> {
    eq: &'a Equations,
}

impl Ctx<'_> {
    /// `let NAME = ...;` for every parameter and state symbol the expressions use.
    fn prelude(&self, exprs: &[&Expr], with_state: bool) -> String {
        let mut used: Vec<String> = exprs.iter().flat_map(|e| e.symbols()).collect();
        used.sort();
        used.dedup();
        // Model names never start with `__` (validation), so these aliases cannot be shadowed
        // by a parameter or coordinate called `p` or `x`.
        let mut s = String::from("let __p = p;\n");
        let descriptors: Vec<(usize, &str)> = self
            .eq
            .descriptors
            .iter()
            .enumerate()
            .filter(|(_, d)| !with_state && used.contains(&d.name))
            .map(|(i, d)| (i, d.name.as_str()))
            .collect();
        if with_state {
            s.push_str("let __x = x;\n");
            let accelerations = self
                .eq
                .coordinates
                .iter()
                .any(|q| used.contains(&crate::derive::acceleration(q)));
            if accelerations {
                // Only `stance_reaction` takes the accelerations, as `qdd`.
                s.push_str("let __a = qdd;\n");
            }
        } else if !descriptors.is_empty() {
            // Functions of the impact posture take the descriptors as `d`.
            s.push_str("let __d = d;\n");
        }
        for (i, name) in descriptors {
            s.push_str(&format!("let {} = __d[{i}];\n", ident(name)));
        }
        for p in &self.eq.parameters {
            if used.contains(&p.name) {
                let id = ident(&p.name);
                if p.derived.is_some() {
                    s.push_str(&format!("let {id} = __p.{id}();\n"));
                } else {
                    s.push_str(&format!("let {id} = __p.{id};\n"));
                }
            }
        }
        if with_state {
            let n = self.eq.coordinates.len();
            for (i, q) in self.eq.coordinates.iter().enumerate() {
                if used.contains(q) {
                    s.push_str(&format!("let {} = __x[{i}];\n", ident(q)));
                }
                let v = format!("{q}_dot");
                if used.contains(&v) {
                    s.push_str(&format!("let {} = __x[{}];\n", ident(&v), i + n));
                }
                let a = crate::derive::acceleration(q);
                if used.contains(&a) {
                    s.push_str(&format!("let {} = __a[{i}];\n", ident(&a)));
                }
            }
        }
        s
    }

    /// A function body evaluating `exprs` into `shape` (a Rust expression template using `{k}`
    /// for the k-th value).
    fn body(
        &self,
        exprs: &[&Expr],
        with_state: bool,
        shape: impl Fn(&[String]) -> String,
    ) -> TokenStream {
        let mut cse = Cse::default();
        let vals: Vec<String> = exprs.iter().map(|e| to_rust(&mut cse, e)).collect();
        let src = format!(
            "{{ {} {} {} }}",
            self.prelude(exprs, with_state),
            cse.statements(),
            shape(&vals)
        );
        tokens(&src)
    }

    fn matrix_body(&self, m: &Matrix, with_state: bool) -> TokenStream {
        super::impact::matrix(&|e, st, shape| self.body(e, st, shape), m, with_state)
    }

    fn vector_body(&self, exprs: &[&Expr], with_state: bool) -> TokenStream {
        self.body(exprs, with_state, |v| format!("[{}]", v.join(", ")))
    }
}

fn ident(name: &str) -> proc_macro2::Ident {
    let s = rust_ident(name).unwrap_or_else(|e| panic!("validated identifier `{name}`: {e}"));
    format_ident!("{}", s)
}

fn f64_lit(x: f64) -> TokenStream {
    if x.is_finite() {
        tokens(&format!("{x:?}_f64"))
    } else {
        quote! { f64::NAN }
    }
}

/// The stance (root) body's angle as `sum_i a_i q_i + c` (`STANCE_ANGLE` = a, `__stance_offset` = c):
/// what the simulator reads falls from. Empty when the angle is not linear in the coordinates
/// with constant coefficients (the simulator then reads the first coordinate).
///
/// A floating root (attached at `at`, its place moved by coordinates of its own: the telescopic
/// walker's free hub) has no stance pivot to fall about, and its angle rate reaching 0 (the
/// frames rocking while both spokes hold) is no fall either: the simulator reads the first
/// coordinate (the hub's x, a fall backward the hub stopping), as for a point mass.
pub(crate) fn stance_linear(eq: &Equations) -> Option<(Vec<f64>, Expr)> {
    let root = eq.bodies.first()?;
    let turns: Vec<String> = root.angle.symbols();
    let floating = root
        .com
        .iter()
        .flat_map(|c| c.symbols())
        .any(|s| eq.coordinates.contains(&s) && !turns.contains(&s));
    if floating {
        return None;
    }
    let (a, rest) = crate::derive::linear_in(&root.angle, &eq.coordinates)?;
    let a: Vec<f64> = a.iter().map(|a| a.eval(&|_| None)).collect::<Option<_>>()?;
    // An angle that no coordinate moves (a point mass's) says nothing about falls.
    a.iter().any(|a| *a != 0.0).then_some((a, rest))
}

/// Whether the generated module has `STANCE_ANGLE` (see [`stance_linear`]).
pub(crate) fn has_stance_angle(eq: &Equations) -> bool {
    stance_linear(eq).is_some()
}

fn stance_angle(eq: &Equations, body: super::impact::Body) -> TokenStream {
    let Some((a, rest)) = stance_linear(eq) else {
        return quote! {};
    };
    let n = a.len();
    let offset = body(&[&rest], false, &|v: &[String]| v[0].clone());
    quote! {
        /// The stance body's angle sum_i a_i q_i + c [rad]: the coefficients a.
        pub const STANCE_ANGLE: [f64; #n] = [#(#a),*];
        /// The stance body's angle's constant part c [rad].
        fn __stance_offset(p: &Params) -> f64 #offset
    }
}

/// The generated module's items for one model; `rt` is the runtime crate's path (`::walker_sim`).
pub fn module(eq: &Equations, rt: &TokenStream) -> TokenStream {
    let ctx = Ctx { eq };
    let n = eq.coordinates.len();
    let n2 = 2 * n;
    let k = eq.damping.names.len();
    let nc = eq.contacts.len();
    let nd = eq.descriptors.len();
    let name = &eq.name;
    let model_hash = eq.source_hash;

    // Parameters.
    let base: Vec<_> = eq
        .parameters
        .iter()
        .filter(|p| p.derived.is_none())
        .collect();
    let fields = base.iter().map(|p| {
        let id = ident(&p.name);
        let doc = format!(
            " {} [{}]. Default {}.",
            p.doc,
            p.unit,
            p.value.unwrap_or(f64::NAN)
        );
        quote! { #[doc = #doc] pub #id: f64 }
    });
    let defaults = base.iter().map(|p| {
        let id = ident(&p.name);
        let v = f64_lit(p.value.unwrap_or(f64::NAN));
        quote! { #id: #v }
    });
    let derived = eq.parameters.iter().filter_map(|p| {
        let e = p.derived.as_ref()?;
        let id = ident(&p.name);
        let doc = format!(" {} [{}] = {}.", p.doc, p.unit, e.to_text());
        let body = ctx.body(&[e], false, |v| v[0].clone());
        Some(quote! { #[doc = #doc] pub fn #id(&self) -> f64 { let p = self; #body } })
    });
    let get_arms = eq.parameters.iter().map(|p| {
        let id = ident(&p.name);
        let s = &p.name;
        if p.derived.is_some() {
            quote! { #s => Some(self.#id()) }
        } else {
            quote! { #s => Some(self.#id) }
        }
    });
    let set_arms = base.iter().map(|p| {
        let id = ident(&p.name);
        let s = &p.name;
        quote! { #s => { self.#id = value; Ok(()) } }
    });
    // A parameter taken to its limit, and those derived from it, exist no more at run time:
    // setting one says so.
    let limit_arm = eq.limit.as_ref().map(|l| {
        let names = std::iter::once(&l.parameter).chain(&l.eliminated);
        let limit = &l.parameter;
        quote! {
            #(#names)|* => Err(#rt::model::SetError::InLimit { name: name.to_string(), limit: #limit.to_string() }),
        }
    });
    // The quantities that keep a sign, checked after every `set` (`model::physical`); those in
    // a parameter taken to its limit have no value at run time.
    let gone: Vec<&str> = eq.limit.as_ref().map_or_else(Vec::new, |l| {
        std::iter::once(l.parameter.as_str())
            .chain(l.eliminated.iter().map(String::as_str))
            .collect()
    });
    let physical: Vec<&crate::derive::PhysicalEq> = eq
        .physical
        .iter()
        .filter(|q| !q.value.symbols().iter().any(|s| gone.contains(&s.as_str())))
        .collect();
    let n_physical = physical.len();
    let physical_infos = physical.iter().map(|q| {
        let (owner, what, unit, zero_ok) = (&q.owner, q.rule.what, q.rule.unit, q.rule.zero_ok);
        quote! { #rt::model::Physical { owner: #owner, what: #what, unit: #unit, zero_ok: #zero_ok } }
    });
    let physical_exprs: Vec<&Expr> = physical.iter().map(|q| &q.value).collect();
    let physical_values = ctx.vector_body(&physical_exprs, false);
    let derived_names: Vec<&str> = eq
        .parameters
        .iter()
        .filter(|p| p.derived.is_some())
        .map(|p| p.name.as_str())
        .collect();
    let infos = eq.parameters.iter().map(|p| {
        let (nm, unit, doc) = (&p.name, &p.unit, &p.doc);
        let v = f64_lit(p.value.unwrap_or(f64::NAN));
        let der = p.derived.as_ref().map(|e| e.to_text()).unwrap_or_default();
        let range = match &p.range {
            Some(r) => {
                let end = |x: f64| match x {
                    f64::INFINITY => quote! { f64::INFINITY },
                    f64::NEG_INFINITY => quote! { f64::NEG_INFINITY },
                    _ => f64_lit(x),
                };
                let (lo, hi) = (end(r.min.value), end(r.max.value));
                let (li, hi_in, text) = (r.min.inclusive, r.max.inclusive, &r.source);
                quote! { Some(#rt::model::ParamRange { min: #lo, min_inclusive: #li, max: #hi, max_inclusive: #hi_in, text: #text }) }
            }
            None => quote! { None },
        };
        quote! { #rt::model::ParamInfo { name: #nm, unit: #unit, doc: #doc, default: #v, derived: #der, range: #range } }
    });
    let np = eq.parameters.len();

    let coord_names = &eq.coordinates;
    let state_names: Vec<String> = eq.state_names();
    let contact_names: Vec<&str> = eq.contacts.iter().map(|c| c.name.as_str()).collect();
    let descriptor_names: Vec<&str> = eq.descriptors.iter().map(|d| d.name.as_str()).collect();
    let descriptor_units: Vec<&str> = eq.descriptors.iter().map(|d| d.unit.as_str()).collect();
    let coordinate_units: Vec<&str> = eq.coordinate_units.iter().map(String::as_str).collect();

    let mass = ctx.matrix_body(&eq.mass_matrix, true);
    let coriolis = ctx.vector_body(&eq.coriolis.data.iter().collect::<Vec<_>>(), true);
    let gravity = ctx.vector_body(&eq.gravity.data.iter().collect::<Vec<_>>(), true);
    let input = ctx.matrix_body(&eq.damping.input, true);
    let torque = ctx.vector_body(&eq.damping.torque.data.iter().collect::<Vec<_>>(), true);
    // forcing = S u - c - g
    let mut forcing_exprs = Vec::new();
    for i in 0..n {
        let mut f = eq.coriolis.get(i, 0).add(eq.gravity.get(i, 0)).neg();
        for d in 0..k {
            f = f.add(&eq.damping.input.get(i, d).mul(eq.damping.torque.get(d, 0)));
        }
        forcing_exprs.push(f);
    }
    let forcing = ctx.vector_body(&forcing_exprs.iter().collect::<Vec<_>>(), true);
    // M and S u - c - g in one body, and again with the contact heights: one evaluation shares
    // every sine and cosine among the three (the flow's and the guards' work per sample).
    let mass_exprs: Vec<&Expr> = eq.mass_matrix.data.iter().collect();
    let height_exprs: Vec<&Expr> = eq.contacts.iter().map(|c| &c.z).collect();
    // dz/dt = sum_j dz/dq_j q_j' (the guards' rates, for the event locator's interpolation).
    let height_rates: Vec<Expr> = eq
        .contacts
        .iter()
        .map(|c| {
            let terms: Vec<Expr> = eq
                .coordinates
                .iter()
                .map(|q| c.z.diff(q).mul(&Expr::symbol(&format!("{q}_dot"))))
                .collect();
            Expr::sum(terms.iter())
        })
        .collect();
    let dynamics_exprs: Vec<&Expr> = mass_exprs.iter().copied().chain(&forcing_exprs).collect();
    let rows = |v: &[String]| -> String {
        let r: Vec<String> = v.chunks(n).map(|c| format!("[{}]", c.join(", "))).collect();
        format!("[{}]", r.join(", "))
    };
    let dynamics = ctx.body(&dynamics_exprs, true, |v| {
        format!("({}, [{}])", rows(&v[..n * n]), v[n * n..].join(", "))
    });
    let with_heights: Vec<&Expr> = dynamics_exprs
        .iter()
        .copied()
        .chain(height_exprs.iter().copied())
        .chain(&height_rates)
        .collect();
    let dynamics_heights = ctx.body(&with_heights, true, |v| {
        let (mf, hz) = v.split_at(n * n + n);
        format!(
            "({}, [{}], [{}], [{}])",
            rows(&mf[..n * n]),
            mf[n * n..].join(", "),
            hz[..nc].join(", "),
            hz[nc..].join(", ")
        )
    });
    let heights = ctx.vector_body(&height_exprs, true);
    // One contact's height alone (the event refinement's guard): only its own sines.
    let height_arms = height_exprs.iter().enumerate().map(|(c, e)| {
        let body = ctx.body(&[*e], true, |v| v[0].clone());
        quote! { #c => #body, }
    });
    let height_of = quote! { { match c { #(#height_arms)* _ => f64::NAN } } };
    let solve = if eq.mass_matrix_is_diagonal() {
        // Times the reciprocal rather than divided by M's entry: M's entries are ready long
        // before f (which waits on the sines), so the division runs beside them and only a
        // multiplication is left on the flow's critical path.
        let idx = (0..n).map(|i| quote! { f[#i] * (1.0 / m[#i][#i]) });
        quote! { [#(#idx),*] }
    } else {
        quote! {
            let mm = #rt::nalgebra::SMatrix::<f64, #n, #n>::from_fn(|i, j| m[i][j]);
            let fv = #rt::nalgebra::SVector::<f64, #n>::from_fn(|i, _| f[i]);
            match mm.lu().solve(&fv) {
                Some(a) => core::array::from_fn(|i| a[i]),
                None => [f64::NAN; #n],
            }
        }
    };
    let energy = ctx.vector_body(&[&eq.kinetic, &eq.potential], true);
    let kinetic = ctx.body(&[&eq.kinetic], true, |v| v[0].clone());
    let energy_rate = ctx.body(&[&eq.energy_rate], true, |v| v[0].clone());
    // `[[x, z], ...]`, one pair per contact.
    let pairs = |v: &[String]| {
        let rows: Vec<String> = v
            .chunks(2)
            .map(|c| format!("[{}, {}]", c[0], c[1]))
            .collect();
        format!("[{}]", rows.join(", "))
    };
    let contact_exprs: Vec<&Expr> = eq.contacts.iter().flat_map(|c| [&c.x, &c.z]).collect();
    let contacts = ctx.body(&contact_exprs, true, pairs);
    // One contact's distance along the slope alone (the heel strike's step length and scuff
    // test): its own sines.
    let x_arms = eq.contacts.iter().enumerate().map(|(k, c)| {
        let body = ctx.body(&[&c.x], true, |v| v[0].clone());
        quote! { #k => #body, }
    });
    let x_of = quote! { { match c { #(#x_arms)* _ => f64::NAN } } };
    // Per contact: J = d(x, z)/dq (2 x n) and J' q'.
    let jacobians: Vec<[Vec<Expr>; 2]> = eq
        .contacts
        .iter()
        .map(|c| c.jacobian(&eq.coordinates))
        .collect();
    let jacobian_exprs: Vec<&Expr> = jacobians.iter().flat_map(|j| j.iter().flatten()).collect();
    let contact_jacobians = ctx.body(&jacobian_exprs, true, |v| {
        let per_contact: Vec<String> = v
            .chunks(2 * n.max(1))
            .map(|c| {
                let (x, z) = c.split_at(n);
                format!("[[{}], [{}]]", x.join(", "), z.join(", "))
            })
            .collect();
        format!("[{}]", per_contact.join(", "))
    });
    let biases: Vec<[Expr; 2]> = eq
        .contacts
        .iter()
        .map(|c| c.bias(&eq.coordinates))
        .collect();
    let bias_exprs: Vec<&Expr> = biases.iter().flatten().collect();
    let contact_bias = ctx.body(&bias_exprs, true, pairs);
    let descriptor_exprs: Vec<&Expr> = eq.descriptors.iter().map(|d| &d.expr).collect();
    let descriptors = ctx.vector_body(&descriptor_exprs, true);
    let reaction = ctx.vector_body(&[&eq.stance_reaction[0], &eq.stance_reaction[1]], true);
    let body =
        |exprs: &[&Expr], st: bool, shape: &dyn Fn(&[String]) -> String| ctx.body(exprs, st, shape);
    let (graph, graph_methods) = super::phases::items(eq, &body, rt);
    let (springs, spring_methods) = super::springs::items(eq, &body);
    let stance_angle = stance_angle(eq, &body);
    let methods = quote! { #graph_methods #spring_methods };
    let impact = super::impact::items(eq, &body, rt, methods);

    let doc_state = format!(
        " Stance state `[{}]`: coordinates [rad or m], then velocities [per s].",
        state_names.join(", ")
    );
    let doc_name = format!(" Model `{name}`.");
    quote! {
        #[doc = #doc_name]
        pub const NAME: &str = #name;
        /// Number of generalized coordinates.
        pub const DOF: usize = #n;
        /// Content hash of the model file this module was generated from.
        pub const MODEL_HASH: u64 = #model_hash;
        #[doc = #doc_state]
        pub type State = [f64; #n2];
        /// Coordinate names, in state order.
        pub const COORDINATES: [&str; #n] = [#(#coord_names),*];
        /// The coordinates' units, as the model file writes them (`rad`, `m`).
        pub const COORDINATE_UNITS: [&str; #n] = [#(#coordinate_units),*];
        /// State names: coordinates, then velocities `NAME_dot`.
        pub const STATE_NAMES: [&str; #n2] = [#(#state_names),*];
        /// Ground contact points, in model order.
        pub const CONTACTS: [&str; #nc] = [#(#contact_names),*];
        /// Gait descriptors evaluated at impact.
        pub const DESCRIPTORS: [&str; #nd] = [#(#descriptor_names),*];
        /// The descriptors' units, as the model file writes them.
        pub const DESCRIPTOR_UNITS: [&str; #nd] = [#(#descriptor_units),*];
        /// Every parameter with unit, doc and default (derived ones with their expression).
        pub const PARAMETERS: [#rt::model::ParamInfo; #np] = [#(#infos),*];
        /// Derived parameters (not settable).
        pub const DERIVED: &[&str] = &[#(#derived_names),*];
        /// The quantities that keep a sign (masses, inertias, damper coefficients,
        /// stiffnesses), checked by `Params::set` and `Params::set_all` once the values are set.
        pub const PHYSICAL: [#rt::model::Physical; #n_physical] = [#(#physical_infos),*];
        /// The values of `PHYSICAL`'s quantities at `p`, each in its unit.
        #[allow(unused_variables)]
        pub fn physical(p: &Params) -> [f64; #n_physical] #physical_values

        /// Base parameters of the model, each in its unit; `Default` gives the model file's values.
        /// A model with an impact map is a walker: `&Params` is a `&dyn Walker` of the runtime.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params { #(#fields),* }
        /// The model file's parameter values.
        pub const DEFAULT: Params = Params { #(#defaults),* };
        impl Default for Params { fn default() -> Self { DEFAULT } }
        impl Params {
            #(#derived)*
            /// A parameter by name (base or derived).
            pub fn get(&self, name: &str) -> Option<f64> { match name { #(#get_arms,)* _ => None } }
            /// Sets a base parameter by name; a value that makes a quantity of `PHYSICAL` break its
            /// rule (a negative mass) is refused, and the parameters stay as they were.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), #rt::model::SetError> {
                self.set_all(&[(name, value)])
            }
            /// Sets several base parameters by name, each checked against its range as it is
            /// set and `PHYSICAL`'s rules once all are in, so that their order does not matter
            /// (a rest length `l - r` with both changed). On any error the parameters stay as
            /// they were.
            pub fn set_all(&mut self, settings: &[(&str, f64)]) -> Result<(), #rt::model::SetError> {
                let before = *self;
                for &(name, value) in settings {
                    if let Err(e) = self.__assign(name, value) {
                        *self = before;
                        return Err(e);
                    }
                }
                let (was, now) = (physical(&before), physical(self));
                if let Some(e) = #rt::model::unphysical(&PHYSICAL, &was, &now, settings, &PARAMETERS) {
                    *self = before;
                    return Err(e);
                }
                Ok(())
            }
            /// One base parameter set by name after its range check, without `PHYSICAL`'s.
            fn __assign(&mut self, name: &str, value: f64) -> Result<(), #rt::model::SetError> {
                let info = PARAMETERS.iter().find(|i| i.name == name && i.derived.is_empty());
                if let Some(info) = info {
                    info.check(value)?;
                }
                match name {
                    #(#set_arms)*
                    #limit_arm
                    _ if DERIVED.contains(&name) => Err(#rt::model::SetError::Derived(name.to_string())),
                    _ => Err(#rt::model::SetError::Unknown(name.to_string())),
                }
            }
        }

        /// sin x (x in rad): the runtime's inlined series (`model::trig`), cheaper than libm's
        /// call in the generated equations.
        #[allow(dead_code)]
        #[inline(always)]
        fn __sin(x: f64) -> f64 { #rt::model::trig::sin(x) }
        /// cos x (x in rad), as `__sin`.
        #[allow(dead_code)]
        #[inline(always)]
        fn __cos(x: f64) -> f64 { #rt::model::trig::cos(x) }

        /// Mass matrix M(q) (eq. 3).
        pub fn mass_matrix(p: &Params, x: &State) -> [[f64; #n]; #n] #mass
        /// Coriolis and centrifugal terms c(q, q').
        pub fn coriolis(p: &Params, x: &State) -> [f64; #n] #coriolis
        /// Gravity vector g(q) (eq. 3).
        pub fn gravity(p: &Params, x: &State) -> [f64; #n] #gravity
        /// Input matrix S (eq. 4).
        pub fn input(p: &Params, x: &State) -> [[f64; #k]; #n] #input
        /// Damper torques u_H [N m] (eq. 4).
        pub fn damper_torque(p: &Params, x: &State) -> [f64; #k] #torque
        /// Generalized forces S u - c - g.
        pub fn forcing(p: &Params, x: &State) -> [f64; #n] #forcing
        // `#[inline]` on the flow's functions: walker-generated compiles incrementally in release
        // (many codegen units), where a function without it stays a call even from the Walker
        // impl next to it; the flow as a call made a crossed_frames step 5 % slower
        // (docs/simulation-speed.md).
        /// M(q) and S u - c - g evaluated together.
        #[inline]
        fn __dynamics(p: &Params, x: &State) -> ([[f64; #n]; #n], [f64; #n]) #dynamics
        /// M(q), S u - c - g, the contact heights z [m] and their rates dz/dt [m/s] evaluated together.
        #[allow(clippy::type_complexity)]
        #[inline]
        fn __dynamics_heights(p: &Params, x: &State) -> ([[f64; #n]; #n], [f64; #n], [f64; #nc], [f64; #nc]) #dynamics_heights
        /// q'' from M q'' = f; NaN if M is singular.
        #[inline]
        fn __solve(m: &[[f64; #n]; #n], f: &[f64; #n]) -> [f64; #n] { #solve }
        /// Accelerations q'' = M^-1 (S u - c - g); NaN if M is singular.
        #[inline]
        pub fn accelerations(p: &Params, x: &State) -> [f64; #n] {
            let (m, f) = __dynamics(p, x);
            __solve(&m, &f)
        }
        /// The stance flow: d/dt [q; q'] = [q'; q''].
        #[inline]
        pub fn flow(p: &Params, x: &State, dx: &mut State) {
            let a = accelerations(p, x);
            for i in 0..#n { dx[i] = x[i + #n]; dx[i + #n] = a[i]; }
        }
        /// The stance flow, the contact heights z [m] and their rates dz/dt [m/s] in one
        /// evaluation sharing their sines and cosines (what the simulator calls at each step's end).
        #[inline]
        pub fn flow_heights(p: &Params, x: &State, dx: &mut State, z: &mut [f64; #nc], zdot: &mut [f64; #nc]) {
            let (m, f, h, hd) = __dynamics_heights(p, x);
            let a = __solve(&m, &f);
            for i in 0..#n { dx[i] = x[i + #n]; dx[i + #n] = a[i]; }
            *z = h;
            *zdot = hd;
        }
        /// Heights z of the contact points above the slope [m] (the `z` of `contact_positions`).
        pub fn contact_heights(p: &Params, x: &State) -> [f64; #nc] #heights
        /// Height z of contact `c` above the slope [m] alone (NaN for no such contact).
        pub fn contact_height(p: &Params, x: &State, c: usize) -> f64 #height_of
        /// Kinetic and potential energy [J] (eq. 1-2).
        pub fn energy(p: &Params, x: &State) -> [f64; 2] #energy
        /// Kinetic energy [J] alone (the first of `energy`; the heel strike's energy check).
        pub fn kinetic_energy(p: &Params, x: &State) -> f64 #kinetic
        /// dE/dt = q'^T S u [W].
        pub fn energy_rate(p: &Params, x: &State) -> f64 #energy_rate
        /// Contact points (x along the slope, z above it) [m], stance contact at the origin.
        pub fn contact_positions(p: &Params, x: &State) -> [[f64; 2]; #nc] #contacts
        /// Distance along the slope of contact `c` from the stance contact [m] alone (the `x`
        /// of `contact_positions`; NaN for no such contact).
        pub fn contact_x(p: &Params, x: &State, c: usize) -> f64 #x_of
        /// Each contact's Jacobian J = d(x, z)/dq, rows x and z over the coordinates (its
        /// velocity is J q' [m/s]): what a constraint holding the contact on the ground
        /// differentiates to.
        #[allow(clippy::type_complexity)]
        pub fn contact_jacobians(p: &Params, x: &State) -> [[[f64; #n]; 2]; #nc] #contact_jacobians
        /// Each contact's J' q' [m/s^2] (x, z): its acceleration when q'' = 0, so that its
        /// acceleration is J q'' + J' q'.
        pub fn contact_bias(p: &Params, x: &State) -> [[f64; 2]; #nc] #contact_bias
        /// Gait descriptors at the state.
        pub fn descriptors(p: &Params, x: &State) -> [f64; #nd] #descriptors
        /// The ground's force on the stance contact (along the slope, normal to it) [N] at the
        /// state and its accelerations `qdd` (from `accelerations`); z > 0 pushes.
        pub fn stance_reaction(p: &Params, x: &State, qdd: &[f64; #n]) -> [f64; 2] #reaction
        #stance_angle
        #graph
        #springs
        #impact
    }
}
