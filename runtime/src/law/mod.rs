//! The control laws behind one trait: pole placement only (18), continuous sliding mode
//! (33)–(41) and discrete sliding mode (42)–(52), all on top of the time-varying pole placement
//! Δu = Λ⁻¹(−D Δx + v) (27).
//!
//! A law is given, at each control tick, the time, the [`Gains`] at that time and
//! Δx = x − x*(t); it returns Δu, its v and σ. Laws are stateful objects: the discrete law keeps
//! its held v and its sample clock.

use crate::config::{Config, LawKind};
use crate::gains::{Gains, M, N};
use crate::pole::PolePlacement;
use crate::sliding::{ContinuousSmc, DiscreteSmc, SlidingError};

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

/// The law a config asks for (`[sliding] law`, with `[pole_placement] alpha` for A*).
pub fn build(config: &Config) -> Result<Box<dyn Law>, SlidingError> {
    let s = &config.sliding;
    let alpha = config.pole_placement.alpha;
    Ok(match s.law {
        LawKind::None => Box::new(PolePlacement),
        LawKind::Continuous => {
            Box::new(ContinuousSmc::new(alpha, s.s0, s.q, s.k, s.boundary_layer))
        }
        LawKind::Discrete => Box::new(DiscreteSmc::new(alpha, s.xi0, s.eta, s.sample_period)?),
    })
}
