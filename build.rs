//! Runs the generator (`tvsmc-codegen`): traces the model and the pole-placement recursion of
//! `tvsmc-core` on the symbolic scalar and writes straight-line Rust into OUT_DIR. The same text
//! is checked in under `generated/` for reading; `tests/generated_fresh.rs` keeps them equal.
//!
//! Inputs: this file and the build-dependencies `tvsmc-core` and `tvsmc-codegen` (cargo
//! rebuilds and reruns the script when they change), nothing else.

use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) {
    // An identical file stays untouched, so that rustc does not rebuild for nothing.
    tvsmc_codegen::builder::write_if_changed(&dir.join(name), text)
        .unwrap_or_else(|e| panic!("{e}"));
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let out = Path::new(&out);
    let all = tvsmc_codegen::targets::all();
    for (name, emitted) in &all {
        write(out, &format!("{name}.rs"), &emitted.code);
        write(out, &format!("{name}.md"), &emitted.report);
    }
    write(out, "REPORT.md", &tvsmc_codegen::targets::report(&all));
}
