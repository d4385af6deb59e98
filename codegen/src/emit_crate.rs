//! The crate-level files of `generated/`: `lib.rs` (module list and the
//! `Model` dispatch enum) and `math.rs` (from `codegen/templates/math.rs`).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use door_params::MECHANISM_KEYS;

use crate::emit::{header, render, return_type, struct_definition};
use crate::layout;
use crate::module::{Function, Module};

/// The math helpers, copied with a header.
pub fn math() -> String {
    format!(
        "{}{}",
        header("codegen/templates/math.rs"),
        include_str!("../templates/math.rs")
    )
}

fn variant(module: &str) -> proc_macro2::Ident {
    let camel: String = module
        .split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect();
    format_ident!("{}", camel)
}

/// `lib.rs`: `folded` are the params-file models in order, then `generic`.
/// `nlinks` are the N-link arms' modules (issue 22), listed after them.
pub fn lib(folded: &[&Module], generic: &Module, nlinks: &[String]) -> String {
    let all: Vec<&Module> = folded.iter().copied().chain([generic]).collect();
    let nlink_mods = nlinks.iter().map(|name| {
        let ident = format_ident!("{}", name);
        let doc = format!(
            " The {}-link planar arm, every parameter at run time (issue 22).",
            name.trim_start_matches("nlink")
        );
        quote!(#[doc = #doc] #[rustfmt::skip] pub mod #ident;)
    });
    let mods = all.iter().map(|m| {
        let name = format_ident!("{}", m.name);
        let doc = match &m.source {
            Some(s) => format!(" Folded from `{s}`."),
            None => " Every parameter at run time.".to_owned(),
        };
        quote!(#[doc = #doc] #[rustfmt::skip] pub mod #name;)
    });
    let variants = all.iter().map(|m| {
        let v = variant(&m.name);
        let module = format_ident!("{}", m.name);
        let doc = format!(" [`{}`] with its runtime parameters.", m.name);
        quote!(#[doc = #doc] #v(#module::Params),)
    });
    let names = all.iter().map(|m| {
        let v = variant(&m.name);
        let n = &m.name;
        quote!(Model::#v(_) => #n,)
    });
    let selects = folded.iter().map(|m| {
        let v = variant(&m.name);
        let module = format_ident!("{}", m.name);
        quote! {
            if matches(#module::FOLDED, values) {
                return Model::#v(#module::Params::from_fn(|k| value(values, k)));
            }
        }
    });
    let generic_variant = variant(&generic.name);
    let keys = MECHANISM_KEYS.iter().map(|(s, k)| format!("{s}.{k}"));
    let n_params = proc_macro2::Literal::usize_unsuffixed(MECHANISM_KEYS.len());
    let methods = generic.functions.iter().map(|f| method(f, &all));
    let structs = layout::ALL.iter().map(|l| struct_definition(l));
    let inputs = crate::kernel::INPUTS;

    let tokens = quote! {
        //! Generated arm–door evaluators, one module per params file plus
        //! `generic`. `no_std`, no dependencies; see `math` for the `std`
        //! feature, and `OPCOUNTS.md` for the size of each function.
        #![no_std]
        #![cfg_attr(rustfmt, rustfmt::skip)]

        #[cfg(feature = "std")]
        extern crate std;

        #[rustfmt::skip]
        pub mod math;
        #(#mods)*
        #(#nlink_mods)*

        /// Every mechanism parameter as "section.key", in the order of the
        /// `values` arrays below.
        pub const KEYS: [&str; #n_params] = [#(#keys),*];

        /// The kernels' input x, in order: x = [φ, φ̇, φ̈, x_b, y_b].
        pub const INPUTS: [&str; 5] = [#(#inputs),*];

        #(#structs)*

        /// A model with its runtime parameters: dispatch over the modules
        /// without trait objects.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Model {
            #(#variants)*
        }

        fn value(values: &[f64; #n_params], key: &str) -> f64 {
            KEYS.iter()
                .zip(values)
                .find(|(k, _)| **k == key)
                .map_or(f64::NAN, |(_, v)| *v)
        }

        fn matches(folded: &[(&str, f64)], values: &[f64; #n_params]) -> bool {
            folded.iter().all(|&(k, v)| value(values, k) == v)
        }

        impl Model {
            /// The first folded model whose folded parameters all equal
            /// `values` (in [`KEYS`] order) exactly, else `generic`.
            pub fn select(values: &[f64; #n_params]) -> Model {
                #(#selects)*
                Model::generic(values)
            }

            /// The `generic` model with `values` (in [`KEYS`] order).
            pub fn generic(values: &[f64; #n_params]) -> Model {
                Model::#generic_variant(generic::Params::from_fn(|k| value(values, k)))
            }

            /// The module's name.
            pub fn module(&self) -> &'static str {
                match self {
                    #(#names)*
                }
            }

            /// Whether parameters are folded (any model but `generic`).
            pub fn is_folded(&self) -> bool {
                !matches!(self, Model::#generic_variant(_))
            }

            #(#methods)*
        }
    };
    render(&header("params/*.toml"), tokens)
}

/// A `Model` method forwarding to each module's function of that name.
/// A batched function also gets `_avx2` and `_avx512` variants compiled
/// for those extensions (x86-64 only), with the module's code inlined, so
/// that each `Lanes` operation is one or two wide instructions.
fn method(f: &Function, all: &[&Module]) -> TokenStream {
    let args: Vec<(proc_macro2::Ident, syn::Type)> = f
        .args
        .iter()
        .filter(|a| a.name != "p")
        .map(|a| {
            (
                format_ident!("{}", a.name),
                syn::parse_str(a.ty).expect("valid type"),
            )
        })
        .collect();
    let params: Vec<TokenStream> = args.iter().map(|(n, t)| quote!(#n: #t)).collect();
    let names: Vec<_> = args.iter().map(|(n, _)| n.clone()).collect();
    let target = format_ident!("{}", f.name);
    let arms: Vec<TokenStream> = all
        .iter()
        .map(|m| {
            let v = variant(&m.name);
            let module = format_ident!("{}", m.name);
            quote!(Model::#v(p) => #module::#target(p, #(#names),*),)
        })
        .collect();
    let ret = return_type(&f.ret, f.batched);
    let doc = format!(" {}", f.doc);
    let body = quote! {{
        match self {
            #(#arms)*
        }
    }};
    if !f.batched {
        return quote! {
            #[doc = #doc]
            #[inline]
            pub fn #target(&self, #(#params),*) -> #ret #body
        };
    }
    let wide = [("avx2", "avx2"), ("avx512", "avx512f")].map(|(suffix, feature)| {
        let name = format_ident!("{}_{}", f.name, suffix);
        let safety = format!(" The CPU must have {feature} (`is_x86_feature_detected!`).");
        let doc = format!(" [`Model::{}`] compiled for {feature}.", f.name);
        quote! {
            #[doc = #doc]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = #safety]
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = #feature)]
            pub fn #name(&self, #(#params),*) -> #ret #body
        }
    });
    quote! {
        #[doc = #doc]
        pub fn #target(&self, #(#params),*) -> #ret #body
        #(#wide)*
    }
}
