//! Scale study (issue 5): the generator on a planar n-link arm, n = 2 … max, μ = (2, …, 2).
//!
//!     cargo run --release -p tvsmc-codegen --example scale -- \
//!         [--min 2] [--max 6] [--out out/scale] [--split N|none] [--no-one-body] [--callgrind]
//!
//! For each n, two emissions of `targets::nlink_with(n, …)`:
//! - *split*: the emitter's default (or `--split N`): bodies longer than N statements are split
//!   into `#[inline(never)]` parts (see `tvsmc_codegen::EmitOptions`); this is what
//!   `targets::nlink(n)` and build.rs emit;
//! - *one body*: `split_at: None`, every function one straight-line body (skipped with
//!   `--no-one-body`; identical to *split* when no body is long enough to split).
//!
//! Per emission:
//! 1. trace + emit is timed (wall clock, median of 5 runs for n ≤ 4, of 3 above) and the
//!    operation counts per function are read from the emitted report;
//! 2. the code goes to `OUT/nN/<split|one>/gen.rs`, with a benchmark wrapper `main.rs`: a
//!    `std`-backed `libm` shim, `mod gen { include!("gen.rs") }`, and a `main` that keeps every
//!    emitted function alive, prints one evaluation of each known function and times it (the
//!    inputs pass through `black_box` by value, so that no constant is folded into the code,
//!    and the functions are called through opaque fn pointers, so that none is inlined);
//! 3. the wrapper is compiled with `rustc --edition 2021 -C opt-level=3 -C codegen-units=1`
//!    (the binary that is timed) and, for *split*, again with `-C codegen-units=4` (the
//!    workspace's release profile); rustc's wall clock and CPU time are recorded;
//! 4. the binary runs: every checked result must equal the numeric path (`tvsmc-core`) to a
//!    relative 1e-10; ns per evaluation: median over 3 runs (the two variants' binaries
//!    alternating) of the median of 15 repeats of ≥ 10 ms each (the minimum goes to the CSV);
//! 5. with `--callgrind`, the binary also runs under `valgrind --tool=callgrind`: instructions
//!    per evaluation of each function (inclusive of the libm calls), a measure that does not
//!    depend on the machine's load.
//!
//! Prints a Markdown table and writes `OUT/scale.csv`, `OUT/scale.md`, `OUT/scale.png` and
//! `OUT/scale.svg`. One rustc runs at a time (the machine has two cores).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use plotters::prelude::*;
use tvsmc_codegen::emit::{EmitOptions, DEFAULT_SPLIT_AT};
use tvsmc_core::jet::Jet;
use tvsmc_core::layout;
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::numeric::{analyze, gains_at, gains_from_jets, GainsAt, Structure};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::{JointReference, JointSine};
use tvsmc_core::sliding::{continuous, Channel};

/// Sample time of the correctness check.
const T_CHECK: f64 = 1.3;
/// Joint jets given to `*_from_jets` in the benchmark (taken along the reference).
const Q_SAMPLES: usize = 64;
/// Largest relative difference (absolute near 0) between the generated and numeric paths.
const TOL: f64 = 1e-10;
/// Repeats of each timing in the wrapper (median reported).
const REPS: usize = 15;
/// Runs of each timed binary (the median of the per-run medians is reported).
const RUNS: usize = 3;
/// The functions the wrapper knows how to call and check, in table order.
const KNOWN: [&str; 4] = ["gains", "control", "gains_from_jets", "t_rate_from_jets"];

struct Args {
    min: usize,
    max: usize,
    out: PathBuf,
    split: Option<usize>,
    one_body: bool,
    callgrind: bool,
}

fn parse_args() -> Args {
    let mut a = Args {
        min: 2,
        max: 6,
        out: PathBuf::from("out/scale"),
        split: Some(DEFAULT_SPLIT_AT),
        one_body: true,
        callgrind: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .unwrap_or_else(|| fail(&format!("{flag} needs a value")))
        };
        let number = |v: String, f: &str| -> usize {
            v.parse()
                .unwrap_or_else(|_| fail(&format!("{f}: {v:?} is not a number")))
        };
        match flag.as_str() {
            "--min" => a.min = number(value(), "--min"),
            "--max" => a.max = number(value(), "--max"),
            "--out" => a.out = PathBuf::from(value()),
            "--split" => {
                let v = value();
                a.split = (v != "none").then(|| number(v, "--split"));
            }
            "--no-one-body" => a.one_body = false,
            "--callgrind" => a.callgrind = true,
            "-h" | "--help" => {
                println!(
                    "usage: scale [--min 2] [--max 6] [--out out/scale] [--split N|none] \
                     [--no-one-body] [--callgrind]"
                );
                std::process::exit(0);
            }
            other => fail(&format!("unknown argument {other:?} (try --help)")),
        }
    }
    if a.min < 2 || a.max < a.min {
        fail("need 2 <= --min <= --max");
    }
    a
}

fn fail(msg: &str) -> ! {
    eprintln!("scale: {msg}");
    std::process::exit(2)
}

/// Operation counts of one emitted function, from the report.
#[derive(Clone, Debug, Default, PartialEq)]
struct FnCounts {
    nodes: usize,
    flops: usize,
    trans: usize,
}

/// One compile of one emission.
#[derive(Clone, Debug)]
struct Compile {
    cgu: u32,
    wall_s: f64,
    cpu_s: f64,
}

