//! tvsmc-core: the method of the paper written once, generic over the scalar.
//!
//! Run on `f64` and num-dual types this is the *numeric path*; run on the symbolic scalar of
//! `tvsmc-codegen` the very same code is traced into straight-line Rust (the *generated path*).
//! Nothing here branches on values (docs/conventions.md §5), so a trace is valid at every time.
//!
//! Pipeline: [`reference`](mod@reference) (x*(t) as Taylor jets) → [`plant`] (f(x, u),
//! linearized with dual numbers over jets, (54)–(55)) → [`placement`] (STEP 1–5, (3)–(25)).

// Index loops read like the recursions of the paper (c_k = Σ_j a_j b_{k−j}); keep them.
#![allow(clippy::needless_range_loop)]

pub mod arm;
pub mod chain;
pub mod closed_form;
pub mod controllability;
pub mod jet;
pub mod layout;
pub mod limits;
pub mod linalg;
pub mod narm;
pub mod numeric;
pub mod placement;
pub mod plant;
pub mod real;
pub mod reference;
pub mod sample;
pub mod sliding;
pub mod spatial;
pub mod waypoints;

pub use jet::Jet;
pub use real::{Real, Scalar};
