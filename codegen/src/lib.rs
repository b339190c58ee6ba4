//! tvsmc-codegen: the generator behind tvsmc's specialized controller.
//!
//! - [`sym`]: [`Sym`], the symbolic tracing scalar (implements `num_dual::DualNum`);
//! - [`graph`]: the thread-local hash-consed expression arena, folding, interpreter
//!   ([`graph::eval`]) and operation counts;
//! - [`emit`]: turns traced outputs into a straight-line Rust module ([`emit_module`]).
//!
//! ```
//! use num_dual::{Dual, DualNum};
//! use tvsmc_codegen::{emit_module, graph, FnSpec, Sym};
//!
//! graph::reset();
//! let x = Sym::input(0, 0, 0.7); // x[0], sampled at 0.7
//! let d = Dual::new(x, Sym::constant(1.0));
//! let y = d.sin() * d; // y.eps = d/dx (x sin x)
//! assert_eq!(graph::eval(&[y.eps], &[&[0.0]]), vec![0.0]);
//! let e = emit_module("Example.", &[FnSpec {
//!     name: "deriv".into(),
//!     doc: "d/dx (x sin x)".into(),
//!     inputs: vec![("x".into(), 1)],
//!     out_struct: "Deriv".into(),
//!     outputs: vec![("dy".into(), vec![y.eps])],
//! }]);
//! assert!(e.code.contains("libm::sincos(x0)"));
//! ```

pub mod emit;
pub mod graph;
pub mod sym;
pub mod targets;

pub use emit::{emit_module, EmitOptions, Emitted, FnSpec};
pub use graph::{count_ops, eval, OpCounts};
pub use sym::Sym;
