//! Scale study (issue 5): the generator on a planar n-link arm, n = 2 … max, μ = (2, …, 2).
//!
//!     cargo run --release -p tvsmc-codegen --example scale -- [--min 2] [--max 6] [--out out/scale]
//!
//! For each n:
//! 1. times `targets::nlink(n)` (trace + emit, wall clock, median of 5 runs for n ≤ 4, of 3
//!    above) and reads the operation counts per function from its report;
//! 2. writes the emitted code to `OUT/nN/gen.rs` and a benchmark wrapper `OUT/nN/main.rs`
//!    (a `std`-backed `libm` shim, `mod gen { include!("gen.rs") }`, and a `main` that checks
//!    one evaluation of each function and then times them on varied inputs);
//! 3. compiles the wrapper with `rustc --edition 2021 -C opt-level=3 -C codegen-units=1` (the
//!    binary that is timed) and again with `-C codegen-units=4` (the workspace release
//!    profile), timing rustc's wall clock;
//! 4. runs the binary: the generated results must equal the numeric path (`tvsmc-core`) to a
//!    relative 1e-10, and the median ns per evaluation over 15 repeats is recorded.
//!
//! Prints a Markdown table and writes `OUT/scale.csv`, `OUT/scale.md`, `OUT/scale.png` and
//! `OUT/scale.svg`. Each n compiles its wrapper twice, one rustc at a time (the machine has
//! two cores; rustc with one codegen unit is single-threaded anyway).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use plotters::prelude::*;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout;
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::numeric::{analyze, gains_at, gains_from_jets};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointReference;

/// Jet length of the n-link arm's generated code (asserted by `targets::nlink`).
const L: usize = 7;
/// Sample time of the correctness check.
const T_CHECK: f64 = 1.3;
/// Joint jets given to `gains_from_jets` in the benchmark (taken along the reference).
const Q_SAMPLES: usize = 64;
/// Largest relative difference (absolute near 0) between the generated and numeric paths.
const TOL: f64 = 1e-10;
/// The functions `targets::nlink` emits, in order.
const FNS: [&str; 3] = ["gains", "gains_from_jets", "t_rate_from_jets"];
/// The two rustc configurations: codegen units of the timed binary, then of the release
/// profile of the workspace (both at opt-level 3).
const CGUS: [u32; 2] = [1, 4];

struct Args {
    min: usize,
    max: usize,
    out: PathBuf,
}