/// One emission of one n: generated, compiled, run.
#[derive(Clone, Debug)]
struct Build {
    emit_ms: f64,
    /// `let` statements in the file (all functions, parts included).
    stmts: usize,
    /// `#[inline(never)]` parts (0 when nothing is split).
    parts: usize,
    code_bytes: usize,
    compiles: Vec<Compile>,
    /// The codegen-units = 1 binary.
    bin: PathBuf,
    /// Per function, per run of the binary: (median, minimum) over its repeats, ns/eval.
    runs: BTreeMap<String, Vec<(f64, f64)>>,
    /// ns per evaluation by function: median over the runs of the per-run medians.
    ns: BTreeMap<String, f64>,
    /// Smallest ns per evaluation seen, by function.
    ns_min: BTreeMap<String, f64>,
    /// Instructions per evaluation by function (callgrind, with `--callgrind`).
    ir: BTreeMap<String, f64>,
    /// Largest relative difference against the numeric path, over all checked functions.
    max_diff: f64,
}

impl Build {
    fn rustc(&self, cgu: u32) -> Option<&Compile> {
        self.compiles.iter().find(|c| c.cgu == cgu)
    }
}

/// One n of the study.
struct Row {
    n: usize,
    mu: Vec<usize>,
    /// Emitted functions in order, with their counts.
    counts: Vec<(String, FnCounts)>,
    split: Build,
    one: Option<Build>,
    /// 1-minute load average when this n started and when it finished.
    load: [f64; 2],
}

