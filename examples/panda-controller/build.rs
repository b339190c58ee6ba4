//! Generates the Panda's controller into OUT_DIR (`panda.rs`, and `panda.md`: operation counts)
//! with tvsmc-codegen's Builder: the chain of `robots/panda.urdf` from its root link to
//! `panda_link8`, gravity (0, 0, −9.81) m/s², the inertial parameters as an input; and the same in
//! single precision (`panda_f32.rs`).

fn main() {
    // The Builder prints `cargo:rerun-if-changed` for the URDF; name this script too.
    println!("cargo:rerun-if-changed=build.rs");
    tvsmc_codegen::Builder::new("../../robots/panda.urdf", "panda_link8")
        .module("panda")
        .generate_into_out_dir()
        .unwrap_or_else(|e| panic!("{e}"));
    // The same controller in single precision, for targets without a double-precision FPU.
    tvsmc_codegen::Builder::new("../../robots/panda.urdf", "panda_link8")
        .module("panda_f32")
        .precision(tvsmc_codegen::Precision::F32)
        .generate_into_out_dir()
        .unwrap_or_else(|e| panic!("{e}"));
}