fn parse_args() -> Args {
    let mut a = Args {
        min: 2,
        max: 6,
        out: PathBuf::from("out/scale"),
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .unwrap_or_else(|| fail(&format!("{flag} needs a value")))
        };
        match flag.as_str() {
            "--min" => {
                a.min = value()
                    .parse()
                    .unwrap_or_else(|_| fail("--min: not a number"))
            }
            "--max" => {
                a.max = value()
                    .parse()
                    .unwrap_or_else(|_| fail("--max: not a number"))
            }
            "--out" => a.out = PathBuf::from(value()),
            "-h" | "--help" => {
                println!("usage: scale [--min 2] [--max 6] [--out out/scale]");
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

/// Operation counts of one emitted function, as in the report.
#[derive(Clone, Debug, Default)]
struct FnCounts {
    nodes: usize,
    flops: usize,
    trans: usize,
}

/// One n of the study.
struct Row {
    n: usize,
    mu: Vec<usize>,
    counts: [FnCounts; 3],
    /// `let` statements in the emitted file (all three functions).
    stmts: usize,
    code_bytes: usize,
    emit_ms: f64,
    /// rustc wall clock, s, per entry of [`CGUS`].
    rustc_s: [f64; 2],
    /// rustc CPU time (user + system), s, per entry of [`CGUS`].
    rustc_cpu_s: [f64; 2],
    /// ns per evaluation of each function of [`FNS`] (codegen-units = 1 binary).
    ns: [f64; 3],
    /// Largest relative difference against the numeric path.
    max_diff: f64,
    /// 1-minute load average when this n started and when it finished.
    load: [f64; 2],
}

/// The report rows `| `name` | inputs | outputs | nodes | add | mul | div | trans | flops |`.
fn parse_report(report: &str) -> [FnCounts; 3] {
    let mut out: [FnCounts; 3] = Default::default();
    let mut found = [false; 3];
    for line in report.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // leading and trailing empty cells around 9 columns
        if cells.len() != 11 {
            continue;
        }
        let name = cells[1].trim_matches('`');
        let Some(k) = FNS.iter().position(|f| *f == name) else {
            continue;
        };
        let num = |c: usize| -> usize {
            cells[c]
                .parse()
                .unwrap_or_else(|_| fail(&format!("report cell {:?} of {name}", cells[c])))
        };
        out[k] = FnCounts {
            nodes: num(4),
            trans: num(8),
            flops: num(9),
        };
        found[k] = true;
    }
    if found != [true; 3] {
        fail(&format!("the report lacks some of {FNS:?}:\n{report}"));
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

/// Every libm function the emitter can call (see `graph::Func`, `graph::Func2`), on `std`.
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

const BENCH_MAIN: &str = r#"
#[allow(dead_code)]
mod gen {
    use super::libm;
    include!("gen.rs");
}

use std::hint::black_box;
use std::time::Instant;

/// Repeats per function; the median ns per evaluation is reported.
const REPS: usize = 15;
/// Each repeat runs at least this long (calibrated once).
const REP_NS: f64 = 10e6;

fn bench(mut f: impl FnMut(usize)) -> f64 {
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
    v[REPS / 2]
}

fn print(key: &str, parts: &[&[f64]]) {
    let v: Vec<String> = parts.iter().flat_map(|p| p.iter()).map(|x| format!("{x:?}")).collect();
    println!("{key}={}", v.join(" "));
}

fn main() {
    let g = gen::gains(&[T_CHECK], &REFERENCE, &MODEL, &DESIGN);
    print("check_gains", &[&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda]);
    let g = gen::gains_from_jets(&QS[0], &MODEL, &DESIGN);
    print("check_gains_from_jets", &[&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda]);
    let r = gen::t_rate_from_jets(&QS[0], &MODEL, &DESIGN);
    print("check_t_rate_from_jets", &[&r.t_dot]);

    let ns = bench(|k| {
        let t = [0.0137 * (k % 1024) as f64];
        black_box(gen::gains(black_box(&t), black_box(&REFERENCE), black_box(&MODEL), black_box(&DESIGN)));
    });
    println!("gains_ns={ns}");
    let ns = bench(|k| {
        black_box(gen::gains_from_jets(black_box(&QS[k % QS.len()]), black_box(&MODEL), black_box(&DESIGN)));
    });
    println!("gains_from_jets_ns={ns}");
    let ns = bench(|k| {
        black_box(gen::t_rate_from_jets(black_box(&QS[k % QS.len()]), black_box(&MODEL), black_box(&DESIGN)));
    });
    println!("t_rate_from_jets_ns={ns}");
}
"#;

/// Joint jets along the default reference at time t, flattened `q[i·L + k]`.
fn jets_at(reference: &tvsmc_core::reference::JointSine<f64>, t: f64) -> Vec<Jet<f64, L>> {
    reference.joints(Jet::<f64, L>::variable(t))
}

fn flatten(q: &[Jet<f64, L>]) -> Vec<f64> {
    q.iter()
        .flat_map(|j| (0..L).map(move |k| j.derivative(k)))
        .collect()
}

/// The wrapper `main.rs` for the n-link arm, plus the numeric values its checks must print.
fn wrapper(n: usize) -> (String, [Vec<f64>; 3]) {
    let arm = NLinkArm::uniform(n);
    let reference = layout::nlink_default_reference(n);
    let design = Design::default_for(n);
    let s = analyze(&arm, &reference, 0.0).expect("STEP 1 on the n-link arm");
    let (rv, mv, dv) = (
        layout::nlink_reference(&reference),
        layout::nlink_model(&arm),
        layout::design(&design),
    );
    let qs: Vec<Vec<f64>> = (0..Q_SAMPLES)
        .map(|k| flatten(&jets_at(&reference, 0.17 * k as f64)))
        .collect();

    let mut src =
        String::from("// Written by codegen/examples/scale.rs: benchmark wrapper of gen.rs.\n\n");
    src.push_str(LIBM_SHIM);
    src.push_str(BENCH_MAIN);
    let _ = writeln!(src, "\nconst T_CHECK: f64 = {T_CHECK:?};");
    let _ = writeln!(
        src,
        "const REFERENCE: [f64; {}] = {};",
        rv.len(),
        array_lit(&rv)
    );
    let _ = writeln!(
        src,
        "const MODEL: [f64; {}] = {};",
        mv.len(),
        array_lit(&mv)
    );
    let _ = writeln!(
        src,
        "const DESIGN: [f64; {}] = {};",
        dv.len(),
        array_lit(&dv)
    );
    let _ = writeln!(src, "const QS: [[f64; {}]; {Q_SAMPLES}] = [", n * L);
    for q in &qs {
        let _ = writeln!(src, "    {},", array_lit(q));
    }
    src.push_str("];\n");

    let gains = |g: &tvsmc_core::numeric::GainsAt| -> Vec<f64> {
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
    };
    let at = gains_at(&arm, &reference, &design, &s, T_CHECK).expect("numeric gains");
    let from_jets = gains_from_jets(&arm, &jets_at(&reference, 0.0), &design, &s, 0.0);
    (
        src,
        [gains(&at), gains(&from_jets), from_jets.t_dot.values()],
    )
}

/// CPU time (user + system) of the waited-for children of this process so far, s: fields
/// `cutime` and `cstime` of `/proc/self/stat` (Linux; clock ticks of 1/100 s). NaN elsewhere.
fn children_cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // the fields after the command name `(…)`: state is field 3, cutime 16, cstime 17
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i - 3).and_then(|v| v.parse::<f64>().ok());
    match (tick(16), tick(17)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}

/// `/proc/loadavg`'s 1-minute load, if readable.
fn load1() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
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

fn study(n: usize, out: &Path) -> Row {
    let load_before = load1().unwrap_or(f64::NAN);
    let runs = if n <= 4 { 5 } else { 3 };
    let mut times = Vec::new();
    let mut emitted = None;
    for _ in 0..runs {
        let t = Instant::now();
        let e = tvsmc_codegen::targets::nlink(n);
        times.push(t.elapsed().as_secs_f64() * 1e3);
        emitted = Some(e);
    }
    let e = emitted.expect("at least one run");
    let emit_ms = median(times);
    let counts = parse_report(&e.report);
    let stmts = e
        .code
        .lines()
        .filter(|l| l.trim_start().starts_with("let "))
        .count();

    let dir = out.join(format!("n{n}"));
    std::fs::create_dir_all(&dir)
        .unwrap_or_else(|err| fail(&format!("cannot create {}: {err}", dir.display())));
    let (main_rs, expected) = wrapper(n);
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text)
            .unwrap_or_else(|err| fail(&format!("cannot write {}: {err}", p.display())));
    };
    write("gen.rs", &e.code);
    write("main.rs", &main_rs);

    let mut rustc_s = [0.0; 2];
    let mut rustc_cpu_s = [0.0; 2];
    for (k, cgu) in CGUS.iter().enumerate() {
        let bin = dir.join(format!("bench-cgu{cgu}"));
        let cpu = children_cpu_s();
        let t = Instant::now();
        run(
            Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
                .args(["--edition", "2021", "-C", "opt-level=3", "-C"])
                .arg(format!("codegen-units={cgu}"))
                .arg(dir.join("main.rs"))
                .arg("-o")
                .arg(&bin),
            &format!("rustc on {}/main.rs (codegen-units={cgu})", dir.display()),
        );
        rustc_s[k] = t.elapsed().as_secs_f64();
        rustc_cpu_s[k] = children_cpu_s() - cpu;
        eprintln!(
            "  n={n}: rustc codegen-units={cgu}: {:.1} s wall, {:.1} s CPU",
            rustc_s[k], rustc_cpu_s[k]
        );
    }

    let bin = dir.join(format!("bench-cgu{}", CGUS[0]));
    let stdout = run(&mut Command::new(&bin), &bin.display().to_string());
    let mut max_diff: f64 = 0.0;
    for (name, num) in FNS.iter().zip(&expected) {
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
    let mut ns = [0.0; 3];
    for (k, name) in FNS.iter().enumerate() {
        ns[k] = value(&stdout, &format!("{name}_ns"))
            .parse()
            .unwrap_or_else(|_| fail("unparsable ns"));
    }
    let arm = NLinkArm::uniform(n);
    let mu = analyze(&arm, &layout::nlink_default_reference(n), 0.0)
        .expect("STEP 1")
        .mu;
    Row {
        n,
        mu,
        counts,
        stmts,
        code_bytes: e.code.len(),
        emit_ms,
        rustc_s,
        rustc_cpu_s,
        ns,
        max_diff,
        load: [load_before, load1().unwrap_or(f64::NAN)],
    }
}

fn mu_text(mu: &[usize]) -> String {
    let v: Vec<String> = mu.iter().map(usize::to_string).collect();
    format!("({})", v.join(","))
}

fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| n | μ | nodes / flops `gains` | nodes / flops `gains_from_jets` | nodes / flops `t_rate_from_jets` | `let`s | trace + emit ms | rustc s, cgu 1 (CPU) | rustc s, cgu 4 (CPU) | ns/eval `gains` | ns/eval `gains_from_jets` |\n\
         |--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n",
    );
    for r in rows {
        let c = &r.counts;
        let _ = writeln!(
            s,
            "| {} | {} | {} / {} | {} / {} | {} / {} | {} | {:.0} | {:.1} ({:.1}) | {:.1} ({:.1}) | {:.0} | {:.0} |",
            r.n,
            mu_text(&r.mu),
            c[0].nodes,
            c[0].flops,
            c[1].nodes,
            c[1].flops,
            c[2].nodes,
            c[2].flops,
            r.stmts,
            r.emit_ms,
            r.rustc_s[0],
            r.rustc_cpu_s[0],
            r.rustc_s[1],
            r.rustc_cpu_s[1],
            r.ns[0],
            r.ns[1],
        );
    }
    s
}

