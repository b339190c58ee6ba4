//! The C back end: one traced function → `{name}.h` and `{name}.c`, C99 that includes nothing
//! but `<math.h>` (and its own header), allocates nothing and follows the calling convention of
//! CasADi's generated code, so that a CasADi user can compile it into a program or load it
//! with `casadi.external`:
//!
//! - `int f(const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w, int
//!   mem)`: `arg[i]` the i-th input array of the [`FnSpec`] (a NULL `arg[i]` reads as zeros, as
//!   in CasADi), `res[k]` the k-th output field (a NULL `res[k]` is not written); `iw`, `w` and
//!   `mem` are not used (`f_work` reports no work array), the locals hold everything; returns 0;
//! - `f_work`, `f_n_in`, `f_n_out`, `f_name_in`, `f_name_out`, `f_sparsity_in`,
//!   `f_sparsity_out` (every input and output a dense column vector, in CasADi's compressed
//!   column format `{nrow, ncol, colind[ncol + 1], row[nnz]}`), `f_default_in` (0), and the
//!   memory and reference-count hooks `f_alloc_mem`, `f_init_mem`, `f_free_mem`, `f_checkout`,
//!   `f_release`, `f_incref`, `f_decref` as no-ops;
//! - `casadi_real` (`double`) and `casadi_int` (`long long int`) are macros unless already
//!   defined, as in CasADi's code; only `double` is supported (a compile-time check refuses
//!   another `casadi_real`).
//!
//! The body is the Rust back end's (`emit/function.rs`) statement for statement: both spell
//! the same plan (`emit/plan.rs`), so the locals have the same names (`m11`, `sigma1`, `xN`; a
//! traced name that is a C keyword or a `<math.h>` function gets a `_` after it, which no
//! traced name of this repository is), the same `/* --- section --- */` lines and `/* (57) */`
//! equation notes, in the same order. A fused `sincos` of the Rust code is a `sin` and a `cos` here (C99
//! has no sincos); both libraries compute each correctly rounded or within an ulp, so the
//! results agree with the Rust code's to rounding (a test of the CLI measures it). Constants
//! are the Rust code's shortest round-trip literals, which a C compiler reads back exactly
//! (GCC and Clang round decimal constants correctly). With `-ffp-contract=off` (the default of
//! GCC's ISO modes, `-std=c99`) no multiply-add is fused, as rustc never does. The body is one
//! function, however long: C compilers take it (GCC 12 at `-O2` on Panda's
//! `control_from_jets`: 4.2 s, docs/c.md), so nothing is split.

use super::plan::{plan, Expr, Plan};
use super::{EmitOptions, FnSpec, Precision};
use crate::graph::{Graph, NodeId, Op};
use std::fmt::Write as _;

/// One function emitted in C.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFunction {
    /// [`FnSpec::name`], the C function's name and the files' stem.
    pub name: String,
    /// `{name}.h`.
    pub header: String,
    /// `{name}.c`.
    pub source: String,
}

/// C keywords, the `<math.h>` functions the code calls or a user's code may, and the names the
/// emitted function uses itself: no local may take them.
const C_RESERVED: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_Bool",
    "_Complex",
    "_Imaginary",
    "sin",
    "cos",
    "tan",
    "sqrt",
    "exp",
    "log",
    "atan",
    "asin",
    "acos",
    "fabs",
    "cbrt",
    "exp2",
    "expm1",
    "log2",
    "log10",
    "log1p",
    "sinh",
    "cosh",
    "tanh",
    "asinh",
    "acosh",
    "atanh",
    "atan2",
    "pow",
    "fmod",
    "copysign",
    "fdim",
    "fma",
    "fmin",
    "fmax",
    "hypot",
    "floor",
    "ceil",
    "round",
    "trunc",
    "j0",
    "j1",
    "jn",
    "y0",
    "y1",
    "yn",
    "gamma",
    "lgamma",
    "tgamma",
    "erf",
    "erfc",
    "casadi_real",
    "casadi_int",
    "arg",
    "res",
    "iw",
    "w",
    "mem",
    "NULL",
    "errno",
    "main",
];

