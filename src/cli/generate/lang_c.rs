//! `tvsmc generate --lang c`: the crate also gets a `c/` directory with the stateless maps in
//! C99 (`tvsmc_codegen::emit::c`: CasADi's calling convention, only `<math.h>`, no
//! allocation) and a C self-check:
//!
//! - `c/<function>.h`, `c/<function>.c` for each function of the crate's `src/lib.rs` (a
//!   robot: `gains_from_jets`, `control_from_jets`, `t_rate_from_jets`; the arm: `gains`,
//!   `control`, `gains_from_jets`, `t_rate_from_jets`), from the same trace as the Rust code;
//! - `c/selfcheck.c` ([`SELFCHECK`]): the self-check's recorded points (the same
//!   `Recorded` inputs as `tests/selfcheck.rs`), the values the Rust code computes there (the
//!   graph interpreter, `TracedModule::eval`, which is the emitted Rust bit for bit) and the
//!   numeric path's; it calls each C function at each point and exits 0 when every entry agrees
//!   with the Rust code to [`C_TOLERANCE`] and with the numeric path to the Rust self-check's
//!   [`super::F64_TOLERANCE`], both with the [`super::FLOOR`] scheme of the parent module's doc
//!   ("Tolerance"); it prints the worst error of each output, then checks the CasADi
//!   interface (sizes, sparsity, a NULL output not written). Build and run:
//!   `cd c && cc -std=c99 -O1 *.c -lm && ./a.out`.
//!
//! f64 only: `--lang c --precision f32` is refused (the C back end emits `double`, and the
//! interpreter that gives the Rust code's values is f64).

use super::{literals, Check, CliError, Recorded, F64_TOLERANCE, FLOOR, REPORT_MARK};
use std::fmt::Write as _;
use tvsmc_codegen::{EmitOptions, TracedModule};

/// The directory of the C files, relative to the crate.
pub const C_DIR: &str = "c";

/// The C self-check, relative to the crate.
pub const SELFCHECK: &str = "c/selfcheck.c";

/// The C code's tolerance against the Rust code at the recorded points (relative, with the
/// [`FLOOR`] scheme): 1e-13, about 450 units of f64 roundoff. Both evaluate the same
/// operations in the same order; they differ where the C library's `sin`, `cos`, `acos`, …
/// round differently from Rust's `libm` (an ulp at most each), as amplified by what follows.
pub const C_TOLERANCE: f64 = 1e-13;

/// The C files of the crate (paths relative to it): each function's header and source, then
/// [`SELFCHECK`] over `points` for the functions of `checks`.
pub(super) fn c_files(
    traced: &TracedModule,
    opts: &EmitOptions,
    checks: &[Check],
    points: &[Recorded],
) -> Result<Vec<(String, String)>, CliError> {
    let mut files = Vec::new();
    for f in traced.emit_c(opts) {
        files.push((format!("{C_DIR}/{}.h", f.name), f.header));
        files.push((format!("{C_DIR}/{}.c", f.name), f.source));
    }
    files.push((SELFCHECK.into(), selfcheck_c(traced, checks, points)?));
    Ok(files)
}

/// `v` as a C array initializer's lines (shortest round-trip literals, which C reads back).
fn initializer(v: &[f64], indent: &str) -> String {
    literals(v, indent)
}

/// A function's outputs at one point: field name and values, in order.
type Outputs = Vec<(String, Vec<f64>)>;

