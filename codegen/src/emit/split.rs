//! A long body split into `#[inline(never)]` parts run in sequence (LLVM's SLP vectorizer
//! grows quadratically with the length of a basic block): each part writes its outputs straight
//! into the output struct and passes the values a later part reads through one local array.

use super::tokens::{allows, ident, FnCtx, Stmt, CARRY, OUT};
use super::{FnSpec, Precision};
use crate::graph::{NodeId, Op};
use crate::sym::Sym;
use proc_macro2::{Ident, TokenStream};
use quote::quote;
use std::collections::BTreeMap;

/// Splits a body into parts of at most `max` statements each (input reads not counted).
/// Returns the part functions, the body of the public function, which builds the output
/// struct (constants and inputs in place, computed entries zero), then calls the parts in
/// order, and the number of `let`s in both. Each part writes the outputs it computes straight
/// into the struct, and passes the values a later part reads through a `carry` array (a slot
/// is reused once its value is dead).
/// Within a part a value from outside is read just before its first use and a value needed
/// later is written just after its definition, so that neither stays live across the part.
pub(super) fn split_body(
    cx: &FnCtx,
    spec: &FnSpec,
    stmts: &[Stmt],
    args: &[TokenStream],
    max: usize,
) -> (Vec<TokenStream>, TokenStream, usize) {
    for name in [CARRY, OUT] {
        assert!(
            spec.inputs.iter().all(|(a, _)| a != name),
            "tvsmc-codegen: `{}`: an input named `{name}` collides with a local of the split body",
            spec.name
        );
    }
    let work: Vec<&Stmt> = stmts.iter().filter(|s| !s.input).collect();
    // section comments: an input read's goes to the next computed statement
    let mut heads = Vec::with_capacity(work.len());
    let mut pending = TokenStream::new();
    for s in stmts {
        if s.input {
            if !s.head.is_empty() {
                pending = s.head.clone();
            }
        } else if s.head.is_empty() {
            heads.push(std::mem::take(&mut pending));
        } else {
            pending = TokenStream::new();
            heads.push(s.head.clone());
        }
    }
    let parts = work.len().div_ceil(max);
    let per = work.len().div_ceil(parts);
    let len = cx.g.len();
    // part defining each node (None for inputs), last part reading it
    let mut def_part: Vec<Option<usize>> = vec![None; len];
    let mut last_use: Vec<Option<usize>> = vec![None; len];
    let reads: BTreeMap<NodeId, &Stmt> = stmts
        .iter()
        .filter(|s| s.input)
        .map(|s| (s.defs[0], s))
        .collect();
    for (k, s) in work.iter().enumerate() {
        let p = k / per;
        for &d in &s.defs {
            def_part[d as usize] = Some(p);
        }
        for &u in &s.uses {
            let l = &mut last_use[u as usize];
            *l = Some(l.map_or(p, |l| l.max(p)));
        }
    }
    // where each computed output goes: (field, index)
    let mut out_at: BTreeMap<NodeId, Vec<(Ident, usize)>> = BTreeMap::new();
    for (f, vals) in &spec.outputs {
        for (i, v) in vals.iter().enumerate() {
            if def_part[v.id() as usize].is_some() {
                out_at.entry(v.id()).or_default().push((ident(f), i));
            }
        }
    }
    // slots: taken where a value read by a later part is defined; free from the part after
    // the last one reading it (reads and writes interleave within a part)
    let mut carried: Vec<Vec<NodeId>> = vec![Vec::new(); parts];
    let mut dies: Vec<Vec<NodeId>> = vec![Vec::new(); parts];
    for (k, s) in work.iter().enumerate() {
        let p = k / per;
        for &d in &s.defs {
            if let Some(l) = last_use[d as usize].filter(|&l| l > p) {
                carried[p].push(d);
                dies[l].push(d);
            }
        }
    }
    let mut slot: BTreeMap<NodeId, usize> = BTreeMap::new();
    let mut free = std::collections::BTreeSet::new();
    let mut slots = 0;
    for p in 0..parts {
        if p > 0 {
            for d in &dies[p - 1] {
                free.insert(slot[d]);
            }
        }
        for &d in &carried[p] {
            let s = free.pop_first().unwrap_or_else(|| {
                slots += 1;
                slots - 1
            });
            slot.insert(d, s);
        }
    }

    let (carry, out_v, out_ty) = (ident(CARRY), ident(OUT), ident(&spec.out_struct));
    let ty = cx.precision.ty();
    let zero = match cx.precision {
        Precision::F64 => quote! { 0.0f64 },
        Precision::F32 => quote! { 0.0f32 },
    };
    let n_slots = proc_macro2::Literal::usize_unsuffixed(slots);
    let lit = |s: usize| proc_macro2::Literal::usize_unsuffixed(s);
    let al = allows();
    let arg_names: Vec<Ident> = spec.inputs.iter().map(|(a, _)| ident(a)).collect();
    let mut fns = Vec::new();
    let mut calls = Vec::new();
    let mut lets = 2; // `out` and `carry` in the public function
    for (p, chunk) in work.chunks(per).enumerate() {
        let mut loaded = std::collections::BTreeSet::new();
        let mut body = Vec::new();
        for (k, st) in chunk.iter().enumerate() {
            for u in &st.uses {
                if !loaded.insert(*u) {
                    continue;
                }
                match (reads.get(u), def_part[*u as usize]) {
                    (Some(r), _) => body.push(r.tokens.clone()),
                    (None, Some(d)) if d < p => {
                        let (n, s) = (&cx.names[u], lit(slot[u]));
                        body.push(quote! { let #n = #carry[#s]; });
                    }
                    _ => continue,
                }
                lets += 1;
            }
            body.push(heads[p * per + k].clone());
            body.push(st.tokens.clone());
            lets += 1;
            for d in &st.defs {
                let n = &cx.names[d];
                // (only values read by a later part have a slot)
                if let Some(&s) = slot.get(d) {
                    let s = lit(s);
                    body.push(quote! { #carry[#s] = #n; });
                }
                for (f, i) in out_at.get(d).into_iter().flatten() {
                    let i = lit(*i);
                    body.push(quote! { #out_v.#f[#i] = #n; });
                }
            }
        }
        let pname = ident(&format!("{}_part{p}", spec.name));
        let doc = format!(" Part {} of {parts} of `{}`.", p + 1, spec.name);
        fns.push(quote! {
            #[doc = #doc]
            #[inline(never)]
            #al
            fn #pname(
                #(#args,)*
                #carry: &mut [#ty; #n_slots],
                #out_v: &mut #out_ty,
            ) {
                #(#body)*
            }
        });
        calls.push(quote! { #pname(#(#arg_names,)* &mut #carry, &mut #out_v); });
    }

    // the output struct: constants and inputs in place, computed entries written by the parts
    let value = |v: &Sym| -> TokenStream {
        match cx.g.op(v.id()) {
            Op::Const(bits) => cx.precision.literal(f64::from_bits(bits), &spec.name),
            Op::Input { arg, index } => {
                let (a, i) = (ident(&spec.inputs[arg as usize].0), lit(index as usize));
                quote! { #a[#i] }
            }
            _ => quote! { 0.0 },
        }
    };
    let field_inits = spec.outputs.iter().map(|(f, vals)| {
        let f = ident(f);
        let vals = vals.iter().map(value);
        quote! { #f: [#(#vals),*] }
    });
    let body = quote! {
        let mut #out_v = #out_ty { #(#field_inits),* };
        let mut #carry = [#zero; #n_slots];
        #(#calls)*
        #out_v
    };
    (fns, body, lets)
}

#[cfg(test)]
mod tests {
    use crate::emit::*;
    use crate::graph::{self, reset};
    use crate::sym::Sym;
    use proc_macro2::TokenStream;
    use tvsmc_core::real::Real;

    /// A chain of dependent operations whose values are read far from where they are made,
    /// with sin/cos pairs, outputs made early and late, a repeated output, a constant and an
    /// input as outputs.
    fn chain_spec() -> FnSpec {
        reset();
        let a = Sym::input(0, 0, 0.3);
        let b = Sym::input(0, 1, -1.2);
        let mut v = vec![a, b];
        for k in 0..40 {
            let (p, q) = (v[k], v[k / 3]);
            let next = match k % 4 {
                0 => p * q + 0.5,
                1 => p.sin() - p.cos() * q,
                2 => (p - q) / (q * q + 1.0),
                _ => p * 1.5 - q,
            };
            v.push(next);
        }
        FnSpec {
            name: "chain".into(),
            doc: "A chain.".into(),
            inputs: vec![("q".into(), 2)],
            out_struct: "Chain".into(),
            outputs: vec![
                ("early".into(), vec![v[3], v[5], Sym::constant(2.0), b]),
                ("late".into(), vec![v[41], v[30], v[3], v[20]]),
            ],
        }
    }

    fn emit_chain(split_at: Option<usize>) -> Emitted {
        let spec = chain_spec();
        emit_groups(
            "",
            &[(graph::take(), vec![spec])],
            &EmitOptions {
                split_at,
                ..EmitOptions::default()
            },
        )
    }

    fn tokens(t: &impl quote::ToTokens) -> String {
        quote!(#t).to_string()
    }

    /// Variables `xN` read by a token stream.
    fn reads(t: TokenStream, out: &mut Vec<String>) {
        for tt in t {
            match tt {
                proc_macro2::TokenTree::Ident(i) => {
                    let s = i.to_string();
                    if s.starts_with('x') && s[1..].chars().all(|c| c.is_ascii_digit()) {
                        out.push(s);
                    }
                }
                proc_macro2::TokenTree::Group(g) => reads(g.stream(), out),
                _ => {}
            }
        }
    }

    fn item_fn<'a>(file: &'a syn::File, name: &str) -> &'a syn::ItemFn {
        file.items
            .iter()
            .find_map(|i| match i {
                syn::Item::Fn(f) if f.sig.ident == name => Some(f),
                _ => None,
            })
            .unwrap_or_else(|| panic!("no fn {name}"))
    }

    /// `name[index]` → (name, index) for a path or `out.field` base.
    fn indexed(e: &syn::Expr) -> Option<(String, String)> {
        match e {
            syn::Expr::Index(i) => Some((tokens(&i.expr).replace(' ', ""), tokens(&i.index))),
            _ => None,
        }
    }

    /// `Emitted::fns` tells what the text holds: its `let`s, its parts, its operation counts.
    #[test]
    fn emitted_fns_describe_the_code() {
        for split_at in [None, Some(5)] {
            let e = emit_chain(split_at);
            let [f] = &e.fns[..] else {
                panic!("one function: {:?}", e.fns)
            };
            assert_eq!(f.name, "chain");
            let lets = e
                .code
                .lines()
                .filter(|l| l.trim_start().starts_with("let "));
            assert_eq!(f.lets, lets.count(), "split at {split_at:?}");
            assert_eq!(f.parts, e.code.matches("fn chain_part").count());
            assert_eq!(f.parts > 0, split_at.is_some());
            let doc = format!("/// Operations: {}.", f.counts.summary());
            assert!(e.code.contains(&doc), "{doc}");
        }
    }

    #[test]
    fn short_bodies_are_not_split() {
        let one = emit_chain(None);
        assert_eq!(emit_chain(Some(1000)), one);
        assert_eq!(emit_chain(Some(DEFAULT_SPLIT_AT)), one);
        assert!(!one.code.contains("_part"));
    }

    /// Runs the split body symbolically: every part reads only what it defines, loads from the
    /// carry array, or reads from the inputs; every load finds the value the slot was last
    /// written with; every statement is one of the one body's; the outputs are the same.
    #[test]
    fn split_body_computes_what_the_one_body_computes() {
        let one_code = emit_chain(None).code;
        let split = emit_chain(Some(5));
        let code = &split.code;
        let one: syn::File = syn::parse_str(&one_code).unwrap();
        let file: syn::File = syn::parse_str(code).expect("split code parses");
        assert_eq!(emit_chain(Some(5)), split, "deterministic");
        assert!(code.contains("#[inline(never)]"));
        assert!(code.contains("Emitted as "), "the doc says it is split");

        // the one body: each `let` by text, and the output struct literal
        let mut one_lets = std::collections::BTreeSet::new();
        let mut one_inputs = BTreeMap::new();
        let mut one_out = None;
        for st in &item_fn(&one, "chain").block.stmts {
            match st {
                syn::Stmt::Local(l) => {
                    one_lets.insert(tokens(l));
                    let init = &l.init.as_ref().unwrap().expr;
                    if indexed(init).is_some() {
                        one_inputs.insert(tokens(&l.pat), tokens(init));
                    }
                }
                syn::Stmt::Expr(syn::Expr::Struct(s), None) => one_out = Some(s.clone()),
                _ => {}
            }
        }
        let one_out = one_out.expect("one body ends in the output struct");

        // the public function: the struct (computed entries 0), the carry array, the calls
        let main = item_fn(&file, "chain");
        let mut out_init = None;
        let mut parts = Vec::new();
        for st in &main.block.stmts {
            match st {
                syn::Stmt::Local(l) => {
                    if let Some(init) = &l.init {
                        if let syn::Expr::Struct(s) = &*init.expr {
                            out_init = Some(s.clone());
                        }
                    }
                }
                syn::Stmt::Expr(syn::Expr::Call(c), Some(_)) => parts.push(tokens(&c.func)),
                _ => {}
            }
        }
        assert!(parts.len() > 3, "split into several parts: {parts:?}");
        let n = parts.len();
        let expected: Vec<String> = (0..n).map(|k| format!("chain_part{k}")).collect();
        assert_eq!(parts, expected, "parts called in order");

        let mut slots: BTreeMap<String, String> = BTreeMap::new();
        let mut outs: BTreeMap<(String, String), String> = BTreeMap::new();
        for p in &parts {
            let f = item_fn(&file, p);
            assert!(f.block.stmts.len() <= 3 * 5 + 10, "{p} is short");
            let mut defined = std::collections::BTreeSet::new();
            for st in &f.block.stmts {
                match st {
                    syn::Stmt::Local(l) => {
                        let init = &l.init.as_ref().unwrap().expr;
                        let mut names = Vec::new();
                        reads(tokens(&l.pat).parse().unwrap(), &mut names);
                        match indexed(init) {
                            Some((base, s)) if base == "carry" => {
                                assert_eq!(slots.get(&s), Some(&names[0]), "{p}: slot {s}");
                            }
                            Some((base, _)) => assert_eq!(base, "q", "{p}: input read"),
                            None => {
                                assert!(one_lets.contains(&tokens(l)), "{p}: {}", tokens(l));
                                let mut used = Vec::new();
                                reads(tokens(init).parse().unwrap(), &mut used);
                                for u in used {
                                    assert!(defined.contains(&u), "{p} reads {u} undefined");
                                }
                            }
                        }
                        defined.extend(names);
                    }
                    syn::Stmt::Expr(syn::Expr::Assign(a), Some(_)) => {
                        let v = tokens(&a.right);
                        assert!(defined.contains(&v), "{p} writes undefined {v}");
                        let (base, i) = indexed(&a.left).expect("indexed write");
                        if base == "carry" {
                            slots.insert(i, v);
                        } else {
                            let field = base.strip_prefix("out.").expect("out.field").to_string();
                            outs.insert((field, i), v);
                        }
                    }
                    other => panic!("{p}: unexpected statement {}", tokens(other)),
                }
            }
        }

        // outputs: the one body's literal, with computed entries taken from the parts' writes
        let out_init = out_init.expect("the public function builds the output struct");
        let entries = |s: &syn::ExprStruct| -> Vec<(String, Vec<String>)> {
            s.fields
                .iter()
                .map(|f| {
                    let syn::Expr::Array(a) = &f.expr else {
                        panic!("array field")
                    };
                    let name = tokens(&f.member);
                    (name, a.elems.iter().map(tokens).collect())
                })
                .collect()
        };
        let mut got = entries(&out_init);
        for (field, vals) in &mut got {
            for (i, v) in vals.iter_mut().enumerate() {
                if let Some(w) = outs.get(&(field.clone(), i.to_string())) {
                    assert_eq!(v, "0.0", "a computed entry starts at 0");
                    *v = w.clone();
                }
            }
        }
        // the one body reads outputs that are inputs through their `let`
        let mut want = entries(&one_out);
        for (_, vals) in &mut want {
            for v in vals.iter_mut() {
                if let Some(i) = one_inputs.get(v) {
                    *v = i.clone();
                }
            }
        }
        assert_eq!(got, want);
        assert!(outs.len() >= 5, "outputs written by the parts: {outs:?}");
    }
}
