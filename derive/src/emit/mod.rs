//! Rust emission: tokens with proc-macro2/quote, checked into a `syn::File`, formatted by
//! prettyplease.

mod impact;
mod module;
mod phases;
mod rust_expr;
mod springs;

pub use rust_expr::{to_rust, Cse};

use crate::derive::Equations;

/// The runtime crate generated code names by default.
pub const RUNTIME_CRATE: &str = "::walker_sim";

/// The formatted source of one model's module, with its `@generated` header, naming the runtime
/// crate as [`RUNTIME_CRATE`].
pub fn emit(eq: &Equations) -> Result<String, syn::Error> {
    emit_with(eq, RUNTIME_CRATE)
}

/// [`emit`] naming the runtime crate by the path `runtime` (e.g. `::walker_sim`, or
/// `::my_crate::walker_sim` for a re-export).
pub fn emit_with(eq: &Equations, runtime: &str) -> Result<String, syn::Error> {
    let rt: proc_macro2::TokenStream =
        syn::parse_str::<syn::Path>(runtime).map(|p| quote::quote! { #p })?;
    let items = module::module(eq, &rt);
    let name = quote::format_ident!("{}", eq.name);
    let doc = format!(" {} (models/{}.toml).", eq.doc, eq.name);
    let tokens = quote::quote! {
        #[doc = #doc]
        #[allow(non_snake_case, unused_variables, unused_parens, unused_braces, clippy::all)]
        pub mod #name { #items }
    };
    let file: syn::File = syn::parse2(tokens)?;
    Ok(format!(
        "// @generated from models/{}.toml: do not edit\n{}",
        eq.name,
        prettyplease::unparse(&file)
    ))
}
