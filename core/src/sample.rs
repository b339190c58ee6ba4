//! Deterministic sample points for checks: a seeded generator, and a serial chain's model,
//! joint jets and design perturbed from given ones. The self-check that `tvsmc generate` records
//! and the tests that compare generated code with the numeric path draw their points here, so
//! they all probe the same kind of state: off the trajectory, with other inertial parameters
//! (the generated code's inputs) and another design.

use crate::chain::ChainParams;
use crate::jet::Jet;
use crate::placement::Design;

/// Pseudo-random numbers in [−1, 1) (xorshift64), the same sequence for the same seed.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next number, in [−1, 1).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `chain` with a tip payload of 0–2 kg, each link's mass and inertia scaled by 0.7–1.3, and
/// armatures of 0–0.1 kg·m²: what the `inertia` input of generated code may carry.
pub fn perturbed_chain(chain: &ChainParams, rng: &mut Rng) -> ChainParams {
    let mut chain = chain.clone();
    chain.add_tip_payload(1.0 + rng.next());
    for link in &mut chain.links {
        let s = 1.0 + 0.3 * rng.next();
        link.mass *= s;
        link.inertia = link.inertia.map(|row| row.map(|v| v * s));
        link.armature = 0.05 * (1.0 + rng.next());
    }
    chain
}

/// Joint jets (q*, q̇*, q̈*) of n joints: |q| < 2 rad, |q̇| < 1.5 rad/s, |q̈| < 3 rad/s².
pub fn random_jets(n: usize, rng: &mut Rng) -> Vec<Jet<f64, 3>> {
    (0..n)
        .map(|_| Jet::from_derivatives(&[2.0 * rng.next(), 1.5 * rng.next(), 3.0 * rng.next()]))
        .collect()
}

/// A design for μ = (2, …, 2) around the default: λ_i in 0.5–1.5, α_0 in 50–150, α_1 in 15–25
/// (Hurwitz: both positive).
pub fn random_design(n: usize, rng: &mut Rng) -> Design<f64> {
    Design {
        lambda: (0..n).map(|_| 1.0 + 0.5 * rng.next()).collect(),
        alpha: (0..n)
            .map(|_| vec![100.0 + 50.0 * rng.next(), 20.0 + 5.0 * rng.next()])
            .collect(),
    }
}
