//! Discrete sliding mode (42)–(52) on the pole-placed closed loop ω̇_i = A_i* ω_i + b_i* v_i
//! (29)–(32), for each of the m channels, μ_i = 2, b_i* = (0, 1).
//!
//! The exact zero-order-hold discretization Φ_i = e^{A_i* Ts}, Γ_i = ∫₀^Ts e^{A_i* s} ds b_i*
//! ([`zoh`]), and the general law of docs/conventions.md §3,
//! v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i], which gives σ(k+1) = (1 − η)σ(k) on the
//! nominal system. It is (46) in companion coordinates: (Φ_i, Γ_i) is not in the companion form
//! (43), so the surface [ξ0_i, 1] of (45) is applied to the companion coordinates ω̃_i = P_i ω_i
//! (P_i Φ_i P_i⁻¹ = F_i*, P_i Γ_i = g_i*), i.e. S_i = P_iᵀ[ξ0_i, 1]ᵀ in ω coordinates; the sliding
//! motion then has its discrete pole at z = −ξ0_i as ξ^i(z) = z + ξ0_i says. S_i is scaled so its
//! ω_{i,1} coefficient is 1, like the continuous surface (σ has the same units in both laws; the
//! scale changes nothing else). v is computed at the sample instants t = k Ts and held between
//! them (each channel keeps its held v_i), while the −Λ⁻¹DΔx part runs at the control rate (49).
//! Ts in s; η_i and ξ0_i are dimensionless; σ_i has the units of the continuous law's (N·m·s for
//! a revolute joint, λ_i = 1).
//!
//! The constants (Φ_i, Γ_i, S_i) are designed in f64 whatever the law's precision, then rounded
//! to it; the sample clock counts in f64 seconds.

use crate::float::Float;
use crate::gains::GainsView;
use crate::law::{check_sizes, Law, LawError, Limits, Output};
use crate::pole_placement::{a_star, omega_channel, Feedback, Square};

type M3 = [[f64; 3]; 3];