/// Report rows `| `name` | inputs | outputs | nodes | add | mul | div | trans | flops |`.
fn parse_report(report: &str) -> Vec<(String, FnCounts)> {
    let mut out = Vec::new();
    for line in report.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() != 11 || !cells[1].starts_with('`') {
            continue;
        }
        let name = cells[1].trim_matches('`').to_string();
        let num = |c: usize| -> usize {
            cells[c]
                .parse()
                .unwrap_or_else(|_| fail(&format!("report cell {:?} of {name}", cells[c])))
        };
        let c = FnCounts {
            nodes: num(4),
            trans: num(8),
            flops: num(9),
        };
        out.push((name, c));
    }
    if out.is_empty() {
        fail(&format!("no function rows in the report:\n{report}"));
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn array_lit(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// Every libm function the emitter can call (`graph::Func`, `graph::Func2`), on `std`.
const LIBM_SHIM: &str = "\
/// The `libm` functions the emitted code may call, on `std` (glibc) instead of the `libm` crate.
#[allow(dead_code)]
mod libm {
    #[inline] pub fn sincos(x: f64) -> (f64, f64) { x.sin_cos() }
    #[inline] pub fn sin(x: f64) -> f64 { x.sin() }
    #[inline] pub fn cos(x: f64) -> f64 { x.cos() }
    #[inline] pub fn tan(x: f64) -> f64 { x.tan() }
    #[inline] pub fn sqrt(x: f64) -> f64 { x.sqrt() }
    #[inline] pub fn exp(x: f64) -> f64 { x.exp() }
    #[inline] pub fn log(x: f64) -> f64 { x.ln() }
    #[inline] pub fn atan(x: f64) -> f64 { x.atan() }
    #[inline] pub fn asin(x: f64) -> f64 { x.asin() }
    #[inline] pub fn acos(x: f64) -> f64 { x.acos() }
    #[inline] pub fn fabs(x: f64) -> f64 { x.abs() }
    #[inline] pub fn cbrt(x: f64) -> f64 { x.cbrt() }
    #[inline] pub fn exp2(x: f64) -> f64 { x.exp2() }
    #[inline] pub fn expm1(x: f64) -> f64 { x.exp_m1() }
    #[inline] pub fn log2(x: f64) -> f64 { x.log2() }
    #[inline] pub fn log10(x: f64) -> f64 { x.log10() }
    #[inline] pub fn log1p(x: f64) -> f64 { x.ln_1p() }
    #[inline] pub fn sinh(x: f64) -> f64 { x.sinh() }
    #[inline] pub fn cosh(x: f64) -> f64 { x.cosh() }
    #[inline] pub fn tanh(x: f64) -> f64 { x.tanh() }
    #[inline] pub fn asinh(x: f64) -> f64 { x.asinh() }
    #[inline] pub fn acosh(x: f64) -> f64 { x.acosh() }
    #[inline] pub fn atanh(x: f64) -> f64 { x.atanh() }
    #[inline] pub fn atan2(y: f64, x: f64) -> f64 { y.atan2(x) }
    #[inline] pub fn pow(x: f64, y: f64) -> f64 { x.powf(y) }
    #[inline] pub fn fmod(x: f64, y: f64) -> f64 { x % y }
    #[inline] pub fn copysign(x: f64, y: f64) -> f64 { x.copysign(y) }
    #[inline] pub fn fdim(x: f64, y: f64) -> f64 { if x > y { x - y } else { 0.0 } }
}
";

/// The part of the wrapper that does not depend on n.
const BENCH_FRAME: &str = r#"
#[allow(dead_code)]
mod gen {
    use super::libm;
    include!("gen.rs");
}

use std::hint::black_box;
use std::time::Instant;

const REPS: usize = {REPS};
/// Each repeat runs at least this long (calibrated once), ns.
const REP_NS: f64 = 10e6;

/// Median and minimum over the repeats of the ns per call of `f(k)`, k = 0, 1, 2, …
fn bench(mut f: impl FnMut(usize)) -> (f64, f64) {
    let mut iters = 8usize;
    loop {
        let s = Instant::now();
        for k in 0..iters {
            f(k);
        }
        if s.elapsed().as_nanos() as f64 >= REP_NS {
            break;
        }
        iters *= 2;
    }
    let mut v: Vec<f64> = (0..REPS)
        .map(|_| {
            let s = Instant::now();
            for k in 0..iters {
                f(k);
            }
            s.elapsed().as_nanos() as f64 / iters as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[REPS / 2], v[0])
}

fn print(key: &str, parts: &[&[f64]]) {
    let v: Vec<String> = parts.iter().flat_map(|p| p.iter()).map(|x| format!("{x:?}")).collect();
    println!("check_{key}={}", v.join(" "));
}

/// Time t of the k-th call: varied, so that nothing is hoisted out of the loop.
fn time(k: usize) -> [f64; 1] {
    [0.0137 * (k % 1024) as f64]
}
"#;

/// Joint jets of length N along the reference at time t, flattened `q[i·N + k]`, and the
/// numeric gains from them.
fn from_jets<const N: usize>(
    arm: &NLinkArm<f64>,
    reference: &JointSine<f64>,
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> (Vec<f64>, GainsAt) {
    let q = reference.joints(Jet::<f64, N>::variable(t));
    let flat = q
        .iter()
        .flat_map(|j| (0..N).map(move |k| j.derivative(k)))
        .collect();
    (flat, gains_from_jets(arm, &q, design, s, t))
}

/// [`from_jets`] for the jet length `len` of the emitted code.
fn from_jets_dyn(
    len: usize,
    arm: &NLinkArm<f64>,
    reference: &JointSine<f64>,
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> (Vec<f64>, GainsAt) {
    match len {
        3 => from_jets::<3>(arm, reference, design, s, t),
        5 => from_jets::<5>(arm, reference, design, s, t),
        7 => from_jets::<7>(arm, reference, design, s, t),
        9 => from_jets::<9>(arm, reference, design, s, t),
        l => fail(&format!(
            "jets of length {l} are not supported by the wrapper"
        )),
    }
}

/// Length of the `q` argument of `gains_from_jets` in the emitted code.
fn q_len(code: &str) -> Option<usize> {
    let at = code.find("pub fn gains_from_jets(")?;
    let rest = &code[at..];
    let q = rest.find("q: &[f64; ")? + "q: &[f64; ".len();
    rest[q..].split(']').next()?.trim().parse().ok()
}

fn gains_values(g: &GainsAt) -> Vec<f64> {
    [
        g.xs.clone(),
        g.us.clone(),
        g.a.values(),
        g.b.values(),
        g.t_mat.values(),
        g.d.values(),
        g.lambda.values(),
    ]
    .concat()
}

/// Names of the emitted public functions, in order.
fn emitted_fns(code: &str) -> Vec<String> {
    code.lines()
        .filter_map(|l| l.strip_prefix("pub fn "))
        .filter_map(|l| l.split('(').next())
        .map(str::to_string)
        .collect()
}

/// The wrapper `main.rs` for the n-link arm, and the numeric values each checked function must
/// print.
fn wrapper(n: usize, code: &str) -> (String, BTreeMap<String, Vec<f64>>) {
    let arm = NLinkArm::uniform(n);
    let reference = layout::nlink_default_reference(n);
    let design = Design::default_for(n);
    let s = analyze(&arm, &reference, 0.0).expect("STEP 1 on the n-link arm");
    let (rv, mv, dv) = (
        layout::nlink_reference(&reference),
        layout::nlink_model(&arm),
        layout::design(&design),
    );
    let q_len = q_len(code).unwrap_or(n * s.jet_len);
    let jet_len = q_len / n;
    if jet_len * n != q_len {
        fail(&format!(
            "gains_from_jets reads q[{q_len}], not a multiple of n = {n}"
        ));
    }
    let qs: Vec<Vec<f64>> = (0..Q_SAMPLES)
        .map(|k| from_jets_dyn(jet_len, &arm, &reference, &design, &s, 0.17 * k as f64).0)
        .collect();
    let at = gains_at(&arm, &reference, &design, &s, T_CHECK).expect("numeric gains");
    let from_jets = from_jets_dyn(jet_len, &arm, &reference, &design, &s, 0.0).1;
    // the control map's state and gains: x = x*(t) + (0.01 rad, −0.02 rad/s), s0 = 10, q = 0.5,
    // k = 5 (DESIGN.md defaults)
    let x: Vec<f64> = at
        .xs
        .iter()
        .enumerate()
        .map(|(i, v)| v + if i < n { 0.01 } else { -0.02 })
        .collect();
    let sliding: Vec<f64> = [vec![10.0; n], vec![0.5; n], vec![5.0; n]].concat();

    let fns = emitted_fns(code);
    let has = |f: &str| fns.iter().any(|g| g == f);
    let mut expected = BTreeMap::new();
    let (r, m, d, nx, ns) = (rv.len(), mv.len(), dv.len(), x.len(), sliding.len());
    let gains_fields = "&[&v.xs, &v.us, &v.a, &v.b, &v.t, &v.d, &v.lambda]";
    // name, fn pointer type, arguments of the check, of the timed calls, printed fields
    let mut calls: Vec<(&str, String, &str, &str, &str)> = Vec::new();
    if has("gains") {
        expected.insert("gains".to_string(), gains_values(&at));
        calls.push((
            "gains",
            format!("fn(&[f64; 1], &[f64; {r}], &[f64; {m}], &[f64; {d}]) -> gen::Gains"),
            "&[T_CHECK], &reference, &model, &design",
            "black_box(&time(k)), black_box(&reference), black_box(&model), black_box(&design)",
            gains_fields,
        ));
    }
    if has("control") {
        let mm = s.mu.len();
        let channels: Vec<Channel<f64>> = (0..mm)
            .map(|i| Channel {
                s: vec![sliding[i]; s.mu[i] - 1],
                q: sliding[mm + i],
                k: sliding[2 * mm + i],
            })
            .collect();
        let dx: Vec<f64> = x.iter().zip(&at.xs).map(|(a, b)| a - b).collect();
        let (du, sigma) = continuous(
            &at.t_mat,
            &at.d,
            &at.lambda,
            &s.mu,
            &design.alpha,
            &channels,
            &dx,
        );
        let tau: Vec<f64> = at.us.iter().zip(&du).map(|(u, d)| u + d).collect();
        expected.insert("control".to_string(), [tau, sigma].concat());
        calls.push((
            "control",
            format!(
                "fn(&[f64; 1], &[f64; {r}], &[f64; {m}], &[f64; {d}], &[f64; {nx}], \
                 &[f64; {ns}]) -> gen::Control"
            ),
            "&[T_CHECK], &reference, &model, &design, &x, &sliding",
            "black_box(&time(k)), black_box(&reference), black_box(&model), black_box(&design), \
             black_box(&x), black_box(&sliding)",
            "&[&v.tau, &v.sigma]",
        ));
    }
    let jets_ty = format!("fn(&[f64; {q_len}], &[f64; {m}], &[f64; {d}])");
    if has("gains_from_jets") {
        expected.insert("gains_from_jets".to_string(), gains_values(&from_jets));
        calls.push((
            "gains_from_jets",
            format!("{jets_ty} -> gen::Gains"),
            "&qs[0], &model, &design",
            "black_box(&qs[k % qs.len()]), black_box(&model), black_box(&design)",
            gains_fields,
        ));
    }
    if has("t_rate_from_jets") {
        expected.insert("t_rate_from_jets".to_string(), from_jets.t_dot.values());
        calls.push((
            "t_rate_from_jets",
            format!("{jets_ty} -> gen::TRate"),
            "&qs[0], &model, &design",
            "black_box(&qs[k % qs.len()]), black_box(&model), black_box(&design)",
            "&[&v.t_dot]",
        ));
    }
    // called through opaque fn pointers: never inlined into the loop, as in any caller that
    // is not specialized to the inputs
    let mut checks = String::new();
    let mut benches = String::new();
    for (name, ty, check, bench, fields) in &calls {
        let _ = writeln!(
            checks,
            "    let f_{name} = black_box(gen::{name} as {ty});\n    \
             let v = f_{name}({check});\n    print(\"{name}\", {fields});"
        );
        let _ = writeln!(
            benches,
            "    let ns = bench(|k| {{ black_box(f_{name}({bench})); }});\n    \
             println!(\"{name}_ns={{}} {{}}\", ns.0, ns.1);"
        );
    }
    // every emitted function is compiled, called or not
    let keep: Vec<String> = fns
        .iter()
        .map(|f| format!("gen::{f} as *const ()"))
        .collect();

    let mut src =
        String::from("// Written by codegen/examples/scale.rs: benchmark wrapper of gen.rs.\n\n");
    src.push_str(LIBM_SHIM);
    src.push_str(&BENCH_FRAME.replace("{REPS}", &REPS.to_string()));
    let _ = writeln!(src, "\nconst T_CHECK: f64 = {T_CHECK:?};");
    let consts = [
        ("REFERENCE", &rv),
        ("MODEL", &mv),
        ("DESIGN", &dv),
        ("X", &x),
        ("SLIDING", &sliding),
    ];
    for (name, v) in consts {
        let _ = writeln!(
            src,
            "#[allow(dead_code)]\nconst {name}: [f64; {}] = {};",
            v.len(),
            array_lit(v)
        );
    }
    let _ = writeln!(
        src,
        "#[allow(dead_code)]\nconst QS: [[f64; {q_len}]; {Q_SAMPLES}] = ["
    );
    for q in &qs {
        let _ = writeln!(src, "    {},", array_lit(q));
    }
    src.push_str(
        "];\n\nfn main() {\n    \
         // the inputs as run-time values: the compiler must not fold them into the code\n    \
         let (reference, model, design) = black_box((REFERENCE, MODEL, DESIGN));\n    \
         let (x, sliding, qs) = black_box((X, SLIDING, QS));\n",
    );
    let _ = writeln!(
        src,
        "    for f in [{}] {{\n        black_box(f);\n    }}",
        keep.join(", ")
    );
    src.push_str(&checks);
    src.push_str(&benches);
    src.push_str("}\n");
    (src, expected)
}

/// CPU time (user + system) of the waited-for children of this process so far, s: fields
/// `cutime` and `cstime` of `/proc/self/stat` (Linux, clock ticks of 1/100 s). NaN elsewhere.
fn children_cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // the fields after the command name `(…)`: the state is field 3, cutime 16, cstime 17
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let field = |i: usize| f.get(i - 3).and_then(|v| v.parse::<f64>().ok());
    match (field(16), field(17)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}

/// The 1-minute load average, NaN if unknown.
fn load1() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(f64::NAN)
}

fn rustc() -> Command {
    Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
}

/// Runs `cmd`, returning its stdout, or exits naming `what`.
fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| fail(&format!("{what}: cannot start: {e}")));
    if !out.status.success() {
        fail(&format!(
            "{what} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn value<'a>(stdout: &'a str, key: &str) -> &'a str {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(key).and_then(|r| r.strip_prefix('=')))
        .unwrap_or_else(|| fail(&format!("the benchmark printed no {key}:\n{stdout}")))
}

fn max_rel_diff(what: &str, gen: &[f64], num: &[f64]) -> f64 {
    if gen.len() != num.len() {
        fail(&format!(
            "{what}: {} generated values, {} numeric",
            gen.len(),
            num.len()
        ));
    }
    gen.iter()
        .zip(num)
        .map(|(g, n)| (g - n).abs() / n.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// Emits (timed), writes, compiles (per codegen-units) and runs one variant.
fn build(n: usize, opts: &EmitOptions, dir: &Path, cgus: &[u32]) -> (Build, String, String) {
    let runs = if n <= 4 { 5 } else { 3 };
    let mut times = Vec::new();
    let mut emitted = None;
    for _ in 0..runs {
        let t = Instant::now();
        let e = tvsmc_codegen::targets::nlink_with(n, opts);
        times.push(t.elapsed().as_secs_f64() * 1e3);
        emitted = Some(e);
    }
    let e = emitted.expect("at least one run");
    let stmts = e
        .code
        .lines()
        .filter(|l| l.trim_start().starts_with("let "))
        .count();
    let parts = e
        .code
        .lines()
        .filter(|l| l.starts_with("fn ") && l.contains("_part"))
        .count();

    std::fs::create_dir_all(dir)
        .unwrap_or_else(|err| fail(&format!("cannot create {}: {err}", dir.display())));
    let (main_rs, expected) = wrapper(n, &e.code);
    for (name, text) in [("gen.rs", &e.code), ("main.rs", &main_rs)] {
        let p = dir.join(name);
        std::fs::write(&p, text)
            .unwrap_or_else(|err| fail(&format!("cannot write {}: {err}", p.display())));
    }

    let mut compiles = Vec::new();
    for &cgu in cgus {
        let bin = dir.join(format!("bench-cgu{cgu}"));
        let cpu = children_cpu_s();
        let t = Instant::now();
        run(
            rustc()
                .args(["--edition", "2021", "-C", "opt-level=3", "-C"])
                .arg(format!("codegen-units={cgu}"))
                .arg(dir.join("main.rs"))
                .arg("-o")
                .arg(&bin),
            &format!("rustc on {}/main.rs (codegen-units={cgu})", dir.display()),
        );
        let c = Compile {
            cgu,
            wall_s: t.elapsed().as_secs_f64(),
            cpu_s: children_cpu_s() - cpu,
        };
        eprintln!(
            "  {}: rustc codegen-units={cgu}: {:.1} s wall, {:.1} s CPU",
            dir.display(),
            c.wall_s,
            c.cpu_s
        );
        compiles.push(c);
    }

    let bin = dir.join(format!("bench-cgu{}", cgus[0]));
    let stdout = run(&mut Command::new(&bin), &bin.display().to_string());
    let mut max_diff: f64 = 0.0;
    for (name, num) in &expected {
        let gen: Vec<f64> = value(&stdout, &format!("check_{name}"))
            .split_whitespace()
            .map(|x| x.parse().unwrap_or_else(|_| fail("unparsable check value")))
            .collect();
        let d = max_rel_diff(name, &gen, num);
        if d.is_nan() || d > TOL {
            fail(&format!(
                "n={n}: `{name}` differs from the numeric path by {d:e} (tolerance {TOL:e})"
            ));
        }
        max_diff = max_diff.max(d);
    }
    let mut b = Build {
        emit_ms: median(times),
        stmts,
        parts,
        code_bytes: e.code.len(),
        compiles,
        bin,
        runs: expected.keys().map(|k| (k.clone(), Vec::new())).collect(),
        ns: BTreeMap::new(),
        ns_min: BTreeMap::new(),
        ir: BTreeMap::new(),
        max_diff,
    };
    b.record(&stdout);
    (b, e.code, e.report)
}

impl Build {
    /// Adds one run's timings (`NAME_ns=median min` lines).
    fn record(&mut self, stdout: &str) {
        for (name, runs) in &mut self.runs {
            let v: Vec<f64> = value(stdout, &format!("{name}_ns"))
                .split_whitespace()
                .map(|x| x.parse().unwrap_or_else(|_| fail("unparsable ns")))
                .collect();
            if v.len() != 2 {
                fail(&format!("{name}_ns: expected median and minimum"));
            }
            runs.push((v[0], v[1]));
        }
        for (name, runs) in &self.runs {
            self.ns
                .insert(name.clone(), median(runs.iter().map(|r| r.0).collect()));
            let min = runs.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
            self.ns_min.insert(name.clone(), min);
        }
    }

    /// Instructions per call of each timed function, counted by callgrind: the inclusive cost
    /// of the calls from `main` (through the fn pointers) over their number.
    fn count_instructions(&mut self) {
        let out = self.bin.with_extension("callgrind");
        run(
            Command::new("valgrind")
                .arg("--tool=callgrind")
                .arg(format!("--callgrind-out-file={}", out.display()))
                .arg(&self.bin),
            &format!("valgrind on {}", self.bin.display()),
        );
        let text = run(
            Command::new("callgrind_annotate")
                .args(["--inclusive=yes", "--tree=calling"])
                .arg(&out),
            "callgrind_annotate",
        );
        let number = |s: &str| s.replace(',', "").parse::<f64>().ok();
        let mut in_main = false;
        for line in text.lines() {
            let t = line.trim_start();
            let Some((cost, rest)) = t.split_once(' ') else {
                continue;
            };
            // `COST (PCT)  * file:function`, callees `>`, callers `<`
            let rest = rest.split_once(')').map_or("", |(_, r)| r).trim_start();
            if let Some(f) = rest.strip_prefix("* ") {
                in_main = f.contains(":main::main ");
            } else if rest.starts_with('<') {
                in_main = false;
            } else if let Some(callee) = rest.strip_prefix("> ").filter(|_| in_main) {
                let callee = callee.trim_start();
                let Some(name) = callee
                    .split_once("main::gen::")
                    .and_then(|(_, r)| r.split_whitespace().next())
                else {
                    continue;
                };
                let calls = callee
                    .split_once(" (")
                    .and_then(|(_, r)| r.split_once("x)"))
                    .and_then(|(c, _)| number(c));
                if let (true, Some(cost), Some(calls)) =
                    (self.runs.contains_key(name), number(cost), calls)
                {
                    self.ir.insert(name.to_string(), cost / calls);
                }
            }
        }
        for name in self.runs.keys() {
            if !self.ir.contains_key(name) {
                fail(&format!(
                    "callgrind: no calls of {name} from main in {}",
                    out.display()
                ));
            }
        }
    }

    /// Runs the binary once more and records its timings.
    fn rerun(&mut self) {
        let stdout = run(
            &mut Command::new(&self.bin),
            &self.bin.display().to_string(),
        );
        self.record(&stdout);
    }
}

fn study(n: usize, args: &Args) -> Row {
    let load_start = load1();
    let dir = args.out.join(format!("n{n}"));
    let split_opts = EmitOptions {
        split_at: args.split,
    };
    let (mut split, split_code, report) = build(n, &split_opts, &dir.join("split"), &[1, 4]);
    let one_opts = EmitOptions { split_at: None };
    let mut one = None;
    let mut same = false;
    if args.one_body {
        if tvsmc_codegen::targets::nlink_with(n, &one_opts).code == split_code {
            eprintln!("  n={n}: no body longer than the split threshold: one code");
            // (a one-body build left by an earlier run with other settings would mislead)
            let _ = std::fs::remove_dir_all(dir.join("one"));
            same = true;
        } else {
            one = Some(build(n, &one_opts, &dir.join("one"), &[1]).0);
        }
    }
    // more runs of the timed binaries, alternating, so that both see the same machine load
    for _ in 1..RUNS {
        split.rerun();
        if let Some(b) = one.as_mut() {
            b.rerun();
        }
    }
    if args.callgrind {
        split.count_instructions();
        if let Some(b) = one.as_mut() {
            b.count_instructions();
        }
    }
    if same {
        let mut b = split.clone();
        b.compiles.retain(|c| c.cgu == 1);
        one = Some(b);
    }
    let mu = analyze(
        &NLinkArm::uniform(n),
        &layout::nlink_default_reference(n),
        0.0,
    )
    .expect("STEP 1")
    .mu;
    Row {
        n,
        mu,
        counts: parse_report(&report),
        split,
        one,
        load: [load_start, load1()],
    }
}

fn mu_text(mu: &[usize]) -> String {
    let v: Vec<String> = mu.iter().map(usize::to_string).collect();
    format!("({})", v.join(","))
}

fn secs(c: Option<&Compile>) -> String {
    c.map_or("–".into(), |c| format!("{:.1}", c.wall_s))
}

fn ns_text(b: Option<&Build>, f: &str) -> String {
    b.and_then(|b| b.ns.get(f))
        .map_or("–".into(), |v| format!("{v:.0}"))
}

fn ir_text(b: Option<&Build>, f: &str) -> String {
    b.and_then(|b| b.ir.get(f))
        .map_or("–".into(), |v| format!("{v:.0}"))
}

/// Two tables: size and build cost; evaluation cost.
fn markdown(rows: &[Row]) -> String {
    let fns: Vec<&str> = rows[0].counts.iter().map(|(f, _)| f.as_str()).collect();
    let mut s = String::from("| n | μ |");
    for f in &fns {
        let _ = write!(s, " `{f}` nodes / flops |");
    }
    s.push_str(
        " `let`s (parts) | trace + emit, ms | rustc, one body, s | rustc, split, s | rustc, \
         split, cgu 4, s |\n|--:|---|",
    );
    s.push_str(&"--:|".repeat(fns.len() + 5));
    s.push('\n');
    for r in rows {
        let _ = write!(s, "| {} | {} |", r.n, mu_text(&r.mu));
        for f in &fns {
            match r.counts.iter().find(|(g, _)| g == f) {
                Some((_, c)) => {
                    let _ = write!(s, " {} / {} |", c.nodes, c.flops);
                }
                None => s.push_str(" – |"),
            }
        }
        let one = r.one.as_ref();
        let _ = writeln!(
            s,
            " {} ({}) | {:.0} | {} | {} | {} |",
            r.split.stmts,
            r.split.parts,
            r.split.emit_ms,
            secs(one.and_then(|b| b.rustc(1))),
            secs(r.split.rustc(1)),
            secs(r.split.rustc(4)),
        );
    }

    let timed: Vec<&str> = KNOWN
        .iter()
        .copied()
        .filter(|f| rows[0].split.ns.contains_key(*f))
        .collect();
    let with_ir = rows.iter().any(|r| !r.split.ir.is_empty());
    s.push_str("\n| n |");
    for f in &timed {
        let _ = write!(s, " `{f}` ns, one body / split |");
        if with_ir {
            let _ = write!(s, " `{f}` instructions, one body / split |");
        }
    }
    s.push_str("\n|--:|");
    s.push_str(&"--:|".repeat(timed.len() * if with_ir { 2 } else { 1 }));
    s.push('\n');
    for r in rows {
        let one = r.one.as_ref();
        let _ = write!(s, "| {} |", r.n);
        for f in &timed {
            let _ = write!(s, " {} / {} |", ns_text(one, f), ns_text(Some(&r.split), f));
            if with_ir {
                let _ = write!(s, " {} / {} |", ir_text(one, f), ir_text(Some(&r.split), f));
            }
        }
        s.push('\n');
    }
    s
}

fn csv(rows: &[Row]) -> String {
    let fns: Vec<&str> = KNOWN.to_vec();
    let mut s = String::from("n,mu");
    for f in &fns {
        let _ = write!(s, ",{f}_nodes,{f}_flops,{f}_trans");
    }
    for v in ["split", "one"] {
        let _ = write!(
            s,
            ",{v}_let_statements,{v}_parts,{v}_code_bytes,{v}_trace_emit_ms,{v}_rustc_cgu1_s,\
             {v}_rustc_cgu1_cpu_s,{v}_rustc_cgu4_s,{v}_rustc_cgu4_cpu_s"
        );
        for f in &fns {
            let _ = write!(s, ",{v}_{f}_ns,{v}_{f}_min_ns,{v}_{f}_instructions");
        }
        let _ = write!(s, ",{v}_max_rel_diff_vs_numeric");
    }
    s.push_str(",load1_start,load1_end\n");
    let opt = |v: Option<f64>, prec: usize| v.map_or(String::new(), |v| format!("{v:.prec$}"));
    for r in rows {
        let mu: Vec<String> = r.mu.iter().map(usize::to_string).collect();
        let _ = write!(s, "{},{}", r.n, mu.join(" "));
        for f in &fns {
            match r.counts.iter().find(|(g, _)| g == f) {
                Some((_, c)) => {
                    let _ = write!(s, ",{},{},{}", c.nodes, c.flops, c.trans);
                }
                None => s.push_str(",,,"),
            }
        }
        for b in [Some(&r.split), r.one.as_ref()] {
            let Some(b) = b else {
                s.push_str(&",".repeat(9 + 3 * fns.len()));
                continue;
            };
            let c1 = b.rustc(1);
            let c4 = b.rustc(4);
            let _ = write!(
                s,
                ",{},{},{},{:.1},{},{},{},{}",
                b.stmts,
                b.parts,
                b.code_bytes,
                b.emit_ms,
                opt(c1.map(|c| c.wall_s), 2),
                opt(c1.map(|c| c.cpu_s), 2),
                opt(c4.map(|c| c.wall_s), 2),
                opt(c4.map(|c| c.cpu_s), 2),
            );
            for f in &fns {
                let _ = write!(
                    s,
                    ",{},{},{}",
                    opt(b.ns.get(*f).copied(), 1),
                    opt(b.ns_min.get(*f).copied(), 1),
                    opt(b.ir.get(*f).copied(), 0)
                );
            }
            let _ = write!(s, ",{:e}", b.max_diff);
        }
        let _ = writeln!(s, ",{:.2},{:.2}", r.load[0], r.load[1]);
    }
    s
}

/// Least-squares slope of log y against log x: y ∝ x^slope.
fn power(xs: &[f64], ys: &[f64]) -> f64 {
    let lx: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|y| y.ln()).collect();
    let k = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / k, ly.iter().sum::<f64>() / k);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    cov / var
}

fn summary(rows: &[Row]) -> String {
    let mut s = String::new();
    if rows.len() >= 2 {
        let col = |f: &dyn Fn(&Row) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
        let n = col(&|r| r.n as f64);
        let stmts = col(&|r| r.split.stmts as f64);
        let flops = col(&|r| {
            r.counts
                .iter()
                .find(|(f, _)| f == "gains")
                .map_or(f64::NAN, |(_, c)| c.flops as f64)
        });
        let emit = col(&|r| r.split.emit_ms);
        let _ = writeln!(
            s,
            "Power laws fitted over n = {} … {}: `gains` flops ∝ n^{:.2}, emitted `let`s ∝ n^{:.2}, \
             trace + emit ∝ n^{:.2}.",
            rows[0].n,
            rows[rows.len() - 1].n,
            power(&n, &flops),
            power(&n, &stmts),
            power(&n, &emit),
        );
        // marginal exponents between the two largest n, where rustc's fixed cost matters least
        let (a, b) = (&rows[rows.len() - 2], &rows[rows.len() - 1]);
        let slope = |ya: f64, yb: f64, xa: f64, xb: f64| (yb / ya).ln() / (xb / xa).ln();
        let mut line = format!(
            "From n = {} to {}: `let`s × {:.2}",
            a.n,
            b.n,
            b.split.stmts as f64 / a.split.stmts as f64
        );
        let variants: [(&str, Option<&Build>, Option<&Build>, u32); 3] = [
            ("one body", a.one.as_ref(), b.one.as_ref(), 1),
            ("split", Some(&a.split), Some(&b.split), 1),
            ("split, cgu 4", Some(&a.split), Some(&b.split), 4),
        ];
        for (what, ba, bb, cgu) in variants {
            let (Some(ca), Some(cb)) =
                (ba.and_then(|x| x.rustc(cgu)), bb.and_then(|x| x.rustc(cgu)))
            else {
                continue;
            };
            let (sa, sb) = (ba.unwrap().stmts as f64, bb.unwrap().stmts as f64);
            let _ = write!(
                line,
                "; rustc ({what}) × {:.2} (∝ `let`s^{:.2})",
                cb.wall_s / ca.wall_s,
                slope(ca.wall_s, cb.wall_s, sa, sb)
            );
        }
        let _ = writeln!(s, "{line}.");
    }
    let loads = rows.iter().flat_map(|r| r.load);
    let (lo, hi) = loads.fold((f64::INFINITY, 0.0f64), |(lo, hi), l| {
        (lo.min(l), hi.max(l))
    });
    let _ = writeln!(
        s,
        "1-minute load average during the runs: {lo:.1} … {hi:.1}, on {} cores.",
        std::thread::available_parallelism().map_or(0, usize::from)
    );
    s
}

// ---------------------------------------------------------------------------------------------
// Plot

const FONT: &str = "sans-serif";
const COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

fn register_font() {
    plotters::style::register_font(
        FONT,
        FontStyle::Normal,
        include_bytes!("../../assets/DejaVuSans.ttf"),
    )
    .unwrap_or_else(|_| fail("assets/DejaVuSans.ttf is not a valid font"));
}

struct Series {
    label: String,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    y_label: &str,
    n_range: (usize, usize),
    series: &[Series],
) -> DrawResult<DB> {
    let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (lo, hi) = ys.fold((f64::INFINITY, 0.0f64), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    let (lo, hi) = (lo / 1.5, hi * 4.0); // room for the legend above the lines
    let x = (n_range.0 as f64 - 0.3)..(n_range.1 as f64 + 0.3);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x, (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("links n")
        .y_desc(y_label)
        .x_labels(n_range.1 - n_range.0 + 1)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| {
            if *v >= 1.0 {
                format!("{v:.0}")
            } else {
                format!("{v}")
            }
        })
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let style = c.stroke_width(2);
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 22, y)], style);
        if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style))?
                .label(s.label.clone())
                .legend(legend);
        } else {
            chart
                .draw_series(LineSeries::new(s.points.clone(), style))?
                .label(s.label.clone())
                .legend(legend);
        }
        chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, 14))
        .draw()?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let n_range = (rows[0].n, rows[rows.len() - 1].n);
    let pts = |f: &dyn Fn(&Row) -> Option<f64>| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| f(r).map(|y| (r.n as f64, y)))
            .collect()
    };
    let panels = root.split_evenly((1, 3));
    let ops: Vec<Series> = rows[0]
        .counts
        .iter()
        .map(|(name, _)| Series {
            label: name.to_string(),
            dashed: false,
            points: pts(&|r| {
                r.counts
                    .iter()
                    .find(|(f, _)| f == name)
                    .map(|(_, c)| c.flops as f64)
            }),
        })
        .collect();
    panel(
        &panels[0],
        "Emitted flops (add + mul + div)",
        "flops",
        n_range,
        &ops,
    )?;
    let mut times = Vec::new();
    if rows.iter().any(|r| r.one.is_some()) {
        times.push(Series {
            label: "rustc, one body per function".into(),
            dashed: true,
            points: pts(&|r| r.one.as_ref()?.rustc(1).map(|c| c.wall_s)),
        });
    }
    times.push(Series {
        label: "rustc, split".into(),
        dashed: false,
        points: pts(&|r| r.split.rustc(1).map(|c| c.wall_s)),
    });
    times.push(Series {
        label: "rustc, split, codegen-units 4".into(),
        dashed: false,
        points: pts(&|r| r.split.rustc(4).map(|c| c.wall_s)),
    });
    times.push(Series {
        label: "trace + emit".into(),
        dashed: false,
        points: pts(&|r| Some(r.split.emit_ms / 1e3)),
    });
    panel(
        &panels[1],
        "Generation and compile time",
        "wall clock, s",
        n_range,
        &times,
    )?;
    let mut ns = Vec::new();
    if rows.iter().any(|r| r.one.is_some()) {
        ns.push(Series {
            label: "gains, one body".into(),
            dashed: true,
            points: pts(&|r| r.one.as_ref()?.ns.get("gains").copied()),
        });
    }
    for f in KNOWN {
        if rows[0].split.ns.contains_key(f) {
            ns.push(Series {
                label: format!("{f}, split"),
                dashed: false,
                points: pts(&|r| r.split.ns.get(f).copied()),
            });
        }
    }
    panel(
        &panels[2],
        "Evaluation time",
        "ns per evaluation",
        n_range,
        &ns,
    )?;
    root.present()
}

