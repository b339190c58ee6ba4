//! Super-twisting sliding mode (Levant) on the sampled sliding variable of the discrete law, for
//! each of the m channels, μ_i = 2: in continuous time
//!
//! σ̇_i = −k1_i |σ_i|^½ sgn σ_i + z_i,  ż_i = −k2_i sgn σ_i,
//!
//! which reaches σ_i = 0 in finite time and stays there under a disturbance whose rate (as seen by
//! σ_i) is bounded by L_i, with Levant's gains k1 = 1.5 √L, k2 = 1.1 L. The integrator z_i
//! learns the disturbance, so v_i is continuous: no switching reaches the torque.
//!
//! **On the sampled plant.** The law runs at the sample instants t = k Ts with v held between
//! them, like the discrete law (42)–(52), on its surface σ_i = S_iᵀω_i (ξ0_i) and its exact
//! zero-order-hold model ω_i(k+1) = Φ_i ω_i(k) + Γ_i v_i(k) of the pole-placed channel
//! (29)–(32). The recursion gives the σ_i(k+1) to reach; v_i is the input that reaches it on the
//! nominal model, (S_iᵀΓ_i)⁻¹[σ_i(k+1) − S_iᵀΦ_i ω_i(k)], so the pole placement's drift is
//! cancelled exactly, not by a switching gain. What the nominal model did not predict, the
//! residual e_i(k) = σ_i(k) − σ̂_i(k) of the last step's prediction, is the disturbance's effect
//! over one period; it is subtracted from the target, so the disturbance is cancelled with one
//! sample's delay and only its change over a period reaches σ: |σ_i| ≤ L_i Ts² (S_iᵀΓ_i ≈ Ts).
//! The recursion below then runs on the nominal closed loop, and z_i − e_i/Ts plays the role of
//! the continuous-time integrator (it converges to the negated disturbance).
//!
//! **Discretization** ([`Discretization`]), with h = Ts and ρ = σ(k) + h z(k):
//! - *implicit* (Acary–Brogliato; Brogliato, Polyakov and Efimov, IEEE TAC 2020), the default:
//!   σ(k+1) and the set-valued sgn σ(k+1) ∈ [−1, 1] solve the backward-Euler step
//!   σ(k+1) + h k1 |σ(k+1)|^½ sgn σ(k+1) + h² k2 Sgn σ(k+1) ∋ ρ. If |ρ| ≤ h² k2, σ(k+1) = 0
//!   and z(k+1) = z(k) − ρ/h (the integrator takes exactly what holds σ at 0); otherwise
//!   |σ(k+1)|^½ = s, the positive root of s² + h k1 s + h² k2 − |ρ| = 0, σ(k+1) = sgn(ρ) s²
//!   and z(k+1) = z(k) − h k2 sgn ρ. On the nominal plant σ reaches 0 in finitely many samples
//!   and stays there: the sample period creates no chattering. Under a disturbance of rate ≤ L
//!   the band is |σ| = O(h²).
//! - *explicit* (forward Euler, for comparison): σ(k+1) = σ(k) + h(−k1 |σ(k)|^½ sgn σ(k) + z(k)),
//!   z(k+1) = z(k) − h k2 sgn σ(k). Near σ = 0 it overshoots, and sgn σ(k) alternates: z
//!   jumps by ±h k2 at every sample, the chattering that the continuous-time law removes.
//!
//! **Reaching** ([`Reaching`]). With *direct* reaching the recursion runs on σ itself, so an
//! initial error is removed at the pace of k1, k2 (about 2 √|σ(0)| / k1), not at the pole
//! placement's: on a plant whose linearization holds over a small region only (Kinova's wrist
//! near a singularity, a 13-joint human arm: docs/robots.md) the nonlinear terms grow during
//! that slow phase and the run diverges from a 0.1 rad offset. *Integral* reaching (the
//! default; integral sliding mode, Utkin and Shi, CDC 1996) runs it on σ̃ = σ − σ_n instead,
//! σ_n(k) = S_iᵀ Φ_i^k ω_i(0) the nominal pole-placed channel's σ from the state at the first
//! sample after a reset: σ̃(0) = 0, on the nominal plant v = 0 exactly (the initial error
//! decays with the pole placement's poles), and the recursion only rejects what the model did
//! not predict. σ_n decays with A*'s poles, after which both are the same law.
//!
//! **Saturation** ([`Law::control_within`]): the step from σ(k) to σ(k+1) is shortened so that
//! Δu stays within the torque limits (the discrete law's rule, `discrete::limit_reaching`), and
//! z is not integrated at an instant where it was (conditional integration: no windup).
//!
//! Units (revolute joint i, λ_i = 1): σ_i in N·m·s, z_i in N·m (that of σ̇_i), k1_i in
//! N·m/(N·m·s)^½, k2_i and L_i in N·m/s; Ts in s.