fn csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "n,mu,gains_nodes,gains_flops,gains_trans,gains_from_jets_nodes,gains_from_jets_flops,\
         gains_from_jets_trans,t_rate_nodes,t_rate_flops,t_rate_trans,let_statements,code_bytes,\
         trace_emit_ms,rustc_cgu1_s,rustc_cgu1_cpu_s,rustc_cgu4_s,rustc_cgu4_cpu_s,gains_ns,\
         gains_from_jets_ns,t_rate_from_jets_ns,max_rel_diff_vs_numeric,load1_start,load1_end\n",
    );
    for r in rows {
        let mu: Vec<String> = r.mu.iter().map(usize::to_string).collect();
        let _ = write!(s, "{},{}", r.n, mu.join(" "));
        for c in &r.counts {
            let _ = write!(s, ",{},{},{}", c.nodes, c.flops, c.trans);
        }
        let _ = writeln!(
            s,
            ",{},{},{:.1},{:.2},{:.2},{:.2},{:.2},{:.1},{:.1},{:.1},{:e},{:.2},{:.2}",
            r.stmts,
            r.code_bytes,
            r.emit_ms,
            r.rustc_s[0],
            r.rustc_cpu_s[0],
            r.rustc_s[1],
            r.rustc_cpu_s[1],
            r.ns[0],
            r.ns[1],
            r.ns[2],
            r.max_diff,
            r.load[0],
            r.load[1],
        );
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
    if rows.len() < 2 {
        return String::new();
    }
    let n: Vec<f64> = rows.iter().map(|r| r.n as f64).collect();
    let stmts: Vec<f64> = rows.iter().map(|r| r.stmts as f64).collect();
    let flops: Vec<f64> = rows.iter().map(|r| r.counts[0].flops as f64).collect();
    let emit: Vec<f64> = rows.iter().map(|r| r.emit_ms).collect();
    let ns: Vec<f64> = rows.iter().map(|r| r.ns[0]).collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Fitted power laws over n = {} … {}: `gains` flops ∝ n^{:.2}, emitted `let`s ∝ n^{:.2}, \
         trace + emit ∝ n^{:.2}, ns/eval of `gains` ∝ n^{:.2}.",
        rows[0].n,
        rows[rows.len() - 1].n,
        power(&n, &flops),
        power(&n, &stmts),
        power(&n, &emit),
        power(&n, &ns),
    );
    for (k, cgu) in CGUS.iter().enumerate() {
        let t: Vec<f64> = rows.iter().map(|r| r.rustc_s[k]).collect();
        let c: Vec<f64> = rows.iter().map(|r| r.rustc_cpu_s[k]).collect();
        let _ = writeln!(
            s,
            "rustc (codegen-units = {cgu}): wall ∝ n^{:.2} ∝ `let`s^{:.2}, CPU ∝ `let`s^{:.2}; \
             {:.0} µs wall per `let` at n = {}.",
            power(&n, &t),
            power(&stmts, &t),
            power(&stmts, &c),
            1e6 * t[t.len() - 1] / stmts[stmts.len() - 1],
            rows[rows.len() - 1].n,
        );
    }
    let loads = rows.iter().flat_map(|r| r.load);
    let (lo, hi) = loads.fold((f64::INFINITY, 0.0f64), |(lo, hi), l| {
        (lo.min(l), hi.max(l))
    });
    let _ = writeln!(
        s,
        "1-minute load average during the runs: {lo:.1} … {hi:.1} on {} cores.",
        std::thread::available_parallelism().map_or(0, usize::from)
    );
    s
}