/// The text of [`SELFCHECK`].
fn selfcheck_c(
    traced: &TracedModule,
    checks: &[Check],
    points: &[Recorded],
) -> Result<String, CliError> {
    let first = points
        .first()
        .ok_or_else(|| CliError::Check("no recorded point".into()))?;
    let input = |p: &Recorded, name: &str| -> Result<Vec<f64>, CliError> {
        p.inputs
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.clone())
            .ok_or_else(|| CliError::Check(format!("no input {name} recorded at {}", p.at)))
    };
    let output = |p: &Recorded, name: &str| -> Result<Vec<f64>, CliError> {
        p.outputs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
            .ok_or_else(|| CliError::Check(format!("no output {name} recorded at {}", p.at)))
    };
    // the Rust code's values at every point: rust[check][point] = [(field, values)]
    let mut rust: Vec<Vec<Outputs>> = Vec::new();
    for check in checks {
        let spec = traced
            .spec(check.function)
            .ok_or_else(|| CliError::Check(format!("no traced function {}", check.function)))?;
        let names: Vec<&str> = spec.inputs.iter().map(|(a, _)| a.as_str()).collect();
        if names != check.args {
            return Err(CliError::Check(format!(
                "{}: traced inputs {names:?}, the self-check's {:?}",
                check.function, check.args
            )));
        }
        let mut at = Vec::new();
        for p in points {
            let args: Vec<Vec<f64>> = names
                .iter()
                .map(|a| input(p, a))
                .collect::<Result<_, _>>()?;
            let slices: Vec<&[f64]> = args.iter().map(Vec::as_slice).collect();
            let values = traced
                .eval(check.function, &slices)
                .expect("the function was found above");
            at.push(values);
        }
        rust.push(at);
    }

    let n = points.len();
    let mut s = format!(
        "/* {REPORT_MARK}\n\
         *\n\
         * The C self-check: each C function of this directory at the {n} points of\n\
         * tests/selfcheck.rs, against the values the Rust code (src/lib.rs) computes there\n\
         * (tolerance C_TOLERANCE) and the numeric path's (NUMERIC_TOLERANCE), entry i of an\n\
         * output passing when |got - e_i| <= tol * max(|e_i|, FLOOR * max_j |e_j|). Prints the\n\
         * worst error of each output; exits 0 when all pass. Then the CasADi interface: the\n\
         * sizes, the sparsity patterns, a NULL output not written.\n\
         *\n\
         *   cd c && cc -std=c99 -O1 *.c -lm && ./a.out\n\
         */\n\
         #include <math.h>\n\
         #include <stdio.h>\n\
         #include <string.h>\n\n"
    );
    for check in checks {
        let _ = writeln!(s, "#include \"{}.h\"", check.function);
    }
    let _ = write!(
        s,
        "\n#define C_TOLERANCE {C_TOLERANCE:e}\n\
         #define NUMERIC_TOLERANCE {F64_TOLERANCE:e}\n\
         #define FLOOR {FLOOR:e}\n\
         #define POINTS {n}\n\n\
         static const char *const at[POINTS] = {{\n"
    );
    for p in points {
        let _ = writeln!(s, "  {:?},", p.at);
    }
    s.push_str("};\n");
    let array = |s: &mut String, name: &str, rows: &[Vec<f64>]| {
        let _ = writeln!(
            s,
            "\nstatic const double {name}[POINTS][{}] = {{",
            rows[0].len()
        );
        for r in rows {
            let _ = write!(s, "  {{\n{}  }},\n", initializer(r, "    "));
        }
        s.push_str("};\n");
    };
    for (name, _) in &first.inputs {
        let rows: Vec<Vec<f64>> = points
            .iter()
            .map(|p| input(p, name))
            .collect::<Result<_, _>>()?;
        array(&mut s, &format!("in_{name}"), &rows);
    }
    for (check, at) in checks.iter().zip(&rust) {
        for (k, o) in check.outputs.iter().enumerate() {
            let f = check.function;
            let rows: Vec<Vec<f64>> = at.iter().map(|v| v[k].1.clone()).collect();
            if at.iter().any(|v| v[k].0 != *o) {
                return Err(CliError::Check(format!("{f}: output {k} is not {o}")));
            }
            array(&mut s, &format!("rust_{f}_{o}"), &rows);
            let rows: Vec<Vec<f64>> = points
                .iter()
                .map(|p| output(p, &format!("{f}_{o}")))
                .collect::<Result<_, _>>()?;
            array(&mut s, &format!("numeric_{f}_{o}"), &rows);
        }
    }
    s.push_str(
        r#"
static int failures = 0;

/* Entry by entry: |got - e_i| / max(|e_i|, FLOOR * max_j |e_j|) (NaN: infinite); the worst
 * kept in *worst, a line printed for each of the first 20 entries above tol. */
static void compare(const char *function, const char *output, int point, const double *got,
                    const double *expected, int len, double tol, double *worst) {
  double largest = 0.0;
  int i;
  for (i = 0; i < len; i++) {
    largest = fmax(largest, fabs(expected[i]));
  }
  for (i = 0; i < len; i++) {
    double scale = fmax(fmax(fabs(expected[i]), FLOOR * largest), 2.2250738585072014e-308);
    double err = fabs(got[i] - expected[i]) / scale;
    if (err != err) {
      err = INFINITY;
    }
    if (err > *worst) {
      *worst = err;
    }
    if (err > tol) {
      if (failures < 20) {
        printf("FAIL %s: %s[%d] at %s: got %.17g, expected %.17g (error %.2e, tolerance %.0e)\n",
               function, output, i, at[point], got[i], expected[i], err, tol);
      }
      failures++;
    }
  }
}

/* f's sizes and sparsity agree with the lengths, and f_work asks for no work array. */
static void interface(const char *function, casadi_int n_in, casadi_int n_out,
                      const casadi_int *in_len, const casadi_int *out_len,
                      int (*work)(casadi_int *, casadi_int *, casadi_int *, casadi_int *),
                      const casadi_int *(*sparsity_in)(casadi_int),
                      const casadi_int *(*sparsity_out)(casadi_int)) {
  casadi_int sz_arg = -1, sz_res = -1, sz_iw = -1, sz_w = -1, i, k;
  if (work(&sz_arg, &sz_res, &sz_iw, &sz_w) != 0 || sz_arg != n_in || sz_res != n_out ||
      sz_iw != 0 || sz_w != 0) {
    printf("FAIL %s_work\n", function);
    failures++;
  }
  for (k = 0; k < n_in + n_out; k++) {
    const casadi_int *sp = k < n_in ? sparsity_in(k) : sparsity_out(k - n_in);
    casadi_int len = k < n_in ? in_len[k] : out_len[k - n_in];
    int ok = sp != 0 && sp[0] == len && sp[1] == 1 && sp[2] == 0 && sp[3] == len;
    for (i = 0; ok && i < len; i++) {
      ok = sp[4 + i] == i;
    }
    if (!ok) {
      printf("FAIL %s: sparsity of %s %d\n", function, k < n_in ? "input" : "output",
             (int)(k < n_in ? k : k - n_in));
      failures++;
    }
  }
  if (sparsity_in(n_in) != 0 || sparsity_out(n_out) != 0) {
    printf("FAIL %s: a sparsity past the last input or output\n", function);
    failures++;
  }
}
"#,
    );
    for check in checks {
        let f = check.function;
        let upper = f.to_ascii_uppercase();
        let outs = &check.outputs;
        let _ = write!(
            s,
            "\n/* {f}: every point against the Rust code and the numeric path, then a call with \
             only\n * its last output wanted. */\nstatic void check_{f}(void) {{\n"
        );
        let _ = writeln!(
            s,
            "  static const char *const outputs[{}] = {{{}}};",
            outs.len(),
            outs.iter()
                .map(|o| format!("\"{o}\""))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            s,
            "  double worst_rust[{0}] = {{0}}, worst_numeric[{0}] = {{0}};",
            outs.len()
        );
        for o in outs.iter() {
            let _ = writeln!(
                s,
                "  double {o}[{upper}_OUT_{}_LEN];",
                o.to_ascii_uppercase()
            );
        }
        let last = outs.last().expect("an output");
        let _ = writeln!(
            s,
            "  double {last}_again[{upper}_OUT_{}_LEN];",
            last.to_ascii_uppercase()
        );
        let _ = writeln!(s, "  double *res[{upper}_N_OUT] = {{{}}};", outs.join(", "));
        let _ = writeln!(
            s,
            "  double *last_only[{upper}_N_OUT] = {{{}}};",
            outs.iter()
                .enumerate()
                .map(|(k, o)| match k + 1 == outs.len() {
                    true => format!("{o}_again"),
                    false => "0".into(),
                })
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            s,
            "  const casadi_int in_len[{upper}_N_IN] = {{{}}};",
            check
                .args
                .iter()
                .map(|a| format!("{upper}_IN_{}_LEN", a.to_ascii_uppercase()))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            s,
            "  const casadi_int out_len[{upper}_N_OUT] = {{{}}};",
            outs.iter()
                .map(|o| format!("{upper}_OUT_{}_LEN", o.to_ascii_uppercase()))
                .collect::<Vec<_>>()
                .join(", ")
        );
        s.push_str("  int p, k;\n  for (p = 0; p < POINTS; p++) {\n");
        let _ = writeln!(
            s,
            "    const double *arg[{upper}_N_IN] = {{{}}};",
            check
                .args
                .iter()
                .map(|a| format!("in_{a}[p]"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(
            s,
            "    if ({f}(arg, res, 0, 0, 0) != 0) {{\n      printf(\"FAIL {f} returned non-zero\\n\");\n      failures++;\n    }}"
        );
        for (k, o) in outs.iter().enumerate() {
            let _ = writeln!(
                s,
                "    compare(\"{f}\", \"{o}\", p, {o}, rust_{f}_{o}[p], out_len[{k}], \
                 C_TOLERANCE, &worst_rust[{k}]);\n    \
                 compare(\"{f}\", \"{o}\", p, {o}, numeric_{f}_{o}[p], out_len[{k}], \
                 NUMERIC_TOLERANCE, &worst_numeric[{k}]);"
            );
        }
        let _ = write!(
            s,
            "    memset({last}_again, 0, sizeof {last}_again);\n    \
             if ({f}(arg, last_only, 0, 0, 0) != 0 || memcmp({last}, {last}_again, sizeof \
             {last}) != 0) {{\n      \
             printf(\"FAIL {f}: with only its last output wanted\\n\");\n      \
             failures++;\n    }}\n  }}\n"
        );
        let _ = write!(
            s,
            "  printf(\"{f}: worst error per output against the Rust code (tolerance %.0e) | the \
             numeric path (%.0e):\", C_TOLERANCE, NUMERIC_TOLERANCE);\n  \
             for (k = 0; k < {upper}_N_OUT; k++) {{\n    \
             printf(\" %s %.2e | %.2e%s\", outputs[k], worst_rust[k], worst_numeric[k], k + 1 < \
             {upper}_N_OUT ? \",\" : \"\\n\");\n  }}\n  \
             if ({f}_n_in() != {upper}_N_IN || {f}_n_out() != {upper}_N_OUT || \
             strcmp({f}_name_in(0), \"{}\") != 0 || strcmp({f}_name_out(0), \"{}\") != 0 || \
             {f}_name_in({upper}_N_IN) != 0) {{\n    \
             printf(\"FAIL {f}: n_in, n_out or names\\n\");\n    failures++;\n  }}\n  \
             interface(\"{f}\", {upper}_N_IN, {upper}_N_OUT, in_len, out_len, {f}_work, \
             {f}_sparsity_in, {f}_sparsity_out);\n}}\n",
            check.args[0], outs[0]
        );
    }
    s.push_str("\nint main(void) {\n");
    for check in checks {
        let _ = writeln!(s, "  check_{}();", check.function);
    }
    s.push_str(
        "  if (failures > 0) {\n    printf(\"%d failures\\n\", failures);\n    return 1;\n  }\n  \
         printf(\"ok\\n\");\n  return 0;\n}\n",
    );
    Ok(s)
}