use crate::discrete::{limit_reaching, DiscreteChannel, Held, SampleClock};
use crate::float::Float;
use crate::gains::GainsView;
use crate::law::{check_sizes, sgn, Law, LawError, Limits, Output};
use crate::pole_placement::{omega_channel, Feedback, Square};

/// Levant's gains from the bound L on the disturbance's rate as σ sees it: k1 = 1.5 √L,
/// k2 = 1.1 L.
pub fn levant_gains(l: f64) -> (f64, f64) {
    (1.5 * libm::sqrt(l), 1.1 * l)
}

/// How the super-twisting recursion is discretized (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Discretization {
    /// Backward Euler with the set-valued sgn (the default).
    #[default]
    Implicit,
    /// Forward Euler.
    Explicit,
}

/// Where the recursion's σ starts ([`SuperTwisting::with_reaching`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Reaching {
    /// Integral sliding mode: the recursion runs on σ̃ = σ − σ_n, σ_n(k) = S Φ^k ω(0) the
    /// nominal pole-placed channel's σ from the state at the reset, so σ̃(0) = 0: no reaching
    /// phase, the initial error decays with the pole placement's poles, and the recursion only
    /// rejects what the nominal model did not predict. σ_n decays with A*'s poles: after the
    /// transient the law is [`Reaching::Direct`]'s.
    #[default]
    Integral,
    /// The recursion runs on σ itself: σ(0) is reached at the pace of k1, k2.
    Direct,
}

/// One channel: the discrete law's ZOH model and surface, the gains and the integrator z_i.
#[derive(Clone, Copy, Debug)]
pub struct SuperTwistingChannel<R> {
    base: DiscreteChannel<R>,
    k1: R,
    k2: R,
    h: R,
    /// z_i, the integrator.
    z: R,
    /// z_i(k+1) of the step being taken.
    z_next: R,
    /// σ_i(k) as the last sample instant predicted it on the nominal model.
    predicted: R,
    /// The prediction residual e_i(k) = σ_i(k) − σ̂_i(k) (0 at the first sample).
    residual: R,
    /// Whether `predicted` holds a prediction (a sample instant has run since the reset).
    primed: bool,
    /// ω_n(k), the nominal pole-placed channel from ω(0) with v = 0 ([`Reaching::Integral`]).
    nominal: [R; 2],
}

impl<R: Float> SuperTwistingChannel<R> {
    /// ZOH of A_i* (`alpha`) at Ts, the surface of ξ^i(z) = z + ξ0, gains k1, k2; `None` when
    /// the sampled channel is not controllable at Ts.
    pub fn new(alpha: [f64; 2], xi0: f64, k1: f64, k2: f64, ts: f64) -> Option<Self> {
        let r = R::from_f64;
        DiscreteChannel::new(alpha, xi0, 0.0, ts).map(|base| SuperTwistingChannel {
            base,
            k1: r(k1),
            k2: r(k2),
            h: r(ts),
            z: R::ZERO,
            z_next: R::ZERO,
            predicted: R::ZERO,
            residual: R::ZERO,
            primed: false,
            nominal: [R::ZERO; 2],
        })
    }

    /// σ_i = S_iᵀ ω_i.
    pub fn sigma(&self, w: [R; 2]) -> R {
        self.base.sigma(w)
    }