fn plot(rows: &[Row], out: &Path) {
    register_font();
    let size = (1560, 540);
    let png = out.join("scale.png");
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw(&root, rows).unwrap_or_else(|e| fail(&format!("{}: {e}", png.display())));
    }
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        draw(&root, rows).unwrap_or_else(|e| fail(&format!("scale.svg: {e}")));
    }
    let svg = out.join("scale.svg");
    std::fs::write(&svg, text).unwrap_or_else(|e| fail(&format!("{}: {e}", svg.display())));
}

fn main() {
    let args = parse_args();
    std::fs::create_dir_all(&args.out)
        .unwrap_or_else(|e| fail(&format!("cannot create {}: {e}", args.out.display())));
    let version = run(rustc().arg("--version"), "rustc --version");
    let mut rows = Vec::new();
    for n in args.min..=args.max {
        eprintln!("n={n}: trace + emit, compile, run …");
        rows.push(study(n, &args));
    }
    let split = args
        .split
        .map_or("never (`--split none`)".to_string(), |k| {
            format!("bodies of more than {k} statements")
        });
    let md = format!(
        "{}\n{}\n\
         Split: {split} are emitted as `#[inline(never)]` parts; one body: `split_at: None`. \
         `let`s: statements in the emitted file, split variant (parts: number of part \
         functions). Trace + emit: median wall clock of `targets::nlink_with(n, …)` in the \
         release build of the example. rustc: wall clock of `rustc --edition 2021 -C \
         opt-level=3 -C codegen-units=1` (cgu 4: `-C codegen-units=4`, the workspace's release \
         profile) on the benchmark wrapper: every emitted function plus a `std`-backed `libm` \
         shim. ns/eval: codegen-units = 1 binary, median over {RUNS} runs (variants alternating) \
         of the median of {REPS} repeats, inputs varied, results consumed with `black_box`. Every checked result equals the numeric path to a \
         relative {TOL:e}. {}.\n",
        markdown(&rows),
        summary(&rows),
        version.trim(),
    );
    println!("{md}");
    for (name, text) in [("scale.md", md), ("scale.csv", csv(&rows))] {
        let p = args.out.join(name);
        std::fs::write(&p, text).unwrap_or_else(|e| fail(&format!("{}: {e}", p.display())));
    }
    plot(&rows, &args.out);
    eprintln!(
        "wrote {0}/scale.md, {0}/scale.csv, {0}/scale.png, {0}/scale.svg",
        args.out.display()
    );
}
