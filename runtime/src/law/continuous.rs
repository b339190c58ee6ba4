//! Continuous sliding mode (33)–(41) on the pole-placed closed loop ω̇_i = A_i* ω_i + b_i* v_i
//! (29)–(32), for each of the m channels, μ_i = 2, b_i* = (0, 1): S_i = [s0_i, 1],
//! σ_i = S_iᵀω_i, v_i = −(S_iᵀA_i*ω_i + q_i sgn σ_i + k_i σ_i), so that
//! σ̇_i = −q_i sgn σ_i − k_i σ_i. With a boundary layer φ_i > 0, sat(σ_i/φ_i) replaces sgn σ_i.
//!
//! Units (revolute joint i, λ_i = 1): ω_i = (λ_i M_i Δθ, λ_i (Ṁ_i Δθ + M_i Δθ̇)), so σ_i is
//! in N·m·s, s0_i in 1/s, q_i in N·m (σ̇_i is), k_i in 1/s, φ_i in N·m·s.

use super::pole_placement::{a_star, omega_channel, Feedback};
use super::{check_channels, check_sizes, sat, sgn, Law, LawOutput};
use crate::gains::Gains;

/// One channel's constants.
#[derive(Clone, Debug)]
struct Channel {
    a: [[f64; 2]; 2],
    s0: f64,
    q: f64,
    k: f64,
    phi: f64,
}

impl Channel {
    /// σ_i and v_i of (35)–(36).
    fn law(&self, w: [f64; 2]) -> (f64, f64) {
        let s = [self.s0, 1.0];
        let sigma = s[0] * w[0] + s[1] * w[1];
        let a = &self.a;
        let saw =
            s[0] * (a[0][0] * w[0] + a[0][1] * w[1]) + s[1] * (a[1][0] * w[0] + a[1][1] * w[1]);
        let switch = if self.phi > 0.0 {
            sat(sigma / self.phi)
        } else {
            sgn(sigma)
        };
        (sigma, -(saw + self.q * switch + self.k * sigma))
    }
}

/// Continuous sliding mode (33)–(41) for m channels.
#[derive(Clone, Debug)]
pub struct ContinuousSmc {
    channels: Vec<Channel>,
    feedback: Feedback,
}

impl ContinuousSmc {
    /// Per channel i (m = `alpha.len()`): `alpha[i] = [α0, α1]` of the pole placement, surface
    /// p + s0_i, gains q_i, k_i, boundary layer φ_i (0 = off, sgn).
    ///
    /// # Panics
    /// When `s0`, `q`, `k` or `phi` does not have m values.
    pub fn new(alpha: &[[f64; 2]], s0: &[f64], q: &[f64], k: &[f64], phi: &[f64]) -> Self {
        let m = alpha.len();
        check_channels(
            m,
            &[("s0", s0), ("q", q), ("k", k), ("boundary layer", phi)],
        );
        Self {
            channels: (0..m)
                .map(|i| Channel {
                    a: a_star(alpha[i]),
                    s0: s0[i],
                    q: q[i],
                    k: k[i],
                    phi: phi[i],
                })
                .collect(),
            feedback: Feedback::new(m),
        }
    }

    /// σ_i and v_i of (35)–(36) for channel i at ω_i.
    pub fn channel_law(&self, i: usize, w: [f64; 2]) -> (f64, f64) {
        self.channels[i].law(w)
    }
}

impl Law for ContinuousSmc {
    fn channels(&self) -> usize {
        self.channels.len()
    }
    fn control(&mut self, _t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        check_sizes(self.channels.len(), g, dx, out);
        for (i, c) in self.channels.iter().enumerate() {
            (out.sigma[i], out.v[i]) = c.law(omega_channel(g, dx, i));
        }
        self.feedback.apply(g, dx, &out.v, &mut out.du);
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "continuous sliding mode"
    }
}