    /// (σ_i(k+1), z_i(k+1)) from σ_i(k) and the integrator, by `d`.
    pub fn next(&self, sigma: R, d: Discretization) -> (R, R) {
        let (h, k1, k2, z) = (self.h, self.k1, self.k2, self.z);
        match d {
            Discretization::Implicit => {
                let rho = sigma + h * z;
                let dead = h * h * k2;
                if rho.abs() <= dead {
                    (R::ZERO, z - rho / h)
                } else {
                    let b = h * k1;
                    let four = R::from_f64(4.0);
                    let s = (b * b + four * (rho.abs() - dead)).sqrt() - b;
                    let s = s / R::from_f64(2.0);
                    (sgn(rho) * s * s, z - h * k2 * sgn(rho))
                }
            }
            Discretization::Explicit => {
                let sg = sgn(sigma);
                (
                    sigma + h * (z - k1 * sigma.abs().sqrt() * sg),
                    z - h * k2 * sg,
                )
            }
        }
    }

    /// The integrator z_i of the recursion (N·m for a revolute joint).
    pub fn integrator(&self) -> R {
        self.z
    }

    /// The disturbance as σ_i saw it over the last sample period, e_i/Ts (units of σ̇_i, N·m
    /// for a revolute joint): the part of v_i that cancels it is −e_i/(S_iᵀΓ_i).
    pub fn disturbance(&self) -> R {
        self.residual / self.h
    }

    /// The v_i currently held.
    pub fn held(&self) -> R {
        self.base.held()
    }

    /// The discrete law's channel this one steers (Φ_i, Γ_i, S_i).
    pub fn discrete(&self) -> &DiscreteChannel<R> {
        &self.base
    }
}

impl<R> Held<R> for SuperTwistingChannel<R> {
    fn held_mut(&mut self) -> (&mut R, &mut R) {
        self.base.held_mut()
    }
}

/// Super-twisting sliding mode for m channels: the channels (with their held v and z) in `C`,
/// the Λ workspace in `W`, ZOH on v with the sample clock t = k Ts.
#[derive(Clone, Debug)]
pub struct SuperTwisting<C, W> {
    clock: SampleClock,
    channels: C,
    feedback: Feedback<W>,
    discretization: Discretization,
    reaching: Reaching,
    /// β ∈ (0, 1]: the residual cancelled is e(k) ← e(k−1) + β[σ(k) − σ̂(k) − e(k−1)].
    residual_gain: f64,
}

impl<C, W> SuperTwisting<C, W> {
    /// From its clock, channels, the Λ workspace (m² values when m ≥ 3) and discretization.
    pub fn from_parts(clock: SampleClock, channels: C, lu: W, d: Discretization) -> Self {
        SuperTwisting {
            clock,
            channels,
            feedback: Feedback::new(lu),
            discretization: d,
            reaching: Reaching::default(),
            residual_gain: 1.0,
        }
    }

    /// With the reaching `r` ([`Reaching`]; default [`Reaching::Integral`]).
    pub fn with_reaching(mut self, r: Reaching) -> Self {
        self.reaching = r;
        self
    }

    /// With the residual filtered by β ∈ (0, 1] (default 1: the whole last residual is
    /// cancelled, the L·Ts² bound): e(k) = e(k−1) + β[σ(k) − σ̂(k) − e(k−1)], a first-order
    /// low pass of time constant ≈ Ts/β on the disturbance estimate. A β < 1 passes less of the
    /// measurement noise in σ(k) into v (the residual is a difference over one period) at the
    /// price of a slower cancellation.
    ///
    /// # Errors
    /// [`LawError::Gain`] when β is not in (0, 1].
    pub fn with_residual_gain(mut self, beta: f64) -> Result<Self, LawError> {
        if !(beta > 0.0 && beta <= 1.0) {
            return Err(LawError::Gain {
                name: "residual_gain",
                channel: 0,
                value: beta,
            });
        }
        self.residual_gain = beta;
        Ok(self)
    }

    /// The channels.
    pub fn channel_list<R>(&self) -> &[SuperTwistingChannel<R>]
    where
        C: AsRef<[SuperTwistingChannel<R>]>,
    {
        self.channels.as_ref()
    }
}

