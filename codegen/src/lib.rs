//! tvsmc-codegen: the generator behind tvsmc's specialized controller.
//!
//! - [`sym`]: [`Sym`], the symbolic tracing scalar (implements `num_dual::DualNum`), and the
//!   evaluation of traced outputs ([`sym::eval`], the reference interpreter);
//! - [`graph`]: the thread-local hash-consed expression arena, folding, interpreter
//!   and operation counts;
//! - [`emit`]: turns traced outputs into a straight-line Rust module ([`emit_module`]);
//! - [`targets`]: what build.rs emits, the paper's arm and the n-link arm traced through
//!   `tvsmc-core`;
//! - [`shipped`]: the robots of `robots/` whose controllers are emitted for this repository
//!   (Panda, UR5);
//! - `trace` (private): what every traced target shares (named inputs, the sample state, the
//!   continuous law traced on the gains);
//! - [`chain`]: the controller of any serial chain (a URDF robot), the closed form of a
//!   mechanical plant traced with the kinematics folded in;
//! - [`builder`]: [`Builder`], the build-script API: a URDF robot's controller written into
//!   `OUT_DIR` by a user's `build.rs`. The stateless gains only; the whole controller of a
//!   config (`Controller`, its law, estimator and limits) and its C ABI (the `extern "C"`
//!   functions, the C header, the C++ wrapper) are the workspace's `tvsmc-build` crate
//!   (`tvsmc_build::ControllerBuilder`, on top of [`Builder`]), which `tvsmc generate` uses too.
//!
//! ```
//! use num_dual::{Dual, DualNum};
//! use tvsmc_codegen::{emit_module, graph, sym, EmitOptions, FnSpec, Sym};
//!
//! graph::reset();
//! let x = Sym::input(0, 0, 0.7); // x[0], sampled at 0.7
//! let d = Dual::new(x, Sym::constant(1.0));
//! let y = d.sin() * d; // y.eps = d/dx (x sin x)
//! assert_eq!(sym::eval(&[y.eps], &[&[0.0]]), vec![0.0]);
//! let e = emit_module("Example.", &[FnSpec {
//!     name: "deriv".into(),
//!     doc: "d/dx (x sin x)".into(),
//!     inputs: vec![("x".into(), 1)],
//!     out_struct: "Deriv".into(),
//!     outputs: vec![("dy".into(), vec![y.eps])],
//! }], &EmitOptions::default());
//! assert!(e.code.contains("libm::sincos(x0)"));
//! assert_eq!(e.fns[0].counts.calls["sincos"], 1);
//! ```

pub mod builder;
pub mod chain;
pub mod emit;
pub mod graph;
pub mod shipped;
pub mod sym;
pub mod targets;
mod trace;

pub use builder::Builder;
pub use emit::{
    emit_module, CFunction, EmitOptions, Emitted, EmittedFn, FnSpec, Precision, TracedModule,
};
pub use graph::OpCounts;
pub use sym::Sym;
pub use sym::{count_ops, eval};
