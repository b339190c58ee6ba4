//! Scale study: the generator on planar n-link arms, n = 2 … max, μ = (2, …, 2), and (with
//! `--spatial`) on the two shipped spatial robots, Panda (7 DOF) and UR5 (6 DOF)
//! (docs/performance.md, "Scale study").
//!
//!     cargo run --release -p tvsmc-codegen --example scale -- --max 6 --callgrind
//!     cargo run --release -p tvsmc-codegen --example scale -- --spatial --no-planar --callgrind
//!
//! (`-- --help` lists the options; `--no-planar` skips the planar series, `--min`/`--max` bound
//! it.) For each n, `targets::nlink_with(n, …)` is emitted twice:
//! *split*, bodies of more than `--split` statements as `#[inline(never)]` parts (the emitter's
//! default, what build.rs emits), and *one body*, `split_at: None` (the same code while no body
//! is that long). Each emission is
//! 1. timed (trace + emit, median of 5 runs), with its operation counts and `let`s from
//!    `Emitted::fns`;
//! 2. written to `OUT/nN/<split|one>/gen.rs` beside `main.rs`, the benchmark [`WRAPPER`]: it
//!    reads its inputs from `OUT/nN/inputs.txt` at run time, so that no constant is folded into
//!    the code, and calls each function through an opaque fn pointer, so that none is inlined;
//! 3. compiled with `rustc --edition 2021 -C opt-level=3 -C codegen-units=1` (the binary that is
//!    timed) and, for *split*, with `codegen-units=4` as well (the workspace's release profile);
//! 4. run 3 times, the two variants alternating: every result must equal the numeric path
//!    (`tvsmc-core`) to a relative 1e-10, and ns per call is the median of the runs' medians of
//!    15 repeats of ≥ 10 ms each;
//! 5. with `--callgrind`, counted: instructions per call of each function (its parts and libm
//!    calls included, `valgrind --tool=callgrind --toggle-collect`), a figure that does not
//!    depend on the machine's load.
//!
//! The spatial series goes through the same steps for the split variant only (the emitter's
//! default), in `OUT/<panda|ur5>/split/`: `chain::robot` as build.rs emits it (inertials as an
//! input), with the benchmark [`ROBOT_WRAPPER`] (`gains_from_jets`, `control_from_jets`,
//! `t_rate_from_jets` on 64 joint-sine jets). Expected values: `closed_form::mechanical_gains`
//! on f64 (Ṫ its `t_dot`), and for the controller map the continuous law
//! (`sliding::continuous`) on those gains, τ = u* + Δu, as `tests/generated_robots.rs` checks
//! it.
//!
//! Prints the Markdown tables of docs/performance.md and writes `OUT/scale.md`; for the planar
//! series `OUT/scale.csv` (every figure), `OUT/scale.png` and `OUT/scale.svg` (`docs/scale.png`);
//! for the spatial series `OUT/scale-spatial.csv` (every figure, one row per robot). One rustc
//! runs at a time.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::{CommandFactory, Parser};
use plotters::prelude::*;
use tvsmc_codegen::chain::{robot, Inertials, RobotTarget};
use tvsmc_codegen::emit::{EmitOptions, Emitted, EmittedFn, DEFAULT_SPLIT_AT};
use tvsmc_codegen::targets::{default_sliding, nlink_with, Shipped, NLINK_JET_LEN, PANDA, UR5};
use tvsmc_core::chain::ChainParams;
use tvsmc_core::closed_form::mechanical_gains;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, CHAIN_JET_LEN};
use tvsmc_core::linalg::Mat;
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::numeric::{analyze, gains_at, gains_from_jets, GainsAt};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::{JointReference, JointSine};
use tvsmc_core::sliding::{continuous, Channel};

/// Scale study of the generator on planar n-link arms (see the doc of
/// codegen/examples/scale.rs).
#[derive(Parser)]
#[command(name = "scale")]
struct Args {
    /// Smallest number of links (at least 2).
    #[arg(long, default_value_t = 2)]
    min: usize,
    /// Largest number of links.
    #[arg(long, default_value_t = 6)]
    max: usize,
    /// Output directory.
    #[arg(long, default_value = "out/scale")]
    out: PathBuf,
    /// The split variant splits bodies of more than this many statements.
    #[arg(long, default_value_t = DEFAULT_SPLIT_AT)]
    split: usize,
    /// Skip the one-body variant.
    #[arg(long)]
    no_one_body: bool,
    /// Also count instructions per call with valgrind's callgrind.
    #[arg(long)]
    callgrind: bool,
    /// Also run the spatial series: the shipped Panda and UR5.
    #[arg(long)]
    spatial: bool,
    /// Skip the planar series (with --spatial: the spatial series alone).
    #[arg(long)]
    no_planar: bool,
}

/// The functions `targets::nlink_with` emits, in table order.
const FNS: [&str; 4] = ["gains", "control", "gains_from_jets", "t_rate_from_jets"];
/// Sample time of the checked call.
const T_CHECK: f64 = 1.3;
/// Joint jets given to `*_from_jets`, along the reference (the first one is checked).
const Q_SAMPLES: usize = 64;
/// Largest relative difference (absolute near 0) between the generated and numeric paths.
const TOL: f64 = 1e-10;
/// Runs of each timed binary.
const RUNS: usize = 3;
/// Calls of a function under callgrind.
const CALLS: usize = 1000;