/// Channel i's design, or why it cannot be built.
fn channel<R: Float>(
    i: usize,
    alpha: [f64; 2],
    xi0: f64,
    (k1, k2): (f64, f64),
    ts: f64,
) -> Result<SuperTwistingChannel<R>, LawError> {
    for (name, value) in [("k1", k1), ("k2", k2)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(LawError::Gain {
                name,
                channel: i,
                value,
            });
        }
    }
    SuperTwistingChannel::new(alpha, xi0, k1, k2, ts).ok_or(LawError::Degenerate { channel: i })
}

impl<R: Float, const M: usize> SuperTwisting<[SuperTwistingChannel<R>; M], Square<R, M>> {
    /// Per channel i of M: `alpha[i] = [α0, α1]` of the pole placement, ξ0_i of (44), gains
    /// k1_i, k2_i; the sampling period Ts (s) and the discretization.
    pub fn new(
        alpha: &[[f64; 2]; M],
        xi0: &[f64; M],
        k1: &[f64; M],
        k2: &[f64; M],
        ts: f64,
        d: Discretization,
    ) -> Result<Self, LawError> {
        let clock = SampleClock::new(ts)?;
        let mut channels = [None; M];
        for (i, c) in channels.iter_mut().enumerate() {
            *c = Some(channel(i, alpha[i], xi0[i], (k1[i], k2[i]), ts)?);
        }
        Ok(Self::from_parts(
            clock,
            channels.map(|c| c.expect("every channel was built")),
            Square::default(),
            d,
        ))
    }
}

#[cfg(feature = "alloc")]
impl<R: Float> SuperTwisting<alloc::vec::Vec<SuperTwistingChannel<R>>, alloc::vec::Vec<R>> {
    /// Per channel i (m = `alpha.len()`, chosen at run time): as [`SuperTwisting::new`].
    ///
    /// # Panics
    /// When `xi0`, `k1` or `k2` does not have m values.
    pub fn from_slices(
        alpha: &[[f64; 2]],
        xi0: &[f64],
        (k1, k2): (&[f64], &[f64]),
        ts: f64,
        d: Discretization,
    ) -> Result<Self, LawError> {
        let m = alpha.len();
        crate::law::check_channels(m, &[("xi0", xi0.len()), ("k1", k1.len()), ("k2", k2.len())]);
        let clock = SampleClock::new(ts)?;
        let channels = (0..m)
            .map(|i| channel(i, alpha[i], xi0[i], (k1[i], k2[i]), ts))
            .collect::<Result<_, _>>()?;
        Ok(Self::from_parts(
            clock,
            channels,
            crate::pole_placement::workspace(m),
            d,
        ))
    }
}

impl<C, W> SuperTwisting<C, W> {
    /// One tick, the step limited at a sample instant when `limits` are given.
    fn step<R: Float>(
        &mut self,
        t: f64,
        g: &GainsView<'_, R>,
        dx: &[R],
        limits: Option<&Limits<'_, R>>,
        mut out: Output<'_, R>,
    ) where
        C: AsMut<[SuperTwistingChannel<R>]>,
        W: AsMut<[R]>,
    {
        let channels = self.channels.as_mut();
        check_sizes(channels.len(), g, dx, &out);
        let sample = self.clock.tick(t);
        for (i, c) in channels.iter_mut().enumerate() {
            let w = omega_channel(g, dx, i);
            let sigma = c.sigma(w);
            out.sigma[i] = sigma;
            if sample {
                let raw = sigma - c.predicted;
                c.residual = if !c.primed {
                    R::ZERO
                } else if self.residual_gain == 1.0 {
                    raw
                } else {
                    c.residual + R::from_f64(self.residual_gain) * (raw - c.residual)
                };
                // σ_n(k), σ_n(k+1) of the nominal channel (0 with direct reaching).
                let (sn, sn_next) = match self.reaching {
                    Reaching::Direct => (R::ZERO, R::ZERO),
                    Reaching::Integral => {
                        if !c.primed {
                            c.nominal = w;
                        }
                        let n = c.nominal;
                        c.nominal = c.base.free(n);
                        (c.sigma(n), c.sigma(c.nominal))
                    }
                };
                let (next, z) = c.next(sigma - sn, self.discretization);
                let next = sn_next + next;
                // The target less what the disturbance will add again over the period; the
                // nominal model predicts that target.
                let e = c.residual;
                c.z_next = z;
                c.predicted = next - e;
                c.primed = true;
                *c.base.held_mut().0 = c.base.toward(w, sigma, next - e);
                if limits.is_some() {
                    out.v[i] = c.base.toward(w, sigma, sigma - e);
                    continue;
                }
                c.z = z;
            }
            out.v[i] = c.held();
        }
        match limits.filter(|_| sample) {
            Some(l) => {
                let kappa = limit_reaching(channels, &mut self.feedback, g, dx, l, &mut out);
                for (i, c) in channels.iter_mut().enumerate() {
                    if kappa >= R::ONE {
                        c.z = c.z_next;
                    } else {
                        // Only a κ of the step was taken: predict that, and leave z alone.
                        let (sigma, e) = (out.sigma[i], c.residual);
                        c.predicted = sigma + kappa * (c.predicted + e - sigma) - e;
                    }
                }
            }
            None => self.feedback.apply(g, dx, out.v, out.du),
        }
    }
}

