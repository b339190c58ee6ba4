//! `tvsmc generate` through the built binary: the standalone crate of a robot config (its four
//! files, their contents, the same bytes on a second run, a previous crate replaced), the
//! `--inertials baked` variant, the paper's arm in f32 and f64 and UR5 in f32 (each crate's
//! `cargo test --offline` run: its self-check passes, and fails once a recorded value is
//! tampered with), and every refusal (a missing config, a bad URDF path, a bad `--precision`,
//! `--inertials baked` on the arm, a foreign or non-directory `--out`): exit 2, nothing written.
//!
//! The nested builds cost time (2 cores: the arm's crates a few seconds each, UR5's ~10 s);
//! Panda's (about 1 MB of code) is left out: `cd DIR && cargo test --offline` runs it by hand.

use std::path::Path;
use std::process::Command;
use tvsmc::cli::generate::capi::{CAPI_FILE, SELFCHECK_C, SELFCHECK_CPP, TICKS_H};
use tvsmc::cli::generate::controller::{CONTROLLER_SOURCES, VENDOR_DIR};
use tvsmc::cli::generate::{CONTROLLER_FILE, FILES};

mod common;
use common::{repo, s, temp};

/// What one run of the binary gave.
struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

fn tvsmc(args: &[&str]) -> Out {
    let out = Command::new(env!("CARGO_BIN_EXE_tvsmc"))
        .args(args)
        .output()
        .expect("the tvsmc binary runs");
    let out = Out {
        code: out.status.code().expect("exited, not killed by a signal"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    for text in [&out.stdout, &out.stderr] {
        assert!(
            !text.contains("panicked") && !text.contains("internal error"),
            "tvsmc {args:?}:\n{text}"
        );
    }
    out
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The four files of the crate in `dir`.
fn read_crate(dir: &Path) -> Vec<String> {
    FILES
        .iter()
        .map(|f| std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")))
        .collect()
}

/// Asserts a bad-input refusal: exit 2, an `error:` line containing each of `words`, nothing on
/// stdout.
fn refused(o: &Out, words: &[&str]) {
    assert_eq!(o.code, 2, "exit code; stderr:\n{}", o.stderr);
    assert!(o.stderr.starts_with("error: "), "{}", o.stderr);
    for w in words {
        assert!(o.stderr.contains(w), "stderr lacks `{w}`:\n{}", o.stderr);
    }
    assert!(o.stdout.is_empty(), "stdout:\n{}", o.stdout);
}

#[test]
fn ur5_crate_has_its_files_and_the_same_bytes_on_a_second_run() {
    let tmp = temp("ur5");
    // A parent that does not exist yet is created.
    let out = tmp.0.join("nested").join("ur5-controller");
    let config = repo("configs/ur5-joint-sine.toml");
    let args = ["generate", "--config", s(&config), "--out", s(&out)];
    let o = tvsmc(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let vendored: Vec<String> = CONTROLLER_SOURCES
        .iter()
        .map(|(name, _)| format!("{VENDOR_DIR}/src/{name}"))
        .collect();
    let all: Vec<String> = FILES
        .iter()
        .map(|f| f.to_string())
        .chain([
            CONTROLLER_FILE.to_string(),
            format!("{VENDOR_DIR}/Cargo.toml"),
        ])
        .chain(vendored)
        .chain([
            CAPI_FILE.to_string(),
            "include/tvsmc_ur5_controller.h".to_string(),
            "include/tvsmc_ur5_controller.hpp".to_string(),
            TICKS_H.to_string(),
            SELFCHECK_C.to_string(),
            SELFCHECK_CPP.to_string(),
        ])
        .collect();
    let expected: Vec<String> = all
        .iter()
        .map(|f| format!("wrote {}", out.join(f).display()))
        .collect();
    assert_eq!(o.stdout.lines().collect::<Vec<_>>(), expected);
    assert_eq!(
        listing(&out),
        [
            "Cargo.toml",
            "REPORT.md",
            "include",
            "src",
            "tests",
            "vendor"
        ]
    );
    assert_eq!(
        listing(&out.join("src")),
        ["capi.rs", "controller.rs", "lib.rs"]
    );
    assert_eq!(listing(&out.join("tests")), ["c", "selfcheck.rs"]);
    assert_eq!(
        listing(&out.join("tests/c")),
        ["selfcheck.c", "selfcheck.cpp", "ticks.h"]
    );
    assert_eq!(
        listing(&out.join("include")),
        ["tvsmc_ur5_controller.h", "tvsmc_ur5_controller.hpp"]
    );
    // The vendored tvsmc-controller is this repository's, file for file.
    for (name, _) in CONTROLLER_SOURCES {
        let copy = std::fs::read_to_string(out.join(VENDOR_DIR).join("src").join(name)).unwrap();
        let source = std::fs::read_to_string(repo("controller/src").join(name)).unwrap();
        assert!(
            copy == source,
            "vendored {name} differs from controller/src/{name}"
        );
    }
    let mut sources: Vec<String> = listing(&repo("controller/src"));
    sources.retain(|f| f.ends_with(".rs"));
    let listed: Vec<&str> = CONTROLLER_SOURCES.iter().map(|(n, _)| *n).collect();
    assert_eq!(sources, listed, "CONTROLLER_SOURCES is controller/src");
    let vendored_toml = std::fs::read_to_string(out.join(VENDOR_DIR).join("Cargo.toml")).unwrap();
    assert!(!vendored_toml.contains("workspace"), "{vendored_toml}");
    // Nothing left beside it.
    assert_eq!(listing(&tmp.0.join("nested")), ["ur5-controller"]);

    let [cargo, lib, report, selfcheck]: [String; 4] = read_crate(&out).try_into().unwrap();
    // Cargo.toml: the package, libm and the vendored controller only, its own workspace.
    assert!(
        cargo.contains("name = \"tvsmc-ur5-controller\"\n"),
        "{cargo}"
    );
    assert!(cargo.contains("edition = \"2021\"\n"), "{cargo}");
    let deps = cargo.split("[dependencies]\n").nth(1).unwrap();
    let dep_lines: Vec<&str> = deps
        .lines()
        .take_while(|l| !l.starts_with('['))
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .collect();
    assert_eq!(
        dep_lines,
        [
            "libm = \"0.2\"",
            "tvsmc-controller = { path = \"vendor/tvsmc-controller\" }"
        ],
        "{cargo}"
    );
    assert!(cargo.lines().any(|l| l == "[workspace]"), "{cargo}");
    // src/lib.rs: no_std, the three functions, the command.
    for needle in [
        "#![no_std]\n",
        "#![deny(unsafe_code)]\n",
        "pub fn gains_from_jets(q: &[f64; 18], inertia: &[f64; 66], design: &[f64; 18]) -> Gains",
        "pub fn control_from_jets(",
        "pub fn t_rate_from_jets(",
        "// @generated by tvsmc generate — do not edit.",
        "//! tvsmc generate --config ",
        "`shoulder_pan_joint`",
        "pub mod capi;\n",
        "pub mod controller;\n",
    ] {
        assert!(lib.contains(needle), "src/lib.rs lacks {needle:?}");
    }
    // The C ABI: the static and shared libraries beside the rlib, std for their panic handler.
    assert!(
        cargo.contains("crate-type = [\"staticlib\", \"cdylib\", \"rlib\"]\n")
            && cargo.contains("default = [\"std\"]\n"),
        "{cargo}"
    );
    let header = std::fs::read_to_string(out.join("include/tvsmc_ur5_controller.h")).unwrap();
    for needle in [
        "#define TVSMC_UR5_N 6\n",
        "#define TVSMC_UR5_JOINT_NAMES { \"shoulder_pan_joint\",",
        "int tvsmc_ur5_step(void *h, double t, const double *q, const double *qd, double *tau, \
         double *sigma);",
        "#define TVSMC_UR5_FAULT_NOT_FINITE 1 ",
        "} tvsmc_ur5_params;",
    ] {
        assert!(header.contains(needle), "the header lacks {needle:?}");
    }
    // UR5: 6 joints, 8 (64 + 64·6 + 4·36) bytes (asserted by the crate when it compiles).
    assert!(header.contains("#define TVSMC_UR5_CONTROLLER_SIZE 4736\n"));
    let hpp = std::fs::read_to_string(out.join("include/tvsmc_ur5_controller.hpp")).unwrap();
    for needle in [
        "#include \"tvsmc_ur5_controller.h\"\n",
        "namespace tvsmc_ur5 {\n",
        "using real = double;\n",
        "    fault_not_finite = TVSMC_UR5_FAULT_NOT_FINITE, ///< ",
        "        alignas(TVSMC_UR5_CONTROLLER_ALIGN) unsigned char bytes[TVSMC_UR5_CONTROLLER_SIZE];\n",
        "    Status step(double t, const Joints &q, const Joints &qd, Joints &tau,\n",
    ] {
        assert!(hpp.contains(needle), "the C++ wrapper lacks {needle:?}");
    }
    // src/controller.rs: the config's law (discrete, measured rates, the URDF's limits).
    let controller = std::fs::read_to_string(out.join(CONTROLLER_FILE)).unwrap();
    for needle in [
        "pub struct Controller {",
        "pub const DEFAULT_PARAMS: Params = Params {",
        "law: LawParams::Discrete {",
        "observer: None,",
        "pub const REFERENCE: JointSine<N> = JointSine {",
        "pub const N: usize = 6;",
    ] {
        assert!(
            controller.contains(needle),
            "src/controller.rs lacks {needle:?}"
        );
    }
    assert!(lib.starts_with("//! # `tvsmc-ur5-controller`\n"));
    // REPORT.md: the marker, the model, both inertials modes.
    for needle in [
        "@generated by tvsmc generate — do not edit.",
        "| robot | `ur5` |",
        "| root link | `world` |",
        "| tip link | `tool0` |",
        "| gravity (root frame) | (0.0, 0.0, -9.81) m/s² |",
        "| joints n | 6 |",
        "| armature | (0.0, 0.0, 0.0, 0.0, 0.0, 0.0) kg·m²",
        "μ = (2, …, 2)",
        "[M_i, 0]",
        "no elimination order is needed",
        "## Operation counts, inertials `input` (this code)",
        "## Operation counts, inertials `baked` (the other mode, for comparison)",
        "| `gains_from_jets` |",
        "ur5.urdf`",
    ] {
        assert!(
            report.contains(needle),
            "REPORT.md lacks {needle:?}:\n{report}"
        );
    }
    let sha = report
        .lines()
        .find_map(|l| l.strip_prefix("| URDF SHA-256 | `"))
        .and_then(|l| l.strip_suffix("` |"))
        .unwrap();
    assert!(
        sha.len() == 64 && sha.chars().all(|c| c.is_ascii_hexdigit()),
        "{sha}"
    );
    // The self-check: ≥ 20 points, every function, nothing but the crate.
    let points = selfcheck.matches("\n        at: \"").count();
    assert!(points >= 20, "{points} points");
    assert!(selfcheck.contains(&format!("static POINTS: [Point; {points}]")));
    assert!(selfcheck.contains("on the config's trajectory\""));
    assert!(selfcheck.contains("\"random off-trajectory state 11\""));
    for f in [
        "gains_from_jets(",
        "t_rate_from_jets(",
        "control_from_jets(",
    ] {
        assert!(selfcheck.contains(f), "{f}");
    }
    let uses: Vec<&str> = selfcheck
        .lines()
        .filter(|l| l.starts_with("use ") || l.starts_with("extern crate"))
        .collect();
    assert_eq!(
        uses,
        ["use tvsmc_ur5_controller::{control_from_jets, gains_from_jets, t_rate_from_jets};"]
    );
    assert!(selfcheck.contains("fn the_controller_answers_as_tvsmc_serve()"));
    assert!(selfcheck.contains("static TICKS: [Recorded; 40]"));
    assert!(selfcheck.contains("const TOLERANCE: f64 = 1e-10;\n"));
    assert!(selfcheck.contains("const SIGMA_TOLERANCE: f64 = 1e-10;\n"));
    assert!(selfcheck.contains("const FLOOR: f64 = 1e-2;\n"));
    assert!(selfcheck.contains("q: [f64; 18],"));
    assert!(lib.contains("--precision f64 --inertials input"));

    // Again: a previous crate is replaced, with the same bytes.
    let before = read_crate(&out);
    std::fs::write(out.join("REPORT.md.orig"), "a stray file").unwrap();
    let o = tvsmc(&args);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(read_crate(&out) == before, "a second run changed the bytes");
    assert!(
        !out.join("REPORT.md.orig").exists(),
        "the old crate is replaced whole"
    );
    assert_eq!(listing(&tmp.0.join("nested")), ["ur5-controller"]);
}

#[test]
fn baked_inertials_take_no_inertia_input() {
    let tmp = temp("baked");
    let out = tmp.0.join("ur5");
    let config = repo("configs/ur5-joint-sine.toml");
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&config),
        "--out",
        s(&out),
        "--inertials",
        "baked",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let [_, lib, report, selfcheck]: [String; 4] = read_crate(&out).try_into().unwrap();
    assert!(lib.contains("pub fn gains_from_jets(q: &[f64; 18], design: &[f64; 18]) -> Gains"));
    assert!(lib.contains("--inertials baked"));
    assert!(report.contains("## Operation counts, inertials `baked` (this code)"));
    assert!(report.contains("## Operation counts, inertials `input` (the other mode"));
    assert!(!selfcheck.contains("inertia:"));
    assert!(selfcheck.contains("gains_from_jets(&p.q, &p.design)"));
}

/// The config's super-twisting options reach the crate's controller: `reaching = "direct"`
/// (the default is integral) and the explicit discretization.
#[test]
fn the_super_twisting_options_reach_the_generated_controller() {
    let tmp = temp("reaching");
    let text = std::fs::read_to_string(repo("configs/ur5-joint-sine.toml")).unwrap();
    let urdf = repo("robots/ur5.urdf");
    let text = text
        .replacen("\"../robots/ur5.urdf\"", &format!("{:?}", s(&urdf)), 1)
        .replacen(
            "law = \"discrete\"",
            "law = \"super_twisting\"\nreaching = \"direct\"\ndiscretization = \"explicit\"",
            1,
        );
    let config = tmp.0.join("ur5.toml");
    std::fs::write(&config, &text).unwrap();
    let out = tmp.0.join("ur5");
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let controller = std::fs::read_to_string(out.join("src/controller.rs")).unwrap();
    for needle in [
        "LawParams::SuperTwisting {",
        "discretization: Discretization::Explicit,",
        "reaching: Reaching::Direct,",
    ] {
        assert!(controller.contains(needle), "{needle:?} missing");
    }
    let defaulted = text.replacen("reaching = \"direct\"\n", "", 1);
    std::fs::write(&config, defaulted).unwrap();
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let controller = std::fs::read_to_string(out.join("src/controller.rs")).unwrap();
    assert!(controller.contains("reaching: Reaching::Integral,"));
}

#[test]
fn bad_configs_exit_2_and_write_nothing() {
    let tmp = temp("bad");
    let out = tmp.0.join("out");
    // No such file.
    let missing = tmp.0.join("missing.toml");
    let o = tvsmc(&["generate", "--config", s(&missing), "--out", s(&out)]);
    refused(&o, &["--config", "missing.toml", "cannot read"]);
    // A URDF path that does not exist.
    let text = std::fs::read_to_string(repo("configs/ur5-joint-sine.toml"))
        .unwrap()
        .replace("\"../robots/ur5.urdf\"", "\"no-such-robot.urdf\"");
    assert!(text.contains("no-such-robot.urdf"));
    let bad = tmp.0.join("bad-urdf.toml");
    std::fs::write(&bad, text).unwrap();
    let o = tvsmc(&["generate", "--config", s(&bad), "--out", s(&out)]);
    refused(&o, &["robot.urdf", "no-such-robot.urdf"]);
    // The paper's arm has no inertials to bake.
    let arm = repo("configs/s1-pp-csmc.toml");
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&arm),
        "--out",
        s(&out),
        "--inertials",
        "baked",
    ]);
    refused(
        &o,
        &["--inertials baked", "the paper's arm", "always an input"],
    );
    // A bad precision (clap).
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&arm),
        "--out",
        s(&out),
        "--precision",
        "f16",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--precision"), "{}", o.stderr);
    assert!(o.stderr.contains("f32"), "{}", o.stderr);
    // A bad flag value.
    let config = repo("configs/ur5-joint-sine.toml");
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&config),
        "--out",
        s(&out),
        "--inertials",
        "heavy",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--inertials"), "{}", o.stderr);
    // C is double precision only; an unknown language (clap).
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&arm),
        "--out",
        s(&out),
        "--lang",
        "c",
        "--precision",
        "f32",
    ]);
    refused(
        &o,
        &["--lang c", "double precision only", "--precision f64"],
    );
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&arm),
        "--out",
        s(&out),
        "--lang",
        "fortran",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--lang"), "{}", o.stderr);
    assert!(
        o.stderr.contains("rust") && o.stderr.contains('c'),
        "{}",
        o.stderr
    );
    // Nothing was written, no temporary left.
    assert_eq!(listing(&tmp.0), ["bad-urdf.toml"]);
}

