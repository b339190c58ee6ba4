//! The control laws that run on the target, written once for the simulator, the command line and
//! a microcontroller: `#![no_std]`, allocation-free at every tick, `#![forbid(unsafe_code)]`,
//! generic over the precision ([`Float`]: `f32` or `f64`) and over the number of channels m
//! (const generics, or — with the `alloc` feature — a number chosen at run time).
//!
//! Every law acts on the pole-placement gains at time t ([`GainsView`]: T, D, Λ, as the generated
//! code computes them) and Δx = x − x*(t), for μ = (2, …, 2) (a mechanical plant, x = (q, q̇)):
//!
//! - [`PolePlacement`]: pole placement only, Δu = −Λ⁻¹DΔx (18);
//! - [`ContinuousSmc`]: continuous sliding mode (33)–(41), optional boundary layer;
//! - [`DiscreteSmc`]: discrete sliding mode (42)–(52) with its zero-order hold and sample clock;
//! - [`SuperTwisting`]: super-twisting sliding mode (Levant) on the discrete law's sampled
//!   surface, implicitly discretized (Acary–Brogliato): continuous v, no chattering from Ts.
//!
//! The discrete and super-twisting laws are saturation-aware ([`Law::control_within`]): given
//! the tick's bounds on Δu ([`Limits`]), they shorten the reaching step instead of leaving it to
//! the clip, and the super-twisting integrator does not wind up.
//!
//! and the state and disturbance estimate a law can run on instead of a differentiated encoder
//! ([`Eso`]: an extended-state observer on A(t), B(t), from measured positions only).
//!
//! [`Tracker`] puts them together as a whole controller tick, from a measurement to a clipped
//! torque (law, observer, friction feed-forward, torque limits, the [`Supervisor`]'s checks and
//! a latched [`Fault`]): what a
//! generated controller crate and a firmware wrap around their generated gains; [`reference`](mod@reference)
//! evaluates a robot config's joint reference for them.
//!
//! The equations, their units and the paper's errata are in the repository's
//! `docs/conventions.md`.
//!
//! # Example
//!
//! The paper's arm (m = 2) in single precision, on gains a generated `gains()` would give (here
//! made up: T = I, D = 0, Λ = I):
//!
//! ```
//! use tvsmc_controller::{DiscreteSmc, GainsView, Law, Output};
//!
//! // α = (100, 20) per channel: both poles at −10 rad/s; ξ0 = −0.9, η = 1, Ts = 10 ms.
//! let mut law = DiscreteSmc::<[_; 2], _>::new(&[[100.0, 20.0]; 2], &[-0.9; 2], &[1.0; 2], 0.01)
//!     .expect("a controllable design");
//! let t_rows: [f32; 16] = core::array::from_fn(|k| if k % 5 == 0 { 1.0 } else { 0.0 });
//! let (d, lambda) = ([0.0f32; 8], [1.0f32, 0.0, 0.0, 1.0]);
//! let g = GainsView::new(4, 2, &t_rows, &d, &lambda);
//! let dx = [0.01f32, -0.02, 0.0, 0.0];
//! let (mut du, mut v, mut sigma) = ([0.0f32; 2], [0.0f32; 2], [0.0f32; 2]);
//! law.control(0.0, &g, &dx, Output { du: &mut du, v: &mut v, sigma: &mut sigma });
//! // With D = 0 and Λ = I, Δu is the sliding input v. With η = 1 the law (46) puts the
//! // sampled channel on its surface in one step: σ(k+1) = S(Φω + Γv) = 0 on the nominal system.
//! assert_eq!(du, v);
//! let c = &law.channel_list()[0];
//! let ((phi, gamma), s) = (c.discretization(), c.surface());
//! let w = [dx[0], dx[1]];
//! let next = [0, 1].map(|r| phi[r][0] * w[0] + phi[r][1] * w[1] + gamma[r] * v[0]);
//! assert!((s[0] * next[0] + s[1] * next[1]).abs() < 1e-6 * sigma[0].abs());
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod continuous;
pub mod discrete;
pub mod estimator;
pub mod float;
pub mod gains;
pub mod law;
pub mod pole_placement;
pub mod reference;
pub mod super_twisting;
pub mod supervisor;
pub mod tracker;

pub use continuous::{ContinuousChannel, ContinuousSmc};
pub use discrete::{DiscreteChannel, DiscreteSmc, SampleClock};
pub use estimator::{Eso, EsoChannel, EstimatorError, ModelView};
pub use float::Float;
pub use gains::GainsView;
pub use law::{sat, sgn, Law, LawError, Limits, Output};
pub use pole_placement::{PolePlacement, Square};
pub use super_twisting::{
    levant_gains, Discretization, Reaching, SuperTwisting, SuperTwistingChannel,
};
pub use supervisor::{Bounds, Fault, FaultKind, OnFault, Quantity, Supervisor};
pub use tracker::{Actuation, AnyLaw, At, LawParams, ObserverParams, Tick, Tracker, TrackerError};