fn mul3(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn norm3(a: &M3) -> f64 {
    a.iter()
        .map(|r| r.iter().map(|x| libm::fabs(*x)).sum::<f64>())
        .fold(0.0, f64::max)
}

/// e^X for a 3×3 X by scaling and squaring with a Taylor series summed to machine precision.
fn expm3(x: &M3) -> M3 {
    let norm = norm3(x);
    let squarings = if norm > 0.5 {
        libm::ceil(libm::log2(norm / 0.5)) as i32
    } else {
        0
    };
    let scale = (0..squarings).fold(1.0, |s, _| s * 0.5);
    let xs: M3 = x.map(|r| r.map(|v| v * scale));
    let mut sum: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut term = sum;
    for k in 1..40 {
        term = mul3(&term, &xs).map(|r| r.map(|v| v / k as f64));
        for i in 0..3 {
            for j in 0..3 {
                sum[i][j] += term[i][j];
            }
        }
        if norm3(&term) <= f64::EPSILON * 1e-3 * norm3(&sum) {
            break;
        }
    }
    for _ in 0..squarings {
        sum = mul3(&sum, &sum);
    }
    sum
}

/// Exact ZOH discretization of ω̇ = A ω + b v, b = (0, 1): Φ = e^{A Ts}, Γ = ∫₀^Ts e^{A s} ds b,
/// from the exponential of the augmented matrix [[A, b], [0, 0]] Ts (Van Loan).
pub fn zoh(a: [[f64; 2]; 2], ts: f64) -> ([[f64; 2]; 2], [f64; 2]) {
    let x: M3 = [
        [a[0][0] * ts, a[0][1] * ts, 0.0],
        [a[1][0] * ts, a[1][1] * ts, ts],
        [0.0, 0.0, 0.0],
    ];
    let e = expm3(&x);
    ([[e[0][0], e[0][1]], [e[1][0], e[1][1]]], [e[0][2], e[1][2]])
}

/// One channel's constants (in the law's precision) and its held v.
#[derive(Clone, Copy, Debug)]
pub struct DiscreteChannel<R> {
    eta: R,
    /// Φ_i, Γ_i.
    phi: [[R; 2]; 2],
    gamma: [R; 2],
    /// S_i in ω coordinates (scaled, `S_i[1] = 1`).
    s: [R; 2],
    /// S_iᵀΓ_i, the divisor of the law (constant).
    sg: R,
    /// v_i held since the last sample instant.
    held: R,
    /// Δu_i of the full reaching step while a sample instant is limited ([`limit_reaching`]).
    scratch: R,
}

impl<R: Float> DiscreteChannel<R> {
    /// ZOH of A_i* at Ts and the surface of ξ^i(z) = z + ξ0 in ω coordinates; `None` when the
    /// sampled channel is not controllable at Ts (reported as [`LawError::Degenerate`]).
    pub fn new(alpha: [f64; 2], xi0: f64, eta: f64, ts: f64) -> Option<Self> {
        let (f, g) = zoh(a_star(alpha), ts);
        // Controllability matrix C = [Γ, ΦΓ]; p1 = row 2 of C⁻¹, p2 = p1 Φ (companion form).
        let fg = [
            f[0][0] * g[0] + f[0][1] * g[1],
            f[1][0] * g[0] + f[1][1] * g[1],
        ];
        let det = g[0] * fg[1] - fg[0] * g[1];
        let p1 = [-g[1] / det, g[0] / det];
        let p2 = [
            p1[0] * f[0][0] + p1[1] * f[1][0],
            p1[0] * f[0][1] + p1[1] * f[1][1],
        ];
        let raw = [xi0 * p1[0] + p2[0], xi0 * p1[1] + p2[1]];
        if !(det.is_finite() && det != 0.0 && raw[1].is_finite() && libm::fabs(raw[1]) > 1e-300) {
            return None;
        }
        let r = R::from_f64;
        let (gamma, s) = (g.map(r), [r(raw[0] / raw[1]), R::ONE]);
        Some(DiscreteChannel {
            eta: r(eta),
            phi: f.map(|row| row.map(r)),
            gamma,
            s,
            sg: s[0] * gamma[0] + s[1] * gamma[1],
            held: R::ZERO,
            scratch: R::ZERO,
        })
    }

    /// A placeholder (all zeros) for filling an array before the channels are built.
    const ZERO: Self = DiscreteChannel {
        eta: R::ZERO,
        phi: [[R::ZERO; 2]; 2],
        gamma: [R::ZERO; 2],
        s: [R::ZERO; 2],
        sg: R::ZERO,
        held: R::ZERO,
        scratch: R::ZERO,
    };

    /// σ_i = S_iᵀ ω_i.
    pub fn sigma(&self, w: [R; 2]) -> R {
        self.s[0] * w[0] + self.s[1] * w[1]
    }

    /// v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i] at ω_i (a sample instant's v).
    pub fn law(&self, w: [R; 2]) -> R {
        self.law_at(w, self.sigma(w))
    }

    /// [`DiscreteChannel::law`] with σ_i = S_iᵀ ω_i already formed.
    fn law_at(&self, w: [R; 2], sigma: R) -> R {
        -(self.drift(w) + self.eta * sigma) / self.sg
    }

    /// Φ_i ω_i: the channel one sample period on with v_i = 0 (the nominal pole-placed loop).
    pub(crate) fn free(&self, w: [R; 2]) -> [R; 2] {
        let f = self.phi;
        [
            f[0][0] * w[0] + f[0][1] * w[1],
            f[1][0] * w[0] + f[1][1] * w[1],
        ]
    }

    /// S_iᵀ(Φ_i − I)ω_i: how much σ_i moves in one sample period with v_i = 0.
    fn drift(&self, w: [R; 2]) -> R {
        let (s, f) = (self.s, self.free(w));
        let fw = [f[0] - w[0], f[1] - w[1]];
        s[0] * fw[0] + s[1] * fw[1]
    }

    /// The v_i that holds σ_i where it is over the next sample period on the nominal system,
    /// −(S_iᵀΓ_i)⁻¹ S_iᵀ(Φ_i − I)ω_i (the law with η = 0: no reaching).
    pub(crate) fn hold(&self, w: [R; 2]) -> R {
        -self.drift(w) / self.sg
    }

    /// The v_i that takes σ_i from `sigma` to `next` over the next sample period on the nominal
    /// system: (S_iᵀΓ_i)⁻¹[next − σ_i − S_iᵀ(Φ_i − I)ω_i].
    pub(crate) fn toward(&self, w: [R; 2], sigma: R, next: R) -> R {
        (next - sigma - self.drift(w)) / self.sg
    }

    /// The surface S_i in ω coordinates (scaled so that `S_i[1] = 1`).
    pub fn surface(&self) -> [R; 2] {
        self.s
    }

    /// Φ_i and Γ_i.
    pub fn discretization(&self) -> ([[R; 2]; 2], [R; 2]) {
        (self.phi, self.gamma)
    }

    /// The v_i currently held.
    pub fn held(&self) -> R {
        self.held
    }
}

/// The sample clock of the discrete law: period Ts (s) and the index of the held sample.
#[derive(Clone, Copy, Debug)]
pub struct SampleClock {
    ts: f64,
    last: Option<i64>,
}

impl SampleClock {
    /// A clock of period `ts` (s) that has not sampled yet.
    pub fn new(ts: f64) -> Result<Self, LawError> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(LawError::SamplePeriod(ts));
        }
        Ok(SampleClock { ts, last: None })
    }

    /// The index k of the sample period containing t (t = k Ts starts period k).
    pub fn index(&self, t: f64) -> i64 {
        libm::floor(t / self.ts + 1e-9) as i64
    }

    /// True when t is in a sample period not yet sampled (then it is marked sampled).
    pub fn tick(&mut self, t: f64) -> bool {
        let k = self.index(t);
        let sample = self.last != Some(k);
        self.last = Some(k);
        sample
    }

    /// Forgets the last sample.
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Ts, s.
    pub fn period(&self) -> f64 {
        self.ts
    }
}

