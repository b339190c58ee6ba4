//! The token-level pieces of an emitted function: identifiers made from the traced names,
//! literals of the chosen precision, doc attributes, the markers of comments added after
//! formatting, and the statement and context types the body ([`super::function`]) and its split
//! ([`super::split`]) share.

use super::Precision;
use crate::graph::{Graph, NodeId, Op};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::collections::BTreeMap;

/// Lints allowed on every generated item.
pub(super) fn allows() -> TokenStream {
    quote! {
        #[allow(
            clippy::all,
            clippy::pedantic,
            clippy::nursery,
            unused,
            unused_parens,
            non_snake_case
        )]
        #[rustfmt::skip]
    }
}

pub(super) fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

pub(super) fn doc_attrs(text: &str) -> TokenStream {
    let lines = text.lines().map(|l| {
        let l = if l.is_empty() {
            String::new()
        } else {
            format!(" {l}")
        };
        quote! { #[doc = #l] }
    });
    quote! { #(#lines)* }
}

/// Shortest round-trip literal for a finite f64 (`1.0`, `0.1`, `1e-7`, `(-2.5)`).
///
/// # Panics
/// On non-finite constants (generation-time error).
pub fn literal(c: f64, context: &str) -> TokenStream {
    assert!(
        c.is_finite(),
        "tvsmc-codegen: non-finite constant {c} in `{context}` (the traced computation \
         produced inf/NaN from constants alone; check the model parameters)"
    );
    let c = if c == 0.0 { 0.0 } else { c };
    let text = format!("{:?}", c.abs());
    let lit: TokenStream = text.parse().expect("f64 Debug output is a valid literal");
    if c < 0.0 {
        quote! { (-#lit) }
    } else {
        lit
    }
}

pub(super) struct FnCtx<'a> {
    pub(super) g: &'a Graph,
    pub(super) names: BTreeMap<NodeId, Ident>,
    pub(super) context: &'a str,
    pub(super) precision: Precision,
}

/// A comment of a function body. `quote` cannot carry comments, so the body holds a marker
/// statement `__tvsmc_note!(k);` for note k, which [`apply_notes`] replaces in the formatted
/// text.
#[derive(Clone, Debug)]
pub(super) enum Note {
    /// A comment line of its own, where the marker is.
    Line(String),
    /// A comment at the end of the line before the marker.
    Trailing(String),
}

pub(super) const NOTE_MARKER: &str = "__tvsmc_note!(";

pub(super) fn note_marker(notes: &mut Vec<Note>, note: Note) -> TokenStream {
    let k = proc_macro2::Literal::usize_unsuffixed(notes.len());
    notes.push(note);
    quote! { __tvsmc_note!(#k); }
}

/// The formatted text with every note marker replaced by its comment.
///
/// # Panics
/// On a marker with no note (an emitter bug).
pub(super) fn apply_notes(text: &str, notes: &[Note]) -> String {
    let mut out: Vec<String> = Vec::new();
    for line in text.lines() {
        let t = line.trim_start();
        let marker = t
            .strip_prefix(NOTE_MARKER)
            .and_then(|r| r.strip_suffix(");"))
            .map(|k| k.parse::<usize>().expect("a note marker holds its index"));
        match marker.map(|k| &notes[k]) {
            None => out.push(line.to_string()),
            Some(Note::Line(c)) => {
                let indent = &line[..line.len() - t.len()];
                out.push(format!("{indent}{c}"));
            }
            Some(Note::Trailing(c)) => {
                let last = out.last_mut().expect("a trailing note follows a line");
                last.push(' ');
                last.push_str(c);
            }
        }
    }
    let mut s = out.join("\n");
    if text.ends_with('\n') {
        s.push('\n');
    }
    s
}

/// Name of the array that carries values between the parts of a split body.
pub(super) const CARRY: &str = "carry";
/// Name of the output struct a split body's parts write into.
pub(super) const OUT: &str = "out";

/// Rust keywords and the names the emitted code uses itself: no local may take them.
pub(super) const RESERVED: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "union", "gen", "libm",
    "f64", "f32", "usize", CARRY, OUT,
];

/// `name` as a Rust identifier: characters other than ASCII letters, digits and `_` become
/// `_`, a leading digit gets a `v` before it, and a name of the form `xN` (an unnamed
/// temporary's), a reserved word ([`RESERVED`]) or one of `also` (another back end's reserved
/// words) gets a `_` after it.
pub(super) fn sanitize(name: &str, also: &[&str]) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'v');
    }
    let temp = s.len() > 1 && s.starts_with('x') && s[1..].chars().all(|c| c.is_ascii_digit());
    if temp || s == "_" || RESERVED.contains(&s.as_str()) || also.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

impl FnCtx<'_> {
    pub(super) fn operand(&self, id: NodeId) -> TokenStream {
        match self.g.op(id) {
            Op::Const(bits) => self.precision.literal(f64::from_bits(bits), self.context),
            _ => {
                let n = &self.names[&id];
                quote! { #n }
            }
        }
    }
}

/// One `let` of a function body: the nodes it defines and the non-constant nodes it reads.
pub(super) struct Stmt {
    pub(super) defs: Vec<NodeId>,
    pub(super) uses: Vec<NodeId>,
    pub(super) tokens: TokenStream,
    /// A read of an input argument (re-emitted in each part that needs it, never counted).
    pub(super) input: bool,
    /// What comes before the statement in one body: the marker of its section's comment line
    /// if a section starts with it. A split body puts it before the statement itself, after the
    /// values the part loads for it, and drops it for input reads.
    pub(super) head: TokenStream,
}
