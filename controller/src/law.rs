//! The interface every law implements ([`Law`]), what it writes ([`Output`]), the switching
//! functions sgn and sat, and why a law cannot be built ([`LawError`]).
//!
//! A law is given, at each control tick, the time, the gains at that time ([`GainsView`]) and
//! Δx = x − x*(t) (n = 2m values); it writes Δu, its v and σ (m values each) into buffers the
//! caller owns: a tick allocates nothing. Laws are stateful objects (the discrete law keeps its
//! held v and its sample clock).

use crate::float::Float;
use crate::gains::GainsView;
use core::fmt;

/// Where a law writes one tick's results, m values each.
#[derive(Debug)]
pub struct Output<'a, R> {
    /// Δu = Λ⁻¹(−D Δx + v) (27), in the units of u (N·m for a revolute joint).
    pub du: &'a mut [R],
    /// The sliding input v (0 for pole placement only).
    pub v: &'a mut [R],
    /// σ_i at this tick (0 for pole placement only).
    pub sigma: &'a mut [R],
}

/// A control law acting on Δx given the gains at t, in precision `R`.
pub trait Law<R: Float> {
    /// m, the number of input channels the law was built for.
    fn channels(&self) -> usize;
    /// Δu, v and σ at time `t` (s) for `dx` = x − x*(t), written into `out`.
    ///
    /// # Panics
    /// When `g` is not (2m, m), `dx` not 2m long or `out` not sized for m.
    fn control(&mut self, t: f64, g: &GainsView<'_, R>, dx: &[R], out: Output<'_, R>);
    /// Forgets any state (held v, sample clock).
    fn reset(&mut self);
    /// Short name for reports.
    fn name(&self) -> &'static str;
}

/// Why a law cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum LawError {
    /// The discrete law's sample period is not finite and positive (s).
    SamplePeriod(f64),
    /// The sampled channel is not controllable at Ts: its surface is degenerate.
    Degenerate {
        /// The channel (0-based).
        channel: usize,
    },
}

impl fmt::Display for LawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LawError::SamplePeriod(ts) => {
                write!(f, "sliding.sample_period: {ts} s must be finite and > 0")
            }
            LawError::Degenerate { channel } => write!(
                f,
                "discrete sliding surface of channel {channel} is degenerate (the ZOH system is \
                 not controllable at Ts)"
            ),
        }
    }
}

impl core::error::Error for LawError {}

/// The switching function sgn with sgn(0) = 0 (and sgn(NaN) = 0).
pub fn sgn<R: Float>(x: R) -> R {
    if x > R::ZERO {
        R::ONE
    } else if x < R::ZERO {
        -R::ONE
    } else {
        R::ZERO
    }
}

/// The boundary-layer switching function sat(x) = clamp(x, −1, 1).
pub fn sat<R: Float>(x: R) -> R {
    x.clamp(-R::ONE, R::ONE)
}

/// Asserts that every per-channel parameter has one value per channel.
#[cfg(feature = "alloc")]
pub(crate) fn check_channels(m: usize, params: &[(&str, usize)]) {
    for (name, len) in params {
        assert_eq!(*len, m, "{name}: {len} values for {m} channels");
    }
}

/// Asserts the sizes [`Law::control`] requires for m channels.
#[inline]
pub(crate) fn check_sizes<R: Copy>(m: usize, g: &GainsView<'_, R>, dx: &[R], out: &Output<'_, R>) {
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