/// `c` as a C double constant: the shortest literal that reads back as `c` (a negative one
/// in parentheses).
///
/// # Panics
/// On a non-finite constant (generation-time error).
fn literal(c: f64, context: &str) -> String {
    assert!(
        c.is_finite(),
        "tvsmc-codegen: non-finite constant {c} in `{context}` (the traced computation \
         produced inf/NaN from constants alone; check the model parameters)"
    );
    let c = if c == 0.0 { 0.0 } else { c };
    match c < 0.0 {
        true => format!("(-{:?})", c.abs()),
        false => format!("{c:?}"),
    }
}

/// `text` as the lines of a C block comment's body (` * …`, [`super::comment_lines`]), `*/`
/// defused.
fn comment_lines(text: &str) -> String {
    super::comment_lines(" *", &text.trim_end().replace("*/", "* /"))
}

struct Body<'a> {
    g: &'a Graph,
    plan: &'a Plan,
    context: &'a str,
}

impl Body<'_> {
    fn operand(&self, id: NodeId) -> String {
        match self.g.op(id) {
            Op::Const(bits) => literal(f64::from_bits(bits), self.context),
            _ => self.plan.names[&id].clone(),
        }
    }
}

/// `spec` traced in `g` as a C header and source ([`CFunction`]; module doc). `module_doc`
/// heads the header's comment (the input layouts, as the Rust module's doc has them).
///
/// # Panics
/// On `opts.precision` other than f64 (the C back end emits `double` only), non-finite
/// constants, inputs out of the declared ranges or handles from another arena.
pub fn emit_c(g: &Graph, spec: &FnSpec, module_doc: &str, opts: &EmitOptions) -> CFunction {
    assert!(
        opts.precision == Precision::F64,
        "tvsmc-codegen: the C back end emits double precision only (`{}` asked in {})",
        spec.name,
        opts.precision.type_name()
    );
    let f = spec.name.as_str();
    let plan = plan(g, spec, opts.names, C_RESERVED, true);
    let body = Body {
        g,
        plan: &plan,
        context: f,
    };
    let upper = f.to_ascii_uppercase();
    let n_in = spec.inputs.len();
    let n_out = spec.outputs.len();

    // the function's own doc, then the convention
    let mut doc = spec.doc.trim_end().to_string();
    if !doc.is_empty() {
        doc.push_str("\n\n");
    }
    let _ = write!(doc, "Operations: {}.", plan.counts.summary());
    let args: Vec<String> = spec
        .inputs
        .iter()
        .enumerate()
        .map(|(i, (a, n))| format!("arg[{i}] = {a}[{n}]"))
        .collect();
    let outs: Vec<String> = spec
        .outputs
        .iter()
        .enumerate()
        .map(|(k, (o, v))| format!("res[{k}] = {o}[{}]", v.len()))
        .collect();
    let convention = format!(
        "CasADi's calling convention: {}; {} (matrices row-major). A NULL arg[i] reads as \
         zeros, a NULL res[k] is not written. No work array (iw, w may be NULL), no memory \
         (mem is ignored), no allocation; returns 0.",
        args.join(", "),
        outs.join(", ")
    );

    // ---- the header
    let mut h = String::new();
    let _ = writeln!(h, "/* @generated by {} — do not edit.", opts.generated_by);
    h.push_str(" *\n");
    if !module_doc.trim().is_empty() {
        h.push_str(&comment_lines(module_doc));
        h.push_str(" *\n");
    }
    let _ = writeln!(h, " * `{f}`:");
    h.push_str(&comment_lines(&doc));
    h.push_str(" *\n");
    h.push_str(&comment_lines(&convention));
    h.push_str(" */\n");
    let _ = write!(
        h,
        "#ifndef TVSMC_{upper}_H\n#define TVSMC_{upper}_H\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         #ifndef casadi_real\n#define casadi_real double\n#endif\n\n\
         #ifndef casadi_int\n#define casadi_int long long int\n#endif\n\n\
         #ifndef CASADI_SYMBOL_EXPORT\n#define CASADI_SYMBOL_EXPORT\n#endif\n\n"
    );
    let _ = writeln!(
        h,
        "/* Inputs (arg[i]) and outputs (res[k]): index and length. */"
    );
    let _ = writeln!(h, "#define {upper}_N_IN {n_in}");
    let _ = writeln!(h, "#define {upper}_N_OUT {n_out}");
    for (i, (a, n)) in spec.inputs.iter().enumerate() {
        let a = a.to_ascii_uppercase();
        let _ = writeln!(
            h,
            "#define {upper}_IN_{a} {i}\n#define {upper}_IN_{a}_LEN {n}"
        );
    }
    for (k, (o, v)) in spec.outputs.iter().enumerate() {
        let o = o.to_ascii_uppercase();
        let _ = writeln!(
            h,
            "#define {upper}_OUT_{o} {k}\n#define {upper}_OUT_{o}_LEN {}",
            v.len()
        );
    }
    let sig = |name: &str, ret: &str, params: &str| {
        format!("CASADI_SYMBOL_EXPORT {ret} {f}{name}({params})")
    };
    let decls = [
        sig(
            "",
            "int",
            "const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w, int mem",
        ),
        sig(
            "_work",
            "int",
            "casadi_int *sz_arg, casadi_int *sz_res, casadi_int *sz_iw, casadi_int *sz_w",
        ),
        sig("_n_in", "casadi_int", "void"),
        sig("_n_out", "casadi_int", "void"),
        sig("_name_in", "const char *", "casadi_int i"),
        sig("_name_out", "const char *", "casadi_int i"),
        sig("_sparsity_in", "const casadi_int *", "casadi_int i"),
        sig("_sparsity_out", "const casadi_int *", "casadi_int i"),
        sig("_default_in", "casadi_real", "casadi_int i"),
        sig("_alloc_mem", "int", "void"),
        sig("_init_mem", "int", "int mem"),
        sig("_free_mem", "void", "int mem"),
        sig("_checkout", "int", "void"),
        sig("_release", "void", "int mem"),
        sig("_incref", "void", "void"),
        sig("_decref", "void", "void"),
    ];
    h.push('\n');
    for d in &decls {
        let _ = writeln!(h, "{d};");
    }
    let _ = write!(
        h,
        "\n#ifdef __cplusplus\n}} /* extern \"C\" */\n#endif\n\n#endif /* TVSMC_{upper}_H */\n"
    );

    // ---- the source
    let mut c = String::new();
    let _ = writeln!(c, "/* @generated by {} — do not edit.", opts.generated_by);
    let _ = writeln!(
        c,
        " *\n * `{f}` in C99 ({f}.h has its doc and the calling convention): one statement per\n \
         * traced operation, in the order and with the names of the Rust emission. */"
    );
    let _ = write!(c, "#include <math.h>\n\n#include \"{f}.h\"\n\n");
    let _ = writeln!(
        c,
        "/* The code is double precision: a casadi_real of another size does not compile. */\n\
         typedef char {f}_real_is_double[sizeof(casadi_real) == sizeof(double) ? 1 : -1];\n"
    );
    // sparsity patterns: one dense column per distinct length, in order of first use
    let mut lengths: Vec<usize> = Vec::new();
    for n in spec
        .inputs
        .iter()
        .map(|(_, n)| *n)
        .chain(spec.outputs.iter().map(|(_, v)| v.len()))
    {
        if !lengths.contains(&n) {
            lengths.push(n);
        }
    }
    let pattern = |n: usize| lengths.iter().position(|&m| m == n).expect("listed");
    let _ = writeln!(
        c,
        "/* Sparsity patterns (CasADi's compressed column format {{nrow, ncol, colind[ncol + 1], \
         row[nnz]}}): dense columns. */"
    );
    for (j, &n) in lengths.iter().enumerate() {
        let mut values: Vec<String> = vec![n.to_string(), "1".into(), "0".into(), n.to_string()];
        values.extend((0..n).map(|r| r.to_string()));
        let _ = write!(
            c,
            "static const casadi_int {f}_s{j}[{}] = {{\n{}}};\n",
            values.len(),
            wrapped(&values, "  ")
        );
    }
    // the inputs the body reads, and the zeros a NULL one reads as
    let read: Vec<bool> = (0..n_in)
        .map(|i| {
            plan.steps
                .iter()
                .any(|s| matches!(s.expr, Expr::Input { arg, .. } if arg == i))
        })
        .collect();
    let zeros = spec
        .inputs
        .iter()
        .zip(&read)
        .filter(|(_, &r)| r)
        .map(|((_, n), _)| *n)
        .max()
        .unwrap_or(0);
    if zeros > 0 {
        let _ = writeln!(
            c,
            "\n/* What a NULL input reads as. */\nstatic const casadi_real {f}_zeros[{zeros}] = {{0}};"
        );
    }
    let _ = write!(c, "\n{} {{\n", decls[0]);
    for (i, (a, _)) in spec.inputs.iter().enumerate() {
        if read[i] {
            let _ = writeln!(
                c,
                "  const casadi_real *{a} = arg[{i}] ? arg[{i}] : {f}_zeros;"
            );
        }
    }
    c.push_str("  (void)iw;\n  (void)w;\n  (void)mem;\n");
    for step in &plan.steps {
        if let Some(title) = &step.section {
            let _ = writeln!(c, "  /* --- {} --- */", title.replace("*/", "* /"));
        }
        let lhs = &plan.names[&step.defs[0]];
        let op = |a: NodeId| body.operand(a);
        let mut line = match step.expr {
            Expr::Input { arg, index } => {
                format!("const casadi_real {lhs} = {}[{index}];", spec.inputs[arg].0)
            }
            Expr::Add(a, b) => format!("const casadi_real {lhs} = {} + {};", op(a), op(b)),
            Expr::Sub(a, b) => format!("const casadi_real {lhs} = {} - {};", op(a), op(b)),
            Expr::Mul(a, b) => format!("const casadi_real {lhs} = {} * {};", op(a), op(b)),
            Expr::Div(a, b) => format!("const casadi_real {lhs} = {} / {};", op(a), op(b)),
            Expr::Neg(a) => format!("const casadi_real {lhs} = -{};", op(a)),
            Expr::Un(func, a) => {
                format!("const casadi_real {lhs} = {}({});", func.libm_name(), op(a))
            }
            Expr::Bin(func, a, b) => format!(
                "const casadi_real {lhs} = {}({}, {});",
                func.libm_name(),
                op(a),
                op(b)
            ),
            Expr::SinCos(a) => {
                let cos = &plan.names[&step.defs[1]];
                let a = op(a);
                format!(
                    "const casadi_real {lhs} = sin({a});\n  const casadi_real {cos} = cos({a});"
                )
            }
        };
        if let Some(eqs) = &step.equations {
            let _ = write!(line, " /* {} */", eqs.replace("*/", "* /"));
        }
        let _ = writeln!(c, "  {line}");
    }
    for (k, (_, vals)) in spec.outputs.iter().enumerate() {
        let _ = writeln!(c, "  if (res[{k}]) {{");
        for (i, v) in vals.iter().enumerate() {
            let _ = writeln!(c, "    res[{k}][{i}] = {};", body.operand(v.id()));
        }
        c.push_str("  }\n");
    }
    c.push_str("  return 0;\n}\n");

    // the interface CasADi reads
    let _ = write!(
        c,
        "\n{} {{\n  if (sz_arg) *sz_arg = {n_in};\n  if (sz_res) *sz_res = {n_out};\n  \
         if (sz_iw) *sz_iw = 0;\n  if (sz_w) *sz_w = 0;\n  return 0;\n}}\n",
        decls[1]
    );
    let _ = write!(c, "\n{} {{\n  return {n_in};\n}}\n", decls[2]);
    let _ = write!(c, "\n{} {{\n  return {n_out};\n}}\n", decls[3]);
    let switch = |decl: &str, cases: Vec<String>, default: &str| {
        let mut s = format!("\n{decl} {{\n  switch (i) {{\n");
        for (k, v) in cases.iter().enumerate() {
            let _ = writeln!(s, "    case {k}: return {v};");
        }
        let _ = write!(s, "    default: return {default};\n  }}\n}}\n");
        s
    };
    c.push_str(&switch(
        &decls[4],
        spec.inputs
            .iter()
            .map(|(a, _)| format!("\"{a}\""))
            .collect(),
        "0",
    ));
    c.push_str(&switch(
        &decls[5],
        spec.outputs
            .iter()
            .map(|(o, _)| format!("\"{o}\""))
            .collect(),
        "0",
    ));
    c.push_str(&switch(
        &decls[6],
        spec.inputs
            .iter()
            .map(|(_, n)| format!("{f}_s{}", pattern(*n)))
            .collect(),
        "0",
    ));
    c.push_str(&switch(
        &decls[7],
        spec.outputs
            .iter()
            .map(|(_, v)| format!("{f}_s{}", pattern(v.len())))
            .collect(),
        "0",
    ));
    let _ = write!(c, "\n{} {{\n  (void)i;\n  return 0;\n}}\n", decls[8]);
    let _ = write!(
        c,
        "\n/* No memory, no reference count: the hooks CasADi may call do nothing. */\n\
         {} {{\n  return 0;\n}}\n\n\
         {} {{\n  (void)mem;\n  return 0;\n}}\n\n\
         {} {{\n  (void)mem;\n}}\n\n\
         {} {{\n  return 0;\n}}\n\n\
         {} {{\n  (void)mem;\n}}\n\n\
         {} {{\n}}\n\n\
         {} {{\n}}\n",
        decls[9], decls[10], decls[11], decls[12], decls[13], decls[14], decls[15]
    );
    CFunction {
        name: f.to_string(),
        header: h,
        source: c,
    }
}

