//! The build-script route of issue 24 (`tvsmc_build::ControllerBuilder`): a crate of its own,
//! whose `build.rs` names a robot config, is built as a static library, and C calls it through
//! the header the build wrote. The robot is the paper's arm as a URDF (`robots/paper-arm.urdf`,
//! 2 joints), with `tvsmc config`'s defaults (super-twisting on the extended-state observer).
//!
//! - The crate (edition 2024) builds without a warning; `OUT_DIR/arm.rs`'s `controller` and
//!   `capi` modules are `tvsmc generate`'s `src/controller.rs` and `src/capi.rs` line for line
//!   (but for their docs, `super::` and the attributes edition 2024 asks for);
//! - The header and the C++ wrapper the build wrote are `tvsmc generate`'s for the same config
//!   but for their first comment (the same C names, sizes and params struct);
//! - `tvsmc generate`'s C and C++ self-checks (`tests/c/selfcheck.c`, `.cpp`, with its
//!   `tests/c/ticks.h`, the ticks `tvsmc serve` recorded), compiled with `cc -std=c99 -Wall
//!   -Wextra -Werror -pedantic` (and `c++ -std=c++17 …`) against the build's header and linked
//!   with the build's static library, exit 0: every τ and σ agrees;
//! - a config with a bad key fails the build (of an edition-2021 crate), with `tvsmc generate`'s
//!   message for the same file: its line, the key, the nearest and the known keys.
//!
//! The two crates share a target directory under target/tmp, kept between runs: cold (the build
//! script's dependencies, tvsmc-codegen and tvsmc-runtime without plots, compile once) 36-44 s
//! wall and 59-71 s of CPU on this 2-core VM, 0.4 GB; warm 1.1-1.3 s.

mod common;

use common::{repo, run, s};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn tvsmc(args: &[&str]) -> String {
    let (ok, text) = run(Command::new(env!("CARGO_BIN_EXE_tvsmc")).args(args));
    assert!(ok, "tvsmc {args:?}:\n{text}");
    text
}

/// The crate `name` (of `edition`) at `dir`, whose build.rs generates the controller of `robot.toml` (written
/// there) into OUT_DIR, the headers also into `include/`. (Two crates in one target directory
/// need two names: cargo hashes a root package by its name and its path within its workspace.)
fn user_crate(dir: &Path, name: &str, edition: &str, config: &str) {
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let path = |p: &str| repo(p).display().to_string();
    let manifest = format!(
        "[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"{edition}\"\n\
         publish = false\n\n\
         [lib]\ncrate-type = [\"staticlib\", \"rlib\"]\n\n\
         [dependencies]\nlibm = \"0.2\"\ntvsmc-controller = {{ path = {:?} }}\n\n\
         [build-dependencies]\ntvsmc-build = {{ path = {:?} }}\n\n\
         [profile.dev]\ndebug = false\nincremental = false\n\n[workspace]\n",
        path("controller"),
        path("tvsmc-build"),
    );
    let build_rs = "fn main() {\n    \
         println!(\"cargo:rerun-if-changed=build.rs\");\n    \
         tvsmc_build::ControllerBuilder::new(\"robot.toml\")\n        \
         .module(\"arm\")\n        \
         .header_dir(\"include\")\n        \
         .generate_into_out_dir()\n        \
         .unwrap_or_else(|e| panic!(\"{e}\"));\n}\n";
    let lib_rs = "#![no_std]\n\
         #![deny(unsafe_code)]\n\
         // The panic handler of the static library.\n\
         extern crate std;\n\n\
         pub mod arm {\n    include!(concat!(env!(\"OUT_DIR\"), \"/arm.rs\"));\n}\n";
    for (file, text) in [
        ("Cargo.toml", manifest.as_str()),
        ("build.rs", build_rs),
        ("src/lib.rs", lib_rs),
        ("robot.toml", config),
    ] {
        let file = dir.join(file);
        if std::fs::read_to_string(&file).ok().as_deref() != Some(text) {
            std::fs::write(file, text).unwrap();
        }
    }
    // The repository's lock file: the versions of the dependencies it has (offline).
    let lock = std::fs::read(repo("Cargo.lock")).unwrap();
    if std::fs::read(dir.join("Cargo.lock")).ok().is_none() {
        std::fs::write(dir.join("Cargo.lock"), lock).unwrap();
    }
}

fn cargo_build(dir: &Path, target: &Path) -> (bool, String) {
    run(
        Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--offline", "--lib"])
            .current_dir(dir)
            .env("CARGO_TARGET_DIR", target)
            .env("RUST_BACKTRACE", "0"),
    )
}

/// `text` without its first comment (`/* … */`).
fn after_first_comment(text: &str) -> &str {
    &text[text.find("*/").expect("a comment") + 2..]
}

