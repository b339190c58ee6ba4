//! The generated controller code, checked in, compiled as a `#![no_std]` crate without an
//! allocator: the proof that what `build.rs` emits runs on an embedded target. Copy `arm.rs`
//! (and a `libm` dependency) into a firmware crate to use it there.
//!
//! @generated from `tvsmc_codegen::targets::TARGETS` — do not edit (the freshness test
//! `tests/generated_fresh.rs` rewrites it).
#![no_std]
#![forbid(unsafe_code)]

/// The paper's 2-link arm: `gains(t, reference, model, design)`, `control`, `gains_from_jets`, `t_rate_from_jets`.
pub mod arm {
    include!("arm.rs");
}

/// The paper's 2-link arm in single precision: the functions of `arm` on f32.
pub mod arm_f32 {
    include!("arm_f32.rs");
}

/// A planar 3-link rigid arm (μ = (2, 2, 2)), the generator's second plant.
pub mod arm3 {
    include!("arm3.rs");
}

/// The Franka Panda (7 joints, `robots/panda.urdf` to `panda_link8`): `gains_from_jets(q, inertia, design)`, `control_from_jets`, `t_rate_from_jets`.
pub mod panda {
    include!("panda.rs");
}

/// The UR5 (6 joints, `robots/ur5.urdf` to `tool0`): the same functions as `panda`.
pub mod ur5 {
    include!("ur5.rs");
}

/// The Franka Panda in single precision.
pub mod panda_f32 {
    include!("panda_f32.rs");
}

/// The UR5 in single precision.
pub mod ur5_f32 {
    include!("ur5_f32.rs");
}
