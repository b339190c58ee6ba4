//! Pole placement on the gains at time t: ω = T Δx (24)–(25), Δu = Λ⁻¹(−D Δx + v) (27), (38),
//! and the companion matrices A_i* of the closed loop (20)–(21).
//!
//! With v = 0 this is the pole-placement-only law (18): the closed loop is equivalent through T(t)
//! to ω̇_i = A_i* ω_i, whose characteristic polynomial is α^i(p) = p² + α1 p + α0 (12).

use super::{Law, LawOutput};
use crate::gains::{Gains, M, N};

/// A_i* of (21) for μ_i = 2: `[[0, 1], [−α0, −α1]]`.
pub fn a_star(alpha: [f64; 2]) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [-alpha[0], -alpha[1]]]
}

/// ω = T(t) Δx of (24); channel i is `(ω[2i], ω[2i+1])` for μ = (2, 2).
pub fn omega(g: &Gains, dx: &[f64; N]) -> [f64; N] {
    let mut w = [0.0; N];
    for (r, wr) in w.iter_mut().enumerate() {
        *wr = (0..N).map(|c| g.t[r][c] * dx[c]).sum();
    }
    w
}

/// Channel i of ω: ω_i = (ω_{2i}, ω_{2i+1}).
pub fn channel(w: &[f64; N], i: usize) -> [f64; 2] {
    [w[2 * i], w[2 * i + 1]]
}

/// Δu = Λ⁻¹(−D Δx + v) of (27)/(38) (Λ is 2×2; solved by Cramer's rule, a singular Λ gives
/// non-finite values the caller reports).
pub fn feedback(g: &Gains, dx: &[f64; N], v: [f64; M]) -> [f64; M] {
    let mut rhs = [0.0; M];
    for (i, r) in rhs.iter_mut().enumerate() {
        *r = v[i] - (0..N).map(|c| g.d[i][c] * dx[c]).sum::<f64>();
    }
    let l = &g.lambda;
    let det = l[0][0] * l[1][1] - l[0][1] * l[1][0];
    [
        (l[1][1] * rhs[0] - l[0][1] * rhs[1]) / det,
        (l[0][0] * rhs[1] - l[1][0] * rhs[0]) / det,
    ]
}

/// Pole placement only: Δu = −Λ⁻¹ D Δx (18), σ reported as 0.
#[derive(Clone, Debug, Default)]
pub struct PolePlacement;

impl Law for PolePlacement {
    fn control(&mut self, _t: f64, g: &Gains, dx: &[f64; N]) -> LawOutput {
        LawOutput {
            du: feedback(g, dx, [0.0; M]),
            v: [0.0; M],
            sigma: [0.0; M],
        }
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "pole placement"
    }
}
