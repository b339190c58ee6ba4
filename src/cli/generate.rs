//! `tvsmc generate --config C --out DIR [--precision f64|f32] [--inertials input|baked] [--lang
//! rust|c]`: a config's controller as a standalone `#![no_std]` crate in DIR, for a firmware or
//! any other project to depend on. C is a URDF robot config (a `[robot]` table) or one of the
//! paper's arm. `--lang c` adds the stateless maps in C99 with CasADi's calling convention and
//! a C self-check in `c/` ([`lang_c`]; f64 only).
//!
//! The crate:
//! - `Cargo.toml`: package `tvsmc-<robot>-controller` (`tvsmc-paper-arm-controller` for the
//!   arm), edition 2021, one dependency (`libm`), an empty `[workspace]` table (it builds
//!   standalone even inside another workspace);
//! - `src/lib.rs`: a crate doc (what it is, the input layouts, the command that made it), then
//!   the emitted code in the precision of `--precision` (every input, output, local and literal
//!   f64 or f32, libm's functions of that type). A robot: what [`tvsmc_codegen::Builder`] emits
//!   for the config's design model (its URDF, `[robot]` tip, gravity and armature):
//!   `gains_from_jets`, `control_from_jets`, `t_rate_from_jets`. The arm ([`arm`]): the four
//!   functions of `generated/arm.rs` (`arm_f32.rs` in f32), `gains`, `control`,
//!   `gains_from_jets`, `t_rate_from_jets`, whose reference, model and design are inputs, and
//!   the config's values of those inputs as `pub const` arrays;
//! - `REPORT.md`: operation counts, the structure (μ, the rows of R⁻¹), the model (a robot: the
//!   URDF's name, path and SHA-256, root, tip, gravity, n, the armatures, both inertials modes;
//!   the arm: the config's parameters);
//! - `tests/selfcheck.rs`: the numeric path's values (tvsmc-core on f64) recorded at
//!   [`TRAJECTORY_POINTS`] times along the config's trajectory and [`RANDOM_POINTS`] random
//!   off-trajectory points, compared by `cargo test` with the crate's functions; it depends on
//!   nothing but the crate.
//!
//! **Tolerance.** Every input of a recorded point is a value of the crate's precision (rounded
//! to f32 first for `--precision f32`), and the expected values are the numeric path's f64
//! results at exactly those inputs: the check measures the error of evaluating the emitted code
//! in that precision, nothing else. An entry e_i of an output (xs, A, τ, …) with largest entry
//! max_j |e_j| at that point passes when |got − e_i| ≤ tol · max(|e_i|, [`FLOOR`] · max_j |e_j|):
//! relative, except that entries far below the largest one of their quantity (an entry of A
//! that is a small difference of large terms, a joint's τ near 0) are held to an absolute floor
//! relative to that largest entry, which is the size of the rounding errors they carry. tol is
//! [`F64_TOLERANCE`], or [`F32_TOLERANCE`] ([`F32_SIGMA_TOLERANCE`] for σ, which x − x*
//! amplifies); their docs give the measured errors. The states x of the control map keep every
//! |σ_i| ≥ [`FLOOR`] times σ_i's own scale (its largest value over the candidate states of
//! `state_off`), so sgn σ_i is the same in either precision, on a heavy shoulder and a light
//! wrist alike.
//!
//! Everything is written into a temporary sibling of DIR and renamed into place at the end. DIR
//! may be missing, empty, or a crate an earlier `tvsmc generate` wrote (its `REPORT.md` carries
//! [`REPORT_MARK`]), which is replaced whole; anything else is refused (exit 2, naming `--out`).

pub mod arm;
pub mod capi;
pub mod controller;
pub mod lang_c;
mod selfcheck;

pub(crate) use selfcheck::{
    continuous_law, design_of, selfcheck_rs, state_off, Check, Recorded, SelfCheck, GAINS_OUTPUTS,
};
use selfcheck::{record, robot_checks, STATE_DRAWS};

