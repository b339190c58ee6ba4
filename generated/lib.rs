//! The generated controller code, checked in, compiled as a `#![no_std]` crate without an
//! allocator: the proof that what `build.rs` emits runs on an embedded target. Copy `arm.rs`
//! (and a `libm` dependency) into a firmware crate to use it there.
#![no_std]
#![forbid(unsafe_code)]

/// The paper's 2-link arm.
pub mod arm {
    include!("arm.rs");
}

/// The paper's 2-link arm in single precision.
pub mod arm_f32 {
    include!("arm_f32.rs");
}

/// A planar 3-link rigid arm.
pub mod arm3 {
    include!("arm3.rs");
}

/// The Franka Panda (7 joints).
pub mod panda {
    include!("panda.rs");
}

/// The UR5 (6 joints).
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
