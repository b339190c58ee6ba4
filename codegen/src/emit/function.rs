//! One traced function → its output struct and its body: one `let` per live node in creation
//! (= topological) order, sin/cos pairs as one `sincos`, named `let`s with their equations and
//! the derivation's section comments; split into parts past [`super::EmitOptions::split_at`]
//! ([`super::split`]).

use super::split::split_body;
use super::tokens::{allows, doc_attrs, ident, note_marker, sanitize, FnCtx, Note, Stmt};
use super::{EmitOptions, FnSpec};
use crate::graph::{Func, Graph, NodeId, Op, OpCounts};
use crate::sym;
use proc_macro2::TokenStream;
use quote::quote;
use std::collections::BTreeMap;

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
    let roots: Vec<NodeId> = spec
        .outputs
        .iter()
        .flat_map(|(_, v)| v.iter().map(|&s| sym::check(g, s)))
        .collect();
    let live = g.reachable(&roots);
    let pairs = g.sincos_pairs(&live);
    let paired_cos: std::collections::BTreeSet<NodeId> = pairs.values().copied().collect();
    let counts = g.count_ops(&roots);

    // renumber live non-constant nodes in creation order; named ones take their names
    let mut names = BTreeMap::new();
    let mut taken: std::collections::BTreeSet<String> =
        spec.inputs.iter().map(|(a, _)| a.clone()).collect();
    for (id, op) in g.ops().iter().enumerate() {
        if live[id] && !matches!(op, Op::Const(_)) {
            let k = names.len();
            let name = match g.name(id as NodeId).filter(|_| opts.names) {
                Some((n, _)) => {
                    let base = sanitize(n);
                    let mut name = base.clone();
                    let mut i = 2;
                    while taken.contains(&name) {
                        name = format!("{base}_{i}");
                        i += 1;
                    }
                    taken.insert(name.clone());
                    name
                }
                None => format!("x{k}"),
            };
            names.insert(id as NodeId, ident(&name));
        }
    }
    let cx = FnCtx {
        g,
        names,
        context,
        precision: opts.precision,
    };
    let sincos = opts.precision.libm("sincos");
    let named = |ids: &[NodeId]| -> Vec<NodeId> {
        ids.iter()
            .copied()
            .filter(|i| cx.names.contains_key(i))
            .collect()
    };

    let mut stmts = Vec::new();
    for (id, op) in g.ops().iter().enumerate() {
        let id = id as NodeId;
        if !live[id as usize] {
            continue;
        }
        let lhs = match cx.names.get(&id) {
            Some(n) => n,
            None => continue, // constant: inlined
        };
        let rhs = match *op {
            Op::Const(_) => unreachable!(),
            Op::Input { arg, index } => {
                let (arg, index) = (arg as usize, index as usize);
                let (aname, len) = spec.inputs.get(arg).unwrap_or_else(|| {
                    panic!(
                        "tvsmc-codegen: `{context}` reads input argument {arg}, but only {} \
                         inputs are declared",
                        spec.inputs.len()
                    )
                });
                assert!(
                    index < *len,
                    "tvsmc-codegen: `{context}` reads {aname}[{index}], but {aname} has length \
                     {len}"
                );
                let a = ident(aname);
                let i = proc_macro2::Literal::usize_unsuffixed(index);
                stmts.push(Stmt {
                    defs: vec![id],
                    uses: vec![],
                    tokens: quote! { let #lhs = #a[#i]; },
                    input: true,
                    head: TokenStream::new(),
                });
                continue;
            }
            Op::Add(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a + #b }
            }
            Op::Sub(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a - #b }
            }
            Op::Mul(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a * #b }
            }
            Op::Div(a, b) => {
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { #a / #b }
            }
            Op::Neg(a) => {
                let a = cx.operand(a);
                quote! { -#a }
            }
            Op::Un(Func::Sin, a) if pairs.contains_key(&id) => {
                let c = &cx.names[&pairs[&id]];
                let arg = cx.operand(a);
                stmts.push(Stmt {
                    defs: vec![id, pairs[&id]],
                    uses: named(&[a]),
                    tokens: quote! { let (#lhs, #c) = libm::#sincos(#arg); },
                    input: false,
                    head: TokenStream::new(),
                });
                continue;
            }
            Op::Un(Func::Cos, _) if paired_cos.contains(&id) => continue,
            Op::Un(f, a) => {
                let f = opts.precision.libm(f.libm_name());
                let a = cx.operand(a);
                quote! { libm::#f(#a) }
            }
            Op::Bin(f, a, b) => {
                let f = opts.precision.libm(f.libm_name());
                let (a, b) = (cx.operand(a), cx.operand(b));
                quote! { libm::#f(#a, #b) }
            }
        };
        stmts.push(Stmt {
            defs: vec![id],
            uses: named(&op.operands().collect::<Vec<_>>()),
            tokens: quote! { let #lhs = #rhs; },
            input: false,
            head: TokenStream::new(),
        });
    }

    let mut notes = Vec::new();
    if opts.names {
        annotate(g, &mut stmts, &mut notes);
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

/// Adds the comments to the statements: a section line before the first statement of each run
/// of statements created in one section (`(continued)` when the section was left and entered
/// again; a computed statement starts a run, an input read only in one body), the equations
/// of the nodes a statement defines after it.
pub(super) fn annotate(g: &Graph, stmts: &mut [Stmt], notes: &mut Vec<Note>) {
    let mut last: Option<&str> = None;
    let mut seen = std::collections::BTreeSet::new();
    for st in stmts.iter_mut() {
        let section = g.section(st.defs[0]);
        if let Some(title) = section.filter(|_| section != last) {
            let again = if seen.insert(title) {
                ""
            } else {
                " (continued)"
            };
            st.head = note_marker(notes, Note::Line(format!("// --- {title}{again} ---")));
        }
        last = section;
        let mut eqs: Vec<&str> = Vec::new();
        for &d in &st.defs {
            if let Some((_, eq)) = g.name(d) {
                if !eq.is_empty() && !eqs.contains(&eq) {
                    eqs.push(eq);
                }
            }
        }
        if !eqs.is_empty() {
            let note = Note::Trailing(format!("// {}", eqs.join(", ")));
            st.tokens.extend(note_marker(notes, note));
        }
    }
}
