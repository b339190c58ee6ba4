//! The continuous sliding-mode law (33)–(41), written once over [`Real`] so that the generator
//! can trace the whole map (t, x) → (τ, σ) into one straight-line function. The runtime's laws
//! (`tvsmc-runtime`) implement the same equations on f64 with the extras a simulation needs
//! (boundary layer, discrete law, state); tests check that both agree.
//!
//! Per channel i with ω_i = T_i Δx (41), S_i = [s_0^i … s_(μi−2)^i, 1] (34):
//! σ_i = S_iᵀ ω_i (40), v_i = −(S_iᵀ A_i* ω_i + q_i sgn σ_i + k_i σ_i) (39) with f(σ) = σ,
//! Δu = Λ⁻¹(−D Δx + v) (38). sgn is `signum` (sgn 0 = +1, as f64::signum).

use crate::linalg::{Lu, Mat};
use crate::real::Real;

/// The gains of one channel's law.
#[derive(Clone, Debug)]
pub struct Channel<T> {
    /// Coefficients s_0 … s_(μi−2) of the sliding polynomial (33).
    pub s: Vec<T>,
    /// Switching gain q_i > 0.
    pub q: T,
    /// Proportional reaching gain k_i > 0.
    pub k: T,
}

/// (Δu, σ) of the continuous law at one time.
pub fn continuous<T: Real>(
    t: &Mat<T>,
    d: &Mat<T>,
    lambda: &Mat<T>,
    mu: &[usize],
    alpha: &[Vec<T>],
    channels: &[Channel<T>],
    dx: &[T],
) -> (Vec<T>, Vec<T>) {
    T::section("continuous sliding-mode law (33)–(41)");
    let omega = t.mul_vec(dx).into_iter().enumerate();
    let omega: Vec<T> = omega
        .map(|(r, w)| w.named_with("(41)", || format!("omega{}", r + 1)))
        .collect();
    let mut sigma = Vec::with_capacity(mu.len());
    let mut v = Vec::with_capacity(mu.len());
    let mut off = 0;
    for (i, &mi) in mu.iter().enumerate() {
        let w = &omega[off..off + mi];
        let ch = &channels[i];
        // σ = Σ s_j ω_j + ω_(μ−1);  Sᵀ A* ω = Σ s_j ω_(j+1) − Σ α_j ω_j.
        let mut s_i = w[mi - 1];
        let mut sa = -(alpha[i][0] * w[0]);
        for j in 0..mi - 1 {
            s_i = s_i + ch.s[j] * w[j];
            sa = sa + ch.s[j] * w[j + 1];
        }
        for j in 1..mi {
            sa = sa - alpha[i][j] * w[j];
        }
        let s_i = s_i.named_with("(40)", || format!("sigma{}", i + 1));
        let sa = sa.named_with("", || format!("s_a_omega{}", i + 1));
        let v_i = -(sa + ch.q * s_i.signum() + ch.k * s_i);
        v.push(v_i.named_with("(39)", || format!("v{}", i + 1)));
        sigma.push(s_i);
        off += mi;
    }
    let rhs: Vec<T> = d
        .mul_vec(dx)
        .iter()
        .zip(&v)
        .map(|(&ddx, &vi)| vi - ddx)
        .collect();
    // Λ is upper triangular with λ_i ≠ 0 on its diagonal (14): the natural order needs no pivot.
    let order: Vec<usize> = (0..mu.len()).collect();
    let du = Lu::new(lambda, &order).solve(&rhs).into_iter().enumerate();
    let du = du.map(|(i, u)| u.named_with("(38)", || format!("du{}", i + 1)));
    (du.collect(), sigma)
}
