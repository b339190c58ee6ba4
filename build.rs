//! Runs the generator (`tvsmc-codegen`): traces the model and the pole-placement recursion of
//! `tvsmc-core` on the symbolic scalar and writes straight-line Rust into OUT_DIR, for the
//! targets of `tvsmc_codegen::targets::TARGETS` that this crate compiles (`compiled_targets`):
//! the paper's arm always, the shipped robots (Panda, UR5) with the `shipped-robots` feature.
//! It also writes
//! `modules.rs`, the module wrappers `src/generated.rs` includes. The same text, for every
//! target, is checked in under `generated/` for reading; `tests/generated_fresh.rs` keeps them
//! equal.
//!
//! Inputs: this file, the `shipped-robots` feature and the build-dependencies `tvsmc-core` and
//! `tvsmc-codegen` (cargo rebuilds and reruns the script when they change), nothing else.

use std::path::Path;
use tvsmc_codegen::targets::{compiled_modules_rs, compiled_targets};

fn write(dir: &Path, name: &str, text: &str) {
    // An identical file stays untouched, so that rustc does not rebuild for nothing.
    tvsmc_codegen::builder::write_if_changed(&dir.join(name), text)
        .unwrap_or_else(|e| panic!("{e}"));
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let out = Path::new(&out);
    let robots = std::env::var_os("CARGO_FEATURE_SHIPPED_ROBOTS").is_some();
    for (_, t) in compiled_targets(robots) {
        write(out, &format!("{}.rs", t.name), &t.emit().code);
    }
    write(out, "modules.rs", &compiled_modules_rs(robots));
}