/// Discrete sliding mode (42)–(52) for m channels: the channels (with their held v) in `C`,
/// the Λ workspace in `W`, ZOH on v with the sample clock t = k Ts.
#[derive(Clone, Debug)]
pub struct DiscreteSmc<C, W> {
    clock: SampleClock,
    channels: C,
    feedback: Feedback<W>,
}

impl<C, W> DiscreteSmc<C, W> {
    /// From its clock, its channels and the Λ workspace (m² values when m ≥ 3).
    pub fn from_parts(clock: SampleClock, channels: C, lu: W) -> Self {
        DiscreteSmc {
            clock,
            channels,
            feedback: Feedback::new(lu),
        }
    }

    /// The channels.
    pub fn channel_list<R>(&self) -> &[DiscreteChannel<R>]
    where
        C: AsRef<[DiscreteChannel<R>]>,
    {
        self.channels.as_ref()
    }

    /// The sample clock.
    pub fn clock(&self) -> &SampleClock {
        &self.clock
    }
}

/// Channel i's design, or [`LawError::Degenerate`].
fn channel<R: Float>(
    i: usize,
    alpha: [f64; 2],
    xi0: f64,
    eta: f64,
    ts: f64,
) -> Result<DiscreteChannel<R>, LawError> {
    DiscreteChannel::new(alpha, xi0, eta, ts).ok_or(LawError::Degenerate { channel: i })
}

