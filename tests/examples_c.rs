//! `examples/c` (issue 24): its Makefile generates Panda's crate with this CLI (f64, and f32
//! for the firmware loop), builds both with cargo, and runs Panda's controller from C, from C++
//! through the wrapper, and in the f32 firmware loop without std, each against the ticks
//! `tvsmc serve` recorded; a tampered tick fails the C program; then the CMake project builds
//! and runs the C and C++ programs on the same crate (where cmake is installed). About 30 s of
//! CPU on a cold build directory (two release builds of Panda's crate, ~10 s each), kept under
//! target/tmp.

mod common;

use common::run;
use std::path::{Path, PathBuf};
use std::process::Command;

fn examples_c() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/c")
}

#[test]
fn the_c_and_cpp_programs_and_the_firmware_loop_agree_with_tvsmc_serve() {
    let build = Path::new(env!("CARGO_TARGET_TMPDIR")).join("examples-c");
    let (ok, text) = run(Command::new("make")
        .arg("-C")
        .arg(examples_c())
        .arg(format!("BUILD={}", build.display()))
        .arg(format!("TVSMC={}", env!("CARGO_BIN_EXE_tvsmc")))
        .arg("CARGO_FLAGS=--offline")
        .arg("all"));
    assert!(ok, "make -C examples/c failed:\n{text}");
    for needle in [
        "C: 7 joints (panda_joint1 … panda_joint7), 40 ticks, worst error ",
        "C++: 7 joints (panda_joint1 … panda_joint7), 40 ticks, worst error ",
        "firmware_loop: 40 f32 ticks agree",
        "firmware_loop.o",
    ] {
        assert!(text.contains(needle), "{needle:?} missing:\n{text}");
    }
    // The firmware's library is the one without std: no std symbol in the linked loop.
    let (ok, symbols) = run(Command::new("nm").arg(build.join("firmware_loop")));
    assert!(ok, "{symbols}");
    assert!(symbols.contains(" T tvsmc_panda_step"), "{symbols}");
    assert!(
        !symbols.contains("std::") && !symbols.contains("3std"),
        "std is linked"
    );

    // One recorded τ moved by 1e-6 relative (10⁴ tolerances in f64) fails the C program.
    let ticks = std::fs::read_to_string(build.join("panda-controller/tests/c/ticks.h")).unwrap();
    let row = ticks
        .lines()
        .find(|l| l.starts_with("    {0.005,"))
        .unwrap();
    let tau: Vec<&str> = row.split("}, {").collect();
    let first: f64 = tau[1].split(',').next().unwrap().parse().unwrap();
    let moved = row.replacen(
        &format!("}}, {{{}", tau[1].split(',').next().unwrap()),
        &format!("}}, {{{:?}", first * (1.0 + 1e-6)),
        1,
    );
    assert_ne!(moved, row);
    let tampered = build.join("tampered");
    std::fs::create_dir_all(&tampered).unwrap();
    std::fs::write(tampered.join("ticks.h"), ticks.replacen(row, &moved, 1)).unwrap();
    let bin = tampered.join("panda");
    let (ok, text) = run(Command::new("cc")
        .arg("-std=c11")
        .arg("-I")
        .arg(&tampered)
        .arg("-I")
        .arg(build.join("panda-controller/include"))
        .arg(examples_c().join("panda.c"))
        .arg(build.join("panda-controller/target/release/libtvsmc_panda_controller.a"))
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&bin));
    assert!(ok, "{text}");
    let (ok, text) = run(&mut Command::new(&bin));
    assert!(!ok, "a tampered tick passed:\n{text}");

    // The CMake project (examples/c/CMakeLists.txt) on the crate make generated: configure,
    // build (cargo finds the library up to date), and ctest runs the C and C++ programs. Only
    // where cmake is installed (`apt-get install cmake`; the Makefile above is the tested route).
    if Command::new("cmake").arg("--version").output().is_err() {
        eprintln!("cmake is not installed: examples/c/CMakeLists.txt not built");
        return;
    }
    let cm = build.join("cmake");
    let crate_dir = build.join("panda-controller");
    let (ok, text) = run(Command::new("cmake")
        .arg("-S")
        .arg(examples_c())
        .arg("-B")
        .arg(&cm)
        .arg(format!("-DTVSMC={}", env!("CARGO_BIN_EXE_tvsmc")))
        .arg(format!("-DTVSMC_CRATE_DIR={}", crate_dir.display()))
        .arg("-DCARGO_FLAGS=--offline"));
    assert!(ok, "cmake configure failed:\n{text}");
    let (ok, text) = run(Command::new("cmake").arg("--build").arg(&cm));
    assert!(ok, "cmake --build failed:\n{text}");
    let (ok, text) = run(Command::new("ctest")
        .arg("--test-dir")
        .arg(&cm)
        .arg("--output-on-failure"));
    assert!(
        ok && text.contains("100% tests passed, 0 tests failed out of 2"),
        "{text}"
    );
}
