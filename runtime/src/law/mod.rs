//! The control laws behind one trait, all on top of the time-varying pole placement
//! Δu = Λ⁻¹(−D Δx + v) (27):
//!
//! - [`pole_placement`]: pole placement only, v = 0 (18), and the shared pieces ω = T Δx (24),
//!   the feedback (27) and A_i* (20)–(21);
//! - [`continuous`]: continuous sliding mode (33)–(41);
//! - [`discrete`]: discrete sliding mode (42)–(52) with its zero-order hold and sample clock.
//!
//! A law is given, at each control tick, the time, the [`Gains`] at that time and
//! Δx = x − x*(t); it returns Δu, its v and σ. Laws are stateful objects: the discrete law keeps
//! its held v and its sample clock. Which law a config asks for is decided by the config
//! ([`Config::law`](crate::config::Config::law)), not here.

pub mod continuous;
pub mod discrete;
pub mod pole_placement;

pub use continuous::ContinuousSmc;
pub use discrete::DiscreteSmc;
pub use pole_placement::PolePlacement;

use crate::gains::{Gains, M, N};

/// What a law computes at one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LawOutput {
    /// Δu = Λ⁻¹(−D Δx + v), N·m.
    pub du: [f64; M],
    /// The sliding input v (0 for pole placement only).
    pub v: [f64; M],
    /// σ_i at this tick (0 for pole placement only).
    pub sigma: [f64; M],
}

/// A control law acting on Δx given the gains at t.
pub trait Law {
    /// Δu, v and σ at time `t` (s) for `dx` = x − x*(t).
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64; N]) -> LawOutput;
    /// Forgets any state (held v, sample clock).
    fn reset(&mut self);
    /// Short name for reports.
    fn name(&self) -> &'static str;
}

/// Why a law cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LawError {
    #[error("sliding.sample_period: {0} s must be finite and > 0")]
    SamplePeriod(f64),
    #[error("discrete sliding surface of channel {channel} is degenerate (the ZOH system is not controllable at Ts)")]
    Degenerate { channel: usize },
}

/// The switching function sgn with sgn(0) = 0.
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The boundary-layer switching function sat(x) = clamp(x, −1, 1).
pub fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}
