//! Generated items of a phase graph: the phase, joint and transition tables, each locked phase's
//! flow in its minimal coordinates (module `phase_NAME`), each transition's plastic reset (module
//! `transition_NAME`), and the `Walker` methods that dispatch on them. A one-phase model gets
//! none of it (the runtime's defaults are its one phase), so its generated code is unchanged.

use crate::derive::{time_derivative, Equations};
use crate::expr::Expr;
use crate::model::Stop;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::impact::{matrix, reset_items, Body};

/// The phase graph's items and the `Walker` methods (inside its impl) that use them.
pub(crate) fn items(eq: &Equations, body: Body, rt: &TokenStream) -> (TokenStream, TokenStream) {
    if !eq.has_phase_graph() {
        return (quote! {}, quote! {});
    }
    let n = eq.coordinates.len();
    let nc = eq.contacts.len();
    let np = eq.phases.len();
    let nj = eq.joints.len();
    let nt = eq.transitions.len();
    let phase_names: Vec<&str> = eq.phases.iter().map(|p| p.name.as_str()).collect();
    let strike_phase = eq.strike_phase();
    let section_phase = eq.section_phase;
    let joints = eq.joints.iter().map(|j| {
        let (name, min) = (&j.name, j.stop == Stop::Min);
        quote! { #rt::model::JointInfo { name: #name, stop_min: #min } }
    });
    let transitions = eq.transitions.iter().map(|t| {
        let (name, from, to) = (&t.name, t.from, t.to);
        let function = t.guard.function(&eq.joints);
        let (rising, plastic) = (function.as_ref().is_some_and(|f| f.1), t.reset.is_some());
        let force = function.is_none();
        let stop = matches!(t.guard, crate::derive::GuardEq::Joint(_));
        quote! { #rt::model::TransitionInfo { name: #name, from: #from, to: #to, rising: #rising, plastic: #plastic, force_guard: #force, joint_stop: #stop } }
    });
    let rate = |e: &Expr| time_derivative(e, &eq.coordinates);
    // Values and their rates along the flow, as a pair of arrays.
    let with_rates = |values: Vec<&Expr>| {
        let k = values.len();
        let rates: Vec<Expr> = values.iter().map(|e| rate(e)).collect();
        let all: Vec<&Expr> = values.into_iter().chain(&rates).collect();
        body(&all, true, &|v: &[String]| {
            format!("([{}], [{}])", v[..k].join(", "), v[k..].join(", "))
        })
    };
    // A guard function g(q) and its rate along the flow, as `[g, g']`.
    let guard_body = |g: &Expr| {
        let g_rate = rate(g);
        body(&[g, &g_rate], true, &|v: &[String]| {
            format!("[{}, {}]", v[0], v[1])
        })
    };
    let heights_body = with_rates(eq.contacts.iter().map(|c| &c.z).collect());

    let mut modules = Vec::new();
    let mut flow_arms = Vec::new();
    let mut flow_heights_arms = Vec::new();
    let mut project_arms = Vec::new();
    let mut energy_arms = Vec::new();
    let mut spoke_arms = Vec::new();
    let mut offset_arms = Vec::new();
    let mut pin_arms = Vec::new();
    for (i, ph) in eq.phases.iter().enumerate() {
        if ph.has_model_flow(eq) {
            continue;
        }
        // Every phase module has its energy, flow and flow with heights.
        let module = format_ident!("phase_{}", ph.name);
        energy_arms.push(quote! { #i => #module::energy(self, x), });
        flow_arms.push(quote! { #i => #module::flow(self, x, d), });
        flow_heights_arms.push(quote! { #i => #module::flow_heights(self, x, d, h, hd), });
        if !ph.constraints.is_empty() {
            modules.push(constrained_module(eq, ph, body, rt));
            spoke_arms.push(quote! {
                #i => {
                    let f = #module::spoke_forces(self, &__array(x, f64::NAN));
                    for (k, &s) in #module::SPOKES.iter().enumerate() {
                        if let Some(o) = out.get_mut(s) { *o = f[k]; }
                    }
                }
            });
            offset_arms.push(quote! {
                #i => {
                    let c = #module::spoke_offsets(self, &__array(x, f64::NAN));
                    for (k, &s) in #module::SPOKES.iter().enumerate() {
                        if let Some(o) = out.get_mut(s) { *o = c[k]; }
                    }
                }
            });
            if !ph.pinned().is_empty() {
                project_arms.push(quote! {
                    #i => #rt::model::constrained::onto_manifold(x, |y| {
                        let (_, _, j, _, _, c) = #module::__dynamics(self, &__array(y, f64::NAN));
                        (j, c)
                    }),
                });
                pin_arms.push(quote! {
                    #i => {
                        let f = #module::pin_forces(self, &__array(x, f64::NAN));
                        for (k, &c) in #module::PINS.iter().enumerate() {
                            if let Some(o) = out.get_mut(c) { *o = f[k]; }
                        }
                    }
                });
            }
            continue;
        }
        let m = ph.free.len();
        let free = &ph.free;
        let forcing = phase_forcing(eq, ph);
        let mut exprs: Vec<&Expr> = ph.mass_matrix.data.iter().collect();
        exprs.extend(forcing.iter());
        let dynamics = body(&exprs, true, &|v: &[String]| {
            let rows: Vec<String> = v[..m * m]
                .chunks(m)
                .map(|c| format!("[{}]", c.join(", ")))
                .collect();
            format!("([{}], [{}])", rows.join(", "), v[m * m..].join(", "))
        });
        // The phase's manifold: each eliminated coordinate from the free ones, and its rate.
        let mut proj: Vec<Expr> = Vec::new();
        for (i, q) in eq.coordinates.iter().enumerate() {
            proj.push(match ph.slaved.iter().find(|(e, _)| *e == i) {
                Some((_, qe)) => qe.clone(),
                None => Expr::symbol(q),
            });
        }
        for i in 0..n {
            let r = rate(&proj[i]);
            proj.push(r);
        }
        let proj_refs: Vec<&Expr> = proj.iter().collect();
        let project = body(&proj_refs, true, &|v: &[String]| {
            format!("[{}]", v.join(", "))
        });
        let energy = body(&[&eq.kinetic, &ph.potential], true, &|v: &[String]| {
            format!("[{}, {}]", v[0], v[1])
        });
        let points: Vec<&Expr> = ph.contact_points.iter().flatten().collect();
        let contact_positions = body(&points, true, &|v: &[String]| {
            let pairs: Vec<String> = v.chunks(2).map(|c| format!("[{}]", c.join(", "))).collect();
            format!("[{}]", pairs.join(", "))
        });
        let mass = matrix(body, &ph.mass_matrix, true);
        let basis = matrix(body, &ph.basis, false);
        let flows = flow_items(n, nc);
        let doc = format!(
            " Phase `{}`: {} Locked: {}. Springs: {}. Its flow in its own coordinates v = q[{:?}], q' = Z v'.",
            ph.name,
            ph.doc,
            if ph.locked.is_empty() { "none".into() } else { ph.locked.join(", ") },
            if ph.springs.is_empty() { "none".into() } else { ph.springs.join(", ") },
            ph.free
        );
        modules.push(quote! {
            #[doc = #doc]
            pub mod #module {
                use super::*;
                /// Indices in the state of the phase's own coordinates v.
                pub const FREE: [usize; #m] = [#(#free),*];
                /// Kinetic and potential energy [J] (the potential of the phase's springs).
                pub fn energy(p: &Params, x: &State) -> [f64; 2] #energy
                /// The phase's mass matrix M_v = Z^T M Z.
                pub fn mass_matrix(p: &Params, x: &State) -> [[f64; #m]; #m] #mass
                /// Z: q' = Z v' (constant).
                pub fn basis(p: &Params) -> [[f64; #m]; #n] #basis
                /// M_v and Z^T (S u - c - g) evaluated together.
                fn __dynamics(p: &Params, x: &State) -> ([[f64; #m]; #m], [f64; #m]) #dynamics
                /// q'' = Z M_v^-1 Z^T (S u - c - g); NaN if M_v is singular.
                pub fn accelerations(p: &Params, x: &State) -> [f64; #n] {
                    let (m, f) = __dynamics(p, x);
                    let mm = #rt::nalgebra::SMatrix::<f64, #m, #m>::from_fn(|i, j| m[i][j]);
                    let fv = #rt::nalgebra::SVector::<f64, #m>::from_fn(|i, _| f[i]);
                    let z = basis(p);
                    match mm.lu().solve(&fv) {
                        Some(v) => core::array::from_fn(|i| (0..#m).map(|j| z[i][j] * v[j]).sum()),
                        None => [f64::NAN; #n],
                    }
                }
                /// `x` on the phase's manifold: the eliminated coordinates and their rates set from
                /// the free ones.
                pub fn project(p: &Params, x: &State) -> State #project
                /// Every contact's point (x, z) [m] from the phase's own coordinates alone (the
                /// eliminated ones substituted).
                pub fn contact_positions(p: &Params, x: &State) -> [[f64; 2]; #nc] #contact_positions
                #flows
            }
        });
        project_arms
            .push(quote! { #i => __copy(x, &#module::project(self, &__array(x, f64::NAN))), });
    }
    let mut reset_arms = Vec::new();
    let mut numeric_arms = Vec::new();
    let mut impulse_arms = Vec::new();
    let mut guard_arms = Vec::new();
    for (k, t) in eq.transitions.iter().enumerate() {
        let module = format_ident!("transition_{}", t.name);
        let (guard, what) = match (&t.guard, t.guard.function(&eq.joints)) {
            (crate::derive::GuardEq::Unpin(c), _) => {
                // The ground's normal force on the pinned contact, from the phase's solve; its
                // rate needs the jerk, so the simulator takes it by a central difference.
                let from = &eq.phases[t.from];
                let k = from
                    .pinned()
                    .iter()
                    .position(|p| p == c)
                    .expect("validated: pinned in `from`");
                let phase = format_ident!("phase_{}", from.name);
                (
                    quote! {{ [#phase::pin_forces(p, x)[#k][1], f64::NAN] }},
                    format!(
                        "contact `{}` lifts off (its normal force falls through 0)",
                        eq.contacts[*c].name
                    ),
                )
            }
            (_, Some((g, rising))) => (guard_body(&g), guard_text(eq, &t.guard, &g, rising)),
            (_, None) => unreachable!("only a lift-off of a pinned contact has no guard function"),
        };
        let (doc, reset) = match &t.reset {
            Some(r) => (
                format!(
                    " Transition `{}` ({} -> {}) when {what}: the plastic impact adding the locks of `{}`, the stance contact pinned.",
                    t.name, eq.phases[t.from].name, eq.phases[t.to].name, eq.phases[t.to].name
                ),
                reset_items(eq, r, body, rt),
            ),
            None => (
                format!(
                    " Transition `{}` ({} -> {}) when {what}: constraints released, the state goes on continuously.",
                    t.name, eq.phases[t.from].name, eq.phases[t.to].name
                ),
                quote! {},
            ),
        };
        modules.push(quote! {
            #[doc = #doc]
            pub mod #module {
                use super::*;
                /// The guard function and its rate along the flow.
                pub fn guard(p: &Params, x: &State) -> [f64; 2] #guard
                #reset
            }
        });
        guard_arms.push(quote! { #k => #module::guard(self, &__array(x, f64::NAN)), });
        if t.reset.is_some() {
            reset_arms.push(quote! { #k => #module::impact(self, &__array(x, f64::NAN)), });
            numeric_arms
                .push(quote! { #k => #module::impact_numeric(self, &__array(x, f64::NAN)), });
            impulse_arms
                .push(quote! { #k => #module::ground_impulse(self, &__array(x, f64::NAN)), });
        } else {
            reset_arms.push(quote! { #k => __array(x, f64::NAN), });
            numeric_arms.push(quote! { #k => Some(__array(x, f64::NAN)), });
            impulse_arms.push(quote! { #k => [0.0, 0.0], });
        }
    }
    let mut fall_arms = Vec::new();
    let falls = eq.falls.iter().enumerate().map(|(k, f)| {
        let guard = guard_body(&f.expr);
        let module = format_ident!("fall_{}", f.name);
        let doc = format!(
            " Fall `{}` when `{}` crosses 0 {}: {}",
            f.name,
            f.expr.to_text(),
            if f.rising { "rising" } else { "falling" },
            f.doc
        );
        fall_arms.push(quote! { #k => #module::guard(self, &__array(x, f64::NAN)), });
        quote! {
            #[doc = #doc]
            pub mod #module {
                use super::*;
                /// The guard function and its rate along the flow.
                pub fn guard(p: &Params, x: &State) -> [f64; 2] #guard
            }
        }
    });
    let falls: Vec<TokenStream> = falls.collect();
    let nf = eq.falls.len();
    let fall_infos = eq.falls.iter().map(|f| {
        let (name, doc, phases, rising) = (&f.name, &f.doc, &f.phases, f.rising);
        quote! { #rt::model::FallInfo { name: #name, doc: #doc, phases: &[#(#phases),*], rising: #rising } }
    });
    let pinned = eq.phases.iter().map(|ph| {
        let pins = ph.pinned();
        let w = (0..nc).map(|c| pins.contains(&c));
        quote! { [#(#w),*] }
    });
    let pins_contacts = eq.phases.iter().any(|ph| !ph.pinned().is_empty());
    let strike_phases = &eq.strike_phases;
    let ns = strike_phases.len();
    let watched = eq.phases.iter().map(|ph| {
        let w = (0..nc).map(|c| ph.contacts.contains(&c));
        quote! { [#(#w),*] }
    });
    let items = quote! {
        /// The phases of a step; the first starts just after the heel strike.
        pub const PHASES: [&str; #np] = [#(#phase_names),*];
        /// Index in [`PHASES`] of the phase the heel strike ends.
        pub const STRIKE_PHASE: usize = #strike_phase;
        /// Index in [`PHASES`] of the phase whose start is the Poincare section.
        pub const SECTION_PHASE: usize = #section_phase;
        /// Joints whose stops guard transitions.
        pub const JOINTS: [#rt::model::JointInfo; #nj] = [#(#joints),*];
        /// Transitions inside the step.
        pub const TRANSITIONS: [#rt::model::TransitionInfo; #nt] = [#(#transitions),*];
        /// Guards that end the step as named falls.
        pub const FALLS: [#rt::model::FallInfo; #nf] = [#(#fall_infos),*];
        /// Per phase, per contact: whether the phase watches it.
        pub const WATCHED: [[bool; #nc]; #np] = [#(#watched),*];
        /// Per phase, per contact: whether the phase pins it at the origin.
        pub const PINNED: [[bool; #nc]; #np] = [#(#pinned),*];
        /// Indices in [`PHASES`] of every phase the heel strike ends ([`STRIKE_PHASE`] first).
        pub const STRIKE_PHASES: [usize; #ns] = [#(#strike_phases),*];
        /// The contact heights z [m] and their rates dz/dt [m/s].
        fn __heights_rates(p: &Params, x: &State) -> ([f64; #nc], [f64; #nc]) #heights_body
        #(#modules)*
        #(#falls)*
    };
    // Without transitions the runtime's defaults stand (a match with no arms but `_` would leave
    // the code after it unreachable).
    let transition_methods = if eq.transitions.is_empty() {
        quote! {}
    } else {
        quote! {
        fn transition_reset(&self, k: usize, x: &[f64], out: &mut [f64]) -> bool {
            let post: State = match k {
                #(#reset_arms)*
                _ => return false,
            };
            __copy(out, &post);
            post.iter().all(|v| v.is_finite())
        }
        fn transition_reset_numeric(&self, k: usize, x: &[f64], out: &mut [f64]) -> bool {
            let post: Option<State> = match k {
                #(#numeric_arms)*
                _ => None,
            };
            match post {
                Some(post) => { __copy(out, &post); true }
                None => false,
            }
        }
        fn transition_guard(&self, k: usize, x: &[f64]) -> [f64; 2] {
            match k {
                #(#guard_arms)*
                _ => [f64::NAN; 2],
            }
        }
        fn transition_impulse(&self, k: usize, x: &[f64]) -> [f64; 2] {
            match k {
                #(#impulse_arms)*
                _ => [f64::NAN; 2],
            }
        }
        }
    };
    let methods = quote! {
        fn phase_names(&self) -> &'static [&'static str] { &PHASES }
        fn strike_phase(&self) -> usize { STRIKE_PHASE }
        fn strikes_in(&self, phase: usize) -> bool { STRIKE_PHASES.contains(&phase) }
        fn pins_contacts(&self) -> bool { #pins_contacts }
        fn pinned(&self, phase: usize, contact: usize) -> bool {
            PINNED.get(phase).and_then(|w| w.get(contact)).copied().unwrap_or(false)
        }
        fn section_phase(&self) -> usize { SECTION_PHASE }
        fn joints(&self) -> &'static [#rt::model::JointInfo] { &JOINTS }
        fn transitions(&self) -> &'static [#rt::model::TransitionInfo] { &TRANSITIONS }
        fn falls(&self) -> &'static [#rt::model::FallInfo] { &FALLS }
        fn fall_guard(&self, k: usize, x: &[f64]) -> [f64; 2] {
            match k {
                #(#fall_arms)*
                _ => [f64::NAN; 2],
            }
        }
        fn watches(&self, phase: usize, contact: usize) -> bool {
            WATCHED.get(phase).and_then(|w| w.get(contact)).copied().unwrap_or(true)
        }
        fn phase_energy(&self, phase: usize, x: &[f64]) -> [f64; 2] {
            __with(x, |x| match phase {
                #(#energy_arms)*
                _ => energy(self, x),
            })
        }
        fn phase_project(&self, phase: usize, x: &mut [f64]) {
            match phase {
                #(#project_arms)*
                _ => {}
            }
        }
        fn phase_flow(&self, phase: usize, x: &[f64], dx: &mut [f64]) {
            let f = |x: &State, d: &mut State| match phase {
                #(#flow_arms)*
                _ => flow(self, x, d),
            };
            __in_place(f, x, dx)
        }
        fn phase_flow_heights(&self, phase: usize, x: &[f64], dx: &mut [f64], z: &mut [f64], zdot: &mut [f64]) {
            let f = |x: &State, d: &mut State, h: &mut [f64; CONTACTS.len()], hd: &mut [f64; CONTACTS.len()]| match phase {
                #(#flow_heights_arms)*
                _ => flow_heights(self, x, d, h, hd),
            };
            __in_place_heights(f, x, dx, z, zdot)
        }
        fn spoke_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
            out.fill([f64::NAN; 2]);
            match phase {
                #(#spoke_arms)*
                _ => {}
            }
        }
        fn spoke_offsets(&self, phase: usize, x: &[f64], out: &mut [f64]) {
            out.fill(f64::NAN);
            match phase {
                #(#offset_arms)*
                _ => {}
            }
        }
        fn pin_forces(&self, phase: usize, x: &[f64], out: &mut [[f64; 2]]) {
            out.fill([f64::NAN; 2]);
            match phase {
                #(#pin_arms)*
                _ => {}
            }
        }
        #transition_methods
    };
    (items, methods)
}

/// A transition guard's words for the generated docs.
fn guard_text(eq: &Equations, g: &crate::derive::GuardEq, f: &Expr, rising: bool) -> String {
    match g {
        crate::derive::GuardEq::Joint(j) => {
            format!("joint `{}` reaches its stop", eq.joints[*j].name)
        }
        _ => format!(
            "`{}` crosses 0 {}",
            f.to_text(),
            if rising { "rising" } else { "falling" }
        ),
    }
}

/// A phase module's `flow` (from its `accelerations`) and `flow_heights` (with the model's
/// contact heights and rates).
fn flow_items(n: usize, nc: usize) -> TokenStream {
    quote! {
        /// The phase's flow: d/dt [q; q'] = [q'; q''].
        pub fn flow(p: &Params, x: &State, dx: &mut State) {
            let a = accelerations(p, x);
            for i in 0..#n { dx[i] = x[i + #n]; dx[i + #n] = a[i]; }
        }
        /// The flow, the contact heights z [m] and their rates [m/s].
        pub fn flow_heights(p: &Params, x: &State, dx: &mut State, z: &mut [f64; #nc], zdot: &mut [f64; #nc]) {
            flow(p, x, dx);
            let (h, hd) = __heights_rates(p, x);
            *z = h;
            *zdot = hd;
        }
    }
}

/// A phase's forcing in its own coordinates, `f_v = S_v u - c_v - g_v` (one entry per row of its
/// M_v).
fn phase_forcing(eq: &Equations, ph: &crate::derive::PhaseEq) -> Vec<Expr> {
    let k = eq.damping.names.len();
    (0..ph.coriolis.rows)
        .map(|r| {
            let mut f = ph.coriolis.get(r, 0).add(ph.gravity.get(r, 0)).neg();
            for d in 0..k {
                f = f.add(&ph.input.get(r, d).mul(ph.torque.get(d, 0)));
            }
            f
        })
        .collect()
}

/// The module of a phase with loaded telescopic spokes: its M, forcing and constraint rows in one
/// evaluation, the run-time constrained solve (`walker_sim::model::constrained`), and the
/// ground's force on each loaded tip.
fn constrained_module(
    eq: &Equations,
    ph: &crate::derive::PhaseEq,
    body: Body,
    rt: &TokenStream,
) -> TokenStream {
    let n = eq.coordinates.len();
    let l = ph.constraints.len();
    let module = format_ident!("phase_{}", ph.name);
    // f = S u - c - g (the phase's own springs in g; free, so its own coordinates are all of q)
    let forcing = phase_forcing(eq, ph);
    let nc = eq.contacts.len();
    let rate = |e: &Expr| time_derivative(e, &eq.coordinates);
    // A loaded spoke's damper, Rayleigh c L'^2 / 2: the force -c L' dL/dq (none on an anchor).
    let forcing: Vec<Expr> = forcing
        .into_iter()
        .enumerate()
        .map(|(r, f)| {
            if eq.anchors[r] {
                return f;
            }
            ph.constraints
                .iter()
                .filter_map(|c| c.spoke())
                .fold(f, |f, c| {
                    let s = &eq.springs[c];
                    if s.damping.is_zero() {
                        return f;
                    }
                    let dl = s.length.diff(&eq.coordinates[r]);
                    f.sub(&s.damping.mul(&rate(&s.length)).mul(&dl))
                })
        })
        .collect();
    let mut exprs: Vec<&Expr> = ph.mass_matrix.data.iter().collect();
    exprs.extend(forcing.iter());
    for c in &ph.constraints {
        exprs.extend(c.jacobian.iter());
    }
    let rates: Vec<Expr> = ph.constraints.iter().map(|c| rate(&c.value)).collect();
    exprs.extend(ph.constraints.iter().map(|c| &c.bias));
    exprs.extend(rates.iter());
    exprs.extend(ph.constraints.iter().map(|c| &c.value));
    let dynamics = body(&exprs, true, &|v: &[String]| {
        let rows = |v: &[String], w: usize| -> String {
            let r: Vec<String> = v.chunks(w).map(|c| format!("[{}]", c.join(", "))).collect();
            format!("[{}]", r.join(", "))
        };
        let (mm, rest) = v.split_at(n * n);
        let (f, rest) = rest.split_at(n);
        let (j, rest) = rest.split_at(n * l);
        let (b, rest) = rest.split_at(l);
        let (r, c) = rest.split_at(l);
        format!(
            "({}, [{}], {}, [{}], [{}], [{}])",
            rows(mm, n),
            f.join(", "),
            rows(j, n),
            b.join(", "),
            r.join(", "),
            c.join(", ")
        )
    });
    // The ground's force on a loaded tip is the leg's force on the walker (a massless leg):
    // the spring's and damper's along the spoke, (k (L - L0) + c L') u/L0, and the
    // constraint's, -lambda dC/dc (the solve's constraint forces are -J^T lambda).
    let mut terms: Vec<Expr> = Vec::new();
    for c in ph.constraints.iter().filter_map(|c| c.spoke()) {
        let s = &eq.springs[c];
        let sp = s.spoke.as_ref().expect("a constraint is a spoke's");
        // The leg's force on the hub along the spoke: k (L - L0) + c L' (dL/dc = -u/L0).
        let pull = s
            .stiffness
            .mul(&s.length.sub(&s.rest_length))
            .add(&s.damping.mul(&rate(&s.length)));
        terms.extend(sp.across());
        terms.extend(sp.along.iter().map(|a| a.mul(&pull)));
    }
    let term_refs: Vec<&Expr> = terms.iter().collect();
    let spoke_terms = body(&term_refs, true, &|v: &[String]| {
        let pairs: Vec<String> = v
            .chunks(4)
            .map(|c| format!("([{}, {}], [{}, {}])", c[0], c[1], c[2], c[3]))
            .collect();
        format!("[{}]", pairs.join(", "))
    });
    let flows = flow_items(n, nc);
    // Rows: the loaded spokes' first (one each), then the pinned contacts' (x, z each).
    let spokes: Vec<usize> = ph.constraints.iter().filter_map(|c| c.spoke()).collect();
    let ns = spokes.len();
    let pins = ph.pinned();
    let np = pins.len();
    let names: Vec<String> = spokes
        .iter()
        .map(|&c| eq.springs[c].name.clone())
        .chain(
            pins.iter()
                .map(|&c| format!("{} (pinned)", eq.contacts[c].name)),
        )
        .collect();
    let energy = body(&[&eq.kinetic, &ph.potential], true, &|v: &[String]| {
        format!("[{}, {}]", v[0], v[1])
    });
    let doc = format!(
        " Phase `{}`: {} Held: {}; the flow is the constrained dynamics [M J^T; J 0] solved at run time with drift control.",
        ph.name,
        ph.doc,
        names.join(", ")
    );
    quote! {
        #[doc = #doc]
        pub mod #module {
            use super::*;
            /// Indices in [`SPRINGS`] of the loaded spokes, in constraint order.
            pub const SPOKES: [usize; #ns] = [#(#spokes),*];
            /// Indices in [`CONTACTS`] of the pinned contacts, in constraint order (two rows
            /// each, after the spokes').
            pub const PINS: [usize; #np] = [#(#pins),*];
            /// Kinetic and potential energy [J] (the potential of the phase's springs).
            pub fn energy(p: &Params, x: &State) -> [f64; 2] #energy
            /// M, f = S u - c - g, J = dC/dq and [J' q', J q', C], evaluated together.
            #[allow(clippy::type_complexity)]
            pub(crate) fn __dynamics(p: &Params, x: &State) -> ([[f64; #n]; #n], [f64; #n], [[f64; #n]; #l], [f64; #l], [f64; #l], [f64; #l]) #dynamics
            /// (q'', lambda) of the constrained dynamics; `None` if singular.
            pub fn solve(p: &Params, x: &State) -> Option<([f64; #n], [f64; #l])> {
                let (m, f, j, b, r, c) = __dynamics(p, x);
                #rt::model::constrained::accelerations(&m, &f, &j, [&b, &r, &c])
            }
            /// q''; NaN if the constrained system is singular.
            pub fn accelerations(p: &Params, x: &State) -> [f64; #n] {
                solve(p, x).map_or([f64::NAN; #n], |s| s.0)
            }
            /// Per loaded spoke: the unit vector across it dC/dc and its spring's force on the
            /// walker k (L - L0) u / L0 [N], (x, z) each.
            fn __spoke_terms(p: &Params, x: &State) -> [([f64; 2], [f64; 2]); #ns] #spoke_terms
            /// The ground's force on each loaded tip (x along the slope, z normal to it) [N];
            /// z > 0 pushes.
            pub fn spoke_forces(p: &Params, x: &State) -> [[f64; 2]; #ns] {
                let lambda = solve(p, x).map_or([f64::NAN; #l], |s| s.1);
                let t = __spoke_terms(p, x);
                core::array::from_fn(|k| {
                    let (across, spring) = t[k];
                    [spring[0] - lambda[k] * across[0], spring[1] - lambda[k] * across[1]]
                })
            }
            /// Each loaded spoke's no-slip constraint C [m] (0 with the hub on the line through
            /// its anchored tip along it).
            pub fn spoke_offsets(p: &Params, x: &State) -> [f64; #ns] {
                let c = __dynamics(p, x).5;
                core::array::from_fn(|k| c[k])
            }
            /// The ground's force on each pinned contact (x along the slope, z normal to it)
            /// [N], z > 0 pushes: its rows hold the point's x and z (dC/dP = I), so the force
            /// -J^T lambda on the walker is the force -lambda at the point.
            pub fn pin_forces(p: &Params, x: &State) -> [[f64; 2]; #np] {
                let lambda = solve(p, x).map_or([f64::NAN; #l], |s| s.1);
                core::array::from_fn(|k| [-lambda[#ns + 2 * k], -lambda[#ns + 2 * k + 1]])
            }
            #flows
        }
    }
}
