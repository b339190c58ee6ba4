//! The control laws behind one trait, all on top of the time-varying pole placement
//! Δu = Λ⁻¹(−D Δx + v) (27), for m input channels of a plant with n = 2m states and
//! controllability indices μ = (2, …, 2) (every mechanical plant x = (q, q̇)):
//!
//! - [`pole_placement`]: pole placement only, v = 0 (18), and the shared pieces: channel i of
//!   ω = T Δx (24)–(25), ω_i = (ω_{2i}, ω_{2i+1}) from T's rows c̃_i⁰, c̃_i¹; the feedback (27),
//!   (38); A_i* (20)–(21);
//! - [`continuous`]: continuous sliding mode (33)–(41);
//! - [`discrete`]: discrete sliding mode (42)–(52) with its zero-order hold and sample clock.
//!
//! A law is given, at each control tick, the time, the [`Gains`] at that time (n = 2m, m) and
//! Δx = x − x*(t) (n values); it writes Δu, its v and σ (m values each) into a [`LawOutput`]
//! the caller allocated once ([`Law::output`]): a tick allocates nothing. Per-channel
//! parameters are given to the constructors as slices of length m. Laws are stateful objects:
//! the discrete law keeps its held v and its sample clock. Which law a config asks for is
//! decided by the config ([`Config::law`](crate::config::Config::law)), not here.

pub mod continuous;
pub mod discrete;
pub mod pole_placement;

pub use continuous::ContinuousSmc;
pub use discrete::DiscreteSmc;
pub use pole_placement::PolePlacement;

use crate::gains::Gains;

/// What a law computes at one tick, m values each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LawOutput {
    /// Δu = Λ⁻¹(−D Δx + v), in the units of u (N·m for a revolute joint).
    pub du: Vec<f64>,
    /// The sliding input v (0 for pole placement only).
    pub v: Vec<f64>,
    /// σ_i at this tick (0 for pole placement only).
    pub sigma: Vec<f64>,
}

impl LawOutput {
    /// Zeros for m channels.
    pub fn new(m: usize) -> Self {
        LawOutput {
            du: vec![0.0; m],
            v: vec![0.0; m],
            sigma: vec![0.0; m],
        }
    }
}

/// A control law acting on Δx given the gains at t.
pub trait Law {
    /// m, the number of input channels the law was built for.
    fn channels(&self) -> usize;
    /// Δu, v and σ at time `t` (s) for `dx` = x − x*(t), written into `out`.
    ///
    /// # Panics
    /// When `g` is not (2m, m), `dx` not 2m long or `out` not sized for m.
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput);
    /// Forgets any state (held v, sample clock).
    fn reset(&mut self);
    /// Short name for reports.
    fn name(&self) -> &'static str;
    /// A zeroed output sized for this law (allocates: call it once, before the loop).
    fn output(&self) -> LawOutput {
        LawOutput::new(self.channels())
    }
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

/// Asserts that every per-channel parameter has one value per channel (m = `alpha.len()`).
fn check_channels(m: usize, params: &[(&str, &[f64])]) {
    for (name, p) in params {
        assert_eq!(p.len(), m, "{name}: {} values for {m} channels", p.len());
    }
}

/// Asserts the sizes [`Law::control`] requires for m channels.
fn check_sizes(m: usize, g: &Gains, dx: &[f64], out: &LawOutput) {
    assert_eq!(
        g.dims(),
        (2 * m, m),
        "gains (n, m) for a law of {m} channels"
    );
    assert_eq!(dx.len(), 2 * m, "Δx length for a law of {m} channels");
    assert!(
        out.du.len() == m && out.v.len() == m && out.sigma.len() == m,
        "law output sized for {m} channels"
    );
}