use super::setup::load_run;
use super::{CliError, PrecisionArg};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
pub use tvsmc_build::package_name;
use tvsmc_build::text::literals_in;
use tvsmc_build::{robot_builder, Route};
use tvsmc_codegen::builder::{inertials_name, tuple, BuildError, GenerationInfo};
use tvsmc_codegen::chain::Inertials;
use tvsmc_codegen::emit::comment_lines as doc_comment;
use tvsmc_codegen::targets::default_sliding;
use tvsmc_codegen::{Emitted, Precision};
use tvsmc_core::chain::{ChainParams, SerialChain};
use tvsmc_core::closed_form::mechanical_gains;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, CHAIN_JET_LEN};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointReference;
use tvsmc_core::sample::{perturbed_chain, random_design, random_jets, Rng};
use tvsmc_core::sliding::{continuous, Channel};
use tvsmc_core::spatial::Inertia;
use tvsmc_runtime::atomic::{check_replaceable, replace_dir, OutputError, Refusal};
use tvsmc_runtime::config::{RobotConfig, RunConfig};

/// `--inertials`: where the inertial parameters live in the generated code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum InertialsArg {
    /// An input array `inertia` (ten parameters per link, then the armatures): a payload or
    /// re-identified parameters need no regeneration.
    #[default]
    Input,
    /// Constants of the code (the config's design model, its `[robot] armature` included).
    Baked,
}

impl From<InertialsArg> for Inertials {
    fn from(a: InertialsArg) -> Inertials {
        match a {
            InertialsArg::Input => Inertials::Input,
            InertialsArg::Baked => Inertials::Baked,
        }
    }
}

/// `--lang`: the languages of the stateless maps in the crate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum LangArg {
    /// Rust only (`src/lib.rs`).
    #[default]
    Rust,
    /// Rust, and the same functions in C99 with CasADi's calling convention in `c/`, with a C
    /// self-check ([`lang_c`]; f64 only).
    C,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Precision {
        match p {
            PrecisionArg::F64 => Precision::F64,
            PrecisionArg::F32 => Precision::F32,
        }
    }
}

/// The line of `REPORT.md` that marks a directory as a crate written by `tvsmc generate` (one
/// that a later run may replace).
pub use tvsmc_build::REPORT_MARK;

/// Points recorded along the config's trajectory (evenly spaced over its duration, both ends
/// included; the arm: over one lap at most, [`tvsmc_runtime::config::Config::horizon`]).
pub const TRAJECTORY_POINTS: usize = 12;
/// Random off-trajectory points (seeded: the same every run).
pub const RANDOM_POINTS: usize = 12;

/// The self-check's tolerance in f64 (module doc, "Tolerance"): 1e-10, 10⁶ times the unit
/// roundoff, with room for the emitted code's other order of operations.
pub const F64_TOLERANCE: f64 = 1e-10;

/// The self-check's tolerance in f32 (module doc, "Tolerance"), for every output but σ: 1e-4,
/// about 1700 times f32's unit roundoff 6e-8. Measured on the recorded points, the worst
/// |got − e| / max(|e|, FLOOR · max |e|) over all outputs but σ: Panda 3.6e-5 (A;
/// `configs/panda-joint-sine.toml`, inertials input), UR5 1.5e-5 (A;
/// `configs/ur5-joint-sine.toml`), the paper's arm 3.3e-5 (an exact zero of Λ off its diagonal,
/// 4.8e-7 against 1.46; `configs/s2-pp-dsmc.toml`); τ alone 5.7e-6, 2.6e-6 and 4.3e-6. A margin
/// of about 3 (6 on UR5), while a wrong constant or a lost term is off by far more.
pub const F32_TOLERANCE: f64 = 1e-4;

/// The self-check's tolerance of σ in f32: 1e-3. σ_i = c̃_i (x − x*) is formed from the
/// difference of the measured state and the reference, so the rounding of x* (about 6e-8 |x*|)
/// comes back amplified by |x*| / |x − x*|, here up to ~100 (offsets of 0.02 rad). Measured:
/// the arm 1.24e-4 (σ_1 = −3.6e-3 at a point whose offsets nearly cancel in it), Panda 2.4e-6,
/// UR5 3.3e-6.
pub const F32_SIGMA_TOLERANCE: f64 = 1e-3;

