//! Rust emission: tokens with proc-macro2/quote, checked into a `syn::File`, formatted by
//! prettyplease.

mod impact;
mod module;
mod rust_expr;

pub use rust_expr::{to_rust, Cse};

use crate::derive::Equations;

/// The formatted source of one model's module, with its `@generated` header.
pub fn emit(eq: &Equations) -> Result<String, syn::Error> {
    let items = module::module(eq);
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
