//! One traced function → its output struct and its Rust body: the statements of its
//! [`super::plan`] (one `let` per live node in creation (= topological) order, sin/cos pairs as
//! one `sincos`, named `let`s with their equations and the derivation's section comments)
//! spelled as Rust tokens; split into parts past [`super::EmitOptions::split_at`]
//! ([`super::split`]).

use super::plan::{plan, Expr};
use super::split::split_body;
use super::tokens::{allows, doc_attrs, ident, note_marker, FnCtx, Note, Stmt};
use super::{EmitOptions, FnSpec};
use crate::graph::{Graph, OpCounts};
use proc_macro2::TokenStream;
use quote::quote;

pub(super) struct Generated {
    pub(super) struct_tokens: TokenStream,
    /// The public function, then its parts if split (one item each).
    pub(super) fn_tokens: Vec<TokenStream>,
    pub(super) counts: OpCounts,
    /// `let` statements in `fn_tokens`.
    pub(super) lets: usize,
    /// The comments the markers in `fn_tokens` stand for ([`apply_notes`]).
    pub(super) notes: Vec<Note>,
}

pub(super) fn emit_fn(g: &Graph, spec: &FnSpec, opts: &EmitOptions) -> Generated {
    let context = spec.name.as_str();
    let plan = plan(g, spec, opts.names, &[], true);
    let counts = plan.counts.clone();
    let cx = FnCtx {
        g,
        names: plan.names.iter().map(|(&id, n)| (id, ident(n))).collect(),
        context,
        precision: opts.precision,
    };
    let sincos = opts.precision.libm("sincos");
    let mut notes = Vec::new();
    let mut stmts = Vec::with_capacity(plan.steps.len());
    for step in &plan.steps {
        let lhs = &cx.names[&step.defs[0]];
        let rhs = match step.expr {
            Expr::Input { arg, index } => {
                let a = ident(&spec.inputs[arg].0);
                let i = proc_macro2::Literal::usize_unsuffixed(index);
                quote! { #a[#i] }
            }
            Expr::Add(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a + #b }
            }
            Expr::Sub(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a - #b }
            }
            Expr::Mul(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a * #b }
            }
            Expr::Div(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a / #b }
            }
            Expr::Neg(a) => {
                let a = cx.operand(a);
                quote! { -#a }
            }
            Expr::SinCos(a) => {
                let arg = cx.operand(a);
                quote! { libm::#sincos(#arg) }
            }
            Expr::Un(f, a) => {
                let f = opts.precision.libm(f.libm_name());
                let a = cx.operand(a);
                quote! { libm::#f(#a) }
            }
            Expr::Bin(f, a, b) => {
                let f = opts.precision.libm(f.libm_name());
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { libm::#f(#a, #b) }
            }
        };
        let mut tokens = match step.expr {
            Expr::SinCos(_) => {
                let c = &cx.names[&step.defs[1]];
                quote! { let (#lhs, #c) = #rhs; }
            }
            _ => quote! { let #lhs = #rhs; },
        };
        let head = match &step.section {
            Some(title) => note_marker(&mut notes, Note::Line(format!("// --- {title} ---"))),
            None => TokenStream::new(),
        };
        if let Some(eqs) = &step.equations {
            tokens.extend(note_marker(&mut notes, Note::Trailing(format!("// {eqs}"))));
        }
        stmts.push(Stmt {
            defs: step.defs.clone(),
            uses: step.uses.clone(),
            tokens,
            input: step.is_input(),
            head,
        });
    }

    let out = ident(&spec.out_struct);
    let ty = opts.precision.ty();
    let args = spec.inputs.iter().map(|(a, n)| {
        let a = ident(a);
        let n = proc_macro2::Literal::usize_unsuffixed(*n);
        quote! { #a: &[#ty; #n] }
    });
    let args: Vec<TokenStream> = args.collect();
    let name = ident(&spec.name);
    let mut doc = spec.doc.trim_end().to_string();
    if !doc.is_empty() {
        doc.push_str("\n\n");
    }
    doc.push_str(&format!("Operations: {}.", counts.summary()));
    let work = stmts.iter().filter(|s| !s.input).count();
    let al = allows();
    let (fn_tokens, lets) = match opts.split_at {
        Some(max) if work > max => {
            let (parts, body, lets) = split_body(&cx, spec, &stmts, &args, max.max(1));
            doc.push_str(&format!(
                "\n\nEmitted as {} `#[inline(never)]` parts of at most {max} statements (rustc \
                 time).",
                parts.len()
            ));
            let doc = doc_attrs(&doc);
            let main = quote! {
                #doc
                #al
                pub fn #name(#(#args),*) -> #out {
                    #body
                }
            };
            (std::iter::once(main).chain(parts).collect(), lets)
        }
        _ => {
            let field_inits = spec.outputs.iter().map(|(f, vals)| {
                let f = ident(f);
                let vals = vals.iter().map(|&s| cx.operand(s.id()));
                quote! { #f: [#(#vals),*] }
            });
            let tokens = stmts.iter().map(|s| {
                let (head, tokens) = (&s.head, &s.tokens);
                quote! { #head #tokens }
            });
            let doc = doc_attrs(&doc);
            let main = quote! {
                #doc
                #al
                pub fn #name(#(#args),*) -> #out {
                    #(#tokens)*
                    #out { #(#field_inits),* }
                }
            };
            (vec![main], stmts.len())
        }
    };

    let fields = spec.outputs.iter().map(|(f, vals)| {
        let d = doc_attrs(&format!(
            "`{f}`: {} values computed by [`{}`].",
            vals.len(),
            spec.name
        ));
        let f = ident(f);
        let n = proc_macro2::Literal::usize_unsuffixed(vals.len());
        quote! { #d pub #f: [#ty; #n] }
    });
    let sdoc = doc_attrs(&format!("Outputs of [`{}`].", spec.name));
    let struct_tokens = quote! {
        #sdoc
        #[derive(Clone, Copy, Debug, PartialEq)]
        #al
        pub struct #out { #(#fields),* }
    };
    Generated {
        struct_tokens,
        fn_tokens,
        counts,
        lets,
        notes,
    }
}
