//! Continuous sliding mode (33)–(41) on the pole-placed closed loop ω̇_i = A_i* ω_i + b_i* v_i
//! (29)–(32), for each of the m channels, μ_i = 2, b_i* = (0, 1): S_i = [s0_i, 1],
//! σ_i = S_iᵀω_i, v_i = −(S_iᵀA_i*ω_i + q_i sgn σ_i + k_i σ_i), so that
//! σ̇_i = −q_i sgn σ_i − k_i σ_i. With a boundary layer φ_i > 0, sat(σ_i/φ_i) replaces sgn σ_i.
//!
//! Units (revolute joint i, λ_i = 1): ω_i = (λ_i M_i Δθ, λ_i (Ṁ_i Δθ + M_i Δθ̇)), so σ_i is
//! in N·m·s, s0_i in 1/s, q_i in N·m (σ̇_i is), k_i in 1/s, φ_i in N·m·s.

use crate::float::Float;
use crate::gains::GainsView;
use crate::law::{check_sizes, sat, sgn, Law, Output};
use crate::pole_placement::{a_star, omega_channel, Feedback, Square};

/// One channel's constants, in the law's precision.
#[derive(Clone, Copy, Debug)]
pub struct ContinuousChannel<R> {
    a: [[R; 2]; 2],
    s0: R,
    q: R,
    k: R,
    phi: R,
}

impl<R: Float> ContinuousChannel<R> {
    /// `alpha = [α0, α1]` of the pole placement, surface p + s0, gains q, k, boundary layer φ
    /// (0 = off, sgn); the values are rounded to `R`.
    pub fn new(alpha: [f64; 2], s0: f64, q: f64, k: f64, phi: f64) -> Self {
        ContinuousChannel {
            a: a_star(alpha).map(|r| r.map(R::from_f64)),
            s0: R::from_f64(s0),
            q: R::from_f64(q),
            k: R::from_f64(k),
            phi: R::from_f64(phi),
        }
    }

    /// σ_i and v_i of (35)–(36) at ω_i.
    pub fn law(&self, w: [R; 2]) -> (R, R) {
        let s = [self.s0, R::ONE];
        let sigma = s[0] * w[0] + s[1] * w[1];
        let a = &self.a;
        let saw =
            s[0] * (a[0][0] * w[0] + a[0][1] * w[1]) + s[1] * (a[1][0] * w[0] + a[1][1] * w[1]);
        let switch = if self.phi > R::ZERO {
            sat(sigma / self.phi)
        } else {
            sgn(sigma)
        };
        (sigma, -(saw + self.q * switch + self.k * sigma))
    }
}

/// Continuous sliding mode (33)–(41) for m channels: the channels in `C`, the Λ workspace in
/// `W` (see [`Feedback`]).
#[derive(Clone, Debug)]
pub struct ContinuousSmc<C, W> {
    channels: C,
    feedback: Feedback<W>,
}

impl<C, W> ContinuousSmc<C, W> {
    /// From its channels and the Λ workspace (m² values when m ≥ 3).
    pub fn from_parts(channels: C, lu: W) -> Self {
        ContinuousSmc {
            channels,
            feedback: Feedback::new(lu),
        }
    }

    /// The channels.
    pub fn channel_list<R>(&self) -> &[ContinuousChannel<R>]
    where
        C: AsRef<[ContinuousChannel<R>]>,
    {
        self.channels.as_ref()
    }
}

impl<R: Float, const M: usize> ContinuousSmc<[ContinuousChannel<R>; M], Square<R, M>> {
    /// Per channel i of M: `alpha[i] = [α0, α1]`, surface p + s0_i, gains q_i, k_i, boundary
    /// layer φ_i (0 = off, sgn).
    pub fn new(
        alpha: &[[f64; 2]; M],
        s0: &[f64; M],
        q: &[f64; M],
        k: &[f64; M],
        phi: &[f64; M],
    ) -> Self {
        Self::from_parts(
            core::array::from_fn(|i| ContinuousChannel::new(alpha[i], s0[i], q[i], k[i], phi[i])),
            Square::default(),
        )
    }
}

#[cfg(feature = "alloc")]
impl<R: Float> ContinuousSmc<alloc::vec::Vec<ContinuousChannel<R>>, alloc::vec::Vec<R>> {
    /// Per channel i (m = `alpha.len()`, chosen at run time): as [`ContinuousSmc::new`].
    ///
    /// # Panics
    /// When `s0`, `q`, `k` or `phi` does not have m values.
    pub fn from_slices(alpha: &[[f64; 2]], s0: &[f64], q: &[f64], k: &[f64], phi: &[f64]) -> Self {
        let m = alpha.len();
        crate::law::check_channels(
            m,
            &[
                ("s0", s0.len()),
                ("q", q.len()),
                ("k", k.len()),
                ("boundary layer", phi.len()),
            ],
        );
        Self::from_parts(
            (0..m)
                .map(|i| ContinuousChannel::new(alpha[i], s0[i], q[i], k[i], phi[i]))
                .collect(),
            crate::pole_placement::workspace(m),
        )
    }
}

impl<R: Float, C: AsRef<[ContinuousChannel<R>]>, W: AsMut<[R]>> Law<R> for ContinuousSmc<C, W> {
    fn channels(&self) -> usize {
        self.channels.as_ref().len()
    }
    fn control(&mut self, _t: f64, g: &GainsView<'_, R>, dx: &[R], out: Output<'_, R>) {
        let channels = self.channels.as_ref();
        check_sizes(channels.len(), g, dx, &out);
        for (i, c) in channels.iter().enumerate() {
            (out.sigma[i], out.v[i]) = c.law(omega_channel(g, dx, i));
        }
        self.feedback.apply(g, dx, out.v, out.du);
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "continuous sliding mode"
    }
}
