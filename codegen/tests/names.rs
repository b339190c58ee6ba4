//! Names change the text only. Each target is emitted with names on (the default) and off
//! (`EmitOptions::names = false`, every local `xN`, no comment): the operation counts, the
//! number of `let`s and parts must be equal, and after renaming every identifier a `let` binds
//! in the named code to the one bound at the same place in the plain code, every function must
//! be token for token the plain one. This fails if naming changed an operation, an operand or
//! the order of the statements, if a name were bound twice in one function, or if a comment
//! broke the code (it would not parse).

use proc_macro2::{Group, TokenStream, TokenTree};
use quote::ToTokens;
use std::collections::BTreeMap;
use tvsmc_codegen::chain::{robot, Inertials, RobotTarget};
use tvsmc_codegen::{targets, EmitOptions, Emitted};

fn with_names(names: bool) -> EmitOptions {
    EmitOptions {
        names,
        ..EmitOptions::default()
    }
}

/// The identifiers each `let` of a function body binds, in order.
fn bound(f: &syn::ItemFn) -> Vec<String> {
    let mut out = Vec::new();
    for st in &f.block.stmts {
        if let syn::Stmt::Local(l) = st {
            collect_idents(l.pat.to_token_stream(), &mut out);
        }
    }
    out
}

fn collect_idents(t: TokenStream, out: &mut Vec<String>) {
    for tt in t {
        match tt {
            TokenTree::Ident(i) if i != "mut" => out.push(i.to_string()),
            TokenTree::Group(g) => collect_idents(g.stream(), out),
            _ => {}
        }
    }
}

/// `t` with the identifiers of `map` renamed, and without the trailing commas the formatter
/// writes when a list breaks over lines (which depends on the names' lengths).
fn rename(t: TokenStream, map: &BTreeMap<String, String>) -> TokenStream {
    let mut tokens: Vec<TokenTree> = t.into_iter().collect();
    if matches!(tokens.last(), Some(TokenTree::Punct(p)) if p.as_char() == ',') {
        tokens.pop();
    }
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Ident(i) => match map.get(&i.to_string()) {
                Some(n) => TokenTree::Ident(proc_macro2::Ident::new(n, i.span())),
                None => TokenTree::Ident(i),
            },
            TokenTree::Group(g) => {
                TokenTree::Group(Group::new(g.delimiter(), rename(g.stream(), map)))
            }
            other => other,
        })
        .collect()
}

/// Asserts that `named` is `plain` up to the names of its locals; returns how many locals
/// carry a name (not `xN`).
fn same_up_to_names(named: &Emitted, plain: &Emitted) -> usize {
    assert_eq!(named.fns, plain.fns, "operation counts, lets and parts");
    assert!(!plain.code.contains("// ---") && !plain.code.contains(" // ("));
    let a: syn::File = syn::parse_str(&named.code).expect("named code parses");
    let b: syn::File = syn::parse_str(&plain.code).expect("plain code parses");
    assert_eq!(a.items.len(), b.items.len());
    let mut named_locals = 0;
    for (x, y) in a.items.iter().zip(&b.items) {
        let (syn::Item::Fn(fx), syn::Item::Fn(fy)) = (x, y) else {
            assert_eq!(
                x.to_token_stream().to_string(),
                y.to_token_stream().to_string()
            );
            continue;
        };
        let (bx, by) = (bound(fx), bound(fy));
        assert_eq!(bx.len(), by.len(), "lets of {}", fx.sig.ident);
        let mut map = BTreeMap::new();
        for (n, p) in bx.iter().zip(&by) {
            if let Some(prev) = map.insert(n.clone(), p.clone()) {
                panic!("{}: `{n}` bound twice ({prev}, {p})", fx.sig.ident);
            }
            if n != p {
                named_locals += 1;
            }
        }
        let (rx, ry) = (
            rename(fx.to_token_stream(), &map).to_string(),
            rename(fy.to_token_stream(), &BTreeMap::new()).to_string(),
        );
        if rx != ry {
            let at = rx
                .bytes()
                .zip(ry.bytes())
                .take_while(|(a, b)| a == b)
                .count();
            let from = at.saturating_sub(200);
            panic!(
                "{} differs beyond its names:\n  named: …{}\n  plain: …{}",
                fx.sig.ident,
                rx.get(from..(at + 100).min(rx.len())).unwrap_or(&rx[at..]),
                ry.get(from..(at + 100).min(ry.len())).unwrap_or(&ry[at..]),
            );
        }
    }
    named_locals
}

#[test]
fn the_arm_reads_by_name_and_computes_the_same() {
    let (named, plain) = (
        targets::arm_with(&with_names(true)),
        targets::arm_with(&with_names(false)),
    );
    assert!(same_up_to_names(&named, &plain) > 100);
    let c = &named.code;
    for want in [
        "let th2_ref_dot = ",
        "let m11 = ",
        "let m12_dot = ",
        "let u1_ref = ",
        "let a32 = ",
        "let b42 = ",
        "let t31 = ",
        "let d24 = ",
        "let lambda22 = ",
        "let sigma1 = ",
        "let tau2 = ",
        "// --- mass matrix",
        "// --- linearization A(t), B(t) (54)–(55)",
        "// --- rows of T",
        "// --- D_i",
        "// --- Λ_ij",
        "// --- continuous sliding-mode law (33)–(41) ---",
        "; // (57)",
    ] {
        assert!(c.contains(want), "no `{want}` in the arm's code");
    }
    assert!(!c.contains("__tvsmc_note"), "a note marker is left");
    assert_eq!(targets::arm_with(&with_names(true)), named, "deterministic");
}

#[test]
fn the_three_link_arm_and_f32_are_the_same_up_to_names() {
    let nlink = |names| targets::nlink_with(3, &with_names(names));
    assert!(same_up_to_names(&nlink(true), &nlink(false)) > 100);
    let f32 = |names| {
        targets::arm_with(&EmitOptions {
            precision: tvsmc_codegen::Precision::F32,
            ..with_names(names)
        })
    };
    assert!(same_up_to_names(&f32(true), &f32(false)) > 100);
}

/// A robot's bodies are split into parts: the names and sections go through the carry array.
#[test]
fn a_split_robot_is_the_same_up_to_names() {
    let chain = targets::UR5.chain();
    let emit = |names| {
        robot(
            &RobotTarget {
                chain: &chain,
                description: "UR5".into(),
                inertials: Inertials::Input,
                forward_dynamics: false,
            },
            &with_names(names),
        )
    };
    let named = emit(true);
    assert!(named.fns.iter().any(|f| f.parts > 0), "split");
    assert!(same_up_to_names(&named, &emit(false)) > 500);
    for want in [
        "let m11 = ",
        "let u1_ref = ",
        "let d1_1 = ",
        "let t1_1 = ",
        "let tau1 = ",
        "// --- mass matrix",
    ] {
        assert!(named.code.contains(want), "no `{want}` in UR5's code");
    }
}