/// The absolute floor of the tolerance, relative to the largest entry of the same output at the
/// same point (module doc, "Tolerance"): an entry below 1 % of it is held to TOLERANCE · 1 % of
/// it, 16 units of f32 roundoff of the largest entry. (With 1e-3 the exact zeros of the arm's Λ
/// reach 3.3e-4 and A's small entries on UR5 7.7e-5: their errors are the largest entry's.)
pub const FLOOR: f64 = 1e-2;

/// The tolerance of `precision` for the output `output` (`sigma` has its own in f32).
pub fn tolerance_of(precision: Precision, output: &str) -> f64 {
    match (precision, output) {
        (Precision::F64, _) => F64_TOLERANCE,
        (Precision::F32, "sigma") => F32_SIGMA_TOLERANCE,
        (Precision::F32, _) => F32_TOLERANCE,
    }
}

/// The tolerance of `precision` for every output but σ.
pub fn tolerance(precision: Precision) -> f64 {
    tolerance_of(precision, "")
}

/// `1e-4` (σ: `1e-3`) for doc text.
fn tolerance_text(precision: Precision) -> String {
    let (t, s) = (tolerance(precision), tolerance_of(precision, "sigma"));
    if t == s {
        format!("{t:e}")
    } else {
        format!("{t:e} (σ: {s:e})")
    }
}

/// The files of the crate, relative to DIR, in the order they are printed.
pub const FILES: [&str; 4] = [
    "Cargo.toml",
    "src/lib.rs",
    "REPORT.md",
    "tests/selfcheck.rs",
];

/// The stateful controller of a robot crate (unless its law is a baseline), relative to DIR.
pub const CONTROLLER_FILE: &str = "src/controller.rs";