impl<R: Float, const M: usize> DiscreteSmc<[DiscreteChannel<R>; M], Square<R, M>> {
    /// Per channel i of M: `alpha[i] = [α0, α1]` of the pole placement, ξ0_i of (44), η_i of
    /// (46); the sampling period Ts (s).
    pub fn new(
        alpha: &[[f64; 2]; M],
        xi0: &[f64; M],
        eta: &[f64; M],
        ts: f64,
    ) -> Result<Self, LawError> {
        let clock = SampleClock::new(ts)?;
        let mut channels = [DiscreteChannel::ZERO; M];
        for (i, c) in channels.iter_mut().enumerate() {
            *c = channel(i, alpha[i], xi0[i], eta[i], ts)?;
        }
        Ok(Self::from_parts(clock, channels, Square::default()))
    }
}

#[cfg(feature = "alloc")]
impl<R: Float> DiscreteSmc<alloc::vec::Vec<DiscreteChannel<R>>, alloc::vec::Vec<R>> {
    /// Per channel i (m = `alpha.len()`, chosen at run time): as [`DiscreteSmc::new`].
    ///
    /// # Panics
    /// When `xi0` or `eta` does not have m values.
    pub fn from_slices(
        alpha: &[[f64; 2]],
        xi0: &[f64],
        eta: &[f64],
        ts: f64,
    ) -> Result<Self, LawError> {
        let m = alpha.len();
        crate::law::check_channels(m, &[("xi0", xi0.len()), ("eta", eta.len())]);
        let clock = SampleClock::new(ts)?;
        let channels = (0..m)
            .map(|i| channel(i, alpha[i], xi0[i], eta[i], ts))
            .collect::<Result<_, _>>()?;
        Ok(Self::from_parts(
            clock,
            channels,
            crate::pole_placement::workspace(m),
        ))
    }
}

impl<C, W> DiscreteSmc<C, W> {
    /// One tick, the reaching step limited at a sample instant when `limits` are given.
    fn step<R: Float>(
        &mut self,
        t: f64,
        g: &GainsView<'_, R>,
        dx: &[R],
        limits: Option<&Limits<'_, R>>,
        mut out: Output<'_, R>,
    ) where
        C: AsMut<[DiscreteChannel<R>]>,
        W: AsMut<[R]>,
    {
        let channels = self.channels.as_mut();
        check_sizes(channels.len(), g, dx, &out);
        let sample = self.clock.tick(t);
        for (i, c) in channels.iter_mut().enumerate() {
            let w = omega_channel(g, dx, i);
            let sigma = c.sigma(w);
            if sample {
                c.held = c.law_at(w, sigma);
                if limits.is_some() {
                    out.v[i] = c.hold(w);
                }
            }
            if !(sample && limits.is_some()) {
                out.v[i] = c.held;
            }
            out.sigma[i] = sigma;
        }
        match limits.filter(|_| sample) {
            Some(l) => {
                limit_reaching(channels, &mut self.feedback, g, dx, l, &mut out);
            }
            None => self.feedback.apply(g, dx, out.v, out.du),
        }
    }
}

impl<R: Float, C, W> Law<R> for DiscreteSmc<C, W>
where
    C: AsRef<[DiscreteChannel<R>]> + AsMut<[DiscreteChannel<R>]>,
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
            c.held = R::ZERO;
        }
    }
    fn name(&self) -> &'static str {
        "discrete sliding mode"
    }
}

/// A channel whose v is held between sample instants: the held v_i and a scratch value.
pub(crate) trait Held<R> {
    /// (held v_i, scratch).
    fn held_mut(&mut self) -> (&mut R, &mut R);
}

impl<R> Held<R> for DiscreteChannel<R> {
    fn held_mut(&mut self) -> (&mut R, &mut R) {
        (&mut self.held, &mut self.scratch)
    }
}