impl<R: Float, C, W> Law<R> for SuperTwisting<C, W>
where
    C: AsRef<[SuperTwistingChannel<R>]> + AsMut<[SuperTwistingChannel<R>]>,
    W: AsMut<[R]>,
{
    fn channels(&self) -> usize {
        self.channels.as_ref().len()
    }
    fn control(&mut self, t: f64, g: &GainsView<'_, R>, dx: &[R], out: Output<'_, R>) {
        self.step(t, g, dx, None, out);
    }
    fn control_within(
        &mut self,
        t: f64,
        g: &GainsView<'_, R>,
        dx: &[R],
        limits: &Limits<'_, R>,
        out: Output<'_, R>,
    ) {
        self.step(t, g, dx, Some(limits), out);
    }
    fn reset(&mut self) {
        self.clock.reset();
        for c in self.channels.as_mut() {
            *c.base.held_mut().0 = R::ZERO;
            c.z = R::ZERO;
            c.z_next = R::ZERO;
            c.predicted = R::ZERO;
            c.residual = R::ZERO;
            c.primed = false;
            c.nominal = [R::ZERO; 2];
        }
    }
    fn name(&self) -> &'static str {
        "super-twisting sliding mode"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type One = SuperTwisting<[SuperTwistingChannel<f64>; 1], Square<f64, 1>>;

    /// The paper's arm's α (double pole at −10 rad/s), ξ0 = −0.9, Ts = 10 ms.
    const ALPHA: [f64; 2] = [100.0, 20.0];
    const TS: f64 = 0.01;
    /// T = I, D = 0, Λ = 1: ω = Δx and Δu = v.
    const T_ROWS: [f64; 4] = [1.0, 0.0, 0.0, 1.0];

    /// Levant's gains for L = 10 N·m/s, direct reaching (the recursion's own transient);
    /// `k2_sign` < 0 flips k2's sign (a mutation).
    fn law(k2_sign: f64, d: Discretization) -> One {
        let (k1, k2) = levant_gains(10.0);
        let mut law = One::new(&[ALPHA], &[-0.9], &[k1], &[k2], TS, d)
            .unwrap()
            .with_reaching(Reaching::Direct);
        law.channels[0].k2 *= k2_sign;
        law
    }

    /// One tick at t on ω = `w`: (Δu, v, σ).
    fn tick(law: &mut One, t: f64, w: [f64; 2], limits: Option<&Limits<'_, f64>>) -> [f64; 3] {
        let g = GainsView::new(2, 1, &T_ROWS, &[0.0; 2], &[1.0]);
        let (mut du, mut v, mut sigma) = ([0.0], [0.0], [0.0]);
        let out = Output {
            du: &mut du,
            v: &mut v,
            sigma: &mut sigma,
        };
        match limits {
            Some(l) => law.control_within(t, &g, &w, l, out),
            None => law.control(t, &g, &w, out),
        }
        [du[0], v[0], sigma[0]]
    }

    /// Runs the sampled channel ω(k+1) = Φω + Γ(Δu + δ(t)) for 600 samples from ω0; per
    /// sample (|σ|, Δu).
    fn run(law: &mut One, w0: [f64; 2], disturbance: impl Fn(f64) -> f64) -> [[f64; 2]; 600] {
        let (phi, gamma) = law.channel_list()[0].discrete().discretization();
        let mut w = w0;
        let mut trace = [[0.0; 2]; 600];
        for (k, row) in trace.iter_mut().enumerate() {
            let t = k as f64 * TS;
            let [du, _, sigma] = tick(law, t, w, None);
            *row = [sigma.abs(), du];
            let u = du + disturbance(t);
            w = [
                phi[0][0] * w[0] + phi[0][1] * w[1] + gamma[0] * u,
                phi[1][0] * w[0] + phi[1][1] * w[1] + gamma[1] * u,
            ];
        }
        trace
    }

    /// δ(t) = 2 sin(2t) N·m: rate ≤ 4 N·m/s < L = 10.
    fn sine(t: f64) -> f64 {
        2.0 * libm::sin(2.0 * t)
    }

    /// max |σ| over the last half of a run.
    fn band(trace: &[[f64; 2]; 600]) -> f64 {
        trace[300..].iter().fold(0.0, |a, r| a.max(r[0]))
    }

    #[test]
    fn the_implicit_law_reaches_sigma_zero_in_finite_time_and_stays() {
        let mut l = law(1.0, Discretization::Implicit);
        let trace = run(&mut l, [0.05, -0.2], |_| 0.0);
        // From some sample on, σ = 0 to rounding (and z = 0): no chattering on the nominal
        // plant; before it, σ ≠ 0 but for a few crossings.
        let reached = 1 + trace.iter().rposition(|r| r[0] >= 1e-12).expect("σ(0) ≠ 0");
        assert!(reached < 100, "σ = 0 from sample {reached} on");
        assert!(trace[..reached].iter().filter(|r| r[0] < 1e-12).count() < 10);
        assert!(l.channel_list()[0].integrator().abs() < 1e-9);
    }

    #[test]
    fn under_a_lipschitz_disturbance_sigma_stays_in_an_o_ts_squared_band() {
        let mut l = law(1.0, Discretization::Implicit);
        let b = band(&run(&mut l, [0.05, -0.2], sine));
        // The prediction residual cancels δ with one sample's delay: its change over a period,
        // ≤ L·Ts, reaches σ through S_iᵀΓ_i ≈ Ts.
        assert!(b > 0.0 && b < 10.0 * TS * TS, "band {b}");
        // z − e/Ts is the negated disturbance, as the continuous-time integrator.
        let c = &l.channel_list()[0];
        let estimate = c.integrator() - c.disturbance();
        assert!((estimate + sine(599.0 * TS)).abs() < 0.1, "{estimate}");
        // With k2 of the wrong sign σ leaves the band.
        let mut bad = law(-1.0, Discretization::Implicit);
        let b_bad = band(&run(&mut bad, [0.05, -0.2], sine));
        assert!(b_bad > 100.0 * b, "{b_bad} vs {b}");
    }

    #[test]
    fn the_explicit_law_chatters_where_the_implicit_one_does_not() {
        let total_variation = |d: Discretization| {
            let trace = run(&mut law(1.0, d), [0.05, -0.2], sine);
            trace[300..]
                .windows(2)
                .map(|w| libm::fabs(w[1][1] - w[0][1]))
                .sum::<f64>()
        };
        let (implicit, explicit) = (
            total_variation(Discretization::Implicit),
            total_variation(Discretization::Explicit),
        );
        // The disturbance alone varies by ∫|δ̇| = 4·(2/π)·3 ≈ 7.6 N·m over the 3 s; the
        // explicit law adds the ±Ts·k2 steps of z at every sample.
        assert!(implicit < 1.6 * 7.6, "implicit {implicit}");
        assert!(
            explicit > 2.0 * implicit,
            "explicit {explicit}, implicit {implicit}"
        );
    }

    #[test]
    fn limits_shorten_the_step_and_freeze_the_integrator() {
        // S A* ω = 0 here: the drift of σ over a period is second order, the step's is first.
        let w = [-0.0946, 1.0];
        let mut free = law(1.0, Discretization::Implicit);
        let unlimited = tick(&mut free, 0.0, w, None)[0];
        // Bounds that do not bind: the same result, bit for bit.
        let mut same = law(1.0, Discretization::Implicit);
        let wide = Limits {
            lo: &[-1e9],
            hi: &[1e9],
        };
        assert_eq!(
            tick(&mut same, 0.0, w, Some(&wide))[0].to_bits(),
            unlimited.to_bits()
        );
        assert_eq!(
            same.channel_list()[0].integrator(),
            free.channel_list()[0].integrator()
        );
        assert!(free.channel_list()[0].integrator() != 0.0);
        // A bound between Δu of holding σ (here v) and that of the full step: Δu at the bound,
        // z not integrated.
        let hold = free.channel_list()[0].discrete().hold(w);
        assert!(hold.abs() < 0.1 * unlimited.abs(), "{hold}, {unlimited}");
        let bound = 0.5 * unlimited.abs();
        let mut tight = law(1.0, Discretization::Implicit);
        let lim = Limits {
            lo: &[-bound],
            hi: &[bound],
        };
        let [du, v, _] = tick(&mut tight, 0.0, w, Some(&lim));
        assert!((du.abs() - bound).abs() < 1e-12 * bound, "{du} vs {bound}");
        assert_eq!(tight.channel_list()[0].integrator(), 0.0);
        assert_eq!(tight.channel_list()[0].held(), v);
    }

    #[test]
    fn a_filtered_residual_still_cancels_the_disturbance() {
        let mut l = law(1.0, Discretization::Implicit)
            .with_residual_gain(0.25)
            .unwrap();
        let b = band(&run(&mut l, [0.05, -0.2], sine));
        let mut full = law(1.0, Discretization::Implicit);
        let b_full = band(&run(&mut full, [0.05, -0.2], sine));
        // Slower cancellation: a wider band than β = 1's, still far inside the k2-limited one
        // of no cancellation (~Ts·|δ| = 0.02).
        assert!(b > b_full && b < 4e-3, "{b} vs {b_full}");
        for beta in [0.0, 1.5, f64::NAN] {
            assert!(law(1.0, Discretization::Implicit)
                .with_residual_gain(beta)
                .is_err());
        }
    }

    #[test]
    fn integral_reaching_leaves_the_nominal_transient_to_the_pole_placement() {
        let integral = || law(1.0, Discretization::Implicit).with_reaching(Reaching::Integral);
        // Nominal plant: v = 0 at every sample (Δu = 0 to rounding), so ω follows Φ^k ω(0),
        // the pole placement's own decay, where direct reaching steers σ at k1, k2's pace.
        let w0 = [0.05, -0.2];
        let trace = run(&mut integral(), w0, |_| 0.0);
        let worst = trace.iter().fold(0.0f64, |a, r| a.max(r[1].abs()));
        assert!(worst < 1e-12, "Δu {worst}");
        let direct = run(&mut law(1.0, Discretization::Implicit), w0, |_| 0.0);
        assert!(
            direct[0][1].abs() > 0.1,
            "direct reaching's first Δu {}",
            direct[0][1]
        );
        // Under the disturbance σ stays in the band around σ_n(k) = S Φ^k ω(0), which decays;
        // once it has, the band is direct reaching's.
        let mut l = integral();
        let b = band(&run(&mut l, w0, sine));
        let b_direct = band(&run(&mut law(1.0, Discretization::Implicit), w0, sine));
        assert!(b > 0.0 && b < 10.0 * TS * TS, "band {b}");
        assert!((b - b_direct).abs() < 0.1 * b_direct, "{b} vs {b_direct}");
        // A reset starts the nominal channel again from the state at the next sample.
        l.reset();
        let again = run(&mut l, [0.5, 1.0], |_| 0.0);
        assert!(again.iter().all(|r| r[1].abs() < 1e-11));
    }

    #[test]
    fn gains_must_be_positive() {
        for (k1, k2, name) in [(0.0, 1.0, "k1"), (1.0, -1.0, "k2"), (f64::NAN, 1.0, "k1")] {
            let e = One::new(
                &[ALPHA],
                &[-0.9],
                &[k1],
                &[k2],
                TS,
                Discretization::Implicit,
            )
            .unwrap_err();
            assert!(
                matches!(e, LawError::Gain { name: n, channel: 0, .. } if n == name),
                "{e}"
            );
        }
    }
}
