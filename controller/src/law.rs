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
    /// [`Law::control`] with bounds on this tick's Δu ([`Limits`]: the torque limits less the
    /// rest of the applied torque). A saturation-aware law (the discrete and super-twisting laws)
    /// shortens its reaching step at a sample instant so that Δu stays within them, and does not
    /// integrate while it does; the others ignore them (their Δu is clipped downstream). When
    /// the bounds do not bind, the result is that of [`Law::control`], bit for bit.
    ///
    /// # Panics
    /// As [`Law::control`], and when `limits` is not sized for m.
    fn control_within(
        &mut self,
        t: f64,
        g: &GainsView<'_, R>,
        dx: &[R],
        limits: &Limits<'_, R>,
        out: Output<'_, R>,
    ) {
        let _ = limits;
        self.control(t, g, dx, out);
    }
    /// Forgets any state (held v, sample clock, integrator).
    fn reset(&mut self);
    /// Short name for reports.
    fn name(&self) -> &'static str;
}

/// Bounds on one tick's Δu, m values each (N·m for a revolute joint): with torque limits ±τ̄_i
/// and the rest of the applied torque r_i (u*_i, a friction feed-forward, −d̂_i),
/// `lo_i = −τ̄_i − r_i` and `hi_i = τ̄_i − r_i`.
#[derive(Clone, Copy, Debug)]
pub struct Limits<'a, R> {
    /// Lower bounds.
    pub lo: &'a [R],
    /// Upper bounds.
    pub hi: &'a [R],
}

impl<R: Float> Limits<'_, R> {
    /// The largest κ ∈ [0, 1] for which Δu0_i + κ·(Δu1_i − Δu0_i) does not move further past
    /// bound i than it is at κ = 0 (κ = 0 when Δu0_i is already past it and the step would add
    /// to the excess), for channel i.
    pub fn fraction(&self, i: usize, du0: R, du1: R) -> R {
        let d = du1 - du0;
        let k = if d > R::ZERO {
            (self.hi[i] - du0) / d
        } else if d < R::ZERO {
            (self.lo[i] - du0) / d
        } else {
            R::ONE
        };
        if k >= R::ONE {
            R::ONE
        } else if k > R::ZERO {
            k
        } else {
            R::ZERO
        }
    }
}

/// Why a law cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum LawError {
    /// The discrete law's sample period is not finite and positive (s).
    SamplePeriod(f64),
    /// A super-twisting gain (k1, k2 of a channel, the residual gain β) is out of its range.
    Gain {
        /// `"k1"`, `"k2"` or `"residual_gain"`.
        name: &'static str,
        /// The channel (0-based).
        channel: usize,
        /// The value.
        value: f64,
    },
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
            LawError::Gain {
                name: "residual_gain",
                value,
                ..
            } => write!(f, "sliding.residual_gain: {value} must be in (0, 1]"),
            LawError::Gain {
                name,
                channel,
                value,
            } => write!(
                f,
                "sliding.{name}[{channel}]: {value} must be finite and > 0"
            ),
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
