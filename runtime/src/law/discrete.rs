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
//! them, while the −Λ⁻¹DΔx part runs at the control rate (49). Ts in s; η_i and ξ0_i are
//! dimensionless; σ_i has the units of the continuous law's (N·m·s for a revolute joint, λ_i = 1).

use super::pole_placement::{a_star, omega_channel, Feedback};
use super::{check_channels, check_sizes, Law, LawError, LawOutput};
use crate::gains::Gains;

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
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// e^X for a 3×3 X by scaling and squaring with a Taylor series summed to machine precision.
fn expm3(x: &M3) -> M3 {
    let norm = norm3(x);
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let scale = 0.5_f64.powi(squarings);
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

/// One channel's constants.
#[derive(Clone, Debug)]
struct Channel {
    eta: f64,
    /// Φ_i, Γ_i.
    phi: [[f64; 2]; 2],
    gamma: [f64; 2],
    /// S_i in ω coordinates (scaled, `S_i[1] = 1`).
    s: [f64; 2],
}

impl Channel {
    /// ZOH of A_i* at Ts and the surface of ξ^i(z) = z + ξ0 in ω coordinates; `None` when the
    /// sampled channel is not controllable at Ts (reported as [`LawError::Degenerate`]).
    fn new(alpha: [f64; 2], xi0: f64, eta: f64, ts: f64) -> Option<Self> {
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
        if !(det.is_finite() && det != 0.0 && raw[1].is_finite() && raw[1].abs() > 1e-300) {
            return None;
        }
        Some(Channel {
            eta,
            phi: f,
            gamma: g,
            s: [raw[0] / raw[1], 1.0],
        })
    }

    /// σ_i = S_iᵀ ω_i.
    fn sigma(&self, w: [f64; 2]) -> f64 {
        self.s[0] * w[0] + self.s[1] * w[1]
    }

    /// v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i].
    fn law(&self, w: [f64; 2]) -> f64 {
        let (s, f, g) = (self.s, self.phi, self.gamma);
        let sg = s[0] * g[0] + s[1] * g[1];
        let fw = [
            f[0][0] * w[0] + f[0][1] * w[1] - w[0],
            f[1][0] * w[0] + f[1][1] * w[1] - w[1],
        ];
        let sfw = s[0] * fw[0] + s[1] * fw[1];
        -(sfw + self.eta * self.sigma(w)) / sg
    }
}

/// Discrete sliding mode (42)–(52) for m channels, ZOH on v with the sample clock t = k Ts.
#[derive(Clone, Debug)]
pub struct DiscreteSmc {
    ts: f64,
    channels: Vec<Channel>,
    /// Sample index of the held v.
    last: Option<i64>,
    held_v: Vec<f64>,
    feedback: Feedback,
}

impl DiscreteSmc {
    /// Per channel i (m = `alpha.len()`): `alpha[i] = [α0, α1]` of the pole placement, ξ0_i of
    /// (44), η_i of (46); the sampling period Ts (s).
    ///
    /// # Panics
    /// When `xi0` or `eta` does not have m values.
    pub fn new(alpha: &[[f64; 2]], xi0: &[f64], eta: &[f64], ts: f64) -> Result<Self, LawError> {
        let m = alpha.len();
        check_channels(m, &[("xi0", xi0), ("eta", eta)]);
        if !(ts.is_finite() && ts > 0.0) {
            return Err(LawError::SamplePeriod(ts));
        }
        let channels = (0..m)
            .map(|i| {
                Channel::new(alpha[i], xi0[i], eta[i], ts)
                    .ok_or(LawError::Degenerate { channel: i })
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            ts,
            channels,
            last: None,
            held_v: vec![0.0; m],
            feedback: Feedback::new(m),
        })
    }

    /// The surface S_i in ω coordinates (scaled so that `S_i[1] = 1`).
    pub fn surface(&self, i: usize) -> [f64; 2] {
        self.channels[i].s
    }

    /// Φ_i and Γ_i.
    pub fn discretization(&self, i: usize) -> ([[f64; 2]; 2], [f64; 2]) {
        (self.channels[i].phi, self.channels[i].gamma)
    }

    /// σ_i = S_iᵀ ω_i.
    pub fn sigma(&self, i: usize, w: [f64; 2]) -> f64 {
        self.channels[i].sigma(w)
    }

    /// v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i] for one channel at a sample instant.
    pub fn channel_law(&self, i: usize, w: [f64; 2]) -> f64 {
        self.channels[i].law(w)
    }

    /// The index k of the sample period containing t (t = k Ts starts period k).
    pub fn sample_index(&self, t: f64) -> i64 {
        (t / self.ts + 1e-9).floor() as i64
    }

    /// The v currently held (m values).
    pub fn held(&self) -> &[f64] {
        &self.held_v
    }
}

impl Law for DiscreteSmc {
    fn channels(&self) -> usize {
        self.channels.len()
    }
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        check_sizes(self.channels.len(), g, dx, out);
        let k = self.sample_index(t);
        let sample = self.last != Some(k);
        self.last = Some(k);
        for (i, c) in self.channels.iter().enumerate() {
            let w = omega_channel(g, dx, i);
            if sample {
                self.held_v[i] = c.law(w);
            }
            out.v[i] = self.held_v[i];
            out.sigma[i] = c.sigma(w);
        }
        self.feedback.apply(g, dx, &out.v, &mut out.du);
    }
    fn reset(&mut self) {
        self.last = None;
        self.held_v.fill(0.0);
    }
    fn name(&self) -> &'static str {
        "discrete sliding mode"
    }
}
