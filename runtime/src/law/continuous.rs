//! Continuous sliding mode (33)–(41) on the pole-placed closed loop ω̇_i = A_i* ω_i + b_i* v_i
//! (29)–(32), μ = (2, 2), b_i* = (0, 1): S_i = [s0_i, 1], σ_i = S_iᵀω_i,
//! v_i = −(S_iᵀA_i*ω_i + q_i sgn σ_i + k_i σ_i), so that σ̇_i = −q_i sgn σ_i − k_i σ_i.
//! With a boundary layer φ_i > 0, sat(σ_i/φ_i) replaces sgn σ_i.

use super::pole_placement::{a_star, channel, feedback, omega};
use super::{sat, sgn, Law, LawOutput};
use crate::gains::{Gains, M, N};

/// Continuous sliding mode (33)–(41).
#[derive(Clone, Debug)]
pub struct ContinuousSmc {
    a: [[[f64; 2]; 2]; M],
    s0: [f64; M],
    q: [f64; M],
    k: [f64; M],
    phi: [f64; M],
}

impl ContinuousSmc {
    /// `alpha[i] = [α0, α1]` of the pole placement, surface p + s0, gains q, k, boundary layer φ
    /// (0 = off, sgn).
    pub fn new(
        alpha: [[f64; 2]; M],
        s0: [f64; M],
        q: [f64; M],
        k: [f64; M],
        phi: [f64; M],
    ) -> Self {
        Self {
            a: [a_star(alpha[0]), a_star(alpha[1])],
            s0,
            q,
            k,
            phi,
        }
    }

    /// σ_i and v_i of (35)–(36) for one channel.
    pub fn channel_law(&self, i: usize, w: [f64; 2]) -> (f64, f64) {
        let s = [self.s0[i], 1.0];
        let sigma = s[0] * w[0] + s[1] * w[1];
        let a = &self.a[i];
        let saw =
            s[0] * (a[0][0] * w[0] + a[0][1] * w[1]) + s[1] * (a[1][0] * w[0] + a[1][1] * w[1]);
        let switch = if self.phi[i] > 0.0 {
            sat(sigma / self.phi[i])
        } else {
            sgn(sigma)
        };
        (sigma, -(saw + self.q[i] * switch + self.k[i] * sigma))
    }
}

impl Law for ContinuousSmc {
    fn control(&mut self, _t: f64, g: &Gains, dx: &[f64; N]) -> LawOutput {
        let w = omega(g, dx);
        let mut out = LawOutput::default();
        for i in 0..M {
            let (s, v) = self.channel_law(i, channel(&w, i));
            out.sigma[i] = s;
            out.v[i] = v;
        }
        out.du = feedback(g, dx, out.v);
        out
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "continuous sliding mode"
    }
}
