//! tvsmc-core: the method of the paper written once, generic over the scalar.
//!
//! Run on `f64` and num-dual types this is the *numeric path*; run on the symbolic scalar of
//! `tvsmc-codegen` the very same code is traced into straight-line Rust (the *generated path*).
//! Nothing here branches on values (docs/conventions.md §5), so a trace is valid at every time.
//!
//! Pipeline: [`reference`](mod@reference) (x*(t) as Taylor jets) → [`plant`] (f(x, u),
//! linearized with dual numbers over jets, (54)–(55)) → [`placement`] (STEP 1–5, (3)–(25)).
//!
//! The paper's arm along its circle on the numeric path: STEP 1 finds μ = (2, 2), and the gains
//! at t = 0.5 s satisfy identity (26):
//!
//! ```
//! use tvsmc_core::arm::ArmParams;
//! use tvsmc_core::numeric::{analyze, gains_at};
//! use tvsmc_core::placement::Design;
//! use tvsmc_core::reference::Circle;
//!
//! let (arm, circle) = (ArmParams::paper().model::<f64>(), Circle::paper());
//! let design = Design::default_for(2); // λ = 1, α(p) = p² + 20p + 100 per channel
//! let structure = analyze(&arm, &circle, 0.0)?;
//! assert_eq!(structure.mu, [2, 2]);
//! let g = gains_at(&arm, &circle, &design, &structure, 0.5)?;
//! assert!(g.residual(&design.alpha) < 1e-9);
//! # Ok::<(), tvsmc_core::numeric::MethodError>(())
//! ```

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