/// `tvsmc generate`: writes the crate and prints one line per file.
pub fn run(
    config: &Path,
    out: &Path,
    inertials: Option<InertialsArg>,
    precision: PrecisionArg,
    lang: LangArg,
) -> Result<(), CliError> {
    for path in generate(config, out, inertials, precision, lang)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Writes the crate of the config `config_path` into `out`; returns the paths written.
/// `inertials` (default input) applies to a robot; the arm's model is always an input, and
/// `--inertials baked` is refused for it. `lang` C adds the `c/` files ([`lang_c`]), in f64
/// only.
pub fn generate(
    config_path: &Path,
    out: &Path,
    inertials: Option<InertialsArg>,
    precision: PrecisionArg,
    lang: LangArg,
) -> Result<Vec<PathBuf>, CliError> {
    if lang == LangArg::C && precision == PrecisionArg::F32 {
        return Err(CliError::Usage(
            "--lang c: the C code is double precision only (CasADi's casadi_real is double);              use --precision f64 with --lang c, or --lang rust for f32 code"
                .into(),
        ));
    }
    let files = match load_run(config_path)? {
        RunConfig::Robot(c) => {
            check_out(out)?;
            robot_crate(
                config_path,
                out,
                &c,
                inertials.unwrap_or_default(),
                precision,
                lang,
            )?
        }
        RunConfig::Arm(c) => {
            if inertials == Some(InertialsArg::Baked) {
                return Err(CliError::Usage(format!(
                    "--inertials baked: --config {} is the paper's arm, whose model (J1 + m1 r1², \
                     J2 + m2 r2², m2 r2 l1, the extra M11 term) is always an input of its code; \
                     --inertials applies to a URDF robot config",
                    config_path.display()
                )));
            }
            check_out(out)?;
            let (texts, c_files) = arm::texts(config_path, out, &c, precision, lang)?;
            let mut files: Vec<(String, String)> =
                FILES.map(String::from).into_iter().zip(texts).collect();
            files.extend(c_files);
            files
        }
    };
    write_crate(out, &files)?;
    Ok(files.iter().map(|(f, _)| out.join(f)).collect())
}

/// The files of a robot config's crate (paths relative to DIR): those of [`FILES`], then, unless
/// the law is a baseline, [`CONTROLLER_FILE`] and the vendored tvsmc-controller
/// ([`controller::vendored`]).
fn robot_crate(
    config_path: &Path,
    out: &Path,
    config: &RobotConfig,
    inertials: InertialsArg,
    precision: PrecisionArg,
    lang: LangArg,
) -> Result<Vec<(String, String)>, CliError> {
    // STEP 1 at t = 0 on the design model: the code is specialized to μ = (2, …, 2).
    config.gain_source().map_err(CliError::Design)?;
    let mode = Inertials::from(inertials);
    let prec = Precision::from(precision);
    let builder = robot_builder(config, mode, prec, "tvsmc generate");
    let (traced, info) = builder.trace().map_err(|e| match e {
        e @ (BuildError::ReadUrdf { .. } | BuildError::Urdf(_)) => CliError::Usage(format!(
            "--config {}: robot.urdf: {e}",
            config_path.display()
        )),
        // emit() writes nothing and names no module: no other error comes from it.
        e => CliError::Check(e.to_string()),
    })?;
    let emitted = traced.emit(&builder.options());
    if info.chain != config.run.design {
        return Err(CliError::Check(format!(
            "{}: the URDF changed while tvsmc generate read it; run it again",
            config.urdf.display()
        )));
    }
    let command = command_line(config_path, out, Some(inertials), precision, lang);
    let package = package_name(&info.robot_name);
    let points = record(config, &info, prec)?;
    let ty = prec.type_name();
    let stateful = controller::controller_rs(config, &info, prec, Route::Generate);
    let ticks = match &stateful {
        Some(_) => controller::record_ticks(config, prec)?,
        None => Vec::new(),
    };
    let extra_tests = match &stateful {
        Some(_) => controller::ticks_test(&package.replace('-', "_"), prec, &ticks),
        None => String::new(),
    };
    let texts = [
        cargo_toml(
            &package,
            &format!(
                "The trajectory-tracking controller of the robot `{}` (tvsmc generate, {ty}): \
                 straight-line, no_std",
                info.robot_name.replace(['"', '\\'], "")
            ),
            stateful.is_some(),
        ),
        lib_rs(
            &package,
            config,
            &info,
            &emitted,
            &command,
            prec,
            stateful.is_some(),
        ),
        report_md(&package, config, &info, &emitted, &command, prec),
        selfcheck_rs(&SelfCheck {
            package: &package,
            precision: prec,
            what: format!(
                "{TRAJECTORY_POINTS} along the config's trajectory and {RANDOM_POINTS} random \
                 off-trajectory states{}",
                match info.inertials {
                    Inertials::Input => " with perturbed inertial parameters",
                    Inertials::Baked => "",
                }
            ),
            checks: robot_checks(info.inertials),
            points: &points,
            extra_tests: &extra_tests,
        }),
    ];
    let mut files: Vec<(String, String)> = FILES.map(String::from).into_iter().zip(texts).collect();
    if lang == LangArg::C {
        files.extend(lang_c::c_files(
            &traced,
            &builder.options(),
            &robot_checks(info.inertials),
            &points,
        )?);
    }
    if let Some(text) = stateful {
        let text = tvsmc_codegen::emit::format_file(&text)
            .map_err(|e| CliError::Check(format!("{CONTROLLER_FILE} does not parse: {e}")))?;
        files.push((CONTROLLER_FILE.into(), text));
        files.extend(controller::vendored());
        let surface = capi::Surface::new(config, &info, prec, Route::Generate);
        let text = tvsmc_codegen::emit::format_file(&capi::capi_rs(&surface))
            .map_err(|e| CliError::Check(format!("{} does not parse: {e}", capi::CAPI_FILE)))?;
        files.push((capi::CAPI_FILE.into(), text));
        let krate = package.replace('-', "_");
        files.push((capi::header_path(&krate), capi::header(&surface)));
        files.push((capi::wrapper_path(&krate), capi::wrapper(&surface)));
        files.push((capi::TICKS_H.into(), capi::ticks_h(&surface, &ticks)));
        files.push((capi::SELFCHECK_C.into(), capi::selfcheck_c(&surface)));
        files.push((capi::SELFCHECK_CPP.into(), capi::selfcheck_cpp(&surface)));
    }
    Ok(files)
}
/// `--out` usable: missing, an empty directory, or a crate of an earlier `tvsmc generate`.
fn check_out(out: &Path) -> Result<(), CliError> {
    let marked = |out: &Path| {
        std::fs::read_to_string(out.join("REPORT.md"))
            .map(|t| t.lines().take(5).any(|l| l == REPORT_MARK))
            .unwrap_or(false)
    };
    check_replaceable(out, marked).map_err(|r| {
        let why = match r {
            Refusal::Unusable(why) => why,
            Refusal::Foreign => format!(
                "a non-empty directory that is not a crate written by tvsmc generate (no \
                 REPORT.md with the line \"{REPORT_MARK}\"): refusing to replace it; choose \
                 another directory or remove this one"
            ),
        };
        CliError::Usage(format!("--out {}: {why}", out.display()))
    })
}

/// Writes `files` (paths relative to `out`) into a temporary sibling of `out`, then puts it in
/// the place of `out` (a previous crate there is removed only once the new one is in place).
fn write_crate(out: &Path, files: &[(String, String)]) -> Result<(), CliError> {
    replace_dir(out, "tvsmc-generate", |tmp: &Path| {
        for (rel, text) in files {
            let path = tmp.join(rel);
            let fail = |path: &Path, source: std::io::Error| {
                CliError::Output(OutputError {
                    path: path.to_path_buf(),
                    source,
                })
            };
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
            }
            std::fs::write(&path, text).map_err(|e| fail(&path, e))?;
        }
        Ok(())
    })
}