// ---------------------------------------------------------------------------------------------
// Plot

const FONT: &str = "sans-serif";
const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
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
    let (lo, hi) = (lo / 1.6, hi * 1.6);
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
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        chart
            .draw_series(LineSeries::new(s.points.clone(), c.stroke_width(2)))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(2)));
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
    let pts = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.n as f64, f(r))).collect()
    };
    let panels = root.split_evenly((1, 3));
    let ops: Vec<Series> = FNS
        .iter()
        .enumerate()
        .map(|(k, name)| Series {
            label: format!("{name} flops"),
            points: pts(&|r| r.counts[k].flops as f64),
        })
        .collect();
    panel(
        &panels[0],
        "Emitted operations",
        "add + mul + div",
        n_range,
        &ops,
    )?;
    let times = vec![
        Series {
            label: "rustc, codegen-units 1".into(),
            points: pts(&|r| r.rustc_s[0]),
        },
        Series {
            label: "rustc, codegen-units 4".into(),
            points: pts(&|r| r.rustc_s[1]),
        },
        Series {
            label: "trace + emit".into(),
            points: pts(&|r| r.emit_ms / 1e3),
        },
    ];
    panel(
        &panels[1],
        "Generation and compile time",
        "wall clock, s",
        n_range,
        &times,
    )?;
    let ns: Vec<Series> = FNS
        .iter()
        .enumerate()
        .map(|(k, name)| Series {
            label: (*name).to_string(),
            points: pts(&|r| r.ns[k]),
        })
        .collect();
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
    let size = (1500, 520);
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
    let rustc_version = run(
        Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into())).arg("--version"),
        "rustc --version",
    );
    let mut rows = Vec::new();
    for n in args.min..=args.max {
        eprintln!("n={n}: trace + emit, compile, run …");
        let r = study(n, &args.out);
        eprintln!(
            "  n={n}: trace + emit {:.0} ms, {} lets, gains {:.0} ns/eval",
            r.emit_ms, r.stmts, r.ns[0]
        );
        rows.push(r);
    }
    let table = markdown(&rows);
    let notes = summary(&rows);
    let md = format!(
        "{table}\n{notes}\nTrace + emit: median wall clock of `targets::nlink(n)` (release build). \
         rustc: wall clock of `rustc --edition 2021 -C opt-level=3 -C codegen-units=1|4` on the \
         benchmark wrapper (the emitted module, all three functions, plus a `std`-backed `libm` \
         shim). ns/eval: median of {REPS} repeats, codegen-units = 1 binary, inputs varied and \
         results consumed with `black_box`. Every generated result equals the numeric path to a \
         relative {TOL:e}. {}\n",
        rustc_version.trim(),
        REPS = 15,
    );
    println!("{md}");
    let write = |name: &str, text: &str| {
        let p = args.out.join(name);
        std::fs::write(&p, text).unwrap_or_else(|e| fail(&format!("{}: {e}", p.display())));
    };
    write("scale.md", &md);
    write("scale.csv", &csv(&rows));
    plot(&rows, &args.out);
    eprintln!(
        "wrote {0}/scale.md, scale.csv, scale.png, scale.svg",
        args.out.display()
    );
}