/// `values`, `, `-separated, wrapped to lines of about 100 columns starting with `indent`, each
/// line ending in a newline.
fn wrapped(values: &[String], indent: &str) -> String {
    let mut s = String::new();
    let mut line = String::new();
    for (k, v) in values.iter().enumerate() {
        let item = match k + 1 == values.len() {
            true => v.clone(),
            false => format!("{v},"),
        };
        if !line.is_empty() && indent.len() + line.len() + 1 + item.len() > 100 {
            let _ = writeln!(s, "{indent}{line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&item);
    }
    if !line.is_empty() {
        let _ = writeln!(s, "{indent}{line}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::TracedModule;
    use crate::graph;
    use crate::sym::Sym;
    use tvsmc_core::real::Real;

    /// A small traced function with names, sections, equations, a sin/cos pair, a constant
    /// output and an unread input.
    fn demo() -> TracedModule {
        graph::reset();
        let q = Sym::input(0, 0, 0.3).named("q0");
        let p = Sym::input(0, 1, 0.4);
        Sym::section("first (1)");
        let a = (q * p).named_eq("m11", "(57)");
        let b = (q + p * -2.5).named("int"); // a C keyword
        Sym::section("second");
        let s = (a.sin() * b + a.cos() * 1e-7).named_eq("sigma1", "(35)");
        let spec = FnSpec {
            name: "demo".into(),
            doc: "A demo.".into(),
            inputs: vec![("q".into(), 2), ("unused".into(), 3)],
            out_struct: "Demo".into(),
            outputs: vec![
                ("y".into(), vec![s, a]),
                ("z".into(), vec![Sym::constant(-0.5), b, p]),
            ],
        };
        TracedModule {
            doc: "Module doc.".into(),
            groups: vec![(graph::take(), vec![spec])],
        }
    }

    /// Deterministic, and the Rust text's named locals, section lines and equation notes in the
    /// same order (a C keyword gets a `_`).
    #[test]
    fn c_is_deterministic_and_has_the_rust_names() {
        let opts = EmitOptions::default();
        let (a, b) = (demo().emit_c(&opts), demo().emit_c(&opts));
        assert_eq!(a, b);
        let [f] = &a[..] else { panic!("one function") };
        let rust = demo().emit(&opts).code;
        let c = &f.source;
        let lets: Vec<&str> = rust
            .lines()
            .filter_map(|l| l.trim().strip_prefix("let "))
            .collect();
        let locals: Vec<&str> = c
            .lines()
            .filter_map(|l| l.trim().strip_prefix("const casadi_real "))
            .filter(|l| !l.starts_with('*'))
            .collect();
        let name = |s: &str| s.split([' ', '=']).next().unwrap().to_string();
        let mut rust_names: Vec<String> = Vec::new();
        for l in &lets {
            match l.strip_prefix('(') {
                Some(pair) => {
                    let (s, rest) = pair.split_once(", ").unwrap();
                    rust_names.push(s.into());
                    rust_names.push(rest.split(')').next().unwrap().into());
                }
                None => rust_names.push(name(l)),
            }
        }
        let c_names: Vec<String> = locals.iter().map(|l| name(l)).collect();
        let rust_names: Vec<String> = rust_names
            .into_iter()
            .map(|n| if n == "int" { "int_".into() } else { n })
            .collect();
        assert_eq!(c_names, rust_names, "{c}\n{rust}");
        for want in ["m11", "sigma1", "q0", "int_"] {
            assert!(c_names.iter().any(|n| n == want), "{want} in {c_names:?}");
        }
        for want in [
            "  /* --- first (1) --- */\n  const casadi_real m11 = q0 * x1; /* (57) */\n",
            "  /* --- second --- */\n",
            "= sin(m11);\n  const casadi_real ",
            " = cos(m11);\n",
            "1e-7",
            "(-2.5)",
            "    res[1][0] = (-0.5);\n",
            "  if (res[0]) {\n",
            "const casadi_real *q = arg[0] ? arg[0] : demo_zeros;",
            "static const casadi_int demo_s0[6] = {\n  2, 1, 0, 2, 0, 1\n};",
            "    case 1: return \"unused\";",
        ] {
            assert!(c.contains(want), "no {want:?} in\n{c}");
        }
        assert!(!c.contains("*unused ="), "an unread input is not declared");
        assert!(rust.contains("// --- first (1) ---") && rust.contains("// (57)"));
        assert!(f.header.contains("Module doc.") && f.header.contains("A demo."));
        assert!(f.header.contains("#define DEMO_IN_UNUSED_LEN 3"));
        assert_eq!(c.matches("#include <").count(), 1, "only <math.h>");
        assert!(c.contains("#include <math.h>"));
    }

    /// With names off, every local is `xN` and there is no comment in the body.
    #[test]
    fn names_off_gives_x_n_and_no_comment() {
        let opts = EmitOptions {
            names: false,
            ..EmitOptions::default()
        };
        let f = &demo().emit_c(&opts)[0];
        let body = &f.source[f.source.find("int demo(").unwrap()..];
        let body = &body[..body.find("\n}\n").unwrap()];
        assert!(!body.contains("/*") && !body.contains("m11"), "{body}");
        assert!(body.contains("const casadi_real x2 = x0 * x1;"), "{body}");
    }

    #[test]
    fn literals_round_trip() {
        for c in [
            1.0,
            0.1,
            -0.5,
            1e-300,
            1e300,
            123456.789,
            -0.0,
            5e-324,
            f64::MAX,
        ] {
            let t = literal(c, "t");
            let back: f64 = t
                .trim_start_matches("(-")
                .trim_end_matches(')')
                .parse()
                .unwrap();
            let back = if t.starts_with("(-") { -back } else { back };
            assert_eq!(back, if c == 0.0 { 0.0 } else { c }, "{t}");
            assert!(
                t.contains('.') || t.contains('e'),
                "{t} is a floating constant"
            );
        }
    }

    #[test]
    #[should_panic(expected = "double precision only")]
    fn single_precision_is_refused() {
        demo().emit_c(&EmitOptions {
            precision: Precision::F32,
            ..EmitOptions::default()
        });
    }
}