/// A path as a shell word: quoted when it holds anything but `[A-Za-z0-9_./-]`.
fn shell_word(p: &Path) -> String {
    let s = p.display().to_string();
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_./-".contains(c))
    {
        s
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The command that writes this crate (the same arguments give the same bytes).
fn command_line(
    config: &Path,
    out: &Path,
    inertials: Option<InertialsArg>,
    precision: PrecisionArg,
    lang: LangArg,
) -> String {
    let mut s = format!(
        "tvsmc generate --config {} --out {} --precision {}",
        shell_word(config),
        shell_word(out),
        Precision::from(precision).type_name()
    );
    if let Some(i) = inertials {
        let _ = write!(s, " --inertials {}", inertials_name(i.into()));
    }
    if lang == LangArg::C {
        s.push_str(" --lang c");
    }
    s
}

/// `x` rounded to the nearest value of `precision` (f32: the value the f32 code is given).
pub fn round_to(precision: Precision, x: f64) -> f64 {
    match precision {
        Precision::F64 => x,
        Precision::F32 => f64::from(x as f32),
    }
}

/// `v`, each rounded to `precision`.
fn rounded(precision: Precision, v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| round_to(precision, x)).collect()
}

/// Shortest round-trip f64 literals, `, `-separated, wrapped to lines of about 100 columns,
/// each starting with `indent`.
fn literals(v: &[f64], indent: &str) -> String {
    literals_in(Precision::F64, v, indent)
}

fn cargo_toml(package: &str, description: &str, vendored: bool) -> String {
    let controller = match vendored {
        true => format!(
            "# The laws, the observer and the controller tick (src/controller.rs runs them), \
             copied from tvsmc.\ntvsmc-controller = {{ path = \"{}\" }}\n",
            controller::VENDOR_DIR
        ),
        false => String::new(),
    };
    let lib = match vendored {
        true => "\n\
                 # The C ABI (src/capi.rs, include/): a static and a shared library beside the rlib.\n\
                 [lib]\n\
                 crate-type = [\"staticlib\", \"cdylib\", \"rlib\"]\n\
                 \n\
                 [features]\n\
                 # Links the host's std for the panic handler the static and shared libraries need. A\n\
                 # firmware depends on the crate with default-features = false (the rlib, its own\n\
                 # #[panic_handler]), or builds the static library with panic-handler (a loop).\n\
                 default = [\"std\"]\n\
                 std = []\n\
                 panic-handler = []\n",
        false => "",
    };
    format!(
        "# {REPORT_MARK}\n\
         [package]\n\
         name = \"{package}\"\n\
         version = \"0.1.0\"\n\
         edition = \"2021\"\n\
         description = \"{description}\"\n\
         publish = false\n\
         \n\
         [dependencies]\n\
         libm = \"0.2\"\n\
         {controller}\
         {lib}\
         \n\
         # Its own workspace: the crate builds standalone even inside another workspace's tree.\n\
         [workspace]\n"
    )
}

/// The layouts of the inputs and outputs, as Markdown list items (for the crate doc).
fn layouts(info: &GenerationInfo, joints: &[String], ty: &str) -> String {
    let n = info.n;
    let inertia = match info.inertials {
        Inertials::Input => format!(
            "- `inertia: &[{ty}; {}]`: per link, root → tip, `[m, m c_x, m c_y, m c_z, I_xx, \
             I_xy, I_yy, I_xz, I_yz, I_zz]` in the joint frame with I about the joint origin (kg, \
             kg·m, kg·m²), then the {n} armatures (kg·m², kg for a prismatic joint). REPORT.md \
             lists the config's design-model values.\n",
            11 * n
        ),
        Inertials::Baked => "- no `inertia` argument: the inertial parameters and armatures of \
                             the config's design model are constants of the code.\n"
            .into(),
    };
    format!(
        "- `q: &[{ty}; {q}]`: the reference's joint jets, `q[3i + k]` = k-th time derivative of \
         joint i (k = 0, 1, 2: q*, q̇*, q̈*; rad or m), joints root → tip: {names}.\n\
         {inertia}\
         - `design: &[{ty}; {q}]`: λ_1 … λ_{n}, then α^i_0, α^i_1 per joint (each error \
         channel's poles are the roots of s² + α^i_1 s + α^i_0).\n\
         - `x: &[{ty}; {x}]`: the measured state (q_1 … q_{n}, q̇_1 … q̇_{n}).\n\
         - `sliding: &[{ty}; {q}]`: s0_1 … s0_{n}, q_1 … q_{n}, k_1 … k_{n} of the continuous \
         law.\n\
         - Outputs, matrices row-major: `Gains {{ xs: [{ty}; {x}], us: [{ty}; {n}], a: [{ty}; \
         {xx}], b: [{ty}; {xn}], t: [{ty}; {xx}], d: [{ty}; {xn}], lambda: [{ty}; {nn}] }}`, \
         `Control {{ tau: [{ty}; {n}], sigma: [{ty}; {n}] }}`, `TRate {{ t_dot: [{ty}; {xx}] \
         }}`.\n",
        q = 3 * n,
        x = 2 * n,
        xx = 4 * n * n,
        xn = 2 * n * n,
        nn = n * n,
        names = joints
            .iter()
            .map(|j| format!("`{j}`"))
            .collect::<Vec<_>>()
            .join(", "),
    )
}

/// A sentence on the precision, for crate docs.
fn precision_note(precision: Precision) -> &'static str {
    match precision {
        Precision::F64 => "Double precision (f64).",
        Precision::F32 => {
            "Single precision: every input, output, local and constant is f32 and libm's f32 \
             functions are called (`sincosf`, `sqrtf`, …), for targets without double-precision \
             hardware."
        }
    }
}