/// The saturation-aware sample instant: on entry `out.v` holds v0 (no reaching: σ held) and
/// each channel's held v the full reaching step v1; on exit both hold v0 + κ(v1 − v0) and
/// `out.du` its Δu, with κ ∈ [0, 1] the largest fraction of the step that keeps every Δu_i
/// within `limits` ([`Limits::fraction`]; one κ for all channels, so the step keeps its
/// direction). κ = 1 gives Δu of v1 exactly, as the law without limits. Returns κ.
pub(crate) fn limit_reaching<R: Float, C: Held<R>, W: AsMut<[R]>>(
    channels: &mut [C],
    feedback: &mut Feedback<W>,
    g: &GainsView<'_, R>,
    dx: &[R],
    limits: &Limits<'_, R>,
    out: &mut Output<'_, R>,
) -> R {
    let m = channels.len();
    assert!(
        limits.lo.len() == m && limits.hi.len() == m,
        "limits sized for {m} channels"
    );
    feedback.apply(g, dx, out.v, out.du);
    for (i, c) in channels.iter_mut().enumerate() {
        let (held, scratch) = c.held_mut();
        *scratch = out.du[i];
        core::mem::swap(held, &mut out.v[i]);
    }
    // out.v = v1, held = v0, scratch = Δu0.
    feedback.apply(g, dx, out.v, out.du);
    let mut kappa = R::ONE;
    for (i, c) in channels.iter_mut().enumerate() {
        let f = limits.fraction(i, *c.held_mut().1, out.du[i]);
        if f < kappa {
            kappa = f;
        }
    }
    for (i, c) in channels.iter_mut().enumerate() {
        let (held, scratch) = c.held_mut();
        if kappa < R::ONE {
            out.v[i] = *held + kappa * (out.v[i] - *held);
            out.du[i] = *scratch + kappa * (out.du[i] - *scratch);
        }
        *held = out.v[i];
    }
    kappa
}

#[cfg(test)]
mod tests {
    use super::*;

    type One = DiscreteSmc<[DiscreteChannel<f64>; 1], Square<f64, 1>>;

    /// One tick of the paper's channel design (η = 1, ξ0 = −0.9, Ts = 10 ms) at t on ω = `w`
    /// (T = I, D = 0, Λ = 1: Δu = v), limited when `bounds` are given: (Δu, the law).
    fn tick(t: f64, w: [f64; 2], bounds: Option<(f64, f64)>) -> (f64, One) {
        let mut law = One::new(&[[100.0, 20.0]], &[-0.9], &[1.0], 0.01).unwrap();
        let g = GainsView::new(2, 1, &[1.0, 0.0, 0.0, 1.0], &[0.0; 2], &[1.0]);
        let (mut du, mut v, mut sigma) = ([0.0], [0.0], [0.0]);
        let out = Output {
            du: &mut du,
            v: &mut v,
            sigma: &mut sigma,
        };
        match bounds {
            Some((lo, hi)) => law.control_within(
                t,
                &g,
                &w,
                &Limits {
                    lo: &[lo],
                    hi: &[hi],
                },
                out,
            ),
            None => law.control(t, &g, &w, out),
        }
        (du[0], law)
    }

    #[test]
    fn a_saturation_aware_sample_reduces_eta_to_the_bound() {
        let w = [-0.0946, 1.0];
        let (free, law) = tick(0.0, w, None);
        let hold = law.channel_list()[0].hold(w);
        assert!(hold.abs() < 0.1 * free.abs(), "{hold}, {free}");
        // Bounds that do not bind: the law's own Δu, bit for bit.
        assert_eq!(tick(0.0, w, Some((-1e9, 1e9))).0.to_bits(), free.to_bits());
        // A bound at half of it: Δu at the bound, the held v is what was applied.
        let b = 0.5 * free.abs();
        let (du, law) = tick(0.0, w, Some((-b, b)));
        assert!((du.abs() - b).abs() < 1e-12 * b, "{du} vs {b}");
        assert_eq!(law.channel_list()[0].held(), du);
        // Already past the bound with the step adding to it: no reaching at all (κ = 0).
        let (du, _) = tick(0.0, w, Some((hold.abs() * 2.0 + 1.0, 1e9)));
        assert_eq!(du.to_bits(), hold.to_bits());
    }
}