#[test]
fn a_foreign_out_directory_is_refused() {
    let tmp = temp("foreign");
    let config = repo("configs/ur5-joint-sine.toml");
    // A non-empty directory that tvsmc generate did not write.
    let foreign = tmp.0.join("mine");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep me").unwrap();
    std::fs::write(foreign.join("REPORT.md"), "# my own report\n").unwrap();
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&foreign)]);
    refused(
        &o,
        &["--out", "mine", "not a crate written by tvsmc generate"],
    );
    assert_eq!(listing(&foreign), ["REPORT.md", "notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "keep me"
    );
    // A file.
    let file = tmp.0.join("file");
    std::fs::write(&file, "x").unwrap();
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&file)]);
    refused(&o, &["--out", "not a directory"]);
    assert_eq!(listing(&tmp.0), ["file", "mine"]);
    // An empty directory is fine.
    let empty = tmp.0.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&empty)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(
        listing(&empty),
        [
            "Cargo.toml",
            "REPORT.md",
            "include",
            "src",
            "tests",
            "vendor"
        ]
    );
}

/// `cargo test --offline` in the crate `dir`, with its own target directory under this test
/// binary's (kept between runs, so libm is built once); returns (passed, stdout + stderr).
fn cargo_test(dir: &Path, name: &str) -> (bool, String) {
    let exe = std::env::current_exe().unwrap();
    let target = exe
        .ancestors()
        .nth(2)
        .unwrap()
        .join("generate-cli-crates")
        .join(name);
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["test", "--offline", "--", "--nocapture"])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("cargo runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

/// The crate's C ABI from C and C++ (issue 24): its header compiles as C99 and C++17 with every
/// warning an error, and `tests/c/selfcheck.c` and `tests/c/selfcheck.cpp` (through the C++17
/// wrapper `include/<crate>.hpp`, its faults and refused params too), linked with the static
/// library that [`cargo_test`] built, replay `tvsmc serve`'s ticks through it (exit 0: every τ
/// and σ within the self-check's tolerance, a NaN faults with τ = 0 until reset, a NULL and short
/// memory are refused).
fn c_selfcheck(dir: &Path, name: &str, krate: &str) {
    let exe = std::env::current_exe().unwrap();
    let target = exe.ancestors().nth(2).unwrap().join("generate-cli-crates");
    let lib = target
        .join(name)
        .join("debug/deps") // where `cargo test` leaves the static library
        .join(format!("lib{krate}.a"));
    assert!(lib.exists(), "{} is missing", lib.display());
    let include = dir.join("include");
    let run = |cmd: &mut Command| {
        let o = cmd.output().expect("the C compiler runs");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        (o.status.success(), text)
    };
    let cpp = target.join(format!("{name}-header.cpp"));
    std::fs::write(
        &cpp,
        format!("#include \"{krate}.h\"\nint main() {{ return 0; }}\n"),
    )
    .unwrap();
    let (ok, text) = run(Command::new("c++")
        .args([
            "-std=c++17",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-fsyntax-only",
            "-I",
        ])
        .arg(&include)
        .arg(&cpp));
    assert!(ok, "the header in C++17:\n{text}");
    // The C self-check, then the same ticks through the C++17 wrapper's `Controller::step`, its
    // faults and refusals: each compiled with every warning an error, linked, run.
    for (compiler, std, source, bin, says) in [
        (
            "cc",
            "-std=c99",
            SELFCHECK_C,
            "selfcheck",
            "40 ticks, worst error",
        ),
        (
            "c++",
            "-std=c++17",
            SELFCHECK_CPP,
            "selfcheck-cpp",
            "C++: 40 ticks, worst error",
        ),
    ] {
        let bin = target.join(format!("{name}-{bin}"));
        let (ok, text) = run(Command::new(compiler)
            .args([std, "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
            .arg(&include)
            .arg(dir.join(source))
            .arg(&lib)
            .args(["-lm", "-lpthread", "-ldl", "-o"])
            .arg(&bin));
        assert!(ok, "{source}:\n{text}");
        let (ok, text) = run(&mut Command::new(&bin));
        assert!(ok, "{source} failed:\n{text}");
        assert!(text.contains(says), "{text}");
    }
}

/// The code lines of a lib.rs (comments left out).
fn code_lines(lib: &str) -> Vec<&str> {
    lib.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect()
}

/// Replaces the first recorded value of `field` in a selfcheck.rs by `value`.
fn tamper(selfcheck: &str, field: &str, value: &str) -> String {
    let start = selfcheck
        .find(&format!("        {field}: [\n"))
        .unwrap_or_else(|| panic!("no field {field}"))
        + field.len()
        + 12;
    let line_end = start + selfcheck[start..].find(',').unwrap();
    format!(
        "{}            {value}{}",
        &selfcheck[..start],
        &selfcheck[line_end..]
    )
}

#[test]
fn paper_arm_crates_pass_their_self_checks_in_f32_and_f64_and_fail_a_tampered_one() {
    let tmp = temp("arm");
    let config = repo("configs/s2-pp-dsmc.toml");
    for precision in ["f32", "f64"] {
        let out = tmp.0.join(format!("arm-{precision}"));
        let args = [
            "generate",
            "--config",
            s(&config),
            "--precision",
            precision,
            "--out",
            s(&out),
        ];
        let o = tvsmc(&args);
        assert_eq!(o.code, 0, "{}", o.stderr);
        let [cargo, lib, report, selfcheck]: [String; 4] = read_crate(&out).try_into().unwrap();
        assert!(cargo.contains("name = \"tvsmc-paper-arm-controller\"\n"));
        let other = if precision == "f32" { "f64" } else { "f32" };
        // The arm's four functions and the config's inputs, all of the precision asked for.
        for needle in [
            format!("pub fn gains(\n    t: &[{precision}; 1],\n    reference: &[{precision}; 6],"),
            format!("pub fn control(\n    t: &[{precision}; 1],"),
            format!(
                "pub fn gains_from_jets(q: &[{precision}; 6], model: &[{precision}; 4], design: \
                 &[{precision}; 6]) -> Gains"
            ),
            format!("pub fn t_rate_from_jets(q: &[{precision}; 6]"),
            format!("pub const REFERENCE: [{precision}; 6] = ["),
            format!("pub const MODEL: [{precision}; 4] = ["),
            format!("pub const DESIGN: [{precision}; 6] = ["),
            format!("pub xs: [{precision}; 4],"),
            "#![no_std]\n".into(),
            "// @generated by tvsmc generate — do not edit.".into(),
            format!("//! tvsmc generate --config {} --out ", s(&config)),
        ] {
            assert!(lib.contains(&needle), "src/lib.rs lacks {needle:?}");
        }
        let code = code_lines(&lib);
        assert!(
            code.iter().all(|l| !l.contains(other)),
            "{other} in the {precision} code: {:?}",
            code.iter().find(|l| l.contains(other))
        );
        if precision == "f32" {
            assert!(lib.contains("libm::sincosf("), "f32 libm calls");
            assert!(!lib.contains("libm::sincos("), "f64 libm calls");
        }
        // The config's values are recorded (s2: the paper's arm and circle, the default design).
        for needle in [
            "| [trajectory] radius | 0.08 m |",
            "| [sliding] law | discrete |",
            "| [sliding] discrete: eta, xi0, sample_period | (1.0, 1.0), (-0.9, -0.9), 0.01 s |",
            "DESIGN    = 1.0, 1.0, 100.0, 20.0, 100.0, 20.0",
            "μ = [2, 2], rows of R⁻¹",
            "| `control` |",
            &format!("Precision: {precision}"),
        ] {
            assert!(
                report.contains(needle),
                "REPORT.md lacks {needle:?}:\n{report}"
            );
        }
        // The self-check compares 24 points with the tolerance of the precision.
        let (tol, sigma) = if precision == "f32" {
            ("1e-4", "1e-3")
        } else {
            ("1e-10", "1e-10")
        };
        assert!(selfcheck.contains(&format!("const TOLERANCE: f64 = {tol};\n")));
        assert!(selfcheck.contains(&format!("const SIGMA_TOLERANCE: f64 = {sigma};\n")));
        assert!(selfcheck.contains("static POINTS: [Point; 24]"));
        assert_eq!(selfcheck.matches("on the config's circle\",").count(), 12);
        assert!(selfcheck.contains(&format!("    t: [{precision}; 1],\n")));
        assert!(selfcheck.contains("    control_tau: [f64; 2],\n"));

        let (ok, text) = cargo_test(&out, &format!("arm-{precision}"));
        assert!(ok, "the {precision} crate's self-check failed:\n{text}");
        for f in ["gains", "control", "gains_from_jets", "t_rate_from_jets"] {
            assert!(
                text.contains(&format!("test {f}_matches_the_numeric_path ... ok")),
                "{f}:\n{text}"
            );
        }
        assert!(text.contains("test the_config_values_are_those_recorded_on_the_circle ... ok"));

        if precision == "f32" {
            // A recorded τ moved by 1e-3 relative fails the check, naming it.
            let first = selfcheck
                .split("        control_tau: [\n            ")
                .nth(1)
                .unwrap();
            let tau: f64 = first.split(',').next().unwrap().trim().parse().unwrap();
            let bad = tamper(&selfcheck, "control_tau", &format!("{:?}", tau * 1.001));
            assert_ne!(bad, selfcheck);
            std::fs::write(out.join("tests/selfcheck.rs"), bad).unwrap();
            let (ok, text) = cargo_test(&out, "arm-f32");
            assert!(!ok, "a tampered τ passed:\n{text}");
            assert!(
                text.contains("control: tau[0] at t = 0.0 s on the config's circle"),
                "{text}"
            );
            assert!(text.contains("test gains_matches_the_numeric_path ... ok"));
        }
    }
}

/// UR5 on `tvsmc config --robot`'s defaults (super-twisting, saturation-aware, the observer on
/// positions alone) in f32: the stateless maps and the `Controller`'s ticks pass the self-check,
/// and a tampered tick fails it, naming it.
#[test]
fn ur5_f32_crate_passes_its_self_check() {
    let tmp = temp("ur5-f32");
    let urdf = repo("robots/ur5.urdf");
    let o = tvsmc(&["config", "--robot", s(&urdf), "--tip", "tool0"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let config = tmp.0.join("ur5.toml");
    std::fs::write(&config, &o.stdout).unwrap();
    let out = tmp.0.join("ur5");
    let o = tvsmc(&[
        "generate",
        "--config",
        s(&config),
        "--out",
        s(&out),
        "--precision",
        "f32",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let [_, lib, report, selfcheck]: [String; 4] = read_crate(&out).try_into().unwrap();
    assert!(lib.contains(
        "pub fn gains_from_jets(q: &[f32; 18], inertia: &[f32; 66], design: &[f32; 18]) -> Gains"
    ));
    assert!(lib.contains("- `q: &[f32; 18]`"));
    assert!(code_lines(&lib).iter().all(|l| !l.contains("f64")));
    assert!(report.contains("Precision: f32"));
    assert!(selfcheck.contains("const TOLERANCE: f64 = 1e-4;\n"));
    assert!(selfcheck.contains("    inertia: [f32; 66],\n"));
    let controller = std::fs::read_to_string(out.join(CONTROLLER_FILE)).unwrap();
    for needle in [
        "law: LawParams::SuperTwisting {",
        "observer: Some(ObserverParams {",
        "saturation_aware: true,",
        "tracker: Tracker<f32, AnyLaw<f32, N>, N>,",
    ] {
        assert!(
            controller.contains(needle),
            "src/controller.rs lacks {needle:?}"
        );
    }
    // Positions alone: no rates recorded.
    assert!(selfcheck.contains("        qd: None,\n"));
    let (ok, text) = cargo_test(&out, "ur5-f32");
    assert!(ok, "UR5's f32 self-check failed:\n{text}");
    c_selfcheck(&out, "ur5-f32", "tvsmc_ur5_controller");
    for f in ["gains_from_jets", "control_from_jets", "t_rate_from_jets"] {
        assert!(
            text.contains(&format!("test {f}_matches_the_numeric_path ... ok")),
            "{f}:\n{text}"
        );
    }
    assert!(text.contains("test the_controller_answers_as_tvsmc_serve ... ok"));
    // τ of the sixth recorded tick moved by 1e-3 relative fails it, naming the tick.
    let sixth = selfcheck.split("        tau: [").nth(6).unwrap();
    let tau: f64 = sixth.split(',').next().unwrap().trim().parse().unwrap();
    let bad = selfcheck.replacen(
        &format!(
            "        tau: [{sixth}",
            sixth = &sixth[..sixth.find(',').unwrap()]
        ),
        &format!("        tau: [{:?}", tau * 1.001),
        1,
    );
    assert_ne!(bad, selfcheck);
    std::fs::write(out.join("tests/selfcheck.rs"), bad).unwrap();
    let (ok, text) = cargo_test(&out, "ur5-f32");
    assert!(!ok, "a tampered tick passed:\n{text}");
    assert!(
        text.contains("Controller::try_step: tau[0] at t = 0.005 s"),
        "{text}"
    );
}

/// A valid config always gives a crate (issue 20 §4): a 7-joint arm whose wrist link is 1000×
/// lighter than its first and has no armature, on `tvsmc config --robot` defaults. σ_i scales
/// with joint i's inertia, so the self-check's states must judge each σ_i on its own scale;
/// the crate's self-check then passes in f64.
#[test]
fn a_light_wrist_without_armature_gives_a_crate_that_passes_its_self_check() {
    let tmp = temp("light-wrist");
    let urdf = repo("tests/data/light_wrist.urdf");
    let o = tvsmc(&["config", "--robot", s(&urdf), "--tip", "end"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let config = tmp.0.join("light_wrist.toml");
    std::fs::write(&config, &o.stdout).unwrap();
    let out = tmp.0.join("crate");
    let o = tvsmc(&["generate", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let (ok, text) = cargo_test(&out, "light-wrist");
    assert!(ok, "the light wrist's self-check failed:\n{text}");
    assert!(text.contains("test control_from_jets_matches_the_numeric_path ... ok"));
}