#[test]
fn a_build_script_crate_is_a_static_library_that_c_calls_as_tvsmc_generate_recorded() {
    let start = Instant::now();
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("builder-capi");
    let target = root.join("target");
    std::fs::create_dir_all(&root).unwrap();
    let config = tvsmc(&[
        "config",
        "--robot",
        s(&repo("robots/paper-arm.urdf")),
        "--tip",
        "end",
    ]);
    let good = root.join("good");
    user_crate(&good, "arm-firmware", "2024", &config);

    // tvsmc generate's crate of the same config: its headers, ticks and C self-checks.
    let generated = root.join("generated");
    tvsmc(&[
        "generate",
        "--config",
        s(&good.join("robot.toml")),
        "--out",
        s(&generated),
    ]);
    let (ok, text) = cargo_build(&good, &target);
    assert!(ok, "cargo build of the build-script crate:\n{text}");
    // Edition 2024 takes the generated code without a warning (cargo replays a fresh unit's).
    assert!(!text.contains("warning"), "{text}");
    let built = start.elapsed();

    let krate = "tvsmc_paper_arm_controller";
    for header in [format!("{krate}.h"), format!("{krate}.hpp")] {
        let ours = std::fs::read_to_string(good.join("include").join(&header)).unwrap();
        let theirs = std::fs::read_to_string(generated.join("include").join(&header)).unwrap();
        assert!(ours.starts_with("/* @generated by tvsmc-build — do not edit."));
        assert_eq!(
            after_first_comment(&ours),
            after_first_comment(&theirs),
            "{header}: the build script's and tvsmc generate's differ"
        );
        // The copy in include/ is OUT_DIR's.
        let out_dir = std::fs::read_dir(target.join("debug/build"))
            .unwrap()
            .map(|e| e.unwrap().path().join("out/include").join(&header))
            .filter(|p| p.exists())
            .collect::<Vec<PathBuf>>();
        assert!(
            out_dir
                .iter()
                .any(|p| std::fs::read_to_string(p).unwrap() == ours),
            "{header} not in an OUT_DIR/include"
        );
    }

    // OUT_DIR/arm.rs: the gains, then the modules, each tvsmc generate's file indented, but for
    // its doc, `super::` for `crate::` and the attributes edition 2024 asks for.
    // (The newest: a build script rebuilt with another tvsmc-build runs in a new OUT_DIR.)
    let arm_rs = std::fs::read_dir(target.join("debug/build"))
        .unwrap()
        .map(|e| e.unwrap().path().join("out/arm.rs"))
        .filter(|p| p.exists() && p.to_string_lossy().contains("arm-firmware-"))
        .max_by_key(|p| std::fs::metadata(p).unwrap().modified().unwrap())
        .expect("OUT_DIR/arm.rs");
    let arm_rs = std::fs::read_to_string(arm_rs).unwrap();
    assert!(arm_rs.starts_with("// @generated by tvsmc-build — do not edit.\n"));
    let code = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| !l.trim_start().starts_with("//!"))
            .map(|l| {
                l.replace("use crate::", "use super::")
                    .replace("#[no_mangle]", "#[unsafe(no_mangle)]")
                    .replace(
                        "#![allow(unsafe_code)]",
                        "#![allow(unsafe_code, unsafe_op_in_unsafe_fn)]",
                    )
            })
            .collect()
    };
    for module in ["controller", "capi"] {
        let start = arm_rs
            .find(&format!("\npub mod {module} {{\n"))
            .unwrap_or_else(|| panic!("no module {module}"));
        let body = &arm_rs[start..];
        let body = &body[body.find('{').unwrap() + 2..body.find("\n}\n").unwrap() + 1];
        let dedented: String = body
            .lines()
            .map(|l| format!("{}\n", l.strip_prefix("    ").unwrap_or(l)))
            .collect();
        let theirs = std::fs::read_to_string(generated.join(format!("src/{module}.rs"))).unwrap();
        let (ours, theirs) = (code(&dedented), code(&theirs));
        let differ = ours.iter().zip(&theirs).position(|(a, b)| a != b);
        assert!(
            differ.is_none() && ours.len() == theirs.len(),
            "module {module}: line {differ:?} of the non-doc lines differs ({} and {} lines)",
            ours.len(),
            theirs.len()
        );
    }

    let lib = target.join("debug/libarm_firmware.a");
    assert!(lib.exists(), "{} is missing", lib.display());
    let tests_c = generated.join("tests/c");
    for (compiler, std, source, says) in [
        ("cc", "-std=c99", "selfcheck.c", "40 ticks, worst error"),
        (
            "c++",
            "-std=c++17",
            "selfcheck.cpp",
            "C++: 40 ticks, worst error",
        ),
    ] {
        let bin = root.join(source.replace('.', "-"));
        let (ok, text) = run(Command::new(compiler)
            .args([std, "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
            .arg(good.join("include"))
            .arg("-I")
            .arg(&tests_c)
            .arg(tests_c.join(source))
            .arg(&lib)
            .args(["-lm", "-lpthread", "-ldl", "-o"])
            .arg(&bin));
        assert!(ok, "{source} against the build script's header:\n{text}");
        let (ok, text) = run(&mut Command::new(&bin));
        assert!(ok, "{source} on the build script's library failed:\n{text}");
        assert!(text.contains(says), "{text}");
        println!("{source}: {}", text.trim());
    }

    // A bad key: the build script fails, naming the file and the key.
    let bad = root.join("bad");
    user_crate(
        &bad,
        "bad-config",
        "2021",
        &config.replacen("\n[sliding]", "\n[sliding]\nlaww = \"discrete\"\n#", 1),
    );
    let (ok, text) = cargo_build(&bad, &target);
    assert!(!ok, "a bad key built:\n{text}");
    // tvsmc generate's message for the same file, word for word.
    let (ok, cli) = run(Command::new(env!("CARGO_BIN_EXE_tvsmc")).args([
        "generate",
        "--config",
        s(&bad.join("robot.toml")),
        "--out",
        s(&root.join("refused")),
    ]));
    assert!(!ok, "{cli}");
    let bad_toml = format!("error: {}: ", bad.join("robot.toml").display());
    let message = cli
        .trim()
        .strip_prefix(&bad_toml)
        .expect("the file, then why");
    assert!(message.contains("unknown key `laww`"), "{message}");
    // The build script names the config as it was given, relative to the crate.
    let message = format!("robot.toml: {message}");
    for needle in [message.as_str(), "failed to run custom build command"] {
        assert!(text.contains(needle), "{needle:?} missing:\n{text}");
    }
    println!(
        "built in {:.1} s, all in {:.1} s",
        built.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
}