/// What the two benchmark wrappers share: the `libm` shim, `gen.rs`, the timing and checking
/// (`study`), reading the inputs. `main INPUTS` checks and times every function, printing
/// `NAME NS VALUES…` per line; `main INPUTS NAME CALLS` only calls one function, for callgrind.
macro_rules! wrapper_common {
    () => {
        r#"// Written by codegen/examples/scale.rs: the benchmark of gen.rs.

/// The `libm` functions the emitter may call (`graph::Func`, `Func2`), on `std`.
#[allow(dead_code)]
mod libm {
    macro_rules! std_fns {
        ($($name:ident = $f:ident),*) => { $(#[inline] pub fn $name(x: f64) -> f64 { x.$f() })* };
    }
    std_fns!(sin = sin, cos = cos, tan = tan, sqrt = sqrt, exp = exp, log = ln, atan = atan,
        asin = asin, acos = acos, fabs = abs, cbrt = cbrt, exp2 = exp2, expm1 = exp_m1,
        log2 = log2, log10 = log10, log1p = ln_1p, sinh = sinh, cosh = cosh, tanh = tanh,
        asinh = asinh, acosh = acosh, atanh = atanh);
    #[inline] pub fn sincos(x: f64) -> (f64, f64) { x.sin_cos() }
    #[inline] pub fn atan2(y: f64, x: f64) -> f64 { y.atan2(x) }
    #[inline] pub fn pow(x: f64, y: f64) -> f64 { x.powf(y) }
    #[inline] pub fn fmod(x: f64, y: f64) -> f64 { x % y }
    #[inline] pub fn copysign(x: f64, y: f64) -> f64 { x.copysign(y) }
    #[inline] pub fn fdim(x: f64, y: f64) -> f64 { if x > y { x - y } else { 0.0 } }
}

mod gen {
    use super::libm;
    include!("gen.rs");
}

use std::hint::black_box;
use std::time::Instant;

/// Median over 15 repeats (of at least 10 ms each) of the ns per call of `f(k)`.
fn bench(f: impl Fn(usize)) -> f64 {
    let mut iters = 8;
    loop {
        let s = Instant::now();
        (0..iters).for_each(&f);
        if s.elapsed().as_nanos() >= 10_000_000 {
            break;
        }
        iters *= 2;
    }
    let mut v: Vec<f64> = (0..15)
        .map(|_| {
            let s = Instant::now();
            (0..iters).for_each(&f);
            s.elapsed().as_nanos() as f64 / iters as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[7]
}

/// Checks and times `call(k)` (k = 0: the checked inputs; the others vary, so that nothing is
/// hoisted out of the loop), or only calls it `mode.1` times if it is `mode.0`.
fn study<T>(
    name: &str,
    mode: Option<(&str, usize)>,
    call: impl Fn(usize) -> T,
    values: impl Fn(T) -> Vec<f64>,
) {
    match mode {
        Some((only, calls)) if only == name => (0..calls).for_each(|k| {
            black_box(call(k));
        }),
        Some(_) => {}
        None => {
            let ns = bench(|k| {
                black_box(call(k));
            });
            let v: Vec<String> = values(call(0)).iter().map(|x| format!("{x:?}")).collect();
            println!("{name} {ns} {}", v.join(" "));
        }
    }
}

fn arr<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into().expect("an input of the length the generated code reads")
}

fn gains_values(g: gen::Gains) -> Vec<f64> {
    [&g.xs[..], &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda].concat()
}

/// The arrays of the inputs file (one a line) and the mode: `Some((NAME, CALLS))` to only
/// call NAME.
fn read_args() -> (Vec<Vec<f64>>, Option<(String, usize)>) {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("the inputs file");
    let v: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().map(|x| x.parse().expect("a number")).collect())
        .collect();
    let mode = args.get(3).map(|c| (args[2].clone(), c.parse().expect("a number of calls")));
    (v, mode)
}
"#
    };
}

/// The benchmark's `main.rs` for the planar arm, the same for every n.
const WRAPPER: &str = concat!(
    wrapper_common!(),
    r#"
fn main() {
    let (v, mode) = read_args();
    let mode = mode.as_ref().map(|(f, c)| (f.as_str(), *c));
    let (t0, rv, mv, dv) = (v[0][0], arr(&v[1]), arr(&v[2]), arr(&v[3]));
    let (xv, sv) = (arr(&v[4]), arr(&v[5]));
    let qs: Vec<_> = v[6..].iter().map(|q| arr(q)).collect();
    // every input passes through black_box at every call, so that nothing is hoisted
    let t = |k: usize| black_box([t0 + 0.0137 * (k % 1024) as f64]);
    let q = |k: usize| black_box(&qs[k % qs.len()]);
    let (r, m, d) = (|| black_box(&rv), || black_box(&mv), || black_box(&dv));
    let (x, s) = (|| black_box(&xv), || black_box(&sv));

    let gains = black_box(gen::gains as fn(&_, &_, &_, &_) -> _);
    study("gains", mode, |k| gains(&t(k), r(), m(), d()), gains_values);
    let control = black_box(gen::control as fn(&_, &_, &_, &_, &_, &_) -> _);
    let tau_sigma = |c: gen::Control| [c.tau, c.sigma].concat();
    study("control", mode, |k| control(&t(k), r(), m(), d(), x(), s()), tau_sigma);
    let from_jets = black_box(gen::gains_from_jets as fn(&_, &_, &_) -> _);
    study("gains_from_jets", mode, |k| from_jets(q(k), m(), d()), gains_values);
    let t_rate = black_box(gen::t_rate_from_jets as fn(&_, &_, &_) -> _);
    let t_dot = |r: gen::TRate| r.t_dot.to_vec();
    study("t_rate_from_jets", mode, |k| t_rate(q(k), m(), d()), t_dot);
}
"#
);

/// The benchmark's `main.rs` for a robot (`chain::robot`): inputs inertia, design, x, sliding,
/// then the joint jets.
const ROBOT_WRAPPER: &str = concat!(
    wrapper_common!(),
    r#"
fn main() {
    let (v, mode) = read_args();
    let mode = mode.as_ref().map(|(f, c)| (f.as_str(), *c));
    let (mv, dv, xv, sv) = (arr(&v[0]), arr(&v[1]), arr(&v[2]), arr(&v[3]));
    let qs: Vec<_> = v[4..].iter().map(|q| arr(q)).collect();
    // every input passes through black_box at every call, so that nothing is hoisted
    let q = |k: usize| black_box(&qs[k % qs.len()]);
    let (m, d) = (|| black_box(&mv), || black_box(&dv));
    let (x, s) = (|| black_box(&xv), || black_box(&sv));

    let from_jets = black_box(gen::gains_from_jets as fn(&_, &_, &_) -> _);
    study("gains_from_jets", mode, |k| from_jets(q(k), m(), d()), gains_values);
    let control = black_box(gen::control_from_jets as fn(&_, &_, &_, &_, &_) -> _);
    let tau_sigma = |c: gen::Control| [c.tau, c.sigma].concat();
    study("control_from_jets", mode, |k| control(q(k), m(), d(), x(), s()), tau_sigma);
    let t_rate = black_box(gen::t_rate_from_jets as fn(&_, &_, &_) -> _);
    let t_dot = |r: gen::TRate| r.t_dot.to_vec();
    study("t_rate_from_jets", mode, |k| t_rate(q(k), m(), d()), t_dot);
}
"#
);

/// One emission of one n, compiled and run.
#[derive(Clone)]
struct Variant {
    /// Operation counts, `let`s and parts of each function.
    fns: Vec<EmittedFn>,
    /// Trace + emit, ms.
    emit_ms: f64,
    /// rustc's wall clock, s, by codegen-units.
    rustc_s: BTreeMap<u32, f64>,
    /// The codegen-units = 1 binary.
    bin: PathBuf,
    /// ns per call in each run, by function.
    ns: BTreeMap<String, Vec<f64>>,
    /// Instructions per call by function (`--callgrind`).
    ir: BTreeMap<String, f64>,
}

/// One n of the study.
struct Row {
    n: usize,
    split: Variant,
    one: Option<Variant>,
    /// 1-minute load average when this n started and when it finished.
    load: [f64; 2],
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs `cmd` and returns its stdout; panics with its stderr if it fails.
fn stdout_of(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{cmd:?}: cannot start: {e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{cmd:?}: {}\n{stderr}", out.status);
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn load1() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(f64::NAN)
}

fn rustc() -> Command {
    Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
}

/// Smallest and largest value (∞, −∞ if there is none).
fn range(v: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = (f64::INFINITY, f64::NEG_INFINITY);
    v.into_iter()
        .fold((lo, hi), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

fn gains_values(g: &GainsAt) -> Vec<f64> {
    let mats = [&g.a, &g.b, &g.t_mat, &g.d, &g.lambda].map(|m| m.values());
    [&g.xs[..], &g.us, &mats.concat()].concat()
}

/// The state x = x* + (0.01 rad, −0.02 rad/s), the channel gains s0 = 10, q = 0.5, k = 5 (as
/// `tvsmc bench`), and (τ, σ) of the continuous law (33)–(41) there, by the numeric path.
fn law_at(
    (xs, us): (&[f64], &[f64]),
    (t, d, lambda): (&Mat<f64>, &Mat<f64>, &Mat<f64>),
    mu: &[usize],
    alpha: &[Vec<f64>],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = us.len();
    let x: Vec<f64> = (xs.iter().enumerate())
        .map(|(i, v)| v + if i < n { 0.01 } else { -0.02 })
        .collect();
    let sliding = default_sliding(n);
    let channels: Vec<Channel<f64>> = (0..n)
        .map(|i| Channel {
            s: vec![sliding[i]; mu[i] - 1],
            q: sliding[n + i],
            k: sliding[2 * n + i],
        })
        .collect();
    let dx: Vec<f64> = x.iter().zip(xs).map(|(a, b)| a - b).collect();
    let (du, sigma) = continuous(t, d, lambda, mu, alpha, &channels, &dx);
    let tau: Vec<f64> = us.iter().zip(&du).map(|(u, d)| u + d).collect();
    (x, sliding, [tau, sigma].concat())
}

/// Writes one array a line.
fn write_lines(path: &Path, lines: &[Vec<f64>]) {
    let text: Vec<String> = (lines.iter())
        .map(|l| {
            l.iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    write(path, &(text.join("\n") + "\n"));
}

/// Writes the benchmark's inputs for a robot to `path` (inertia, design, x, sliding, then the
/// joint jets, smooth joint sines) and returns what each function must compute from them, by
/// the numeric path (`closed_form::mechanical_gains` on f64).
fn robot_inputs(chain: &ChainParams, path: &Path) -> BTreeMap<&'static str, Vec<f64>> {
    let model = chain.model::<f64>();
    let n = model.dof();
    let design = Design::default_for(n);
    let sine = JointSine {
        center: (0..n).map(|i| 0.1 * i as f64 - 0.2).collect(),
        amplitude: vec![0.4; n],
        period: (0..n).map(|i| 3.0 + 0.5 * i as f64).collect(),
        phase: (0..n).map(|i| 0.7 * i as f64).collect(),
    };
    let qs: Vec<Vec<Jet<f64, CHAIN_JET_LEN>>> = (0..Q_SAMPLES)
        .map(|k| sine.joints(Jet::variable(T_CHECK + 0.17 * k as f64)))
        .collect();
    let g = mechanical_gains(&model, &qs[0], &design);
    let (x, sliding, tau_sigma) = law_at(
        (&g.xs, &g.us),
        (&g.t, &g.d, &g.lambda),
        &vec![2; n],
        &design.alpha,
    );
    let mut lines = vec![
        layout::chain_inertia(&model),
        layout::design(&design),
        x,
        sliding,
    ];
    lines.extend(qs.iter().map(|q| layout::joint_jets(q)));
    write_lines(path, &lines);
    let mats = [&g.a, &g.b, &g.t, &g.d, &g.lambda].map(|m| m.values());
    BTreeMap::from([
        (
            "gains_from_jets",
            [&g.xs[..], &g.us, &mats.concat()].concat(),
        ),
        ("control_from_jets", tau_sigma),
        ("t_rate_from_jets", g.t_dot.values()),
    ])
}

/// Writes the benchmark's inputs for the n-link arm to `path` (one array per line: t, reference,
/// model, design, x, sliding, then the joint jets) and returns what each function must compute
/// from them, by the numeric path.
fn inputs(n: usize, path: &Path) -> BTreeMap<&'static str, Vec<f64>> {
    let arm = NLinkArm::uniform(n);
    let reference = layout::nlink_default_reference(n);
    let design = Design::default_for(n);
    let s = analyze(&arm, &reference, 0.0).expect("STEP 1 on the n-link arm");
    let at = gains_at(&arm, &reference, &design, &s, T_CHECK).expect("numeric gains");
    let (x, sliding, tau_sigma) = law_at(
        (&at.xs, &at.us),
        (&at.t_mat, &at.d, &at.lambda),
        &s.mu,
        &design.alpha,
    );
    let qs: Vec<Vec<Jet<f64, NLINK_JET_LEN>>> = (0..Q_SAMPLES)
        .map(|k| reference.joints(Jet::variable(0.17 * k as f64)))
        .collect();
    let from_jets = gains_from_jets(&arm, &qs[0], &design, &s, 0.0);

    let mut lines = vec![
        vec![T_CHECK],
        layout::nlink_reference(&reference),
        layout::nlink_model(&arm),
        layout::design(&design),
        x,
        sliding,
    ];
    lines.extend(qs.iter().map(|q| layout::joint_jets(q)));
    write_lines(path, &lines);
    BTreeMap::from([
        ("gains", gains_values(&at)),
        ("control", tau_sigma),
        ("gains_from_jets", gains_values(&from_jets)),
        ("t_rate_from_jets", from_jets.t_dot.values()),
    ])
}

impl Variant {
    /// Emits (timed), writes with the benchmark `wrapper` and compiles one variant, once per
    /// codegen-units in `cgus`.
    fn build(
        emit: &dyn Fn(&EmitOptions) -> Emitted,
        wrapper: &str,
        split_at: Option<usize>,
        dir: &Path,
        cgus: &[u32],
    ) -> Variant {
        let opts = EmitOptions {
            generated_by: "codegen/examples/scale.rs",
            split_at,
            ..EmitOptions::default()
        };
        let mut ms = Vec::new();
        let mut emitted = None;
        for _ in 0..5 {
            let t = Instant::now();
            emitted = Some(emit(&opts));
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let e = emitted.expect("emitted");
        std::fs::create_dir_all(dir).unwrap_or_else(|err| panic!("{}: {err}", dir.display()));
        write(&dir.join("gen.rs"), &e.code);
        write(&dir.join("main.rs"), wrapper);
        let mut rustc_s = BTreeMap::new();
        for &cgu in cgus {
            let t = Instant::now();
            stdout_of(
                rustc()
                    .args(["--edition", "2021", "-C", "opt-level=3", "-C"])
                    .arg(format!("codegen-units={cgu}"))
                    .arg(dir.join("main.rs"))
                    .arg("-o")
                    .arg(dir.join(format!("bench-cgu{cgu}"))),
            );
            let s = t.elapsed().as_secs_f64();
            eprintln!("  {}: rustc codegen-units={cgu}: {s:.1} s", dir.display());
            rustc_s.insert(cgu, s);
        }
        Variant {
            fns: e.fns,
            emit_ms: median(ms),
            rustc_s,
            bin: dir.join("bench-cgu1"),
            ns: BTreeMap::new(),
            ir: BTreeMap::new(),
        }
    }

    /// Runs the benchmark once: checks every result against `expected` and records the timings.
    fn bench(&mut self, inputs: &Path, expected: &BTreeMap<&str, Vec<f64>>) {
        let out = stdout_of(Command::new(&self.bin).arg(inputs));
        for line in out.lines() {
            let (name, rest) = line.split_once(' ').expect("NAME NS VALUES…");
            let v: Vec<f64> = rest
                .split(' ')
                .map(|x| x.parse().expect("a number"))
                .collect();
            let want = &expected[name];
            assert_eq!(v.len(), 1 + want.len(), "{}: {name}", self.bin.display());
            let diff = (v[1..].iter().zip(want))
                .map(|(g, w)| (g - w).abs() / w.abs().max(1.0))
                .fold(0.0, f64::max);
            assert!(
                diff <= TOL,
                "{}: `{name}` differs from the numeric path by {diff:e}",
                self.bin.display()
            );
            self.ns.entry(name.into()).or_default().push(v[0]);
        }
        assert_eq!(self.ns.len(), expected.len(), "every function ran: {out}");
    }

    /// Counts the instructions per call of each function with callgrind.
    fn count_instructions(&mut self, inputs: &Path) {
        let names: Vec<String> = self.fns.iter().map(|f| f.name.clone()).collect();
        for name in names {
            let out = self.bin.with_extension(format!("{name}.callgrind"));
            stdout_of(
                Command::new("valgrind")
                    .arg("--tool=callgrind")
                    .arg(format!("--callgrind-out-file={}", out.display()))
                    .arg(format!("--toggle-collect=main::gen::{name}"))
                    .arg(&self.bin)
                    .arg(inputs)
                    .arg(&name)
                    .arg(CALLS.to_string()),
            );
            let text = std::fs::read_to_string(&out).expect("callgrind's output");
            let total: f64 = (text.lines())
                .find_map(|l| l.strip_prefix("totals: ")?.trim().parse().ok())
                .unwrap_or_else(|| panic!("{}: no totals", out.display()));
            self.ir.insert(name, total / CALLS as f64);
        }
    }

    fn ns(&self, f: &str) -> Option<f64> {
        Some(median(self.ns.get(f)?.clone()))
    }

    fn lets(&self) -> usize {
        self.fns.iter().map(|f| f.lets).sum()
    }

    fn parts(&self) -> usize {
        self.fns.iter().map(|f| f.parts).sum()
    }

    fn flops(&self, f: &str) -> Option<f64> {
        let f = self.fns.iter().find(|g| g.name == f)?;
        Some(f.counts.flops() as f64)
    }
}

fn study(n: usize, args: &Args) -> Row {
    let load = load1();
    let dir = args.out.join(format!("n{n}"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let inputs_path = dir.join("inputs.txt");
    let expected = inputs(n, &inputs_path);
    let emit = |opts: &EmitOptions| nlink_with(n, opts);
    let mut split = Variant::build(
        &emit,
        WRAPPER,
        Some(args.split),
        &dir.join("split"),
        &[1, 4],
    );
    // (a one-body build left by an earlier run would mislead)
    let _ = std::fs::remove_dir_all(dir.join("one"));
    let mut one = (!args.no_one_body && split.parts() > 0)
        .then(|| Variant::build(&emit, WRAPPER, None, &dir.join("one"), &[1]));
    for _ in 0..RUNS {
        split.bench(&inputs_path, &expected);
        if let Some(v) = &mut one {
            v.bench(&inputs_path, &expected);
        }
    }
    if args.callgrind {
        split.count_instructions(&inputs_path);
        if let Some(v) = &mut one {
            v.count_instructions(&inputs_path);
        }
    }
    if !args.no_one_body && one.is_none() {
        eprintln!(
            "  n={n}: no body longer than {} statements: one code",
            args.split
        );
        let mut same = split.clone();
        same.rustc_s.retain(|&cgu, _| cgu == 1);
        one = Some(same);
    }
    Row {
        n,
        split,
        one,
        load: [load, load1()],
    }
}

/// One robot of the spatial series: its split variant (the emitter's default, as build.rs).
struct RobotRow {
    name: &'static str,
    dof: usize,
    split: Variant,
    load: [f64; 2],
}

fn robot_study(shipped: &Shipped, args: &Args) -> RobotRow {
    let load = load1();
    let dir = args.out.join(shipped.name);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let chain = shipped.chain();
    let inputs_path = dir.join("inputs.txt");
    let expected = robot_inputs(&chain, &inputs_path);
    let emit = |opts: &EmitOptions| {
        let target = RobotTarget {
            chain: &chain,
            description: format!("{}, the chain to `{}`.", shipped.source, shipped.tip),
            inertials: Inertials::Input,
            forward_dynamics: false,
        };
        robot(&target, opts)
    };
    let split_dir = dir.join("split");
    let mut split = Variant::build(&emit, ROBOT_WRAPPER, Some(args.split), &split_dir, &[1, 4]);
    for _ in 0..RUNS {
        split.bench(&inputs_path, &expected);
    }
    if args.callgrind {
        split.count_instructions(&inputs_path);
    }
    RobotRow {
        name: shipped.name,
        dof: chain.dof(),
        split,
        load: [load, load1()],
    }
}

/// The spatial series' table (every figure in `scale-spatial.csv`).
fn robot_markdown(rows: &[RobotRow]) -> String {
    let mut s = String::from(
        "| robot | dof | `control_from_jets` flops | `gains_from_jets` flops | emitted `let`s \
         | trace + emit, ms | rustc (split), s | `gains_from_jets` ns \
         | `gains_from_jets` instructions |\n\
         |---|--:|--:|--:|--:|--:|--:|--:|--:|\n",
    );
    for r in rows {
        let v = &r.split;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.0} | {} | {} | {} |",
            r.name,
            r.dof,
            opt(v.flops("control_from_jets"), 0),
            opt(v.flops("gains_from_jets"), 0),
            v.lets(),
            v.emit_ms,
            opt(v.rustc_s.get(&1).copied(), 1),
            opt(v.ns("gains_from_jets"), 0),
            opt(v.ir.get("gains_from_jets").copied(), 0),
        );
    }
    let (lo, hi) = range(rows.iter().flat_map(|r| r.load));
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    let _ = writeln!(
        s,
        "\n1-minute load average during the runs: {lo:.1} … {hi:.1}, on {cores} cores."
    );
    s
}

/// Every figure of the spatial series, one row per robot.
/// A CSV of `rows`, one line each, the header from the first row's (column, value) cells.
fn table_csv<R>(rows: &[R], cells: impl Fn(&R) -> Vec<(String, String)>) -> String {
    let header: Vec<String> = cells(&rows[0]).into_iter().map(|c| c.0).collect();
    let mut s = header.join(",") + "\n";
    for r in rows {
        let values: Vec<String> = cells(r).into_iter().map(|c| c.1).collect();
        s += &(values.join(",") + "\n");
    }
    s
}

fn robot_csv(rows: &[RobotRow]) -> String {
    let cells = |r: &RobotRow| {
        let v = &r.split;
        let mut c = vec![
            ("robot".to_string(), r.name.to_string()),
            ("dof".into(), r.dof.to_string()),
        ];
        for f in &v.fns {
            let k = &f.counts;
            let counts = [
                ("nodes", k.nodes),
                ("flops", k.flops()),
                ("calls", k.transcendental()),
                ("lets", f.lets),
                ("parts", f.parts),
            ];
            c.extend(counts.map(|(what, x)| (format!("{}_{what}", f.name), x.to_string())));
        }
        c.push(("lets".into(), v.lets().to_string()));
        c.push(("parts".into(), v.parts().to_string()));
        c.push(("trace_emit_ms".into(), format!("{:.1}", v.emit_ms)));
        for cgu in [1, 4] {
            let rustc = v.rustc_s.get(&cgu).copied();
            c.push((format!("rustc_cgu{cgu}_s"), opt(rustc, 2)));
        }
        for f in &v.fns {
            c.push((format!("{}_ns", f.name), opt(v.ns(&f.name), 1)));
            let ir = v.ir.get(&f.name).copied();
            c.push((format!("{}_instructions", f.name), opt(ir, 0)));
        }
        c.push(("load1_start".into(), format!("{:.2}", r.load[0])));
        c.push(("load1_end".into(), format!("{:.2}", r.load[1])));
        c
    };
    table_csv(rows, cells)
}

/// `v` to `prec` decimals, empty if there is none.
fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or(String::new(), |v| format!("{v:.prec$}"))
}

/// The planar table of docs/performance.md.
fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| n | `control` flops | `gains` flops | emitted `let`s | trace + emit, ms \
         | rustc (split), s | rustc (one body), s | `gains` ns | `gains` instructions |\n\
         |--:|--:|--:|--:|--:|--:|--:|--:|--:|\n",
    );
    for r in rows {
        let (sp, one) = (&r.split, r.one.as_ref());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.0} | {} | {} | {} | {} |",
            r.n,
            opt(sp.flops("control"), 0),
            opt(sp.flops("gains"), 0),
            sp.lets(),
            sp.emit_ms,
            opt(sp.rustc_s.get(&1).copied(), 1),
            opt(one.and_then(|v| v.rustc_s.get(&1).copied()), 1),
            opt(sp.ns("gains"), 0),
            opt(sp.ir.get("gains").copied(), 0),
        );
    }
    s
}

/// Every figure, one row per n.
fn csv(rows: &[Row]) -> String {
    let cells = |r: &Row| {
        let mut c = vec![("n".to_string(), r.n.to_string())];
        for f in &r.split.fns {
            let k = &f.counts;
            let counts = [
                ("nodes", k.nodes),
                ("flops", k.flops()),
                ("calls", k.transcendental()),
            ];
            c.extend(counts.map(|(what, v)| (format!("{}_{what}", f.name), v.to_string())));
        }
        for (name, v) in [("split", Some(&r.split)), ("one", r.one.as_ref())] {
            let mut push = |col: String, f: &dyn Fn(&Variant) -> Option<f64>, prec| {
                c.push((format!("{name}_{col}"), opt(v.and_then(f), prec)));
            };
            push("lets".into(), &|v| Some(v.lets() as f64), 0);
            push("parts".into(), &|v| Some(v.parts() as f64), 0);
            push("trace_emit_ms".into(), &|v| Some(v.emit_ms), 1);
            for cgu in [1, 4] {
                push(
                    format!("rustc_cgu{cgu}_s"),
                    &|v| v.rustc_s.get(&cgu).copied(),
                    2,
                );
            }
            for f in FNS {
                push(format!("{f}_ns"), &|v| v.ns(f), 1);
                push(format!("{f}_instructions"), &|v| v.ir.get(f).copied(), 0);
            }
        }
        c.push(("load1_start".into(), format!("{:.2}", r.load[0])));
        c.push(("load1_end".into(), format!("{:.2}", r.load[1])));
        c
    };
    table_csv(rows, cells)
}

/// Least-squares slope of log y against log x: y ∝ x^slope.
fn power(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let k = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / k, ly.iter().sum::<f64>() / k);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    cov / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

/// Power laws over all n, rustc's growth between the two largest n, the cost of splitting in
/// instructions, the load.
fn summary(rows: &[Row]) -> String {
    let mut s = String::new();
    if let [.., a, b] = rows {
        let col = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
        let n = col(&|r| r.n as f64);
        let _ = writeln!(
            s,
            "Power laws over n = {} … {}: `gains` flops ∝ n^{:.2}, emitted `let`s ∝ n^{:.2}, \
             trace + emit ∝ n^{:.2}.",
            rows[0].n,
            b.n,
            power(&n, &col(&|r| r.split.flops("gains").unwrap_or(f64::NAN))),
            power(&n, &col(&|r| r.split.lets() as f64)),
            power(&n, &col(&|r| r.split.emit_ms)),
        );
        // marginal exponents, where rustc's fixed cost matters least
        let exponent = |va: &Variant, vb: &Variant, cgu| {
            let time = vb.rustc_s.get(&cgu)? / va.rustc_s.get(&cgu)?;
            Some(time.ln() / (vb.lets() as f64 / va.lets() as f64).ln())
        };
        let one = a.one.as_ref().zip(b.one.as_ref());
        let _ = writeln!(
            s,
            "From n = {} to {}: rustc ∝ `let`s^{} (one body), ^{} (split), ^{} (split, cgu 4).",
            a.n,
            b.n,
            opt(one.and_then(|(va, vb)| exponent(va, vb, 1)), 2),
            opt(exponent(&a.split, &b.split, 1), 2),
            opt(exponent(&a.split, &b.split, 4), 2),
        );
    }
    // instructions of the split functions over those of their one body
    let mut extra = Vec::new();
    for r in rows {
        for f in r.split.fns.iter().filter(|f| f.parts > 0) {
            let one = r.one.as_ref().and_then(|v| v.ir.get(&f.name));
            if let (Some(split), Some(one)) = (r.split.ir.get(&f.name), one) {
                extra.push(100.0 * (split / one - 1.0));
            }
        }
    }
    if !extra.is_empty() {
        let (lo, hi) = range(extra);
        let _ = writeln!(
            s,
            "Split functions cost {lo:.0} … {hi:.0} % more instructions per call than one body."
        );
    }
    let (lo, hi) = range(rows.iter().flat_map(|r| r.load));
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    let _ = writeln!(
        s,
        "1-minute load average during the runs: {lo:.1} … {hi:.1}, on {cores} cores."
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

/// A line of a panel: its label, whether dashed, its (n, y) points.
type Series = (String, bool, Vec<(f64, f64)>);

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// One log-scale panel over n.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    (title, y_label): (&str, &str),
    n: (usize, usize),
    series: &[Series],
) -> DrawResult<DB> {
    let (lo, hi) = range(series.iter().flat_map(|s| s.2.iter().map(|p| p.1)));
    let x = (n.0 as f64 - 0.3)..(n.1 as f64 + 0.3);
    // room for the legend above the lines
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x, (lo / 1.5..hi * 4.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("links n")
        .y_desc(y_label)
        .x_labels(n.1 - n.0 + 1)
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
    for (k, (label, dashed, points)) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let style = c.stroke_width(2);
        let line = if *dashed {
            chart.draw_series(DashedLineSeries::new(points.clone(), 8, 5, style))?
        } else {
            chart.draw_series(LineSeries::new(points.clone(), style))?
        };
        line.label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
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

/// Three panels: emitted flops, generation and compile time, evaluation time.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let n = (rows[0].n, rows[rows.len() - 1].n);
    let line = |label: &str, dashed, f: &dyn Fn(&Row) -> Option<f64>| -> Series {
        let points = rows.iter().filter_map(|r| Some((r.n as f64, f(r)?)));
        (label.into(), dashed, points.collect())
    };
    let flops: Vec<Series> = FNS.map(|f| line(f, false, &|r| r.split.flops(f))).into();
    let has_one = rows.iter().any(|r| r.one.is_some());
    let mut times = Vec::new();
    if has_one {
        times.push(line("rustc, one body per function", true, &|r| {
            r.one.as_ref()?.rustc_s.get(&1).copied()
        }));
    }
    times.push(line("rustc, split", false, &|r| {
        r.split.rustc_s.get(&1).copied()
    }));
    times.push(line("rustc, split, codegen-units 4", false, &|r| {
        r.split.rustc_s.get(&4).copied()
    }));
    times.push(line("trace + emit", false, &|r| {
        Some(r.split.emit_ms / 1e3)
    }));
    let mut ns = Vec::new();
    if has_one {
        ns.push(line("gains, one body", true, &|r| {
            r.one.as_ref()?.ns("gains")
        }));
    }
    ns.extend(FNS.map(|f| line(&format!("{f}, split"), false, &|r| r.split.ns(f))));
    let panels = root.split_evenly((1, 3));
    panel(
        &panels[0],
        ("Emitted flops (add + mul + div)", "flops"),
        n,
        &flops,
    )?;
    panel(
        &panels[1],
        ("Generation and compile time", "wall clock, s"),
        n,
        &times,
    )?;
    panel(&panels[2], ("Evaluation time", "ns per evaluation"), n, &ns)?;
    root.present()
}

fn plot(rows: &[Row], out: &Path) {
    plotters::style::register_font(
        FONT,
        FontStyle::Normal,
        include_bytes!("../../assets/DejaVuSans.ttf"),
    )
    .unwrap_or_else(|_| panic!("assets/DejaVuSans.ttf is not a valid font"));
    let size = (1560, 540);
    let png = out.join("scale.png");
    let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    draw(
        &BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area(),
        rows,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", png.display()));
    // The `png` crate directly, as tvsmc's plots do (plotters' encoder pulls in `image`).
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut w| w.write_image_data(&rgb))
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()));
    std::fs::write(&png, &bytes).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
    let mut svg = String::new();
    draw(
        &SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        rows,
    )
    .unwrap_or_else(|e| panic!("scale.svg: {e}"));
    write(&out.join("scale.svg"), &svg);
}

fn main() {
    let args = Args::parse();
    if !args.no_planar && (args.min < 2 || args.max < args.min) {
        let kind = clap::error::ErrorKind::ValueValidation;
        Args::command()
            .error(kind, "need 2 <= --min <= --max")
            .exit();
    }
    if args.no_planar && !args.spatial {
        let kind = clap::error::ErrorKind::ArgumentConflict;
        Args::command()
            .error(kind, "--no-planar without --spatial: nothing to run")
            .exit();
    }
    std::fs::create_dir_all(&args.out).unwrap_or_else(|e| panic!("{}: {e}", args.out.display()));
    let planar = if args.no_planar {
        0..0
    } else {
        args.min..args.max + 1
    };
    let rows: Vec<Row> = planar
        .map(|n| {
            eprintln!("n={n}: trace + emit, compile, run …");
            study(n, &args)
        })
        .collect();
    let robots: Vec<RobotRow> = (if args.spatial { &[PANDA, UR5][..] } else { &[] })
        .iter()
        .map(|r| {
            eprintln!("{}: trace + emit, compile, run …", r.name);
            robot_study(r, &args)
        })
        .collect();
    let version = stdout_of(rustc().arg("--version"));
    let mut md = String::new();
    if !rows.is_empty() {
        md += &format!("{}\n{}\n", markdown(&rows), summary(&rows));
    }
    if !robots.is_empty() {
        md += &format!(
            "Spatial series (`chain::robot`, inertials as inputs, the split variant):\n\n{}\n",
            robot_markdown(&robots)
        );
    }
    md += &format!(
        "Split: bodies of more than {} statements are emitted as `#[inline(never)]` \
         parts; one body: `split_at: None`. Emitted `let`s: in the file of the split variant. \
         Trace + emit: median wall clock of `targets::nlink_with(n, …)` (`chain::robot` for a \
         robot) in this build of the example. rustc: wall clock of `rustc --edition 2021 -C \
         opt-level=3 -C codegen-units=1` on the benchmark (every emitted function, a \
         `std`-backed `libm` shim). ns: median over {RUNS} runs of the median of 15 repeats, \
         inputs varied, through fn pointers. Instructions per call: callgrind. Every result \
         equals the numeric path to a relative {TOL:e}. {}\n",
        args.split,
        version.trim(),
    );
    println!("{md}");
    write(&args.out.join("scale.md"), &md);
    let mut written = vec!["scale.md"];
    if !rows.is_empty() {
        write(&args.out.join("scale.csv"), &csv(&rows));
        plot(&rows, &args.out);
        written.extend(["scale.csv", "scale.png", "scale.svg"]);
    }
    if !robots.is_empty() {
        write(&args.out.join("scale-spatial.csv"), &robot_csv(&robots));
        written.push("scale-spatial.csv");
    }
    eprintln!("wrote {}: {}", args.out.display(), written.join(", "));
}
