//! The Franka Panda's trajectory-tracking controller, generated at build time by `build.rs`
//! with [`tvsmc_codegen::Builder`](https://docs.rs/tvsmc-codegen) from `robots/panda.urdf`
//! (the chain from `world` to `panda_link8`): straight-line code, `#![no_std]`, no allocator,
//! only the `libm` crate.
//!
//! The functions, in [`panda`] (input layouts in its module doc):
//! - [`panda::gains_from_jets`]`(q, inertia, design)`: x*, u*, A, B, T, D, Λ from the joint jets
//!   `q[3i + k]` (k-th time derivative of joint i, k = 0, 1, 2);
//! - [`panda::control_from_jets`]`(q, inertia, design, x, sliding)`: (τ, σ) of the continuous
//!   sliding-mode law at the state `x = (q, q̇)`;
//! - [`panda::t_rate_from_jets`]`(q, inertia, design)`: Ṫ, for identity (26).
//!
//! `inertia` holds ten parameters per link, then the 7 armatures; `design` = λ_1..7, then α0, α1
//! per joint; `sliding` = s0_1..7, q_1..7, k_1..7. `tests/numeric.rs` checks the functions
//! against tvsmc's numeric path.
#![no_std]
#![forbid(unsafe_code)]

/// The Panda's controller, as `build.rs` wrote it into OUT_DIR.
pub mod panda {
    include!(concat!(env!("OUT_DIR"), "/panda.rs"));
}

/// The same controller in single precision (`Builder::precision(Precision::F32)`): f32 inputs,
/// outputs and constants, libm's f32 functions.
pub mod panda_f32 {
    include!(concat!(env!("OUT_DIR"), "/panda_f32.rs"));
}