fn lib_rs(
    package: &str,
    config: &RobotConfig,
    info: &GenerationInfo,
    emitted: &Emitted,
    command: &str,
    precision: Precision,
    stateful: bool,
) -> String {
    let joints: Vec<String> = config.joints.iter().map(|j| j.name.clone()).collect();
    let args = match info.inertials {
        Inertials::Input => "q, inertia, design",
        Inertials::Baked => "q, design",
    };
    let ty = precision.type_name();
    let doc = format!(
        "# `{package}`\n\
         \n\
         The trajectory-tracking controller of the robot `{robot}` ({file}: the chain from \
         `{root}` to `{tip}`, {n} joints, gravity {g} m/s² in the root frame), generated by \
         tvsmc: time-varying pole placement (Mutoh) with a continuous sliding-mode law, as \
         straight-line Rust. `#![no_std]`, no allocator, no `unsafe`, {deps}; \
         the only value-dependent operation is sgn σ (`libm::copysign`). {note}\n\
         \n\
         {stateful}\
         - [`gains_from_jets`]`({args})` → [`Gains`]: x*, u*, A, B, T, D, Λ of the linearization \
         along the reference and the pole placement, from the reference's joint jets (any \
         trajectory: the trajectory is an input);\n\
         - [`control_from_jets`]`({args}, x, sliding)` → [`Control`]: (τ, σ) of the continuous \
         law at the state x, τ = u* + Δu (N·m, N);\n\
         - [`t_rate_from_jets`]`({args})` → [`TRate`]: Ṫ, for checking identity (26).\n\
         \n\
         ## Input layouts ({ty}, SI units)\n\
         \n\
         {layouts}\
         \n\
         ## How it was generated\n\
         \n\
         ```text\n\
         {command}\n\
         ```\n\
         \n\
         by tvsmc {version} from `{urdf}` (SHA-256 `{sha}`), inertials `{mode}`, armature {arm}. \
         REPORT.md has the operation counts (both inertials modes) and the model; \
         `tests/selfcheck.rs` holds the values of tvsmc's numeric path at {points} points, \
         which `cargo test` compares with these functions to {tol} relative.",
        robot = info.robot_name,
        file = info.urdf_file_name(),
        root = info.root,
        tip = info.tip,
        n = info.n,
        g = tuple(&info.gravity),
        note = precision_note(precision),
        layouts = layouts(info, &joints, ty),
        version = env!("CARGO_PKG_VERSION"),
        urdf = info.urdf.display(),
        sha = info.urdf_sha256,
        mode = inertials_name(info.inertials),
        arm = tuple(&info.armature),
        points = TRAJECTORY_POINTS + RANDOM_POINTS,
        tol = tolerance_text(precision),
        deps = match stateful {
            true => "two dependencies (`libm`, and `tvsmc-controller`, copied into `vendor/`)",
            false => "one dependency (`libm`)",
        },
        stateful = match stateful {
            true =>
                "[`controller::Controller`] is the config's whole controller: its law, \
                     estimator, friction feed-forward and torque limits ([`controller::\
                     DEFAULT_PARAMS`]) on [`gains_from_jets`] along the config's reference, one \
                     tick from measured positions (and rates) to a clipped torque, as `tvsmc \
                     serve` answers. The stateless maps:\n\n",
            false => "",
        },
    );
    let mut s = doc_comment("//!", &doc);
    if stateful {
        s.push_str(
            "#![no_std]\n\
             // Only the C ABI (src/capi.rs) uses unsafe code, at the boundary.\n\
             #![deny(unsafe_code)]\n\n\
             // The host's std, for the panic handler a staticlib or cdylib needs (the default \
             feature);\n\
             // a firmware links the rlib with its own handler, or takes `panic-handler`.\n\
             #[cfg(feature = \"std\")]\n\
             extern crate std;\n\n\
             #[cfg(all(feature = \"panic-handler\", not(feature = \"std\")))]\n\
             #[panic_handler]\n\
             fn panic(_: &core::panic::PanicInfo) -> ! {\n    loop {}\n}\n\n\
             pub mod capi;\n\
             pub mod controller;\n\n",
        );
    } else {
        s.push_str("#![no_std]\n#![forbid(unsafe_code)]\n\n");
    }
    s.push_str(&emitted.code);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    s
}

/// The "Self-check" section of a REPORT.md: `points` describes where the values come from.
fn selfcheck_section(points: &str, precision: Precision) -> String {
    format!(
        "\n## Self-check (`tests/selfcheck.rs`)\n\n{points} Every input is a value of the \
         crate's precision ({ty}), and the expected values are the numeric path's f64 results at \
         exactly those inputs. `cargo test` compares every output of every function with them: \
         entry i of an output passes when |got − e_i| ≤ tol · max(|e_i|, {FLOOR:e} · max_j \
         |e_j|), the max over the entries of that output at that point (an absolute floor for \
         entries far below the largest of their quantity, which carry rounding errors of its \
         size), tol = {tol}. The states x keep every |σ_i| ≥ {FLOOR:e} times σ_i's own \
         scale (its largest value over {STATE_DRAWS} candidate states), so sgn σ is the same in \
         any precision. `cargo test -- --nocapture` prints the worst error of each output.\n",
        ty = precision.type_name(),
        tol = tolerance_text(precision),
    )
}

fn report_md(
    package: &str,
    config: &RobotConfig,
    info: &GenerationInfo,
    emitted: &Emitted,
    command: &str,
    precision: Precision,
) -> String {
    let model = info.chain.model::<f64>();
    let mut s = format!(
        "# `{package}`: the controller of `{}`\n\n{REPORT_MARK}\n\nWritten by tvsmc {} with\n\n\
         ```text\n{command}\n```\n\nPrecision: {}\n\n",
        info.robot_name,
        env!("CARGO_PKG_VERSION"),
        precision.type_name(),
    );
    s.push_str(&info.markdown(emitted));
    let _ = write!(
        s,
        "\n## The design model's `inertia` input\n\n\
         The config's design model (the URDF, `[robot] armature`) in the layout of the `inertia` \
         argument ({} values: ten per link, then the armatures){}:\n\n```text\n{}```\n",
        11 * info.n,
        match info.inertials {
            Inertials::Input => "",
            Inertials::Baked => "; with `--inertials baked` these are constants of the code",
        },
        literals(&layout::chain_inertia(&model), "")
    );
    let design = layout::design(&config.design());
    s.push_str(&selfcheck_section(
        &format!(
            "The values of tvsmc's numeric path (`tvsmc_core::closed_form::mechanical_gains` on \
             f64, and `tvsmc_core::sliding::continuous` + u* for the control map) at \
             {TRAJECTORY_POINTS} times evenly spaced over the config's duration ({} s) on its \
             trajectory, with the config's design ({}), and at {RANDOM_POINTS} seeded random \
             off-trajectory joint jets with another design{}; sliding = ([10; n], [0.5; n], \
             [5; n]), x = x* + a deterministic offset.",
            config.horizon(),
            tuple(&design),
            match info.inertials {
                Inertials::Input =>
                    " and perturbed inertial parameters (masses and inertias scaled by up to \
                     ±30 %, a tip payload of up to 2 kg, armatures in [0, 0.1])",
                Inertials::Baked => " (the inertial parameters are baked in: the design model's)",
            }
        ),
        precision,
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_round_trip_and_wrap() {
        let v = [0.1, -2.5, 1e-7, 0.0, 1.0 / 3.0];
        let text = literals(&v, "  ");
        let back: Vec<f64> = text
            .split(',')
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(back, v);
        let long = literals(&[1.0 / 7.0; 40], "    ");
        assert!(long.lines().all(|l| l.len() <= 100), "{long}");
    }

    #[test]
    fn commands_quote_odd_paths() {
        let c = command_line(
            Path::new("configs/ur5.toml"),
            Path::new("my dir"),
            Some(InertialsArg::Baked),
            PrecisionArg::F32,
            LangArg::Rust,
        );
        assert_eq!(
            c,
            "tvsmc generate --config configs/ur5.toml --out 'my dir' --precision f32 \
             --inertials baked"
        );
        let c = command_line(
            Path::new("configs/s2.toml"),
            Path::new("arm"),
            None,
            PrecisionArg::F64,
            LangArg::C,
        );
        assert_eq!(
            c,
            "tvsmc generate --config configs/s2.toml --out arm --precision f64 --lang c"
        );
    }
}
